// studio/trace_review.h: which steps fail, the one-line step result and the goal-part
// tracking, on hand-made steps whose answers are known.
#include "studio/trace_review.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "policy/trace.h"

namespace gos {
namespace {

TraceStepResult Reached(double translation_mm, double rotation_deg) {
  TraceStepResult result;
  result.reference = TraceAction{};
  result.reference_phase = "plan";
  result.translation_error_mm = translation_mm;
  result.rotation_error_deg = rotation_deg;
  result.executor = "reached";
  return result;
}

TEST(TraceReviewTest, AStepFailsOnItsErrorsOrItsExecutor) {
  EXPECT_FALSE(StepFails(Reached(10, 5)));
  EXPECT_TRUE(StepFails(Reached(31, 5)));   // > 30 mm
  EXPECT_TRUE(StepFails(Reached(10, 21)));  // > 20 deg
  TraceStepResult gripper = Reached(10, 5);
  gripper.gripper_agrees = false;
  EXPECT_TRUE(StepFails(gripper));
  TraceStepResult unreachable = Reached(10, 5);
  unreachable.executor = "unreachable";
  EXPECT_TRUE(StepFails(unreachable));
  // Without a reference only the executor counts.
  TraceStepResult done;
  done.reference_phase = "done";
  done.executor = "reached";
  EXPECT_FALSE(StepFails(done));

  EpisodeTrace trace;
  trace.steps.resize(3);
  EXPECT_EQ(FirstFailingStep(trace), -1);  // no results
  trace.steps[0].result = Reached(10, 5);
  trace.steps[1].result = Reached(262, 14);
  trace.steps[2].result = Reached(300, 14);
  EXPECT_EQ(FirstFailingStep(trace), 1);
}

TEST(TraceReviewTest, StepResultLineSaysTheErrorsTheExecutorAndStuck) {
  Trace step;
  step.model = "gos";
  EXPECT_EQ(StepResultLine(step), "");
  TraceStepResult result = Reached(262, 14);
  result.gripper_agrees = false;
  result.stuck = true;
  step.result = result;
  EXPECT_EQ(StepResultLine(step),
            "ref 262 mm / 14.0 deg off, gripper disagrees | executor: reached | STUCK");
  TraceStepResult done;
  done.reference_phase = "done";
  done.executor = "off by 12 mm";
  step.result = done;
  EXPECT_EQ(StepResultLine(step), "no reference (done) | executor: off by 12 mm");
  step.model = kExpertTraceModel;
  step.result = Reached(0, 0);
  EXPECT_EQ(StepResultLine(step), "expert's own action | executor: reached");
}

TEST(TraceReviewTest, AnchorLineNamesTheSegmentAndSaysWhetherTheGateFired) {
  Trace step;
  step.model = "gos";
  EXPECT_EQ(AnchorLine(step), "");
  TraceView front;
  front.camera = "front";
  front.segments = {{4, "oven/door", 400, {0, 0, 10, 10}}, {7, "oven/handle", 30, {2, 2, 4, 3}}};
  step.views = {front};
  TraceAnchor anchor;
  anchor.camera = "front";
  anchor.segment_id = 7;
  anchor.probability = 0.314;
  anchor.centroid_W = Eigen::Vector3d(0.3, 0, 1.0);
  anchor.mean_W = Eigen::Vector3d(0.3, 0.042, 1.0);              // centroid + 42 mm
  anchor.heatmap_target_W = Eigen::Vector3d(0.3, 0.042, 1.012);  // 12 mm away
  step.anchor = anchor;
  EXPECT_EQ(AnchorLine(step),
            "translation: anchored on front's 'oven/handle' (p 0.31), centroid + 42 mm; the "
            "heatmaps' target 12 mm away");
  step.anchor->gated = true;
  step.anchor->heatmap_target_W = Eigen::Vector3d(0.3, 0.042, 1.081);
  EXPECT_EQ(AnchorLine(step),
            "translation: the heatmaps' target (gated: the anchor on front's 'oven/handle' (p "
            "0.31) was 81 mm from it)");
  step.anchor->segment_id = 9;  // not among the traced segments
  EXPECT_NE(AnchorLine(step).find("front's segment 9"), std::string::npos);
  step.views[0].segments[1].name = "";  // an `auto` segment has no name
  step.anchor->segment_id = 7;
  EXPECT_NE(AnchorLine(step).find("front's segment 7"), std::string::npos);
}

// Four segments; block 1 merges the handle with the floor (the floor dominates), block 2 prunes
// the door, block 3 is plain. Goal parts: the door and the handle; the table is never merged.
Trace MakeGoalPartStep() {
  TraceView view;
  view.camera = "front";
  view.width = 4;
  view.height = 1;
  const char* names[] = {"room/floor", "table/top", "oven/door", "oven/handle/left"};
  for (int s = 0; s < 4; ++s) view.segments.push_back({s, names[s], 1, {s, 0, s + 1, 1}});
  view.labels = {0, 1, 2, 3};
  TraceBlock merge;
  merge.kind = BlockKind::kMerge;
  merge.tokens = {{{0, 3}, 0.5}, {{1}, 0.2}, {{2}, 0.3}};
  merge.groups = {{0, {0, 3}, {0.6, 0.4}}};
  TraceBlock prune;
  prune.kind = BlockKind::kPrune;
  prune.tokens = {{{0, 3}, 0.7}, {{1}, 0.3}};
  prune.pruned = {{2, {2}, 0.15}};
  TraceBlock plain;
  plain.kind = BlockKind::kPlain;
  plain.tokens = prune.tokens;
  view.blocks = {merge, prune, plain};
  TraceView wrist = view;
  wrist.camera = "wrist";
  wrist.segments = {{0, "room/floor", 4, {0, 0, 4, 1}}};
  wrist.labels = {0, 0, 0, 0};
  wrist.blocks.clear();
  Trace step;
  step.model = "gos";
  step.views = {view, wrist};
  return step;
}

TEST(TraceReviewTest, GoalPartsAreFollowedThroughTheBlocks) {
  const std::vector<GoalPartTrack> tracks =
      TrackGoalParts(MakeGoalPartStep(), {"oven/door", "oven/handle"});
  ASSERT_EQ(tracks.size(), 4u);  // per part, per view
  const GoalPartTrack& door = tracks[0];
  EXPECT_EQ(door.part, "oven/door");
  EXPECT_EQ(door.camera, "front");
  EXPECT_EQ(door.segments, (std::vector<int>{2}));
  ASSERT_EQ(door.blocks.size(), 4u);
  EXPECT_EQ(door.blocks[0].state, GoalPartState::kAlone);
  EXPECT_EQ(door.blocks[1].state, GoalPartState::kAlone);
  EXPECT_EQ(door.blocks[1].token, 2);
  EXPECT_EQ(door.blocks[2].state, GoalPartState::kPruned);
  EXPECT_EQ(door.blocks[3].state, GoalPartState::kPruned);
  EXPECT_EQ(door.pruned_block, 2);
  EXPECT_EQ(door.first_background_block, 0);
  EXPECT_EQ(GoalPartSummary(door), "pruned in block 2 (score 0.150)");

  // "oven/handle/left" is a segment of the part "oven/handle".
  const GoalPartTrack& handle = tracks[2];
  EXPECT_EQ(handle.part, "oven/handle");
  EXPECT_EQ(handle.segments, (std::vector<int>{3}));
  EXPECT_EQ(handle.blocks[0].state, GoalPartState::kAlone);
  EXPECT_EQ(handle.blocks[1].state, GoalPartState::kWithBackground);
  EXPECT_EQ(handle.blocks[1].token, 0);
  EXPECT_EQ(handle.blocks[1].with, (std::vector<std::string>{"room/floor"}));
  EXPECT_DOUBLE_EQ(handle.blocks[3].score, 0.7);  // its token's goal attention
  EXPECT_EQ(handle.first_background_block, 1);
  EXPECT_EQ(handle.pruned_block, 0);
  EXPECT_EQ(GoalPartSummary(handle), "merged with room/floor after block 1");

  // The wrist does not see either part.
  EXPECT_EQ(tracks[1].camera, "wrist");
  EXPECT_TRUE(tracks[1].segments.empty());
  EXPECT_EQ(tracks[1].blocks[0].state, GoalPartState::kNotSeen);
  EXPECT_EQ(GoalPartSummary(tracks[3]), "not seen in this view");
}

TEST(TraceReviewTest, GoalPartsOfAnUnknownTaskAreNone) {
  EXPECT_FALSE(GoalPartsOfTask("open_oven").empty());
  EXPECT_TRUE(GoalPartsOfTask("make_coffee").empty());
}

}  // namespace
}  // namespace gos
