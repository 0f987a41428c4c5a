#include "cli/recipe_commands.h"

#include <cstdio>
#include <filesystem>

#include "cli/child_process.h"

namespace gos {

namespace fs = std::filesystem;

namespace {

std::string FlagNumber(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", value);
  return text;
}

// The flags both training stages share.
std::vector<std::string> TrainCommon(const PolicyRecipe& recipe, const RecipeMachine& machine,
                                     const fs::path& out) {
  std::vector<std::string> command = {"train",
                                      "--data",
                                      recipe.demos.string(),
                                      "--model",
                                      recipe.model,
                                      "--config",
                                      recipe.config,
                                      "--out",
                                      out.string(),
                                      "--batch",
                                      std::to_string(recipe.batch),
                                      "--threads",
                                      std::to_string(machine.threads),
                                      "--cache-mb",
                                      std::to_string(machine.cache_mb)};
  if (recipe.task != "all") command.insert(command.end(), {"--tasks", recipe.task});
  return command;
}

void AddAnchorAssignment(std::vector<std::string>* command) {
  command->insert(command->end(), {"--anchor-assign", "part-views", "--anchor-view-tolerance",
                                   std::to_string(kRecipeAnchorViewToleranceMm)});
}

}  // namespace

std::vector<std::vector<std::string>> RecipeDemoCommands(const PolicyRecipe& recipe,
                                                         const RecipeMachine& machine) {
  std::vector<std::vector<std::string>> commands;
  for (const RecipeDemoSet& set : DefaultRecipeDemoSets(recipe.demo_scale)) {
    std::vector<std::string> command = {"demos",
                                        "--task",
                                        recipe.task,
                                        "--variant",
                                        VariantName(set.variant),
                                        "--episodes",
                                        std::to_string(set.episodes),
                                        "--seed",
                                        std::to_string(set.seed),
                                        "--every",
                                        std::to_string(recipe.every),
                                        "--size",
                                        std::to_string(recipe.camera_size_px),
                                        "--jobs",
                                        std::to_string(machine.jobs),
                                        "--out",
                                        recipe.demos.string()};
    if (set.perturb > 0) command.insert(command.end(), {"--perturb", FlagNumber(set.perturb)});
    commands.push_back(std::move(command));
  }
  return commands;
}

std::vector<std::string> RecipeNetworkCommand(const PolicyRecipe& recipe,
                                              const PolicyRecipePaths& paths,
                                              const RecipeMachine& machine, bool has_anchor_head,
                                              bool resume) {
  std::vector<std::string> command = TrainCommon(recipe, machine, paths.network);
  command.insert(command.end(), {"--epochs", std::to_string(recipe.epochs), "--seed",
                                 std::to_string(recipe.seed)});
  if (has_anchor_head) AddAnchorAssignment(&command);
  if (resume) command.push_back("--resume");
  return command;
}

std::vector<std::string> RecipeAnchorCommand(const PolicyRecipe& recipe,
                                             const PolicyRecipePaths& paths,
                                             const RecipeMachine& machine, bool resume) {
  std::vector<std::string> command = TrainCommon(recipe, machine, paths.anchor);
  command.insert(command.end(),
                 {"--epochs", std::to_string(recipe.anchor_epochs), "--seed",
                  std::to_string(recipe.seed + 1), "--train-only", "anchor", "--lr",
                  FlagNumber(kRecipeAnchorLr), "--warmup", std::to_string(kRecipeAnchorWarmup)});
  AddAnchorAssignment(&command);
  if (resume) {
    command.push_back("--resume");
  } else {
    command.insert(command.end(), {"--init", paths.network.string()});
  }
  return command;
}

std::vector<std::string> RecipeEvalCommand(const PolicyRecipe& recipe,
                                           const PolicyRecipePaths& paths, Variant variant) {
  const bool canonical = variant == Variant::kCanonical;
  EvalCommandSpec spec;
  spec.checkpoint = paths.policy.string();
  spec.task = recipe.task;
  spec.variant = VariantName(variant);
  spec.episodes = canonical ? recipe.canonical_episodes : recipe.challenging_episodes;
  spec.seed = recipe.eval_seed;
  spec.camera_size_px = recipe.camera_size_px;
  spec.max_steps = recipe.max_steps;
  spec.out = (canonical ? paths.canonical : paths.challenging).string();
  return GosEvalCommand(spec);
}

}  // namespace gos
