// gos recipe's stages as command lines (cli/recipe_commands.h).
#include "cli/recipe_commands.h"

#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace gos {
namespace {

bool Has(const std::vector<std::string>& command, const std::string& flag) {
  return std::find(command.begin(), command.end(), flag) != command.end();
}

// The value after `flag`; "" when the flag is absent.
std::string ValueOf(const std::vector<std::string>& command, const std::string& flag) {
  const auto it = std::find(command.begin(), command.end(), flag);
  return it == command.end() || it + 1 == command.end() ? "" : *(it + 1);
}

TEST(RecipeCommandsTest, TheStagesCommandLines) {
  PolicyRecipe recipe;
  recipe.demos = "/d";
  recipe.task = "open_grill";
  recipe.seed = 5;
  const PolicyRecipePaths paths = RecipePaths("/r");
  const RecipeMachine machine;

  const auto demos = RecipeDemoCommands(recipe, machine);
  ASSERT_EQ(demos.size(), 4u);
  EXPECT_EQ(ValueOf(demos[2], "--perturb"), "0.3");
  EXPECT_FALSE(Has(demos[0], "--perturb"));
  EXPECT_EQ(ValueOf(demos[1], "--variant"), "challenging_train");
  EXPECT_EQ(ValueOf(demos[3], "--episodes"), "200");
  EXPECT_EQ(ValueOf(demos[0], "--task"), "open_grill");
  EXPECT_EQ(ValueOf(demos[0], "--out"), "/d");

  const auto network = RecipeNetworkCommand(recipe, paths, machine, true, false);
  EXPECT_EQ(network.front(), "train");
  EXPECT_EQ(ValueOf(network, "--out"), "/r/network.ckpt");
  EXPECT_EQ(ValueOf(network, "--epochs"), "24");
  EXPECT_EQ(ValueOf(network, "--seed"), "5");
  EXPECT_EQ(ValueOf(network, "--tasks"), "open_grill");
  EXPECT_EQ(ValueOf(network, "--anchor-assign"), "part-views");
  EXPECT_FALSE(Has(network, "--resume"));
  EXPECT_TRUE(Has(RecipeNetworkCommand(recipe, paths, machine, true, true), "--resume"));
  EXPECT_FALSE(Has(RecipeNetworkCommand(recipe, paths, machine, false, false), "--anchor-assign"));

  const auto anchor = RecipeAnchorCommand(recipe, paths, machine, false);
  EXPECT_EQ(ValueOf(anchor, "--train-only"), "anchor");
  EXPECT_EQ(ValueOf(anchor, "--init"), "/r/network.ckpt");
  EXPECT_EQ(ValueOf(anchor, "--out"), "/r/anchor.ckpt");
  EXPECT_EQ(ValueOf(anchor, "--seed"), "6");
  EXPECT_EQ(ValueOf(anchor, "--anchor-view-tolerance"), "40");
  EXPECT_EQ(ValueOf(anchor, "--lr"), "0.0005");
  const auto anchor_resumed = RecipeAnchorCommand(recipe, paths, machine, true);
  EXPECT_TRUE(Has(anchor_resumed, "--resume"));
  EXPECT_FALSE(Has(anchor_resumed, "--init"));  // gos train refuses both

  const auto eval = RecipeEvalCommand(recipe, paths, Variant::kChallenging);
  EXPECT_EQ(ValueOf(eval, "--checkpoint"), "/r/policy.ckpt");
  EXPECT_EQ(ValueOf(eval, "--episodes"), "20");
  EXPECT_EQ(eval.back(), "/r/eval_challenging.json");
}

}  // namespace
}  // namespace gos
