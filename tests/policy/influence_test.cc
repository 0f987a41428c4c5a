// policy/influence.h: a traced step's input rebuilt from the trace, and the counterfactual
// influence of its segments, with stand-in networks of known behaviour
// (tests/support/known_network.h), so that every number is known.
#include "policy/influence.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "base/error.h"
#include "engine/image_io.h"
#include "policy/trace.h"
#include "tests/support/known_network.h"

namespace gos {
namespace {

constexpr int kSide = testing::kKnownViewSide;
using testing::KnownNetwork;
using testing::PruningNetwork;
Trace MakeStep() { return testing::MakeKnownStep(); }
StepInput MakeInput() { return testing::MakeKnownInput(); }

TEST(InfluenceTest, TheSampleIsRebuiltFromTheTrace) {
  const Trace step = MakeStep();
  const PolicySample sample = SampleFromTraceStep(step, MakeInput());
  ASSERT_EQ(sample.views.size(), 1u);
  EXPECT_EQ(sample.proprio, MakeInput().proprio);
  EXPECT_EQ(sample.language, "open the oven");
  const PolicyView& view = sample.views[0];
  EXPECT_EQ(view.camera.fx, 20);
  EXPECT_EQ(view.camera.cx, 8);
  EXPECT_EQ(view.frame.rgb[0], 250);
  EXPECT_FLOAT_EQ(view.frame.depth_m[3], 1.003f);
  ASSERT_EQ(view.segments.size(), 3u);
  EXPECT_EQ(view.segments[1].name, "room/floor");
  int in_mask = 0;
  for (const uint8_t m : view.segments[1].mask) in_mask += m;
  EXPECT_EQ(in_mask, 8 * kSide);
}

TEST(InfluenceTest, WhatARebuildNeedsIsNamed) {
  StepInput input = MakeInput();
  input.cameras.clear();
  EXPECT_THROW(SampleFromTraceStep(MakeStep(), input), InputError);
  Trace step = MakeStep();
  step.views[0].depth_png.clear();
  try {
    SampleFromTraceStep(step, MakeInput());
    FAIL() << "no depth image, yet rebuilt";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("trace step 4: view 'front': no images"),
              std::string::npos)
        << error.what();
  }
}

TEST(InfluenceTest, InputsRoundTripAndComeFromTheSample) {
  EpisodeInputs inputs;
  inputs.steps = {MakeInput()};
  inputs.steps[0].cameras[0].X_WorldCamera(0, 3) = 1.25;
  const EpisodeInputs back = ParseEpisodeInputsJson(EpisodeInputsJson(inputs), "inputs.json");
  ASSERT_EQ(back.steps.size(), 1u);
  EXPECT_EQ(back.steps[0], inputs.steps[0]);
  EXPECT_THROW(ParseEpisodeInputsJson("{}", "inputs.json"), InputError);
  const PolicySample sample = SampleFromTraceStep(MakeStep(), inputs.steps[0]);
  EXPECT_EQ(StepInputOfSample(sample, 4).cameras[0], inputs.steps[0].cameras[0]);
  EXPECT_FALSE(sample.fine_pass);
  // A two-pass policy's step says so, and its rebuilt sample is a second-pass one again (the
  // field is left out otherwise, so files of one-pass policies read as before).
  EXPECT_EQ(EpisodeInputsJson(inputs).find("fine_pass"), std::string::npos);
  inputs.steps[0].fine_pass = true;
  const EpisodeInputs fine = ParseEpisodeInputsJson(EpisodeInputsJson(inputs), "inputs.json");
  EXPECT_TRUE(fine.steps[0].fine_pass);
  EXPECT_TRUE(SampleFromTraceStep(MakeStep(), fine.steps[0]).fine_pass);
  EXPECT_TRUE(StepInputOfSample(SampleFromTraceStep(MakeStep(), fine.steps[0]), 4).fine_pass);
}

TEST(InfluenceTest, RemovingThePeakSegmentMovesTheTargetAndEmptyBackgroundDoesNot) {
  const StepInfluence influence = ComputeStepInfluence(MakeStep(), MakeInput(), KnownNetwork);
  EXPECT_EQ(influence.step, 4);
  ASSERT_EQ(influence.segments.size(), 3u);
  const SegmentInfluence& peak = influence.segments[0];
  const SegmentInfluence& floor = influence.segments[1];
  const SegmentInfluence& empty = influence.segments[2];
  // Without the handle the brightest is the floor: the centroid moves from u 2 to u 12 px,
  // 0.1 m; the one-hot heatmap moves to another cell (change 1).
  EXPECT_EQ(peak.name, "oven/handle");
  EXPECT_NEAR(peak.target_shift_mm, 100.0, 1e-9);
  EXPECT_NEAR(peak.heatmap_change, 1.0, 1e-9);
  EXPECT_EQ(peak.pruned_in_block, 1);
  EXPECT_NEAR(floor.target_shift_mm, 0.0, 1e-9);
  EXPECT_NEAR(empty.target_shift_mm, 0.0, 1e-9);
  EXPECT_NEAR(empty.heatmap_change, 0.0, 1e-9);
  EXPECT_EQ(empty.pruned_in_block, 0);
  // The pruning dropped the one segment the target depends on.
  const std::vector<SegmentInfluence> pruned = ListInfluentialPruned(influence);
  ASSERT_EQ(pruned.size(), 1u);
  EXPECT_EQ(pruned[0].name, "oven/handle");
}

TEST(InfluenceTest, APrunedSegmentForcedBackInIsMeasuredToo) {
  const StepInfluence influence = ComputeStepInfluence(MakeStep(), MakeInput(), PruningNetwork);
  ASSERT_EQ(influence.segments.size(), 3u);
  const SegmentInfluence& handle = influence.segments[0];
  // Removing it changes nothing (the pass had pruned it); forcing it back in moves the target
  // from the floor (u 12 px) to the handle (u 2 px): 0.1 m.
  EXPECT_NEAR(handle.target_shift_mm, 0.0, 1e-9);
  ASSERT_TRUE(handle.kept_computed);
  EXPECT_NEAR(handle.kept_target_shift_mm, 100.0, 1e-9);
  EXPECT_NEAR(handle.kept_heatmap_change, 1.0, 1e-9);
  EXPECT_DOUBLE_EQ(LargestTargetShiftMm(handle), 100.0);
  // Only pruned segments get the second pass.
  EXPECT_FALSE(influence.segments[1].kept_computed);
  EXPECT_FALSE(influence.segments[2].kept_computed);
  // Removal alone would not flag it; the forced pass does.
  const std::vector<SegmentInfluence> listed = ListInfluentialPruned(influence);
  ASSERT_EQ(listed.size(), 1u);
  EXPECT_EQ(listed[0].name, "oven/handle");
}

TEST(InfluenceTest, CounterfactualSamplesDropOrForceOneSegment) {
  const PolicySample full = SampleFromTraceStep(MakeStep(), MakeInput());
  const PolicySample dropped = CounterfactualSample(full, 0, 1, Counterfactual::kDrop);
  ASSERT_EQ(dropped.views[0].segments.size(), 2u);
  EXPECT_EQ(dropped.views[0].segments[1].name, "room/wall");
  const PolicySample kept = CounterfactualSample(full, 0, 0, Counterfactual::kKeep);
  EXPECT_EQ(kept.views[0].segments.size(), 3u);
  EXPECT_EQ(kept.views[0].forced_kept_segment_ids, std::vector<int>{full.views[0].segments[0].id});
  EXPECT_THROW(CounterfactualSample(full, 1, 0, Counterfactual::kDrop), InputError);
  EXPECT_THROW(CounterfactualSample(full, 0, 3, Counterfactual::kKeep), InputError);
  EXPECT_STREQ(CounterfactualName(Counterfactual::kKeep), "keep");
}

TEST(InfluenceTest, ReportJsonRoundTrips) {
  InfluenceReport report;
  report.trace = "out/trace.json";
  report.steps = {ComputeStepInfluence(MakeStep(), MakeInput(), KnownNetwork)};
  const InfluenceReport back =
      ParseInfluenceReportJson(InfluenceReportJson(report), "influence.json");
  EXPECT_EQ(back.trace, report.trace);
  ASSERT_EQ(back.steps.size(), 1u);
  ASSERT_EQ(back.steps[0].segments.size(), 3u);
  EXPECT_EQ(back.steps[0].segments[0].name, "oven/handle");
  EXPECT_DOUBLE_EQ(back.steps[0].segments[0].target_shift_mm,
                   report.steps[0].segments[0].target_shift_mm);
  EXPECT_TRUE(back.steps[0].segments[0].kept_computed);
  EXPECT_DOUBLE_EQ(back.steps[0].segments[0].kept_target_shift_mm,
                   report.steps[0].segments[0].kept_target_shift_mm);
  EXPECT_FALSE(back.steps[0].segments[1].kept_computed);
  // A report of the first format (no "kept") still reads.
  const InfluenceReport old = ParseInfluenceReportJson(
      R"({"format": "gos-influence-1", "trace": "t.json", "steps": [{"step": 0, "segments": [)"
      R"({"camera": "front", "segment": 0, "name": "a", "area_px": 4, "pruned_in_block": 2,)"
      R"( "target_shift_mm": 3.5, "heatmap_change": 0.1, "gripper_changed": false}]}]})",
      "old.json");
  ASSERT_EQ(old.steps.at(0).segments.size(), 1u);
  EXPECT_FALSE(old.steps[0].segments[0].kept_computed);
  EXPECT_DOUBLE_EQ(old.steps[0].segments[0].target_shift_mm, 3.5);
  EXPECT_THROW(ParseInfluenceReportJson("{\"format\": 1}", "x.json"), InputError);
}

}  // namespace
}  // namespace gos
