// The per-step trace (DESIGN.md, "The trace"): what one inference forward pass did, view by
// view and block by block -- which segments each token holds, which were merged and which
// pruned, with their goal attention -- plus the action. JSON with a `schema` version; the HTML
// snapshot and the ImGui studio read only this.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "policy/model_config.h"

namespace gos {

// Bumped on any incompatible change; readers refuse other versions.
inline constexpr int kTraceSchema = 1;

struct TraceSegment {
  int id = 0;
  std::string name;  // "" when unknown (auto segments)
  int area_px = 0;
  std::array<int, 4> bbox_px{0, 0, 0, 0};  // x_min, y_min, x_max, y_max (max exclusive)
  bool operator==(const TraceSegment&) const = default;
};

struct TraceToken {
  std::vector<int> members;    // original segment ids this token holds (sorted)
  double goal_attention = 0;   // head-mean attention the goal token pays it in this block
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
  std::vector<TraceToken> tokens;          // alive after the block
  std::vector<TraceMergeGroup> groups;     // merge blocks only
  std::vector<TracePrunedToken> pruned;    // prune blocks only
  bool operator==(const TraceBlock&) const = default;
};

struct TraceView {
  std::string camera;  // "front", ...
  int width = 0, height = 0;  // of the image the segments are in
  std::vector<TraceSegment> segments;
  std::vector<TraceBlock> blocks;
  // The view's translation heatmap (heatmap_size x heatmap_size, row-major, sums to 1) and its
  // argmax in image pixels (u right, v down). Empty heatmap for the wrist (not used).
  int heatmap_size = 0;
  std::vector<double> heatmap;
  std::array<double, 2> argmax_px{0, 0};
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

struct Trace {
  int schema = kTraceSchema;
  std::string model;     // "gos", ...
  std::string config;    // "small" | "paper"
  std::string schedule;  // "B10,C8,B6,C5,A5,B4,A4"
  std::string segment_source;  // "parts" | "auto" | "vlm" | "grid"
  std::string task, variant, language;
  uint64_t seed = 0;
  int step = 0;  // the episode step (keyframe) this pass predicted
  std::vector<TraceView> views;
  TraceAction action;
  bool operator==(const Trace&) const = default;
};

// Deterministic JSON (fixed key order, numbers with enough digits to round-trip).
std::string TraceToJson(const Trace& trace);
// Throws InputError("<source_name>: <problem>") on malformed JSON, a missing or mistyped field,
// a schema other than kTraceSchema, or inconsistent content (a member that is not a segment
// id, a group input out of range, weights that do not sum to 1, ...).
Trace ParseTraceJson(const std::string& text, const std::string& source_name);
// Atomic write (temporary file, then rename); read throws InputError naming the file.
void WriteTrace(const std::filesystem::path& path, const Trace& trace);
Trace ReadTrace(const std::filesystem::path& path);

}  // namespace gos
