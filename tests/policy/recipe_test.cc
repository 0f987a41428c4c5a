// gos recipe's rules (policy/recipe.h): the demo sets, recipe.json, the held-out check and the
// stages' command lines. The folder's resume rule runs end to end in
// tests/cli/recipe_cli_test.cc.
#include "policy/recipe.h"

#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "base/error.h"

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

TEST(PolicyRecipeTest, TheDemoSetsAreTheShippedPolicysAndScaleToAtLeastOneEpisode) {
  const std::vector<RecipeDemoSet> full = DefaultRecipeDemoSets(1.0);
  const std::vector<RecipeDemoSet> expected = {{Variant::kCanonical, 100, 1000, 0.0},
                                               {Variant::kChallengingTrain, 30, 2000, 0.0},
                                               {Variant::kCanonical, 60, 3000, 0.3},
                                               {Variant::kCanonical, 200, 4000, 0.0}};
  EXPECT_EQ(full, expected);
  const std::vector<RecipeDemoSet> tiny = DefaultRecipeDemoSets(0.01);
  ASSERT_EQ(tiny.size(), 4u);
  EXPECT_EQ(tiny[0].episodes, 1);
  EXPECT_EQ(tiny[1].episodes, 1);  // 0.3 rounds to 0: kept at one
  EXPECT_EQ(tiny[2].episodes, 1);
  EXPECT_EQ(tiny[3].episodes, 2);
  EXPECT_EQ(tiny[3].seed, 4000u);
}

TEST(PolicyRecipeTest, RecipeJsonRoundTripsAndADifferenceNamesItsFlag) {
  PolicyRecipe recipe;
  recipe.demos = "/data/demos192";
  recipe.task = "open_oven";
  recipe.demo_scale = 0.5;
  recipe.epochs = 7;
  recipe.anchor_epochs = 0;
  recipe.evaluate = false;
  recipe.eval_seed = 10;
  const PolicyRecipe parsed = ParsePolicyRecipe(PolicyRecipeJson(recipe), "recipe.json");
  EXPECT_EQ(parsed, recipe);
  EXPECT_EQ(PolicyRecipeDifference(parsed, recipe), "");
  PolicyRecipe longer = recipe;
  longer.epochs = 30;
  EXPECT_EQ(PolicyRecipeDifference(recipe, longer), "--epochs 7, not 30");
  PolicyRecipe evaluated = recipe;
  evaluated.evaluate = true;
  EXPECT_EQ(PolicyRecipeDifference(recipe, evaluated), "--no-eval on, not off");

  EXPECT_THROW(ParsePolicyRecipe("[1]", "r.json"), InputError);
  std::string broken = PolicyRecipeJson(recipe);
  broken.replace(broken.find("\"epochs\""), 8, "\"epoch_s\"");
  try {
    ParsePolicyRecipe(broken, "r.json");
    FAIL() << "a recipe without epochs was read";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()), "r.json: lacks 'epochs'");
  }
}

TEST(PolicyRecipeTest, EvaluationSeedsThatAreDemoSeedsOfTheSameVariantAreRefused) {
  PolicyRecipe recipe;
  EXPECT_NO_THROW(CheckRecipeEvaluationIsHeldOut(recipe));  // 0-29 / 0-19
  recipe.eval_seed = 990;  // canonical 990-1019 overlaps the demos' 1000-1099
  EXPECT_THROW(CheckRecipeEvaluationIsHeldOut(recipe), InputError);
  recipe.eval_seed = 2000;  // challenging 2000-2019 is not challenging_train's 2000-2029
  recipe.canonical_episodes = 1;
  EXPECT_NO_THROW(CheckRecipeEvaluationIsHeldOut(recipe));
  recipe.eval_seed = 1000;
  recipe.evaluate = false;  // nothing is evaluated
  EXPECT_NO_THROW(CheckRecipeEvaluationIsHeldOut(recipe));
}

TEST(PolicyRecipeTest, TheStagesCommandLines) {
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
