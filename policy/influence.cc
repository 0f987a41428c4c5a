// Counterfactual influence of segments (policy/influence.h).
#include "policy/influence.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/file_io.h"
#include "engine/image_io.h"

namespace gos {

namespace {

using Json = nlohmann::ordered_json;

std::string StepLabel(const Trace& step) { return "trace step " + std::to_string(step.step); }

PolicyView ViewFromTrace(const Trace& step, const TraceView& view, const InputCamera& input) {
  const std::string where = StepLabel(step) + ": view '" + view.camera + "'";
  if (view.rgb_png.empty() || view.depth_png.empty()) throw InputError(where + ": no images");
  const size_t pixels = static_cast<size_t>(view.width) * view.height;
  if (view.labels.size() != pixels) throw InputError(where + ": no label map");
  PolicyView out;
  Camera& camera = out.camera;
  camera.name = view.camera;
  camera.width = view.width;
  camera.height = view.height;
  camera.fx = input.fx;
  camera.fy = input.fy;
  camera.cx = input.cx;
  camera.cy = input.cy;
  camera.X_WorldCamera.matrix() = input.X_WorldCamera;
  const PngImage rgb = DecodePngBytes(view.rgb_png, where + " rgb");
  const PngImage depth = DecodePngBytes(view.depth_png, where + " depth");
  if (rgb.width != view.width || rgb.height != view.height || depth.width != view.width ||
      depth.height != view.height || depth.channels != 1 || rgb.channels < 3) {
    throw InputError(where + ": images are not the view's size");
  }
  out.frame.width = view.width;
  out.frame.height = view.height;
  out.frame.rgb.resize(pixels * 3);
  out.frame.depth_m.resize(pixels);
  const int shift = rgb.bit_depth == 16 ? 8 : 0;
  for (size_t p = 0; p < pixels; ++p) {
    for (int c = 0; c < 3; ++c) {
      out.frame.rgb[p * 3 + c] = static_cast<uint8_t>(rgb.samples[p * rgb.channels + c] >> shift);
    }
    out.frame.depth_m[p] = static_cast<float>(depth.samples[p] * 1e-3);
  }
  for (size_t s = 0; s < view.segments.size(); ++s) {
    const TraceSegment& traced = view.segments[s];
    Segment segment;
    segment.id = static_cast<int>(s);
    segment.name = traced.name;
    segment.part_id = static_cast<uint32_t>(s + 1);
    segment.area_px = traced.area_px;
    segment.bbox_px = traced.bbox_px;
    segment.mask.assign(pixels, 0);
    for (size_t p = 0; p < pixels; ++p) segment.mask[p] = view.labels[p] == static_cast<int>(s);
    out.segments.push_back(std::move(segment));
  }
  return out;
}

// Half the L1 distance between two heatmaps of one view (both sum to 1): in [0, 1].
double HeatmapDistance(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size() || a.empty()) return a.size() == b.size() ? 0.0 : 1.0;
  double sum = 0;
  for (size_t i = 0; i < a.size(); ++i) sum += std::abs(static_cast<double>(a[i]) - b[i]);
  return 0.5 * sum;
}

// The block (1-based) in which the traced pass pruned segment s of `view`, 0 if never.
int PrunedInBlock(const TraceView& view, int segment) {
  for (size_t b = 0; b < view.blocks.size(); ++b) {
    for (const TracePrunedToken& pruned : view.blocks[b].pruned) {
      if (std::find(pruned.members.begin(), pruned.members.end(), segment) !=
          pruned.members.end()) {
        return static_cast<int>(b) + 1;
      }
    }
  }
  return 0;
}

}  // namespace

PolicySample SampleFromTraceStep(const Trace& step, const StepInput& input) {
  if (input.cameras.size() != step.views.size()) {
    throw InputError(StepLabel(step) + ": the inputs hold " + std::to_string(input.cameras.size()) +
                     " cameras for " + std::to_string(step.views.size()) + " views");
  }
  PolicySample sample;
  sample.language = step.language;
  sample.proprio = input.proprio;
  sample.fine_pass = input.fine_pass;
  for (size_t v = 0; v < step.views.size(); ++v) {
    if (input.cameras[v].name != step.views[v].camera) {
      throw InputError(StepLabel(step) + ": input camera " + std::to_string(v) + " is '" +
                       input.cameras[v].name + "', the view '" + step.views[v].camera + "'");
    }
    sample.views.push_back(ViewFromTrace(step, step.views[v], input.cameras[v]));
  }
  return sample;
}

StepInput StepInputOfSample(const PolicySample& sample, int step) {
  StepInput input;
  input.step = step;
  input.proprio = sample.proprio;
  input.fine_pass = sample.fine_pass;
  for (size_t v = 0; v < sample.views.size(); ++v) {
    const Camera& camera = sample.views[v].camera;
    input.cameras.push_back(
        {camera.name, camera.fx, camera.fy, camera.cx, camera.cy, camera.X_WorldCamera.matrix()});
  }
  return input;
}

std::string EpisodeInputsJson(const EpisodeInputs& inputs) {
  Json json;
  json["format"] = "gos-inputs-1";
  json["steps"] = Json::array();
  for (const StepInput& step : inputs.steps) {
    Json cameras = Json::array();
    for (const InputCamera& c : step.cameras) {
      Json pose = Json::array();
      for (int i = 0; i < 16; ++i) pose.push_back(c.X_WorldCamera(i / 4, i % 4));
      cameras.push_back({{"name", c.name},
                         {"fx", c.fx},
                         {"fy", c.fy},
                         {"cx", c.cx},
                         {"cy", c.cy},
                         {"world_from_camera", pose}});
    }
    Json entry = {{"step", step.step}, {"proprio", step.proprio}, {"cameras", cameras}};
    if (step.fine_pass) entry["fine_pass"] = true;
    json["steps"].push_back(std::move(entry));
  }
  return json.dump() + "\n";
}

EpisodeInputs ParseEpisodeInputsJson(const std::string& text, const std::string& source_name) {
  EpisodeInputs inputs;
  try {
    const Json json = Json::parse(text);
    if (json.at("format") != "gos-inputs-1") {
      throw InputError(source_name + ": format is not gos-inputs-1");
    }
    for (const Json& step : json.at("steps")) {
      StepInput input;
      input.step = step.at("step").get<int>();
      input.proprio = step.at("proprio").get<std::vector<double>>();
      if (step.contains("fine_pass")) input.fine_pass = step.at("fine_pass").get<bool>();
      for (const Json& c : step.at("cameras")) {
        InputCamera camera;
        camera.name = c.at("name").get<std::string>();
        camera.fx = c.at("fx").get<double>();
        camera.fy = c.at("fy").get<double>();
        camera.cx = c.at("cx").get<double>();
        camera.cy = c.at("cy").get<double>();
        const std::vector<double> pose = c.at("world_from_camera").get<std::vector<double>>();
        if (pose.size() != 16)
          throw InputError(source_name + ": world_from_camera needs 16 numbers");
        for (int i = 0; i < 16; ++i) camera.X_WorldCamera(i / 4, i % 4) = pose[i];
        input.cameras.push_back(std::move(camera));
      }
      inputs.steps.push_back(std::move(input));
    }
  } catch (const Json::exception& error) {
    throw InputError(source_name + ": not an inputs file (" + std::string(error.what()) + ")");
  }
  return inputs;
}

InferSample RunPolicyOnSample(const Policy& policy) {
  return [&policy](const PolicySample& sample) { return policy.Infer({sample}).samples.at(0); };
}

double LargestTargetShiftMm(const SegmentInfluence& segment) {
  return segment.kept_computed ? std::max(segment.target_shift_mm, segment.kept_target_shift_mm)
                               : segment.target_shift_mm;
}

const char* CounterfactualName(Counterfactual kind) {
  return kind == Counterfactual::kDrop ? "drop" : "keep";
}

PolicySample CounterfactualSample(const PolicySample& full, int view, int segment,
                                  Counterfactual kind) {
  if (view < 0 || view >= static_cast<int>(full.views.size())) {
    throw InputError("counterfactual: no view " + std::to_string(view) + " (the sample has " +
                     std::to_string(full.views.size()) + ")");
  }
  const std::vector<Segment>& segments = full.views[view].segments;
  if (segment < 0 || segment >= static_cast<int>(segments.size())) {
    throw InputError("counterfactual: view " + std::to_string(view) + " has no segment " +
                     std::to_string(segment) + " (it has " + std::to_string(segments.size()) + ")");
  }
  PolicySample changed = full;
  PolicyView& changed_view = changed.views[view];
  if (kind == Counterfactual::kDrop) {
    changed_view.segments.erase(changed_view.segments.begin() + segment);
  } else {
    changed_view.forced_kept_segment_ids = {segments[segment].id};
  }
  return changed;
}

OutputChange CompareOutputs(const PolicySampleOutput& base, const PolicySampleOutput& changed) {
  OutputChange change;
  change.target_shift_mm = (changed.action.target_W - base.action.target_W).norm() * 1000;
  double distance = 0;
  const size_t maps = std::min(changed.heatmaps.size(), base.heatmaps.size());
  for (size_t m = 0; m < maps; ++m)
    distance += HeatmapDistance(changed.heatmaps[m], base.heatmaps[m]);
  change.heatmap_change = maps > 0 ? distance / maps : 0.0;
  change.gripper_changed = changed.action.gripper_open != base.action.gripper_open;
  return change;
}

StepInfluence ComputeStepInfluence(const Trace& step, const StepInput& input,
                                   const InferSample& infer) {
  const PolicySample full = SampleFromTraceStep(step, input);
  const PolicySampleOutput base = infer(full);
  StepInfluence influence;
  influence.step = step.step;
  for (size_t v = 0; v < step.views.size(); ++v) {
    const TraceView& view = step.views[v];
    for (size_t s = 0; s < view.segments.size(); ++s) {
      const int view_index = static_cast<int>(v), segment_index = static_cast<int>(s);
      SegmentInfluence entry;
      entry.camera = view.camera;
      entry.segment = segment_index;
      entry.name = view.segments[s].name;
      entry.area_px = view.segments[s].area_px;
      entry.pruned_in_block = PrunedInBlock(view, segment_index);
      const OutputChange dropped = CompareOutputs(
          base,
          infer(CounterfactualSample(full, view_index, segment_index, Counterfactual::kDrop)));
      entry.target_shift_mm = dropped.target_shift_mm;
      entry.heatmap_change = dropped.heatmap_change;
      entry.gripper_changed = dropped.gripper_changed;
      if (entry.pruned_in_block > 0) {
        const OutputChange kept = CompareOutputs(
            base,
            infer(CounterfactualSample(full, view_index, segment_index, Counterfactual::kKeep)));
        entry.kept_computed = true;
        entry.kept_target_shift_mm = kept.target_shift_mm;
        entry.kept_heatmap_change = kept.heatmap_change;
        entry.kept_gripper_changed = kept.gripper_changed;
      }
      influence.segments.push_back(std::move(entry));
    }
  }
  return influence;
}

std::vector<SegmentInfluence> ListInfluentialPruned(const StepInfluence& step,
                                                    double min_shift_mm) {
  std::vector<SegmentInfluence> list;
  for (const SegmentInfluence& segment : step.segments) {
    if (segment.pruned_in_block > 0 && LargestTargetShiftMm(segment) >= min_shift_mm) {
      list.push_back(segment);
    }
  }
  std::stable_sort(list.begin(), list.end(), [](const auto& a, const auto& b) {
    return LargestTargetShiftMm(a) > LargestTargetShiftMm(b);
  });
  return list;
}

std::string InfluenceReportJson(const InfluenceReport& report) {
  Json json;
  json["format"] = "gos-influence-2";
  json["trace"] = report.trace;
  json["steps"] = Json::array();
  for (const StepInfluence& step : report.steps) {
    Json segments = Json::array();
    for (const SegmentInfluence& s : step.segments) {
      segments.push_back(
          {{"camera", s.camera},
           {"segment", s.segment},
           {"name", s.name},
           {"area_px", s.area_px},
           {"pruned_in_block", s.pruned_in_block},
           {"target_shift_mm", s.target_shift_mm},
           {"heatmap_change", s.heatmap_change},
           {"gripper_changed", s.gripper_changed},
           {"kept", s.kept_computed ? Json{{"target_shift_mm", s.kept_target_shift_mm},
                                           {"heatmap_change", s.kept_heatmap_change},
                                           {"gripper_changed", s.kept_gripper_changed}}
                                    : Json(nullptr)}});
    }
    json["steps"].push_back({{"step", step.step}, {"segments", segments}});
  }
  return json.dump() + "\n";
}

InfluenceReport ParseInfluenceReportJson(const std::string& text, const std::string& source_name) {
  InfluenceReport report;
  try {
    const Json json = Json::parse(text);
    const Json& format = json.at("format");
    if (format != "gos-influence-1" && format != "gos-influence-2") {
      throw InputError(source_name + ": format is not gos-influence-2 (nor gos-influence-1)");
    }
    report.trace = json.at("trace").get<std::string>();
    for (const Json& step : json.at("steps")) {
      StepInfluence parsed;
      parsed.step = step.at("step").get<int>();
      for (const Json& s : step.at("segments")) {
        SegmentInfluence segment;
        segment.camera = s.at("camera").get<std::string>();
        segment.segment = s.at("segment").get<int>();
        segment.name = s.at("name").get<std::string>();
        segment.area_px = s.at("area_px").get<int>();
        segment.pruned_in_block = s.at("pruned_in_block").get<int>();
        segment.target_shift_mm = s.at("target_shift_mm").get<double>();
        segment.heatmap_change = s.at("heatmap_change").get<double>();
        segment.gripper_changed = s.at("gripper_changed").get<bool>();
        if (s.contains("kept") && !s.at("kept").is_null()) {
          const Json& kept = s.at("kept");
          segment.kept_computed = true;
          segment.kept_target_shift_mm = kept.at("target_shift_mm").get<double>();
          segment.kept_heatmap_change = kept.at("heatmap_change").get<double>();
          segment.kept_gripper_changed = kept.at("gripper_changed").get<bool>();
        }
        parsed.segments.push_back(std::move(segment));
      }
      report.steps.push_back(std::move(parsed));
    }
  } catch (const Json::exception& error) {
    throw InputError(source_name + ": not an influence report (" + std::string(error.what()) + ")");
  }
  return report;
}

namespace {

std::string ReadWholeFile(const std::filesystem::path& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot read the " + what);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

InfluenceReport ReadInfluenceReport(const std::filesystem::path& path) {
  return ParseInfluenceReportJson(ReadWholeFile(path, "influence report"), path.string());
}

void WriteInfluenceReport(const std::filesystem::path& path, const InfluenceReport& report) {
  WriteTextFileAtomically(path, InfluenceReportJson(report));
}

EpisodeInputs ReadEpisodeInputs(const std::filesystem::path& path) {
  return ParseEpisodeInputsJson(ReadWholeFile(path, "inputs file"), path.string());
}

void WriteEpisodeInputs(const std::filesystem::path& path, const EpisodeInputs& inputs) {
  WriteTextFileAtomically(path, EpisodeInputsJson(inputs));
}

}  // namespace gos
