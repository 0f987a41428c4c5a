// policy/influence.h: a traced step's input rebuilt from the trace, and the counterfactual
// influence of its segments, with a stand-in network of known behaviour (its target is the
// centroid of the brightest segment it is given), so that every number is known.
#include "policy/influence.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "base/error.h"
#include "engine/image_io.h"
#include "policy/trace.h"

namespace gos {
namespace {

constexpr int kSide = 16;
constexpr int kHeatmap = 4;  // one cell per 4 x 4 pixels

// Segment 0 "oven/handle": columns 0-3, bright red (the heatmap's peak); segment 1
// "room/floor": columns 8-15, dim; segment 2 "room/wall": columns 4-7, black (empty
// background). The trace's pass pruned segment 0 in block 1 (what a bad pruning looks like).
Trace MakeStep() {
  TraceView view;
  view.camera = "front";
  view.width = view.height = kSide;
  PngImage rgb{kSide, kSide, 3, 8, {}};
  PngImage depth{kSide, kSide, 1, 16, {}};
  const char* names[] = {"oven/handle", "room/floor", "room/wall"};
  const int areas[] = {4 * kSide, 8 * kSide, 4 * kSide};
  const std::array<int, 4> boxes[] = {{0, 0, 4, kSide}, {8, 0, kSide, kSide}, {4, 0, 8, kSide}};
  for (int s = 0; s < 3; ++s) view.segments.push_back({s, names[s], areas[s], boxes[s]});
  for (int y = 0; y < kSide; ++y) {
    for (int x = 0; x < kSide; ++x) {
      const int label = x < 4 ? 0 : x < 8 ? 2 : 1;
      view.labels.push_back(label);
      const uint8_t red = label == 0 ? 250 : label == 1 ? 60 : 0;
      rgb.samples.insert(rgb.samples.end(), {red, 10, 10});
      depth.samples.push_back(static_cast<uint16_t>(1000 + x));
    }
  }
  view.rgb_png = EncodePngBytes(rgb, "rgb");
  view.depth_png = EncodePngBytes(depth, "depth");
  TraceBlock prune;
  prune.kind = BlockKind::kPrune;
  prune.tokens = {{{1}, 0.6}, {{2}, 0.4}};
  prune.pruned = {{0, {0}, 0.1}};
  view.blocks = {prune};
  Trace step;
  step.model = "prune";
  step.step = 4;
  step.language = "open the oven";
  step.views = {view};
  return step;
}

StepInput MakeInput() {
  StepInput input;
  input.step = 4;
  input.proprio = {0, -0.78, 0, -2.35, 0, 1.57, 0.78, 0.04, 0.04};
  input.cameras = {{"front", 20, 20, 8, 8, Eigen::Matrix4d::Identity()}};
  return input;
}

// The stand-in network: target = (u, v, 0) / 100 of the centroid of the segment with the
// highest mean red; heatmap = one-hot at that centroid's cell.
PolicySampleOutput KnownNetwork(const PolicySample& sample) {
  const PolicyView& view = sample.views.at(0);
  int best = -1;
  double best_red = -1, best_u = 0, best_v = 0;
  for (size_t s = 0; s < view.segments.size(); ++s) {
    double red = 0, u = 0, v = 0;
    int count = 0;
    for (int p = 0; p < view.frame.width * view.frame.height; ++p) {
      if (!view.segments[s].mask[p]) continue;
      red += view.frame.rgb[p * 3];
      u += p % view.frame.width + 0.5;
      v += p / view.frame.width + 0.5;
      ++count;
    }
    if (count > 0 && red / count > best_red) {
      best = static_cast<int>(s), best_red = red / count, best_u = u / count, best_v = v / count;
    }
  }
  PolicySampleOutput out;
  out.heatmap_size = kHeatmap;
  out.heatmaps = {std::vector<float>(kHeatmap * kHeatmap, 0.0f)};
  if (best >= 0) {
    out.action.target_W = Eigen::Vector3d(best_u / 100, best_v / 100, 0);
    out.heatmaps[0][static_cast<int>(best_v / 4) * kHeatmap + static_cast<int>(best_u / 4)] = 1;
  }
  return out;
}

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
  EXPECT_THROW(ParseInfluenceReportJson("{\"format\": 1}", "x.json"), InputError);
}

}  // namespace
}  // namespace gos
