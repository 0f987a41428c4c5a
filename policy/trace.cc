// The trace's JSON. Sections:
//   1. Writer      - ordered_json in the fixed key order of the structs
//   2. Reader      - a JSON node that knows its path; types and fixed sizes
//   3. Files
// The consistency rules (ValidateTrace, ValidateEpisodeTrace): policy/trace_validation.cc.
#include "policy/trace.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/file_io.h"
#include "base/json_limits.h"
#include "engine/image_io.h"
#include "policy/trace_json.h"

namespace gos {

namespace {

using Json = nlohmann::ordered_json;

// ---------------------------------------------------------------------------------------------
// 1. Writer

template <typename Vector>
Json NumberArray(const Vector& values) {
  Json array = Json::array();
  for (int i = 0; i < static_cast<int>(values.size()); ++i) array.push_back(values[i]);
  return array;
}

Json SegmentJson(const TraceSegment& segment) {
  Json json;
  json["id"] = segment.id;
  json["name"] = segment.name;
  json["area_px"] = segment.area_px;
  json["bbox_px"] = NumberArray(segment.bbox_px);
  return json;
}

Json ViewJson(const TraceView& view) {
  Json json;
  json["camera"] = view.camera;
  json["width"] = view.width;
  json["height"] = view.height;
  json["segments"] = Json::array();
  for (const TraceSegment& segment : view.segments)
    json["segments"].push_back(SegmentJson(segment));
  json["blocks"] = Json::array();
  for (const TraceBlock& block : view.blocks) json["blocks"].push_back(TraceBlockJson(block));
  json["heatmap_size"] = view.heatmap_size;
  Json heatmap = Json::array();
  for (const double value : view.heatmap) heatmap.push_back(RoundHeatmapValue(value));
  json["heatmap"] = std::move(heatmap);
  json["argmax_px"] = NumberArray(view.argmax_px);
  json["labels"] = RunLengthPairs(view.labels);
  json["rgb_png_base64"] = EncodeBase64(view.rgb_png);
  json["depth_png_base64"] = EncodeBase64(view.depth_png);
  return json;
}

// ---------------------------------------------------------------------------------------------
// 2. Reader

// A JSON value with its path from the root ("views[2].blocks[1]"; "" at the root) and the
// source name, so that every error names both.
class Node {
 public:
  Node(const Json& value, std::string path, const std::string& source)
      : value_(value), path_(std::move(path)), source_(source) {}

  [[noreturn]] void Fail(const std::string& problem) const {
    throw InputError(source_ + ": " + (path_.empty() ? "" : path_ + ": ") + problem);
  }

  // Requires an object with exactly `keys` (a missing or an unknown key is an error).
  void ExpectFields(const std::vector<const char*>& keys) const {
    if (!value_.is_object()) Fail("expected an object, got " + Describe());
    for (const char* key : keys) {
      if (!value_.contains(key)) Fail(std::string("missing field '") + key + "'");
    }
    for (const auto& item : value_.items()) {
      if (std::find_if(keys.begin(), keys.end(),
                       [&](const char* key) { return item.key() == key; }) == keys.end()) {
        Fail("unknown field '" + item.key() + "'");
      }
    }
  }

  Node Field(const char* key) const {
    return Node(value_.at(key), path_.empty() ? key : path_ + "." + key, source_);
  }

  // Requires an array; with `expected_size` >= 0, of that length.
  std::vector<Node> Items(int expected_size = -1) const {
    if (!value_.is_array()) Fail("expected an array, got " + Describe());
    if (expected_size >= 0 && static_cast<int>(value_.size()) != expected_size) {
      Fail("expected " + std::to_string(expected_size) + " values, got " +
           std::to_string(value_.size()));
    }
    std::vector<Node> items;
    for (size_t i = 0; i < value_.size(); ++i) {
      items.emplace_back(value_[i], path_ + "[" + std::to_string(i) + "]", source_);
    }
    return items;
  }

  int Int() const {
    if (!value_.is_number_integer()) Fail("expected an integer, got " + Describe());
    if (value_.is_number_unsigned()) {
      if (value_.get<uint64_t>() > static_cast<uint64_t>(std::numeric_limits<int>::max())) {
        Fail("integer out of range: " + value_.dump());
      }
      return static_cast<int>(value_.get<uint64_t>());
    }
    const int64_t value = value_.get<int64_t>();
    if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max()) {
      Fail("integer out of range: " + value_.dump());
    }
    return static_cast<int>(value);
  }
  uint64_t Uint64() const {
    if (!value_.is_number_integer() ||
        (!value_.is_number_unsigned() && value_.get<int64_t>() < 0)) {
      Fail("expected a non-negative integer, got " + Describe());
    }
    return value_.get<uint64_t>();
  }
  double Number() const {
    if (!value_.is_number()) Fail("expected a number, got " + Describe());
    return value_.get<double>();
  }
  bool is_null() const { return value_.is_null(); }
  bool Bool() const {
    if (!value_.is_boolean()) Fail("expected true or false, got " + Describe());
    return value_.get<bool>();
  }
  std::string String() const {
    if (!value_.is_string()) Fail("expected a string, got " + Describe());
    return value_.get<std::string>();
  }

  std::vector<int> IntList() const {
    std::vector<int> values;
    for (const Node& item : Items()) values.push_back(item.Int());
    return values;
  }
  std::vector<double> NumberList() const {
    std::vector<double> values;
    for (const Node& item : Items()) values.push_back(item.Number());
    return values;
  }
  template <int N>
  Eigen::Matrix<double, N, 1> FixedVector() const {
    Eigen::Matrix<double, N, 1> vector;
    const std::vector<Node> items = Items(N);
    for (int i = 0; i < N; ++i) vector[i] = items[i].Number();
    return vector;
  }

 private:
  // "string", "null", ..., or the number itself (1.5 is not an integer).
  std::string Describe() const {
    return value_.is_number() ? value_.dump() : std::string(value_.type_name());
  }

  const Json& value_;
  std::string path_;
  const std::string& source_;
};

BlockKind ParseBlockKind(const Node& node) {
  const std::string name = node.String();
  for (const BlockKind kind : {BlockKind::kPlain, BlockKind::kMerge, BlockKind::kPrune}) {
    if (name == BlockKindName(kind)) return kind;
  }
  node.Fail("unknown block kind '" + name + "' (known: plain, merge, prune)");
}

TraceSegment ParseSegment(const Node& node) {
  node.ExpectFields({"id", "name", "area_px", "bbox_px"});
  TraceSegment segment;
  segment.id = node.Field("id").Int();
  segment.name = node.Field("name").String();
  segment.area_px = node.Field("area_px").Int();
  const std::vector<Node> bbox = node.Field("bbox_px").Items(4);
  for (int i = 0; i < 4; ++i) segment.bbox_px[i] = bbox[i].Int();
  return segment;
}

TraceBlock ParseBlock(const Node& node) {
  node.ExpectFields({"kind", "tokens", "groups", "pruned"});
  TraceBlock block;
  block.kind = ParseBlockKind(node.Field("kind"));
  for (const Node& item : node.Field("tokens").Items()) {
    item.ExpectFields({"members", "goal_attention"});
    block.tokens.push_back(
        {item.Field("members").IntList(), item.Field("goal_attention").Number()});
  }
  for (const Node& item : node.Field("groups").Items()) {
    item.ExpectFields({"token", "inputs", "weights"});
    block.groups.push_back({item.Field("token").Int(), item.Field("inputs").IntList(),
                            item.Field("weights").NumberList()});
  }
  for (const Node& item : node.Field("pruned").Items()) {
    item.ExpectFields({"input", "members", "score"});
    block.pruned.push_back(
        {item.Field("input").Int(), item.Field("members").IntList(), item.Field("score").Number()});
  }
  return block;
}

// Expands run-length pairs; at most `max_values` values (the view's pixel count) so that a
// corrupt count cannot exhaust memory.
std::vector<int> ParseRunLength(const Node& node, int64_t max_values) {
  const std::vector<Node> items = node.Items();
  if (items.size() % 2 != 0) node.Fail("run-length pairs: odd number of values");
  std::vector<int> values;
  for (size_t i = 0; i < items.size(); i += 2) {
    const int value = items[i].Int();
    const int count = items[i + 1].Int();
    if (count <= 0) items[i + 1].Fail("run length must be positive, got " + std::to_string(count));
    if (static_cast<int64_t>(values.size()) + count > max_values) {
      items[i + 1].Fail("runs cover more than the image's " + std::to_string(max_values) +
                        " pixels");
    }
    values.insert(values.end(), count, value);
  }
  return values;
}

std::vector<uint8_t> ParseBase64(const Node& node) {
  const std::string text = node.String();
  std::vector<uint8_t> bytes;
  try {
    bytes = DecodeBase64(text, "base64");
  } catch (const InputError& error) {
    node.Fail(error.what());
  }
  return bytes;
}

TraceView ParseView(const Node& node) {
  node.ExpectFields({"camera", "width", "height", "segments", "blocks", "heatmap_size", "heatmap",
                     "argmax_px", "labels", "rgb_png_base64", "depth_png_base64"});
  TraceView view;
  view.camera = node.Field("camera").String();
  view.width = node.Field("width").Int();
  view.height = node.Field("height").Int();
  for (const Node& item : node.Field("segments").Items())
    view.segments.push_back(ParseSegment(item));
  for (const Node& item : node.Field("blocks").Items()) view.blocks.push_back(ParseBlock(item));
  view.heatmap_size = node.Field("heatmap_size").Int();
  view.heatmap = node.Field("heatmap").NumberList();
  const Eigen::Vector2d argmax_px = node.Field("argmax_px").FixedVector<2>();
  view.argmax_px = {argmax_px.x(), argmax_px.y()};
  const int64_t pixels = static_cast<int64_t>(std::max(0, view.width)) * std::max(0, view.height);
  view.labels = ParseRunLength(node.Field("labels"), pixels);
  view.rgb_png = ParseBase64(node.Field("rgb_png_base64"));
  view.depth_png = ParseBase64(node.Field("depth_png_base64"));
  return view;
}

TraceAction ParseAction(const Node& node) {
  node.ExpectFields(
      {"target_W", "euler_xyz_deg", "quaternion_xyzw", "gripper_open", "ignore_collisions"});
  TraceAction action;
  action.target_W = node.Field("target_W").FixedVector<3>();
  action.euler_xyz_deg = node.Field("euler_xyz_deg").FixedVector<3>();
  action.quaternion_xyzw = node.Field("quaternion_xyzw").FixedVector<4>();
  action.gripper_open = node.Field("gripper_open").Bool();
  action.ignore_collisions = node.Field("ignore_collisions").Bool();
  return action;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Public API

nlohmann::ordered_json TraceBlockJson(const TraceBlock& block) {
  Json json;
  json["kind"] = BlockKindName(block.kind);
  json["tokens"] = Json::array();
  for (const TraceToken& token : block.tokens) {
    json["tokens"].push_back(
        {{"members", token.members}, {"goal_attention", token.goal_attention}});
  }
  json["groups"] = Json::array();
  for (const TraceMergeGroup& group : block.groups) {
    json["groups"].push_back(
        {{"token", group.token}, {"inputs", group.inputs}, {"weights", group.weights}});
  }
  json["pruned"] = Json::array();
  for (const TracePrunedToken& pruned : block.pruned) {
    json["pruned"].push_back(
        {{"input", pruned.input}, {"members", pruned.members}, {"score", pruned.score}});
  }
  return json;
}

std::vector<int> RunLengthPairs(const std::vector<int>& values) {
  std::vector<int> runs;
  size_t i = 0;
  while (i < values.size()) {
    size_t end = i + 1;
    while (end < values.size() && values[end] == values[i]) ++end;
    runs.push_back(values[i]);
    runs.push_back(static_cast<int>(end - i));
    i = end;
  }
  return runs;
}

double RoundHeatmapValue(double value) {
  if (value == 0 || !std::isfinite(value)) return value;
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g", value);
  return std::strtod(text, nullptr);
}

namespace {

Json ActionJson(const TraceAction& trace_action) {
  Json action;
  action["target_W"] = NumberArray(trace_action.target_W);
  action["euler_xyz_deg"] = NumberArray(trace_action.euler_xyz_deg);
  action["quaternion_xyzw"] = NumberArray(trace_action.quaternion_xyzw);
  action["gripper_open"] = trace_action.gripper_open;
  action["ignore_collisions"] = trace_action.ignore_collisions;
  return action;
}

Json StepJson(const Trace& trace) {
  Json json;
  json["model"] = trace.model;
  json["config"] = trace.config;
  json["schedule"] = trace.schedule;
  json["segment_source"] = trace.segment_source;
  json["task"] = trace.task;
  json["variant"] = trace.variant;
  json["language"] = trace.language;
  json["seed"] = trace.seed;
  json["step"] = trace.step;
  json["views"] = Json::array();
  for (const TraceView& view : trace.views) json["views"].push_back(ViewJson(view));
  json["action"] = ActionJson(trace.action);
  if (trace.result) {
    const TraceStepResult& r = *trace.result;
    Json result;
    result["reference"] = r.reference ? ActionJson(*r.reference) : Json();
    result["reference_phase"] = r.reference_phase;
    result["translation_error_mm"] = r.translation_error_mm;
    result["rotation_error_deg"] = r.rotation_error_deg;
    result["gripper_agrees"] = r.gripper_agrees;
    result["collision_agrees"] = r.collision_agrees;
    result["executor"] = r.executor;
    result["executor_error_mm"] = r.executor_error_mm;
    result["stuck"] = r.stuck;
    result["check"] = r.check;
    json["result"] = std::move(result);
  } else {
    json["result"] = nullptr;
  }
  if (trace.anchor) {
    const TraceAnchor& a = *trace.anchor;
    json["anchor"] = {{"camera", a.camera},
                      {"segment_id", a.segment_id},
                      {"probability", a.probability},
                      {"centroid_W", NumberArray(a.centroid_W)},
                      {"mean_W", NumberArray(a.mean_W)},
                      {"heatmap_target_W", NumberArray(a.heatmap_target_W)},
                      {"gated", a.gated}};
  } else {
    json["anchor"] = nullptr;
  }
  return json;
}

Json ParseJsonText(const std::string& text, const std::string& source_name) {
  CheckJsonText(text, source_name);
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& error) {
    // what(): "[json.exception.parse_error.101] parse error at line 1, column 2: ..."
    std::string detail = error.what();
    const size_t start = detail.find("parse error");
    if (start != std::string::npos) detail = detail.substr(start);
    throw InputError(source_name + ": not valid JSON (" + detail + ")");
  }
}

TraceStepResult ParseStepResult(const Node& node) {
  node.ExpectFields({"reference", "reference_phase", "translation_error_mm", "rotation_error_deg",
                     "gripper_agrees", "collision_agrees", "executor", "executor_error_mm", "stuck",
                     "check"});
  TraceStepResult result;
  const Node reference = node.Field("reference");
  if (!reference.is_null()) result.reference = ParseAction(reference);
  result.reference_phase = node.Field("reference_phase").String();
  result.translation_error_mm = node.Field("translation_error_mm").Number();
  result.rotation_error_deg = node.Field("rotation_error_deg").Number();
  result.gripper_agrees = node.Field("gripper_agrees").Bool();
  result.collision_agrees = node.Field("collision_agrees").Bool();
  result.executor = node.Field("executor").String();
  result.executor_error_mm = node.Field("executor_error_mm").Number();
  result.stuck = node.Field("stuck").Bool();
  result.check = node.Field("check").String();
  return result;
}

TraceAnchor ParseAnchor(const Node& node) {
  node.ExpectFields(
      {"camera", "segment_id", "probability", "centroid_W", "mean_W", "heatmap_target_W", "gated"});
  TraceAnchor anchor;
  anchor.camera = node.Field("camera").String();
  anchor.segment_id = node.Field("segment_id").Int();
  anchor.probability = node.Field("probability").Number();
  anchor.centroid_W = node.Field("centroid_W").FixedVector<3>();
  anchor.mean_W = node.Field("mean_W").FixedVector<3>();
  anchor.heatmap_target_W = node.Field("heatmap_target_W").FixedVector<3>();
  anchor.gated = node.Field("gated").Bool();
  return anchor;
}

// Schema 2 steps have no "result", schema 2 and 3 steps no "anchor".
Trace ParseStep(const Node& node, int schema = kTraceSchema) {
  std::vector<const char*> fields = {"model", "config",  "schedule", "segment_source",
                                     "task",  "variant", "language", "seed",
                                     "step",  "views",   "action"};
  if (schema >= 3) fields.push_back("result");
  if (schema >= 4) fields.push_back("anchor");
  node.ExpectFields(fields);
  Trace trace;
  trace.model = node.Field("model").String();
  trace.config = node.Field("config").String();
  trace.schedule = node.Field("schedule").String();
  trace.segment_source = node.Field("segment_source").String();
  trace.task = node.Field("task").String();
  trace.variant = node.Field("variant").String();
  trace.language = node.Field("language").String();
  trace.seed = node.Field("seed").Uint64();
  trace.step = node.Field("step").Int();
  for (const Node& item : node.Field("views").Items()) trace.views.push_back(ParseView(item));
  trace.action = ParseAction(node.Field("action"));
  if (schema >= 3 && !node.Field("result").is_null()) {
    trace.result = ParseStepResult(node.Field("result"));
  }
  if (schema >= 4 && !node.Field("anchor").is_null()) {
    trace.anchor = ParseAnchor(node.Field("anchor"));
  }
  return trace;
}

}  // namespace

std::string TraceToJson(const Trace& trace) { return StepJson(trace).dump() + "\n"; }

Trace ParseTraceJson(const std::string& text, const std::string& source_name) {
  const Json json = ParseJsonText(text, source_name);
  const Node root(json, "", source_name);
  Trace trace = ParseStep(root);
  ValidateTrace(trace, source_name);
  return trace;
}

std::string EpisodeTraceToJson(const EpisodeTrace& trace) {
  Json json;
  json["schema"] = kTraceSchema;
  json["steps"] = Json::array();
  for (const Trace& step : trace.steps) json["steps"].push_back(StepJson(step));
  if (trace.outcome) {
    Json outcome;
    outcome["success"] = trace.outcome->success;
    outcome["reason"] = trace.outcome->reason;
    outcome["steps"] = trace.outcome->steps;
    json["outcome"] = std::move(outcome);
  } else {
    json["outcome"] = nullptr;
  }
  return json.dump() + "\n";
}

EpisodeTrace ParseEpisodeTraceJson(const std::string& text, const std::string& source_name) {
  const Json json = ParseJsonText(text, source_name);
  const Node root(json, "", source_name);
  if (!json.is_object()) root.Fail("expected a JSON object");
  // The version first: a newer trace fails on its schema, not on a field it added.
  if (!json.contains("schema")) root.Fail("missing field 'schema'");
  const int schema = root.Field("schema").Int();
  if (schema != kTraceSchema && schema != 2 && schema != 3) {
    root.Fail("trace schema " + std::to_string(schema) + " is not supported (expected " +
              std::to_string(kTraceSchema) + ")");
  }
  root.ExpectFields({"schema", "steps", "outcome"});
  EpisodeTrace trace;
  for (const Node& item : root.Field("steps").Items()) {
    trace.steps.push_back(ParseStep(item, schema));
  }
  if (!json.at("outcome").is_null()) {
    const Node outcome = root.Field("outcome");
    outcome.ExpectFields({"success", "reason", "steps"});
    trace.outcome = TraceOutcome{outcome.Field("success").Bool(), outcome.Field("reason").String(),
                                 outcome.Field("steps").Int()};
  }
  ValidateEpisodeTrace(trace, source_name);
  return trace;
}

// ---------------------------------------------------------------------------------------------
// 3. Files

void WriteTrace(const std::filesystem::path& path, const EpisodeTrace& trace) {
  ValidateEpisodeTrace(trace, path.string());
  WriteTextFileAtomically(path, EpisodeTraceToJson(trace));
}

EpisodeTrace ReadTrace(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw InputError(path.string() + ": cannot open");
  std::ostringstream text;
  text << stream.rdbuf();
  if (stream.bad()) throw InputError(path.string() + ": cannot read");
  return ParseEpisodeTraceJson(text.str(), path.string());
}

}  // namespace gos
