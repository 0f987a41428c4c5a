// studio/counterfactual.h and the script's drop / keep: the studio's re-run of a traced pass
// with a segment dropped or forced kept, with a network of known behaviour
// (tests/support/known_network.h). The real network in the window and headless: the CLI test
// (tests/cli/studio_cli_test.cc).
#include "studio/counterfactual.h"

#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "base/error.h"
#include "studio/studio_script.h"
#include "tests/support/known_network.h"

namespace gos {
namespace {

using testing::MakeKnownInput;
using testing::MakeKnownStep;

std::shared_ptr<const EpisodeTrace> KnownEpisode() {
  auto episode = std::make_shared<EpisodeTrace>();
  episode->steps = {MakeKnownStep()};
  return episode;
}

std::shared_ptr<const StudioCounterfactuals> KnownCounterfactuals(
    std::shared_ptr<const EpisodeTrace> episode, int* passes = nullptr) {
  EpisodeInputs inputs;
  inputs.steps = {MakeKnownInput()};
  return std::make_shared<const StudioCounterfactuals>(
      [passes](const PolicySample& sample) {
        if (passes) ++*passes;
        return testing::PruningNetwork(sample);
      },
      std::move(episode), inputs);
}

TEST(StudioCounterfactualTest, KeepingThePrunedHandleMovesTheTargetToIt) {
  int passes = 0;
  const auto counterfactuals = KnownCounterfactuals(KnownEpisode(), &passes);
  const StudioCounterfactualResult kept = counterfactuals->Run({Counterfactual::kKeep, 0, 0, 0});
  ASSERT_EQ(kept.error, "");
  // The handle pruned, the pass aims at the floor (u 12 px); forced back in, at the handle
  // (u 2 px): 0.1 m, and the one-hot heatmap moves to another cell.
  EXPECT_NEAR(kept.base_target_W.x(), 0.12, 1e-12);
  EXPECT_NEAR(kept.target_W.x(), 0.02, 1e-12);
  EXPECT_NEAR(kept.change.target_shift_mm, 100.0, 1e-9);
  EXPECT_NEAR(kept.change.heatmap_change, 1.0, 1e-9);
  EXPECT_EQ(kept.heatmap_size, testing::kKnownHeatmapSide);
  ASSERT_EQ(kept.heatmap.size(), 16u);
  EXPECT_EQ(kept.heatmap[2 * 4 + 0], 1.0f);  // the handle's cell: u 2, v 8 -> row 2, column 0
  EXPECT_EQ(kept.segment_label, "oven/handle (segment 0)");
  EXPECT_EQ(DescribeCounterfactual(kept),
            "keep oven/handle (segment 0): target moves 100 mm, heatmap change 1.00");
  EXPECT_EQ(passes, 2);  // the pass with every segment, and the counterfactual

  // Dropping the floor too leaves the black wall (u 6 px): 60 mm. The full pass is reused.
  const StudioCounterfactualResult dropped = counterfactuals->Run({Counterfactual::kDrop, 0, 0, 1});
  ASSERT_EQ(dropped.error, "");
  EXPECT_NEAR(dropped.change.target_shift_mm, 60.0, 1e-9);
  EXPECT_EQ(passes, 3);
}

TEST(StudioCounterfactualTest, WhatCannotRunIsAnErrorInTheResult) {
  const auto counterfactuals = KnownCounterfactuals(KnownEpisode());
  EXPECT_EQ(counterfactuals->Run({Counterfactual::kDrop, 1, 0, 0}).error, "no step 1 in the trace");
  EXPECT_EQ(counterfactuals->Run({Counterfactual::kDrop, 0, 0, 3}).error,
            "the view has 3 segments");
  // A trace step the inputs file does not hold.
  auto other = std::make_shared<EpisodeTrace>(*KnownEpisode());
  other->steps[0].step = 7;
  const StudioCounterfactualResult missing =
      KnownCounterfactuals(other)->Run({Counterfactual::kDrop, 0, 0, 0});
  EXPECT_EQ(missing.error, "the inputs file has no step 7");
  EXPECT_EQ(DescribeCounterfactual(missing),
            "drop oven/handle (segment 0): the inputs file has no step 7");
}

// The InputError message of parsing and checking `text` from `initial`, or "" when it passes.
std::string CheckError(const std::string& text, const StudioSelection& initial) {
  try {
    StudioScript script = ParseStudioScript(text, "s.txt");
    CheckStudioScript(
        initial, [](const std::filesystem::path&) { return KnownEpisode(); }, &script);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(StudioCounterfactualTest, TheScriptChecksDropAndKeep) {
  const auto episode = KnownEpisode();
  StudioSelection with_network;
  SelectTrace(episode, "t.json", &with_network);
  with_network.counterfactuals = KnownCounterfactuals(episode);
  StudioSelection without_network;
  SelectTrace(episode, "t.json", &without_network);

  EXPECT_EQ(CheckError("keep 0\ndrop 2\ncapture a\n", with_network), "");
  EXPECT_EQ(CheckError("drop 0\n", without_network),
            "s.txt:1: 'drop' re-runs the network: give gos studio --checkpoint with --trace");
  EXPECT_EQ(CheckError("drop 3\n", with_network),
            "s.txt:1: segment 3 is out of range: view 'front' has 3 segments");
  EXPECT_EQ(CheckError("keep 1\n", with_network),
            "s.txt:1: segment 1 of view 'front' was not pruned: forcing it kept changes nothing "
            "('drop' removes it)");
  EXPECT_EQ(CheckError("load other.json\ndrop 0\n", with_network),
            "s.txt:2: counterfactuals run on the --trace trace only (its inputs are the ones "
            "read), not on other.json");
  EXPECT_EQ(CheckError("drop x\n", with_network),
            "s.txt:1: 'drop' needs a non-negative integer, got 'x'");
  EXPECT_EQ(CheckError("keep 0\n", StudioSelection()),
            "s.txt:1: no trace loaded yet ('load TRACE' first, or --trace)");
}

TEST(StudioCounterfactualTest, CommandsAskAndANewStepOrTraceClears) {
  auto episode = std::make_shared<EpisodeTrace>(*KnownEpisode());
  episode->steps.push_back(episode->steps[0]);
  episode->steps[1].step = 5;
  StudioSelection selection;
  SelectTrace(episode, "t.json", &selection);
  selection.counterfactuals = KnownCounterfactuals(episode);
  StudioScript script =
      ParseStudioScript("keep 0\nblock 0\nview front\nstep 0\nstep 1\ndrop 2\n", "s.txt");
  CheckStudioScript(selection, nullptr, &script);
  ApplyStudioCommand(script.commands[0], &selection);
  ASSERT_TRUE(selection.counterfactual.has_value());
  EXPECT_EQ(*selection.counterfactual,
            (StudioCounterfactualRequest{Counterfactual::kKeep, 0, 0, 0}));
  // Another block keeps it; so do the same view and the same step.
  for (int i = 1; i < 4; ++i) ApplyStudioCommand(script.commands[i], &selection);
  EXPECT_TRUE(selection.counterfactual.has_value());
  ApplyStudioCommand(script.commands[4], &selection);  // another step
  EXPECT_FALSE(selection.counterfactual.has_value());
  ApplyStudioCommand(script.commands[5], &selection);
  EXPECT_EQ(*selection.counterfactual,
            (StudioCounterfactualRequest{Counterfactual::kDrop, 1, 0, 2}));
  // A fresh trace clears it.
  SelectTrace(episode, "t.json", &selection);
  EXPECT_FALSE(selection.counterfactual.has_value());
}

}  // namespace
}  // namespace gos
