// gos recipe's rules (policy/recipe.h): the demo sets, recipe.json and the held-out check. The
// stages' command lines: tests/cli/recipe_commands_test.cc; the folder's resume rule end to end:
// tests/cli/recipe_cli_test.cc.
#include "policy/recipe.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "base/error.h"

namespace gos {
namespace {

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

}  // namespace
}  // namespace gos
