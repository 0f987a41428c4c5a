// The HTML report of `gos diagnose` (policy/diagnosis.h, section 4): inline CSS and SVG only.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "base/html_escape.h"
#include "policy/diagnosis.h"

namespace gos {

namespace {

std::string Format(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof(text), format, value);
  return text;
}

// Translation error (mm, log scale) per step, one polyline per episode: green for successes.
std::string ErrorPlotSvg(const std::vector<const DiagnosedEpisode*>& episodes, int max_steps) {
  constexpr int kWidth = 520, kHeight = 200, kLeft = 48, kBottom = 24, kTop = 8, kRight = 8;
  const double plot_w = kWidth - kLeft - kRight, plot_h = kHeight - kTop - kBottom;
  const double log_min = std::log10(1.0), log_max = std::log10(1000.0);  // 1 mm .. 1 m
  const auto x_of = [&](int step) { return kLeft + plot_w * step / std::max(1, max_steps - 1); };
  const auto y_of = [&](double mm) {
    const double l = std::clamp(std::log10(std::max(mm, 1.0)), log_min, log_max);
    return kTop + plot_h * (1 - (l - log_min) / (log_max - log_min));
  };
  std::string svg = "<svg class=\"plot\" width=\"" + std::to_string(kWidth) + "\" height=\"" +
                    std::to_string(kHeight) + "\" role=\"img\" aria-label=\"translation error " +
                    "per step\">";
  for (const double mm : {1.0, 10.0, 30.0, 100.0, 1000.0}) {
    const double y = y_of(mm);
    svg += "<line x1=\"" + std::to_string(kLeft) + "\" x2=\"" + std::to_string(kWidth - kRight) +
           "\" y1=\"" + Format("%.1f", y) + "\" y2=\"" + Format("%.1f", y) +
           "\" class=\"grid\"/><text x=\"2\" y=\"" + Format("%.1f", y + 4) + "\">" +
           Format("%.0f", mm) + " mm</text>";
  }
  for (int step = 0; step < max_steps; step += std::max(1, max_steps / 10)) {
    svg += "<text x=\"" + Format("%.1f", x_of(step) - 3) + "\" y=\"" + std::to_string(kHeight - 6) +
           "\">" + std::to_string(step) + "</text>";
  }
  for (const DiagnosedEpisode* episode : episodes) {
    std::string points;
    for (const DiagnosedStep& step : episode->steps) {
      if (!step.diagnosis.has_reference) continue;
      points += Format("%.1f", x_of(step.step)) + "," +
                Format("%.1f", y_of(step.diagnosis.translation_error_m * 1000)) + " ";
    }
    if (points.empty()) continue;
    svg += "<polyline class=\"" + std::string(episode->result.success ? "ok" : "bad") +
           "\" points=\"" + points + "\"><title>seed " + std::to_string(episode->result.seed) +
           ": " + EscapeHtml(episode->cause) + "</title></polyline>";
  }
  return svg + "</svg>";
}

std::string CauseBarsSvg(const std::map<std::string, int>& causes, int total) {
  constexpr int kWidth = 360, kRow = 18;
  std::string svg = "<svg class=\"bars\" width=\"" + std::to_string(kWidth) + "\" height=\"" +
                    std::to_string(kRow * std::max<size_t>(1, causes.size()) + 4) + "\">";
  int row = 0;
  for (const auto& [cause, count] : causes) {
    const double w = 200.0 * count / std::max(1, total);
    const int y = row++ * kRow;
    svg += "<text x=\"0\" y=\"" + std::to_string(y + 13) + "\">" + EscapeHtml(cause) +
           "</text><rect x=\"120\" y=\"" + std::to_string(y + 3) + "\" width=\"" +
           Format("%.1f", w) + "\" height=\"12\" class=\"" + (cause == "success" ? "ok" : "bad") +
           "\"/><text x=\"" + Format("%.1f", 124 + w) + "\" y=\"" + std::to_string(y + 13) + "\">" +
           std::to_string(count) + "</text>";
  }
  return svg + "</svg>";
}

std::string StepTable(const DiagnosedEpisode& episode) {
  std::string html =
      "<table class=\"steps\"><tr><th>step</th><th>reference</th><th>error mm</th>"
      "<th>rot deg</th><th>gripper</th><th>executor</th><th>stuck</th><th>anchored on</th></tr>";
  for (const DiagnosedStep& step : episode.steps) {
    const StepDiagnosis& d = step.diagnosis;
    const bool failing = step.step == episode.first_failing_step;
    html += std::string("<tr") + (failing ? " class=\"first\"" : "") + "><td>" +
            std::to_string(step.step) + "</td><td>" + EscapeHtml(d.reference_phase) +
            (d.reference_plan_index >= 0 ? " #" + std::to_string(d.reference_plan_index) : "") +
            "</td><td>" + (d.has_reference ? Format("%.0f", d.translation_error_m * 1000) : "-") +
            "</td><td>" +
            (d.has_reference ? Format("%.0f", d.rotation_error_rad * 57.29577951308232) : "-") +
            "</td><td>" + (d.gripper_agrees ? "agrees" : "<b>differs</b>") + "</td><td>" +
            EscapeHtml(d.executor) + "</td><td>" + (d.stuck ? "stuck" : "") + "</td><td>" +
            (step.anchor ? EscapeHtml(step.anchor->camera + ": " + step.anchor->segment) +
                               Format(" (p %.2f)", step.anchor->probability) +
                               (step.anchor->gated ? " gated" : "")
                         : std::string()) +
            "</td></tr>";
  }
  return html + "</table>";
}

constexpr char kStyle[] =
    "body{font:14px system-ui,sans-serif;margin:24px;color:#222}"
    "table{border-collapse:collapse;margin:8px 0}td,th{border:1px solid #ccc;padding:2px 6px;"
    "text-align:right}th{background:#f3f3f3}td:first-child,th:first-child{text-align:left}"
    ".plot text,.bars text{font-size:11px;fill:#555}.grid{stroke:#ddd}"
    "polyline{fill:none;stroke-width:1.5;opacity:.7}polyline.ok{stroke:#2a8a3a}"
    "polyline.bad{stroke:#c0392b}rect.ok{fill:#2a8a3a}rect.bad{fill:#c0392b}"
    "tr.first td{background:#fde2e0}details{margin:2px 0}summary{cursor:pointer}"
    "section{border-top:1px solid #ddd;margin-top:16px}";

}  // namespace

std::string DiagnosisReportHtml(const DiagnosisResults& results) {
  std::map<std::string, std::vector<const DiagnosedEpisode*>> by_task;
  std::vector<std::string> order;
  for (const DiagnosedEpisode& episode : results.episodes) {
    if (!by_task.count(episode.result.task)) order.push_back(episode.result.task);
    by_task[episode.result.task].push_back(&episode);
  }
  std::string html = "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>gos diagnose: " +
                     EscapeHtml(results.model) + "</title><style>" + kStyle +
                     "</style></head><body>";
  html += "<h1>gos diagnose</h1><p>model <b>" + EscapeHtml(results.model) + "</b>" +
          (results.checkpoint.empty() ? "" : ", checkpoint " + EscapeHtml(results.checkpoint)) +
          ", up to " + std::to_string(results.max_steps) + " keyframe steps, " +
          std::to_string(results.camera_size_px) +
          " px cameras. Each step compares the policy's action with the scripted expert's next "
          "keyframe from the same state. A step fails when its target is &gt; 30 mm or its "
          "rotation &gt; 20&deg; from the reference, its gripper disagrees, or the executor did "
          "not reach it.</p>";
  html +=
      "<table><tr><th>task</th><th>episodes</th><th>success</th><th>median step-0 error mm"
      "</th><th>median first failing step</th></tr>";
  for (const std::string& task : order) {
    const auto& list = by_task[task];
    int successes = 0;
    std::vector<double> step0, first;
    for (const DiagnosedEpisode* e : list) {
      successes += e->result.success;
      if (!e->steps.empty() && e->steps[0].diagnosis.has_reference) {
        step0.push_back(e->steps[0].diagnosis.translation_error_m * 1000);
      }
      if (e->first_failing_step >= 0) first.push_back(e->first_failing_step);
    }
    const auto median = [](std::vector<double> v) {
      if (v.empty()) return std::string("-");
      std::sort(v.begin(), v.end());
      return Format("%.0f", v[v.size() / 2]);
    };
    html += "<tr><td>" + EscapeHtml(task) + "</td><td>" + std::to_string(list.size()) +
            "</td><td>" + std::to_string(successes) + " (" +
            Format("%.0f", 100.0 * successes / list.size()) + "%)</td><td>" + median(step0) +
            "</td><td>" + median(first) + "</td></tr>";
  }
  html += "</table>";
  for (const std::string& task : order) {
    const auto& list = by_task[task];
    std::map<std::string, int> causes;
    for (const DiagnosedEpisode* e : list) ++causes[e->cause];
    html += "<section><h2>" + EscapeHtml(task) + "</h2><h3>Translation error per step</h3>" +
            ErrorPlotSvg(list, results.max_steps) + "<h3>Causes</h3>" +
            CauseBarsSvg(causes, static_cast<int>(list.size())) + "<h3>Episodes</h3>";
    for (const DiagnosedEpisode* e : list) {
      html += "<details><summary>seed " + std::to_string(e->result.seed) + " (" +
              VariantName(e->result.variant) + "): " + EscapeHtml(e->cause) +
              (e->first_failing_step >= 0
                   ? ", first failing step " + std::to_string(e->first_failing_step)
                   : "") +
              " &mdash; " + EscapeHtml(e->result.reason) + "</summary>" + StepTable(*e) +
              "</details>";
    }
    html += "</section>";
  }
  return html + "</body></html>\n";
}

}  // namespace gos
