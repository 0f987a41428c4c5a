// The trace's consistency rules (ValidateTrace, ValidateEpisodeTrace in policy/trace.h): what
// a reader checks after parsing and a writer before writing. The JSON itself: policy/trace.cc.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include "base/error.h"
#include "engine/image_io.h"
#include "policy/model_config.h"
#include "policy/trace.h"
#include "scenes/task.h"

namespace gos {

namespace {

constexpr const char* kSegmentSources[] = {"parts", "auto", "vlm", "grid"};
constexpr double kWeightSumTolerance = 1e-4;
constexpr double kHeatmapSumTolerance = 1e-3;
constexpr double kQuaternionNormTolerance = 1e-3;
constexpr double kAttentionTolerance = 1e-6;  // softmax sums may overshoot 1 by rounding

// Throws InputError("<source>: <path>: <problem>").
class Checker {
 public:
  explicit Checker(const std::string& source) : source_(source) {}

  [[noreturn]] void Fail(const std::string& path, const std::string& problem) const {
    throw InputError(source_ + ": " + path + ": " + problem);
  }
  void Check(bool condition, const std::string& path, const std::string& problem) const {
    if (!condition) Fail(path, problem);
  }
  void Finite(double value, const std::string& path) const {
    Check(std::isfinite(value), path, "not a finite number");
  }
  void UnitInterval(double value, const std::string& path) const {
    Finite(value, path);
    Check(value >= 0 && value <= 1 + kAttentionTolerance, path,
          "must be in [0, 1], got " + FormatNumber(value));
  }
  // Run `parse`, turning its InputError into "<source>: <path>: <its message>".
  template <typename Parse>
  void Known(Parse parse, const std::string& path) const {
    try {
      parse();
    } catch (const InputError& error) {
      Fail(path, error.what());
    }
  }

  static std::string FormatNumber(double value) {
    std::ostringstream stream;
    stream.precision(9);
    stream << value;
    return stream.str();
  }

 private:
  const std::string& source_;
};

std::string ListString(const std::vector<int>& values) {
  std::string text = "[";
  for (size_t i = 0; i < values.size(); ++i) text += (i ? ", " : "") + std::to_string(values[i]);
  return text + "]";
}

void ValidateSegments(const Checker& check, const TraceView& view, const std::string& path) {
  for (size_t i = 0; i < view.segments.size(); ++i) {
    const TraceSegment& segment = view.segments[i];
    const std::string at = path + ".segments[" + std::to_string(i) + "]";
    check.Check(segment.id == static_cast<int>(i), at + ".id",
                std::to_string(segment.id) + ", expected " + std::to_string(i) +
                    " (ids are 0..n-1 in order)");
    const auto& [x_min, y_min, x_max, y_max] = segment.bbox_px;
    check.Check(0 <= x_min && x_min < x_max && x_max <= view.width && 0 <= y_min && y_min < y_max &&
                    y_max <= view.height,
                at + ".bbox_px",
                ListString({x_min, y_min, x_max, y_max}) + " is not a box in the " +
                    std::to_string(view.width) + "x" + std::to_string(view.height) + " image");
    const int64_t box_area = static_cast<int64_t>(x_max - x_min) * (y_max - y_min);
    check.Check(segment.area_px >= 1 && segment.area_px <= box_area, at + ".area_px",
                std::to_string(segment.area_px) + " does not fit its bbox (1.." +
                    std::to_string(box_area) + ")");
  }
}

// Members: sorted, distinct segment ids.
void ValidateMembers(const Checker& check, const std::vector<int>& members, int num_segments,
                     const std::string& path) {
  check.Check(!members.empty(), path, "empty (a token holds at least one segment)");
  for (size_t i = 0; i < members.size(); ++i) {
    check.Check(members[i] >= 0 && members[i] < num_segments, path,
                std::to_string(members[i]) + " is not a segment id");
    check.Check(i == 0 || members[i - 1] < members[i], path,
                "not sorted ascending without repeats: " + ListString(members));
  }
}

// One block against the tokens alive before it (`previous`, members per token).
void ValidateBlock(const Checker& check, const TraceBlock& block, int num_segments,
                   const std::vector<std::vector<int>>& previous, const std::string& path) {
  const int num_previous = static_cast<int>(previous.size());
  // Members of the alive and the pruned tokens: each segment alive before, exactly once.
  std::map<int, std::string> holder;  // segment -> "tokens[i]" / "pruned[i]"
  std::set<int> alive_before;
  for (const std::vector<int>& members : previous)
    alive_before.insert(members.begin(), members.end());
  const auto claim = [&](const std::vector<int>& members, const std::string& name) {
    const std::string at = path + "." + name + ".members";
    ValidateMembers(check, members, num_segments, at);
    for (const int member : members) {
      check.Check(alive_before.count(member) > 0, at,
                  "segment " + std::to_string(member) + " was not alive before this block");
      const auto [it, inserted] = holder.emplace(member, name);
      check.Check(inserted, at, "segment " + std::to_string(member) + " is also in " + it->second);
    }
  };
  for (size_t i = 0; i < block.tokens.size(); ++i) {
    const std::string name = "tokens[" + std::to_string(i) + "]";
    claim(block.tokens[i].members, name);
    check.UnitInterval(block.tokens[i].goal_attention, path + "." + name + ".goal_attention");
  }
  for (size_t i = 0; i < block.pruned.size(); ++i) {
    const std::string name = "pruned[" + std::to_string(i) + "]";
    claim(block.pruned[i].members, name);
    check.UnitInterval(block.pruned[i].score, path + "." + name + ".score");
  }
  for (const int member : alive_before) {
    check.Check(holder.count(member) > 0, path,
                "segment " + std::to_string(member) + " is in no token and was not pruned");
  }

  switch (block.kind) {
    case BlockKind::kPlain: {
      check.Check(block.groups.empty(), path + ".groups", "a plain block merges nothing");
      check.Check(block.pruned.empty(), path + ".pruned", "a plain block prunes nothing");
      check.Check(static_cast<int>(block.tokens.size()) == num_previous, path + ".tokens",
                  std::to_string(block.tokens.size()) + " tokens, but a plain block keeps the " +
                      std::to_string(num_previous) + " it gets");
      for (int i = 0; i < num_previous; ++i) {
        check.Check(block.tokens[i].members == previous[i],
                    path + ".tokens[" + std::to_string(i) + "].members",
                    "a plain block keeps its tokens (expected " + ListString(previous[i]) + ")");
      }
      break;
    }
    case BlockKind::kMerge: {
      check.Check(block.pruned.empty(), path + ".pruned", "a merge block prunes nothing");
      std::set<int> outputs, inputs;
      for (size_t g = 0; g < block.groups.size(); ++g) {
        const TraceMergeGroup& group = block.groups[g];
        const std::string at = path + ".groups[" + std::to_string(g) + "]";
        check.Check(group.token >= 0 && group.token < static_cast<int>(block.tokens.size()),
                    at + ".token", std::to_string(group.token) + " is not a token of this block");
        check.Check(outputs.insert(group.token).second, at + ".token",
                    "token " + std::to_string(group.token) + " is the output of two groups");
        check.Check(!group.inputs.empty(), at + ".inputs", "empty");
        std::vector<int> union_members;
        for (const int input : group.inputs) {
          check.Check(input >= 0 && input < num_previous, at + ".inputs",
                      std::to_string(input) + " is out of range (the block gets " +
                          std::to_string(num_previous) + " tokens)");
          check.Check(inputs.insert(input).second, at + ".inputs",
                      "input " + std::to_string(input) + " is merged twice");
          union_members.insert(union_members.end(), previous[input].begin(), previous[input].end());
        }
        std::sort(union_members.begin(), union_members.end());
        check.Check(block.tokens[group.token].members == union_members, at,
                    "token " + std::to_string(group.token) +
                        "'s members are not the union of its inputs' members " +
                        ListString(union_members));
        check.Check(group.weights.size() == group.inputs.size(), at + ".weights",
                    std::to_string(group.weights.size()) + " weights for " +
                        std::to_string(group.inputs.size()) + " inputs");
        double sum = 0;
        for (size_t w = 0; w < group.weights.size(); ++w) {
          check.UnitInterval(group.weights[w], at + ".weights[" + std::to_string(w) + "]");
          sum += group.weights[w];
        }
        check.Check(std::abs(sum - 1) <= kWeightSumTolerance, at + ".weights",
                    "sum to " + Checker::FormatNumber(sum) + " (expected 1)");
      }
      break;
    }
    case BlockKind::kPrune: {
      check.Check(block.groups.empty(), path + ".groups", "a prune block merges nothing");
      std::set<int> inputs;
      for (size_t p = 0; p < block.pruned.size(); ++p) {
        const TracePrunedToken& pruned = block.pruned[p];
        const std::string at = path + ".pruned[" + std::to_string(p) + "]";
        check.Check(pruned.input >= 0 && pruned.input < num_previous, at + ".input",
                    std::to_string(pruned.input) + " is out of range (the block gets " +
                        std::to_string(num_previous) + " tokens)");
        check.Check(inputs.insert(pruned.input).second, at + ".input",
                    "token " + std::to_string(pruned.input) + " is pruned twice");
        check.Check(pruned.members == previous[pruned.input], at + ".members",
                    "not the members of input " + std::to_string(pruned.input) + " " +
                        ListString(previous[pruned.input]));
      }
      break;
    }
  }
}

void ValidateLabels(const Checker& check, const TraceView& view, const std::string& path) {
  if (view.labels.empty()) return;
  const int64_t pixels = static_cast<int64_t>(view.width) * view.height;
  check.Check(static_cast<int64_t>(view.labels.size()) == pixels, path + ".labels",
              std::to_string(view.labels.size()) + " pixels, expected " +
                  std::to_string(view.width) + "x" + std::to_string(view.height));
  const int num_segments = static_cast<int>(view.segments.size());
  std::vector<int> counts(num_segments, 0);
  for (int y = 0; y < view.height; ++y) {
    for (int x = 0; x < view.width; ++x) {
      const int label = view.labels[static_cast<size_t>(y) * view.width + x];
      if (label == -1) continue;
      check.Check(label >= 0 && label < num_segments, path + ".labels",
                  "pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") has label " +
                      std::to_string(label) + ", not -1 or a segment index < " +
                      std::to_string(num_segments));
      const std::array<int, 4>& box = view.segments[label].bbox_px;
      check.Check(x >= box[0] && x < box[2] && y >= box[1] && y < box[3], path + ".labels",
                  "pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") of segment " +
                      std::to_string(label) + " lies outside its bbox");
      ++counts[label];
    }
  }
  for (int i = 0; i < num_segments; ++i) {
    check.Check(counts[i] <= view.segments[i].area_px, path + ".labels",
                std::to_string(counts[i]) + " pixels labelled " + std::to_string(i) +
                    ", more than its area " + std::to_string(view.segments[i].area_px));
  }
}

void ValidateImage(const Checker& check, const std::vector<uint8_t>& png, const TraceView& view,
                   int channels, int bit_depth, const std::string& path) {
  if (png.empty()) return;
  PngImage image;
  check.Known([&] { image = DecodePngBytes(png, "PNG"); }, path);
  check.Check(image.width == view.width && image.height == view.height &&
                  image.channels == channels && image.bit_depth == bit_depth,
              path,
              std::to_string(image.width) + "x" + std::to_string(image.height) + ", " +
                  std::to_string(image.channels) + " channel(s), " +
                  std::to_string(image.bit_depth) + "-bit; expected " + std::to_string(view.width) +
                  "x" + std::to_string(view.height) + ", " + std::to_string(channels) +
                  " channel(s), " + std::to_string(bit_depth) + "-bit");
}

void ValidateView(const Checker& check, const TraceView& view,
                  const std::vector<BlockSpec>& schedule, const std::string& schedule_text,
                  const std::string& path) {
  check.Check(!view.camera.empty(), path + ".camera", "empty");
  check.Check(view.width > 0 && view.height > 0, path + ".width",
              "image size " + std::to_string(view.width) + "x" + std::to_string(view.height) +
                  " is not positive");
  ValidateSegments(check, view, path);

  ValidateLabels(check, view, path);
  ValidateImage(check, view.rgb_png, view, 3, 8, path + ".rgb_png_base64");
  ValidateImage(check, view.depth_png, view, 1, 16, path + ".depth_png_base64");
  check.Check(view.blocks.size() == schedule.size(), path + ".blocks",
              std::to_string(view.blocks.size()) + " blocks, but the schedule '" + schedule_text +
                  "' has " + std::to_string(schedule.size()));
  const int num_segments = static_cast<int>(view.segments.size());
  std::vector<std::vector<int>> tokens;  // before the first block: one per segment
  for (int id = 0; id < num_segments; ++id) tokens.push_back({id});
  for (size_t b = 0; b < view.blocks.size(); ++b) {
    const TraceBlock& block = view.blocks[b];
    const std::string at = path + ".blocks[" + std::to_string(b) + "]";
    check.Check(block.kind == schedule[b].kind, at + ".kind",
                std::string("'") + BlockKindName(block.kind) + "', but the schedule '" +
                    schedule_text + "' has '" + BlockKindName(schedule[b].kind) + "' here");
    ValidateBlock(check, block, num_segments, tokens, at);
    tokens.clear();
    for (const TraceToken& token : block.tokens) tokens.push_back(token.members);
  }

  const int64_t cells = static_cast<int64_t>(view.heatmap_size) * view.heatmap_size;
  check.Check(view.heatmap_size >= 0, path + ".heatmap_size", "negative");
  check.Check(static_cast<int64_t>(view.heatmap.size()) == cells, path + ".heatmap",
              std::to_string(view.heatmap.size()) +
                  " values, expected heatmap_size^2 = " + std::to_string(cells));
  double sum = 0;
  for (size_t i = 0; i < view.heatmap.size(); ++i) {
    const std::string at = path + ".heatmap[" + std::to_string(i) + "]";
    check.Finite(view.heatmap[i], at);
    check.Check(view.heatmap[i] >= 0, at, "negative: " + Checker::FormatNumber(view.heatmap[i]));
    sum += view.heatmap[i];
  }
  check.Check(view.heatmap.empty() || std::abs(sum - 1) <= kHeatmapSumTolerance, path + ".heatmap",
              "sums to " + Checker::FormatNumber(sum) + " (expected 1)");
  for (int i = 0; i < 2; ++i) check.Finite(view.argmax_px[i], path + ".argmax_px");
  check.Check(view.argmax_px[0] >= 0 && view.argmax_px[0] <= view.width && view.argmax_px[1] >= 0 &&
                  view.argmax_px[1] <= view.height,
              path + ".argmax_px",
              "(" + Checker::FormatNumber(view.argmax_px[0]) + ", " +
                  Checker::FormatNumber(view.argmax_px[1]) + ") is outside the " +
                  std::to_string(view.width) + "x" + std::to_string(view.height) + " image");
}

void ValidateAction(const Checker& check, const TraceAction& action, const std::string& prefix) {
  for (int i = 0; i < 3; ++i) {
    check.Finite(action.target_W[i], prefix + "action.target_W");
    check.Finite(action.euler_xyz_deg[i], prefix + "action.euler_xyz_deg");
  }
  for (int i = 0; i < 4; ++i) {
    check.Finite(action.quaternion_xyzw[i], prefix + "action.quaternion_xyzw");
  }
  const double norm = action.quaternion_xyzw.norm();
  check.Check(std::abs(norm - 1) <= kQuaternionNormTolerance, prefix + "action.quaternion_xyzw",
              "norm " + Checker::FormatNumber(norm) + " (expected 1)");
}

// ValidateTrace's rules with every path prefixed by `prefix` ("steps[2]." or "").
void ValidateStep(const Checker& check, const Trace& trace, const std::string& prefix) {
  const bool expert = trace.model == kExpertTraceModel;
  std::vector<BlockSpec> schedule;
  if (expert) {
    check.Check(trace.config.empty(), prefix + "config", "must be empty for model 'expert'");
    check.Check(trace.schedule.empty(), prefix + "schedule", "must be empty for model 'expert'");
  } else {
    check.Known([&] { ParseModelVariant(trace.model); }, prefix + "model");
    check.Known([&] { ParseModelConfig(trace.config); }, prefix + "config");
    check.Known([&] { schedule = ParseBlockSchedule(trace.schedule); }, prefix + "schedule");
  }
  check.Check(
      std::find(std::begin(kSegmentSources), std::end(kSegmentSources), trace.segment_source) !=
          std::end(kSegmentSources),
      prefix + "segment_source",
      "unknown segment source '" + trace.segment_source + "' (known: parts, auto, vlm, grid)");
  check.Check(!trace.task.empty(), prefix + "task", "empty");
  check.Known([&] { ParseVariant(trace.variant); }, prefix + "variant");
  check.Check(trace.step >= 0, prefix + "step", "negative: " + std::to_string(trace.step));
  check.Check(!trace.views.empty(), prefix + "views", "no views");
  std::set<std::string> cameras;
  for (size_t v = 0; v < trace.views.size(); ++v) {
    const std::string path = prefix + "views[" + std::to_string(v) + "]";
    ValidateView(check, trace.views[v], schedule, trace.schedule, path);
    check.Check(!expert || trace.views[v].heatmap_size == 0, path + ".heatmap_size",
                "must be 0 for model 'expert'");
    check.Check(cameras.insert(trace.views[v].camera).second, path + ".camera",
                "camera '" + trace.views[v].camera + "' appears twice");
  }
  ValidateAction(check, trace.action, prefix);
  if (trace.result) {
    const TraceStepResult& r = *trace.result;
    if (r.reference) ValidateAction(check, *r.reference, prefix + "result.reference.");
    for (const auto& [value, name] : {std::pair{r.translation_error_mm, "translation_error_mm"},
                                      std::pair{r.rotation_error_deg, "rotation_error_deg"},
                                      std::pair{r.executor_error_mm, "executor_error_mm"}}) {
      check.Finite(value, prefix + "result." + name);
      check.Check(value >= 0, prefix + "result." + name, "negative");
    }
  }
  if (trace.anchor) {
    const TraceAnchor& a = *trace.anchor;
    check.Check(!expert, prefix + "anchor", "must be null for model 'expert'");
    check.Check(cameras.count(a.camera) == 1, prefix + "anchor.camera",
                "camera '" + a.camera + "' is not one of the step's views");
    check.UnitInterval(a.probability, prefix + "anchor.probability");
    for (int i = 0; i < 3; ++i) {
      check.Finite(a.centroid_W[i], prefix + "anchor.centroid_W");
      check.Finite(a.mean_W[i], prefix + "anchor.mean_W");
      check.Finite(a.heatmap_target_W[i], prefix + "anchor.heatmap_target_W");
    }
  }
}

}  // namespace

void ValidateTrace(const Trace& trace, const std::string& source_name) {
  ValidateStep(Checker(source_name), trace, "");
}

void ValidateEpisodeTrace(const EpisodeTrace& trace, const std::string& source_name) {
  const Checker check(source_name);
  check.Check(!trace.steps.empty(), "steps", "no steps");
  const Trace& first = trace.steps.front();
  for (size_t i = 0; i < trace.steps.size(); ++i) {
    const Trace& step = trace.steps[i];
    const std::string prefix = "steps[" + std::to_string(i) + "].";
    ValidateStep(check, step, prefix);
    if (i == 0) continue;
    check.Check(step.step > trace.steps[i - 1].step, prefix + "step",
                std::to_string(step.step) + " does not follow step " +
                    std::to_string(trace.steps[i - 1].step));
    const auto same = [&](const std::string& value, const std::string& expected,
                          const char* field) {
      check.Check(value == expected, prefix + field,
                  "'" + value + "' differs from steps[0]'s '" + expected + "'");
    };
    same(step.model, first.model, "model");
    same(step.config, first.config, "config");
    same(step.schedule, first.schedule, "schedule");
    same(step.segment_source, first.segment_source, "segment_source");
    same(step.task, first.task, "task");
    same(step.variant, first.variant, "variant");
    same(step.language, first.language, "language");
    same(std::to_string(step.seed), std::to_string(first.seed), "seed");
  }
  if (trace.outcome) {
    check.Check(trace.outcome->steps >= static_cast<int>(trace.steps.size()), "outcome.steps",
                std::to_string(trace.outcome->steps) + " executed steps, fewer than the " +
                    std::to_string(trace.steps.size()) + " traced");
    check.Check(!trace.outcome->reason.empty(), "outcome.reason", "empty");
  }
}

}  // namespace gos
