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
#include "studio/trace_review.h"
#include "studio/visual_style.h"

namespace gos {

namespace {

using Json = nlohmann::ordered_json;

// The template's placeholders, each replaced once.
constexpr std::string_view kTitlePlaceholder = "<!--GOS:TITLE-->";
constexpr std::string_view kStylePlaceholder = "/*GOS:STYLE*/";
constexpr std::string_view kScriptPlaceholder = "/*GOS:SCRIPT*/";
constexpr std::string_view kTracePlaceholder = "/*GOS:TRACE*/";

// The heatmap as its heat levels (studio/visual_style.h HeatmapLevel, the rule every surface
// draws with) times 255, rounded: the page only shows it, and 8 bits are a fifth of the JSON
// numbers' size (a 48 x 48 heatmap: 3 kB of base64 instead of ~23 kB).
std::vector<uint8_t> QuantiseHeatmap(const std::vector<double>& heatmap) {
  const HeatmapRange range = HeatmapRangeOf(heatmap);
  std::vector<uint8_t> bytes(heatmap.size(), 0);
  for (size_t i = 0; i < heatmap.size(); ++i) {
    bytes[i] = static_cast<uint8_t>(std::lround(HeatmapLevel(heatmap[i], range) * 255.0));
  }
  return bytes;
}

Json PixelJson(const std::optional<std::array<double, 2>>& pixel) {
  if (!pixel) return nullptr;
  return {(*pixel)[0], (*pixel)[1]};
}

Json ActionJson(const TraceAction& action) {
  return {{"target_W", {action.target_W.x(), action.target_W.y(), action.target_W.z()}},
          {"euler_xyz_deg",
           {action.euler_xyz_deg.x(), action.euler_xyz_deg.y(), action.euler_xyz_deg.z()}},
          {"gripper_open", action.gripper_open},
          {"ignore_collisions", action.ignore_collisions}};
}

Json ResultJson(const Trace& step) {
  if (!step.result) return nullptr;
  const TraceStepResult& r = *step.result;
  return {{"reference", r.reference ? ActionJson(*r.reference) : Json(nullptr)},
          {"reference_phase", r.reference_phase},
          {"translation_error_mm", r.translation_error_mm},
          {"rotation_error_deg", r.rotation_error_deg},
          {"gripper_agrees", r.gripper_agrees},
          {"collision_agrees", r.collision_agrees},
          {"executor", r.executor},
          {"executor_error_mm", r.executor_error_mm},
          {"stuck", r.stuck},
          {"check", r.check},
          {"fails", StepFails(r)},
          {"line", StepResultLine(step)}};
}

Json GoalPartsJson(const Trace& step, const std::vector<std::string>& parts) {
  Json tracks = Json::array();
  for (const GoalPartTrack& track : TrackGoalParts(step, parts)) {
    Json blocks = Json::array();
    for (const GoalPartCell& cell : track.blocks) {
      blocks.push_back({{"state", GoalPartStateName(cell.state)},
                        {"token", cell.token},
                        {"with", cell.with},
                        {"pruned_in_block", cell.pruned_in_block},
                        {"score", cell.score}});
    }
    tracks.push_back({{"part", track.part},
                      {"camera", track.camera},
                      {"segments", track.segments},
                      {"first_background_block", track.first_background_block},
                      {"pruned_block", track.pruned_block},
                      {"summary", GoalPartSummary(track)},
                      {"blocks", blocks}});
  }
  return tracks;
}

Json ViewJson(const Trace& step, const TraceView& view) {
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
  const HeatmapRange range = HeatmapRangeOf(view.heatmap);
  json["heatmap_size"] = view.heatmap.empty() ? 0 : view.heatmap_size;
  json["heatmap_min"] = range.min_value;
  json["heatmap_max"] = range.max_value;
  json["heatmap_u8"] = EncodeBase64(QuantiseHeatmap(view.heatmap));
  json["argmax_px"] = view.argmax_px;
  // The targets where the rig camera sees them (the wrist: null): the policy's 3D target and
  // the expert's reference; an expert step's own action is its reference.
  const bool expert = step.model == kExpertTraceModel;
  json["predicted_px"] =
      expert ? Json(nullptr) : PixelJson(ProjectToView(view, step.action.target_W));
  const std::optional<TraceAction> reference =
      expert ? std::optional<TraceAction>(step.action)
             : (step.result ? step.result->reference : std::nullopt);
  json["reference_px"] =
      reference ? PixelJson(ProjectToView(view, reference->target_W)) : Json(nullptr);
  json["labels"] = RunLengthPairs(view.labels);
  json["rgb_png"] = EncodeBase64(view.rgb_png);
  return json;
}

Json StepInfluenceJson(const StepInfluence& influence) {
  Json segments = Json::array();
  for (const SegmentInfluence& s : influence.segments) {
    segments.push_back(
        {{"camera", s.camera},
         {"segment", s.segment},
         {"name", s.name},
         {"pruned_in_block", s.pruned_in_block},
         {"target_shift_mm", s.target_shift_mm},
         {"heatmap_change", s.heatmap_change},
         {"kept_target_shift_mm", s.kept_computed ? Json(s.kept_target_shift_mm) : Json(nullptr)}});
  }
  Json pruned = Json::array();
  for (const SegmentInfluence& s : ListInfluentialPruned(influence)) {
    pruned.push_back(
        {{"camera", s.camera},
         {"segment", s.segment},
         {"name", s.name},
         {"pruned_in_block", s.pruned_in_block},
         {"target_shift_mm", s.target_shift_mm},
         {"kept_target_shift_mm", s.kept_computed ? Json(s.kept_target_shift_mm) : Json(nullptr)}});
  }
  return {{"segments", segments}, {"influential_pruned", pruned}};
}

Json StepJson(const Trace& step, const std::vector<std::string>& goal_parts,
              const StepInfluence* influence) {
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
  json["action"] = ActionJson(step.action);
  json["result"] = ResultJson(step);
  json["anchor_line"] = step.anchor ? Json(AnchorLine(step)) : Json(nullptr);
  json["goal_parts"] = GoalPartsJson(step, goal_parts);
  json["influence"] = influence ? StepInfluenceJson(*influence) : Json(nullptr);
  json["views"] = Json::array();
  for (const TraceView& view : step.views) json["views"].push_back(ViewJson(step, view));
  return json;
}

// One trace's part of the page: its steps, outcome, first failing step and goal parts.
Json EpisodeJson(const EpisodeTrace& trace, const std::string& name,
                 const InfluenceReport* influence) {
  Json json;
  json["name"] = name;
  const std::vector<std::string> goal_parts =
      trace.steps.empty() ? std::vector<std::string>{} : GoalPartsOfTask(trace.steps[0].task);
  json["goal_parts"] = goal_parts;
  json["steps"] = Json::array();
  for (const Trace& step : trace.steps) {
    const StepInfluence* step_influence = nullptr;
    if (influence) {
      for (const StepInfluence& candidate : influence->steps) {
        if (candidate.step == step.step) step_influence = &candidate;
      }
    }
    json["steps"].push_back(StepJson(step, goal_parts, step_influence));
  }
  if (trace.outcome) {
    json["outcome"] = {{"success", trace.outcome->success},
                       {"reason", trace.outcome->reason},
                       {"steps", trace.outcome->steps}};
  } else {
    json["outcome"] = nullptr;
  }
  json["first_failing_step"] = FirstFailingStep(trace);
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

std::string SnapshotTraceJson(const EpisodeTrace& trace, const std::string& title,
                              const SnapshotExtras& extras) {
  Json json = EpisodeJson(trace, extras.name, extras.influence);
  json["title"] = title;
  json["compare"] =
      extras.compare ? EpisodeJson(*extras.compare, extras.compare_name, nullptr) : Json(nullptr);
  // Invalid UTF-8 in a part name becomes U+FFFD rather than an exception.
  return EscapeJsonForScript(json.dump(-1, ' ', false, Json::error_handler_t::replace));
}

std::string BuildSnapshotHtml(const EpisodeTrace& trace, const std::string& title,
                              const SnapshotExtras& extras) {
  const std::string_view page = SnapshotViewerHtml();
  const std::pair<std::string_view, std::string> replacements[] = {
      {kTitlePlaceholder, EscapeHtml(title)},
      {kStylePlaceholder, std::string(SnapshotViewerCss())},
      {kScriptPlaceholder, std::string(SnapshotViewerJs())},
      {kTracePlaceholder, SnapshotTraceJson(trace, title, extras)},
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
  if (!extras.checks_html.empty()) {
    const size_t body = html.find("<body>");
    GOS_CHECK(body != std::string::npos);
    html.insert(body + std::string_view("<body>").size(), "\n" + extras.checks_html);
  }
  return html;
}

void WriteSnapshot(const std::filesystem::path& out, const EpisodeTrace& trace,
                   const std::string& title, const SnapshotExtras& extras) {
  WriteTextFileAtomically(
      out, BuildSnapshotHtml(trace, title.empty() ? DefaultTitle(trace) : title, extras));
}

}  // namespace gos
