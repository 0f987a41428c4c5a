#include "policy/recipe.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "base/error.h"
#include "policy/checkpoint.h"
#include "policy/json_fields.h"
#include "policy/model_config.h"
#include "policy/training.h"

namespace gos {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// ---- 1. The recipe ------------------------------------------------------------------------------

std::vector<RecipeDemoSet> DefaultRecipeDemoSets(double scale) {
  const auto scaled = [&](int episodes) {
    return std::max(1, static_cast<int>(std::lround(episodes * scale)));
  };
  return {{Variant::kCanonical, scaled(100), 1000, 0.0},
          {Variant::kChallengingTrain, scaled(30), 2000, 0.0},
          {Variant::kCanonical, scaled(60), 3000, 0.3},
          {Variant::kCanonical, scaled(200), 4000, 0.0}};
}

std::string PolicyRecipeJson(const PolicyRecipe& recipe) {
  Json json;
  json["demos"] = recipe.demos.string();
  json["task"] = recipe.task;
  json["camera_size_px"] = recipe.camera_size_px;
  json["every"] = recipe.every;
  json["demo_scale"] = recipe.demo_scale;
  json["model"] = recipe.model;
  json["config"] = recipe.config;
  json["epochs"] = recipe.epochs;
  json["batch"] = recipe.batch;
  json["seed"] = recipe.seed;
  json["anchor_epochs"] = recipe.anchor_epochs;
  json["evaluate"] = recipe.evaluate;
  json["canonical_episodes"] = recipe.canonical_episodes;
  json["challenging_episodes"] = recipe.challenging_episodes;
  json["eval_seed"] = recipe.eval_seed;
  json["max_steps"] = recipe.max_steps;
  return json.dump(2) + "\n";
}

PolicyRecipe ParsePolicyRecipe(const std::string& text, const std::string& source_name) {
  const JsonFields fields(text, source_name);
  PolicyRecipe recipe;
  recipe.demos = fields.Text("demos");
  recipe.task = fields.Text("task");
  recipe.camera_size_px = static_cast<int>(fields.NonNegativeInt("camera_size_px"));
  recipe.every = static_cast<int>(fields.NonNegativeInt("every"));
  recipe.demo_scale = fields.PositiveNumber("demo_scale");
  recipe.model = fields.Text("model");
  recipe.config = fields.Text("config");
  recipe.epochs = static_cast<int>(fields.NonNegativeInt("epochs"));
  recipe.batch = static_cast<int>(fields.NonNegativeInt("batch"));
  recipe.seed = static_cast<uint64_t>(fields.NonNegativeInt("seed"));
  recipe.anchor_epochs = static_cast<int>(fields.NonNegativeInt("anchor_epochs"));
  recipe.evaluate = fields.Bool("evaluate");
  recipe.canonical_episodes = static_cast<int>(fields.NonNegativeInt("canonical_episodes"));
  recipe.challenging_episodes = static_cast<int>(fields.NonNegativeInt("challenging_episodes"));
  recipe.eval_seed = static_cast<uint64_t>(fields.NonNegativeInt("eval_seed"));
  recipe.max_steps = static_cast<int>(fields.NonNegativeInt("max_steps"));
  return recipe;
}

std::string PolicyRecipeDifference(const PolicyRecipe& stored, const PolicyRecipe& requested) {
  std::string difference;
  const auto check = [&](const char* flag, const auto& was, const auto& now) {
    if (!difference.empty() || was == now) return;
    std::ostringstream text;
    text << flag << " " << was << ", not " << now;
    difference = text.str();
  };
  check("--demos", stored.demos.string(), requested.demos.string());
  check("--task", stored.task, requested.task);
  check("--size", stored.camera_size_px, requested.camera_size_px);
  check("--every", stored.every, requested.every);
  check("--demo-scale", stored.demo_scale, requested.demo_scale);
  check("--model", stored.model, requested.model);
  check("--config", stored.config, requested.config);
  check("--epochs", stored.epochs, requested.epochs);
  check("--batch", stored.batch, requested.batch);
  check("--seed", stored.seed, requested.seed);
  check("--anchor-epochs", stored.anchor_epochs, requested.anchor_epochs);
  check("--no-eval", stored.evaluate ? "off" : "on", requested.evaluate ? "off" : "on");
  check("--eval-episodes", stored.canonical_episodes, requested.canonical_episodes);
  check("--eval-challenging-episodes", stored.challenging_episodes, requested.challenging_episodes);
  check("--eval-seed", stored.eval_seed, requested.eval_seed);
  check("--max-steps", stored.max_steps, requested.max_steps);
  return difference;
}

void CheckRecipeEvaluationIsHeldOut(const PolicyRecipe& recipe) {
  if (!recipe.evaluate) return;
  const std::pair<Variant, int> sweeps[] = {{Variant::kCanonical, recipe.canonical_episodes},
                                            {Variant::kChallenging, recipe.challenging_episodes}};
  for (const RecipeDemoSet& set : DefaultRecipeDemoSets(recipe.demo_scale)) {
    for (const auto& [variant, episodes] : sweeps) {
      if (set.variant != variant) continue;
      const uint64_t eval_end = recipe.eval_seed + static_cast<uint64_t>(episodes);
      const uint64_t demo_end = set.seed + static_cast<uint64_t>(set.episodes);
      if (recipe.eval_seed < demo_end && set.seed < eval_end) {
        throw InputError("--eval-seed " + std::to_string(recipe.eval_seed) + ": the " +
                         VariantName(variant) + " evaluation (seeds " +
                         std::to_string(recipe.eval_seed) + "-" + std::to_string(eval_end - 1) +
                         ") overlaps the demos' seeds " + std::to_string(set.seed) + "-" +
                         std::to_string(demo_end - 1) + "; choose held-out seeds");
      }
    }
  }
}

// ---- 2. The folder ------------------------------------------------------------------------------

PolicyRecipePaths RecipePaths(const fs::path& out) {
  PolicyRecipePaths paths;
  paths.recipe = out / "recipe.json";
  paths.network = out / "network.ckpt";
  paths.network_runs = out / "network_runs.json";
  paths.anchor = out / "anchor.ckpt";
  paths.anchor_runs = out / "anchor_runs.json";
  paths.policy = out / "policy.ckpt";
  paths.canonical = out / "eval_canonical.json";
  paths.challenging = out / "eval_challenging.json";
  return paths;
}

const fs::path& ExportedFrom(const PolicyRecipePaths& paths, bool has_anchor_stage) {
  return has_anchor_stage ? paths.anchor : paths.network;
}

namespace {

bool OlderThan(const fs::path& file, const fs::path& source) {
  std::error_code error;
  return fs::last_write_time(file, error) < fs::last_write_time(source, error);
}

// The epoch a checkpoint of `model` was trained to; 0 when the file does not exist.
int TrainedEpochs(const fs::path& checkpoint, const std::string& model) {
  if (!fs::exists(checkpoint)) return 0;
  const LoadedCheckpoint loaded = LoadCheckpoint(checkpoint, ParseModelVariant(model));
  TrainerOptions stored;
  return ParseTrainingState(loaded.meta.training_json, checkpoint.string(), &stored).epoch;
}

// "" when `path` holds the recipe's sweep of `variant` for the exported policy, else why not:
// "missing", "interrupted" (a file gos eval left unfinished and resumes; *held its episodes) or
// what is wrong.
std::string ResultsProblem(const fs::path& path, const PolicyRecipePaths& paths,
                           const PolicyRecipe& recipe, Variant variant, int* held) {
  if (!fs::exists(path)) return "missing";
  EvalResults results;
  try {
    results = ReadEvalResults(path);
  } catch (const InputError& error) {
    return error.what();
  }
  if (results.model != recipe.model) return "holds model " + results.model;
  if (results.max_steps != recipe.max_steps || results.camera_size_px != recipe.camera_size_px) {
    return "another max_steps or camera size than the recipe's";
  }
  std::vector<std::string> tasks;
  if (recipe.task == "all") {
    for (const auto& task : AllTasks()) tasks.push_back(task->name());
  } else {
    tasks.push_back(recipe.task);
  }
  const int episodes =
      variant == Variant::kCanonical ? recipe.canonical_episodes : recipe.challenging_episodes;
  if (OlderThan(path, paths.policy)) return "older than policy.ckpt";
  // gos eval marks the file complete at its end and resumes one that is not: work left, not a
  // file to make again.
  if (!results.complete) {
    *held = static_cast<int>(results.episodes.size());
    return "interrupted";
  }
  if (!HoldsThePlan(results, PlanEvalEpisodes(tasks, variant, episodes, recipe.eval_seed))) {
    return "not the recipe's episodes";
  }
  return "";
}

}  // namespace

PolicyRecipeState InspectRecipe(const fs::path& out, const PolicyRecipe& recipe,
                                bool has_anchor_stage) {
  const PolicyRecipePaths paths = RecipePaths(out);
  PolicyRecipeState state;
  const auto note = [&](const fs::path& file, const std::string& why) {
    state.problem += (state.problem.empty() ? "" : "; ") + file.filename().string() + ": " + why;
  };
  state.network_epochs = TrainedEpochs(paths.network, recipe.model);
  state.network_done = state.network_epochs >= recipe.epochs;
  if (has_anchor_stage) {
    state.anchor_epochs = TrainedEpochs(paths.anchor, recipe.model);
    if (state.anchor_epochs > 0 && OlderThan(paths.anchor, paths.network)) {
      note(paths.anchor, "older than network.ckpt");
      state.anchor_stale = true;
    }
    state.anchor_done =
        state.network_done && !state.anchor_stale && state.anchor_epochs >= recipe.anchor_epochs;
  } else {
    state.anchor_done = state.network_done;
  }
  const fs::path& source = ExportedFrom(paths, has_anchor_stage);
  if (fs::exists(paths.policy)) {
    if (OlderThan(paths.policy, source)) {
      note(paths.policy, "older than " + source.filename().string());
    } else {
      state.exported = state.anchor_done;
    }
  }
  if (state.exported && recipe.evaluate) {
    const auto done = [&](const fs::path& path, Variant variant, int* held) {
      const std::string problem = ResultsProblem(path, paths, recipe, variant, held);
      if (!problem.empty() && problem != "missing" && problem != "interrupted") {
        note(path, problem);
      }
      return problem.empty();
    };
    state.canonical_done = done(paths.canonical, Variant::kCanonical, &state.canonical_held);
    state.challenging_done =
        done(paths.challenging, Variant::kChallenging, &state.challenging_held);
  }
  return state;
}

}  // namespace gos
