// What the studio derives from a trace to tell a user why an episode went as it did, the same
// for every surface (debug frames, the HTML snapshot, the ImGui studio): where a 3D target lies
// in each view, which steps fail against the expert's reference and the one-line account of a
// step's result, and where the task's goal parts went, block by block (goal-part tracking).
// Pure functions of a trace (and the task's goal-part names); no GL.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "policy/trace.h"

namespace gos {

// ---- Targets in the views

// Where world point p_W appears in `view` (image pixels, u right, v down, origin at the image's
// top-left corner), through the rig camera that took it (studio/studio_scene.h
// RigCameraForView); nullopt for the wrist (its pose is not traced), a camera the rig does not
// have, or a point behind the camera. A point outside the image is returned as it projects.
std::optional<std::array<double, 2>> ProjectToView(const TraceView& view,
                                                   const Eigen::Vector3d& p_W);

// ---- Step results (policy/trace.h TraceStepResult)

// The rule of `gos diagnose` (policy/diagnosis.h ClassifyFailure): with a reference, the target
// is more than kFailingTranslationM from it, the rotation more than kFailingRotationRad off or
// the gripper disagrees; or the executor did not reach the action (anything but "reached").
bool StepFails(const TraceStepResult& result);
// The index into trace.steps of the first failing step, or -1 (none failed, or no results).
int FirstFailingStep(const EpisodeTrace& trace);
// Whether a step has a result that says the policy repeats itself (TraceStepResult::stuck).
bool StepStuck(const Trace& step);

// One line for captions and tooltips: "ref 262 mm / 14.0 deg off, gripper disagrees | executor:
// reached | STUCK", "expert's own action | executor: reached" for an expert step, "no
// reference (done) | executor: ..." when the expert had nothing left, "" without a result.
std::string StepResultLine(const Trace& step);

// Where an anchor-head policy's translation came from (Trace::anchor), "" for other steps:
// "translation: anchored on front's 'oven/handle' (p 0.31), centroid + 42 mm; the heatmaps'
// target 12 mm away", or, when the gate fired, "translation: the heatmaps' target (gated: the
// anchor on front's 'oven/handle' (p 0.31) was 81 mm from it)".
std::string AnchorLine(const Trace& step);

// ---- Goal-part tracking

// What became of a goal part in one view after block k.
enum class GoalPartState {
  kNotSeen,         // no segment of the view shows it
  kAlone,           // its token holds this part's segments only
  kWithGoalParts,   // merged, but only with other goal parts
  kWithBackground,  // merged with a segment that is not a goal part
  kPruned,          // every segment of it pruned
};
const char* GoalPartStateName(GoalPartState state);  // "not seen", "alone", ...

struct GoalPartCell {
  GoalPartState state = GoalPartState::kNotSeen;
  int token = -1;                 // the alive token holding (most of) its segments; -1 pruned
  std::vector<int> tokens;        // every alive token holding one of its segments
  std::vector<std::string> with;  // the other parts' names sharing those tokens (sorted, once)
  int pruned_in_block = 0;        // kPruned: the block that pruned its last segment (1-based)
  double score = 0;  // kPruned: that token's prune score; else the token's goal attention
};

// One goal part in one view: its segments and a cell per block 0..blocks (0: before the first).
struct GoalPartTrack {
  std::string part;    // "oven/handle"
  std::string camera;  // "front"
  std::vector<int> segments;
  std::vector<GoalPartCell> blocks;
  // The first block (1-based) after which it is merged with background, pruned: 0 if never.
  int first_background_block = 0;
  int pruned_block = 0;
};

// For each goal part (in the given order) and each view of `step` (in order): the track.
// Segments are matched by name: a segment whose name is the part's, or starts with it and '/'.
std::vector<GoalPartTrack> TrackGoalParts(const Trace& step,
                                          const std::vector<std::string>& goal_parts);

// The task's goal parts (scenes/task.h GoalPartNames), or none for a task this build does not
// know (a trace from elsewhere).
std::vector<std::string> GoalPartsOfTask(const std::string& task);

// "merged with room/floor, table/top after block 1; pruned in block 4 (score 0.150)" for a
// track, or "alone through every block", "not seen in this view".
std::string GoalPartSummary(const GoalPartTrack& track);

}  // namespace gos
