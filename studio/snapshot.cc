// The HTML snapshot: the compact trace JSON, the escaping, and the page assembled from the
// embedded viewer template (studio/snapshot_viewer.html holds the placeholders below).
#include "studio/snapshot.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/file_io.h"
#include "base/html_escape.h"
#include "engine/image_io.h"
#include "policy/model_config.h"
#include "policy/trace_json.h"

namespace gos {

namespace {

using Json = nlohmann::ordered_json;

// The template's placeholders, each replaced once.
constexpr std::string_view kTitlePlaceholder = "<!--GOS:TITLE-->";
constexpr std::string_view kStylePlaceholder = "/*GOS:STYLE*/";
constexpr std::string_view kScriptPlaceholder = "/*GOS:SCRIPT*/";
constexpr std::string_view kTracePlaceholder = "/*GOS:TRACE*/";

// The heatmap as bytes scaled to its maximum: the page only shows it, and 8 bits are a fifth
// of the JSON numbers' size (a 48 x 48 heatmap: 3 kB of base64 instead of ~23 kB).
std::vector<uint8_t> QuantiseHeatmap(const std::vector<double>& heatmap, double max_value) {
  std::vector<uint8_t> bytes(heatmap.size(), 0);
  if (!(max_value > 0)) return bytes;
  for (size_t i = 0; i < heatmap.size(); ++i) {
    const double scaled = std::clamp(heatmap[i] / max_value, 0.0, 1.0) * 255.0;
    bytes[i] = static_cast<uint8_t>(std::lround(scaled));
  }
  return bytes;
}

Json ViewJson(const TraceView& view) {
  Json json;
  json["camera"] = view.camera;
  json["width"] = view.width;
  json["height"] = view.height;
  json["segments"] = Json::array();
  for (const TraceSegment& segment : view.segments) {
    json["segments"].push_back(
        {{"name", segment.name}, {"area_px", segment.area_px}, {"bbox_px", segment.bbox_px}});
  }
  json["blocks"] = Json::array();
  for (const TraceBlock& block : view.blocks) json["blocks"].push_back(TraceBlockJson(block));
  const double heatmap_max =
      view.heatmap.empty() ? 0.0 : *std::max_element(view.heatmap.begin(), view.heatmap.end());
  json["heatmap_size"] = view.heatmap.empty() ? 0 : view.heatmap_size;
  json["heatmap_max"] = heatmap_max;
  json["heatmap_u8"] = EncodeBase64(QuantiseHeatmap(view.heatmap, heatmap_max));
  json["argmax_px"] = view.argmax_px;
  json["labels"] = RunLengthPairs(view.labels);
  json["rgb_png"] = EncodeBase64(view.rgb_png);
  return json;
}

Json StepJson(const Trace& step) {
  Json json;
  json["step"] = step.step;
  json["model"] = step.model;
  json["config"] = step.config;
  json["schedule"] = step.schedule;
  json["segment_source"] = step.segment_source;
  json["task"] = step.task;
  json["variant"] = step.variant;
  json["language"] = step.language;
  json["seed"] = step.seed;
  const TraceAction& action = step.action;
  json["action"] = {
      {"target_W", {action.target_W.x(), action.target_W.y(), action.target_W.z()}},
      {"euler_xyz_deg",
       {action.euler_xyz_deg.x(), action.euler_xyz_deg.y(), action.euler_xyz_deg.z()}},
      {"gripper_open", action.gripper_open},
      {"ignore_collisions", action.ignore_collisions}};
  json["views"] = Json::array();
  for (const TraceView& view : step.views) json["views"].push_back(ViewJson(view));
  return json;
}

// JSON text made safe inside a <script> element: '<', '>' and '&' occur only inside JSON
// strings, where \u003c etc. read back as the same characters; so do U+2028 and U+2029 (line
// terminators to older JavaScript parsers).
std::string EscapeJsonForScript(const std::string& json) {
  std::string out;
  out.reserve(json.size() + json.size() / 64);
  for (size_t i = 0; i < json.size(); ++i) {
    const char c = json[i];
    if (c == '<') {
      out += "\\u003c";
    } else if (c == '>') {
      out += "\\u003e";
    } else if (c == '&') {
      out += "\\u0026";
    } else if (c == '\xE2' && i + 2 < json.size() && json[i + 1] == '\x80' &&
               (json[i + 2] == '\xA8' || json[i + 2] == '\xA9')) {
      out += json[i + 2] == '\xA8' ? "\\u2028" : "\\u2029";
      i += 2;
    } else {
      out += c;
    }
  }
  return out;
}

std::string DefaultTitle(const EpisodeTrace& trace) {
  if (trace.steps.empty()) return "GoS snapshot";
  const Trace& first = trace.steps.front();
  return "GoS snapshot: " + first.task + " (" + first.variant + ", seed " +
         std::to_string(first.seed) + ")";
}

}  // namespace

std::string SnapshotTraceJson(const EpisodeTrace& trace, const std::string& title) {
  Json json;
  json["title"] = title;
  json["steps"] = Json::array();
  for (const Trace& step : trace.steps) json["steps"].push_back(StepJson(step));
  if (trace.outcome) {
    json["outcome"] = {{"success", trace.outcome->success},
                       {"reason", trace.outcome->reason},
                       {"steps", trace.outcome->steps}};
  } else {
    json["outcome"] = nullptr;
  }
  // Invalid UTF-8 in a part name becomes U+FFFD rather than an exception.
  return EscapeJsonForScript(json.dump(-1, ' ', false, Json::error_handler_t::replace));
}

std::string BuildSnapshotHtml(const EpisodeTrace& trace, const std::string& title,
                              const std::string& checks_html) {
  const std::string_view page = SnapshotViewerHtml();
  const std::pair<std::string_view, std::string> replacements[] = {
      {kTitlePlaceholder, EscapeHtml(title)},
      {kStylePlaceholder, std::string(SnapshotViewerCss())},
      {kScriptPlaceholder, std::string(SnapshotViewerJs())},
      {kTracePlaceholder, SnapshotTraceJson(trace, title)},
  };
  // One pass over the template, so that nothing substituted is searched again.
  std::string html;
  html.reserve(page.size() + replacements[2].second.size() + replacements[3].second.size());
  size_t position = 0;
  while (position < page.size()) {
    size_t next = std::string_view::npos;
    const std::pair<std::string_view, std::string>* found = nullptr;
    for (const auto& replacement : replacements) {
      const size_t at = page.find(replacement.first, position);
      if (at < next) {
        next = at;
        found = &replacement;
      }
    }
    if (found == nullptr) {
      html.append(page.substr(position));
      break;
    }
    html.append(page.substr(position, next - position));
    html.append(found->second);
    position = next + found->first.size();
  }
  if (!checks_html.empty()) {
    const size_t body = html.find("<body>");
    GOS_CHECK(body != std::string::npos);
    html.insert(body + std::string_view("<body>").size(), "\n" + checks_html);
  }
  return html;
}

void WriteSnapshot(const std::filesystem::path& out, const EpisodeTrace& trace,
                   const std::string& title, const std::string& checks_html) {
  WriteTextFileAtomically(
      out, BuildSnapshotHtml(trace, title.empty() ? DefaultTitle(trace) : title, checks_html));
}

}  // namespace gos
