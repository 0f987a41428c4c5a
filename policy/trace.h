// The per-step trace (DESIGN.md, "The trace"): what one inference forward pass did, view by
// view and block by block -- which segments each token holds, which were merged and which
// pruned, with their goal attention -- plus the action. JSON with a `schema` version; the HTML
// snapshot and the ImGui studio read only this.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "policy/model_config.h"

namespace gos {

// Bumped on any incompatible change; readers refuse other versions. Schema 2: a file holds an
// episode (steps plus outcome), views carry label maps and their images. Schema 3: a closed-
// loop step carries its result (the expert's reference, errors, what the executor did);
// schema 2 files still read (their steps have no result). Schema 4: a step of an anchor-head
// policy says which segment its translation came from (Trace::anchor); 2 and 3 still read.
inline constexpr int kTraceSchema = 4;

struct TraceSegment {
  int id = 0;
  std::string name;  // "" when unknown (auto segments)
  int area_px = 0;
  std::array<int, 4> bbox_px{0, 0, 0, 0};  // x_min, y_min, x_max, y_max (max exclusive)
  bool operator==(const TraceSegment&) const = default;
};

struct TraceToken {
  std::vector<int> members;   // original segment ids this token holds (sorted)
  double goal_attention = 0;  // head-mean attention the goal token pays it in this block
  bool operator==(const TraceToken&) const = default;
};

// A merge block's group: the tokens (indices into the previous block's tokens) joined into
// output token `token`, with their softmax weights (sum 1).
struct TraceMergeGroup {
  int token = 0;
  std::vector<int> inputs;
  std::vector<double> weights;
  bool operator==(const TraceMergeGroup&) const = default;
};

// A prune block's dropped token: index into the previous block's tokens, its members, score.
struct TracePrunedToken {
  int input = 0;
  std::vector<int> members;
  double score = 0;  // its goal attention, the lowest k of the block
  bool operator==(const TracePrunedToken&) const = default;
};

struct TraceBlock {
  BlockKind kind = BlockKind::kPlain;
  std::vector<TraceToken> tokens;        // alive after the block
  std::vector<TraceMergeGroup> groups;   // merge blocks only
  std::vector<TracePrunedToken> pruned;  // prune blocks only
  bool operator==(const TraceBlock&) const = default;
};

struct TraceView {
  std::string camera;         // "front", ...
  int width = 0, height = 0;  // of the image the segments are in
  std::vector<TraceSegment> segments;
  std::vector<TraceBlock> blocks;
  // The view's translation heatmap (heatmap_size x heatmap_size, row-major, sums to 1) and its
  // argmax in image pixels (u right, v down). Empty heatmap for the wrist (not used).
  int heatmap_size = 0;
  std::vector<double> heatmap;
  std::array<double, 2> argmax_px{0, 0};
  // The label map, [height * width] row-major: the index into `segments` of the segment each
  // pixel belongs to, -1 for none (background, or a segment beyond max_segments). Overlays are
  // drawn from it and the blocks alone. Empty: not recorded. JSON "labels": run-length pairs
  // [value, count, value, count, ...] covering the pixels in order.
  std::vector<int> labels;
  // The view's images as PNG files, empty when not recorded: 8-bit RGB and 16-bit depth in
  // millimetres (0 = no hit), both width x height. JSON: base64 strings.
  std::vector<uint8_t> rgb_png;
  std::vector<uint8_t> depth_png;
  bool operator==(const TraceView&) const = default;
};

struct TraceAction {
  Eigen::Vector3d target_W = Eigen::Vector3d::Zero();       // TCP translation, world, m
  Eigen::Vector3d euler_xyz_deg = Eigen::Vector3d::Zero();  // from the rotation bins
  Eigen::Vector4d quaternion_xyzw = Eigen::Vector4d(0, 0, 0, 1);
  bool gripper_open = true;
  bool ignore_collisions = false;
  bool operator==(const TraceAction&) const = default;
};

// A closed-loop step's result (policy/evaluation.h StepDiagnosis): the scripted expert's
// next keyframe from the same state, how far the action was from it, what the executor did.
struct TraceStepResult {
  std::optional<TraceAction> reference;  // none: the expert had nothing left, or not asked
  std::string reference_phase;           // "plan", "replan", "done" or "" (not asked)
  double translation_error_mm = 0;
  double rotation_error_deg = 0;  // the gripper's half-turn counted as the same grasp
  bool gripper_agrees = true;
  bool collision_agrees = true;
  std::string executor;  // "reached", "off by N mm", "unreachable", "knocked 'NAME' ..."
  double executor_error_mm = 0;
  bool stuck = false;  // the same action as the step before, and nothing moved
  std::string check;   // the task's check after the step
  bool operator==(const TraceStepResult&) const = default;
};

// An anchor-head policy's translation (ModelConfig::anchor_head; policy/anchor_head.h): the
// mixture component whose mean was the mode, and whether the action took it.
struct TraceAnchor {
  std::string camera;  // the component's view
  int segment_id = 0;  // its segment: TraceSegment::id in that view
  double probability = 0;
  Eigen::Vector3d centroid_W = Eigen::Vector3d::Zero();        // the segment's centroid, world, m
  Eigen::Vector3d mean_W = Eigen::Vector3d::Zero();            // centroid + offset: the mode's base
  Eigen::Vector3d heatmap_target_W = Eigen::Vector3d::Zero();  // the heatmaps' own target
  // The mode lay farther than ModelConfig::anchor_gate_mm from the heatmaps' target, so the
  // action took the heatmaps' target instead.
  bool gated = false;
  bool operator==(const TraceAnchor&) const = default;
};

// The model name of a scripted expert's steps.
inline constexpr const char kExpertTraceModel[] = "expert";

// One step: one forward pass. model "expert" (a scripted expert's step, `gos record --expert`)
// has config "", schedule "" and views with segments but no blocks and no heatmap.
struct Trace {
  std::string model;           // "gos", ... or "expert"
  std::string config;          // "small" | "paper" ("" for expert)
  std::string schedule;        // "B10,C8,B6,C5,A5,B4,A4" ("" for expert)
  std::string segment_source;  // "parts" | "auto" | "vlm" | "grid"
  std::string task, variant, language;
  uint64_t seed = 0;
  int step = 0;  // the episode step (keyframe) this pass predicted
  std::vector<TraceView> views;
  TraceAction action;
  std::optional<TraceStepResult> result;  // closed-loop steps (gos record); none for gos infer
  std::optional<TraceAnchor> anchor;      // anchor-head policies only
  bool operator==(const Trace&) const = default;
};

// How the episode ended (closed loop, `gos record`); EvalEpisodeResult's fields.
struct TraceOutcome {
  bool success = false;
  std::string reason;
  int steps = 0;  // keyframe steps executed
  bool operator==(const TraceOutcome&) const = default;
};

// What a trace file holds: the steps of one episode in order (one for `gos infer`) and, for a
// finished episode, its outcome. JSON {"schema": 4, "steps": [...], "outcome": {...} | null}.
struct EpisodeTrace {
  std::vector<Trace> steps;
  std::optional<TraceOutcome> outcome;
  bool operator==(const EpisodeTrace&) const = default;
};

// One step as a JSON object (no schema key: that is the file's, EpisodeTraceToJson).
// Deterministic compact JSON: fixed key order, every key always present (groups and pruned
// are [] where a block has none), one line plus a newline. Doubles are written so that they
// read back bit-identical, except the heatmap values, which are rounded to 6 significant
// digits (relative error < 5e-6) to keep a trace small: a trace read back equals the one
// written once its heatmaps are rounded the same way (RoundHeatmapValue). Does not validate.
std::string TraceToJson(const Trace& trace);
// The value a heatmap entry reads back as.
double RoundHeatmapValue(double value);
// A label map as the trace's run-length pairs [value, count, value, count, ...].
std::vector<int> RunLengthPairs(const std::vector<int>& values);

// Throws InputError("<source_name>: <path>: <problem>"), one line, where <path> is the JSON
// path of the offending value ("views[2].blocks[1].tokens[0].members"), on malformed JSON, a
// missing, unknown or mistyped field, or content that breaks ValidateTrace's rules.
Trace ParseTraceJson(const std::string& text, const std::string& source_name);

// The file format. Parsing also refuses a schema other than 2, 3 and kTraceSchema ("<source_name>:
// trace schema 1 is not supported (expected 3)"); the paths are "steps[3].views[2]...". A
// step's "result" is null or {"reference": A | null, "reference_phase", "translation_error_mm",
// "rotation_error_deg", "gripper_agrees", "collision_agrees", "executor", "executor_error_mm",
// "stuck", "check"}, A an action object like "action".
std::string EpisodeTraceToJson(const EpisodeTrace& trace);
EpisodeTrace ParseEpisodeTraceJson(const std::string& text, const std::string& source_name);

// The consistency rules, for a trace read or about to be written (InputError as above):
// - model, config, schedule, segment_source (parts|auto|vlm|grid) and variant are known
//   names; views have distinct camera names and a positive size;
// - segments[i].id == i; each bbox lies in the image and holds the segment's area (>= 1);
// - each view has one block per schedule entry, of the schedule's kind;
// - members are sorted segment ids. The tokens before the first block are the segments, one
//   each; in every block the members of the alive tokens plus those of the pruned tokens are
//   exactly the members alive before it, each once;
// - plain blocks keep the tokens as they were; a merge group's token holds the union of its
//   inputs' members, its inputs (indices into the previous tokens) are in range and in one
//   group only, and its weights (one per input, in [0, 1]) sum to 1 within 1e-4; a pruned
//   token's members are those of its input; merge blocks list no pruned tokens and prune
//   blocks no groups;
// - goal attentions and scores are in [0, 1]; a heatmap has heatmap_size^2 values >= 0
//   summing to 1 within 1e-3 (or none, heatmap_size 0); argmax_px lies in the image;
// - labels are empty or width * height values in [-1, segments); the pixels labelled i lie in
//   segment i's bbox and number at most its area; images are empty or PNGs of the view's size
//   (RGB 8-bit; depth 16-bit gray);
// - all numbers finite; the quaternion has norm 1 within 1e-3 (the reference's too); errors
//   are >= 0.
// model "expert": config and schedule "", no blocks, no heatmap.
void ValidateTrace(const Trace& trace, const std::string& source_name);

// Every step valid; at least one step; step numbers strictly increasing; every step has the
// same model, config, schedule, segment_source, task, variant, seed and language; an outcome
// has steps >= the number of traced steps and a non-empty reason.
void ValidateEpisodeTrace(const EpisodeTrace& trace, const std::string& source_name);

// Validates (InputError naming the file), then writes atomically (temporary file, then
// rename). Read throws InputError naming the file.
void WriteTrace(const std::filesystem::path& path, const EpisodeTrace& trace);
EpisodeTrace ReadTrace(const std::filesystem::path& path);

}  // namespace gos
