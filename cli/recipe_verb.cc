// gos recipe: the small GoS training recipe as one command (issue 12): record the
// demonstrations, train every parameter from scratch, train the anchor head alone on the frozen
// network (configs with one), export the weights without the optimizer state, evaluate both
// variants on held-out seeds. Each stage is its own `gos` child process (gos demos / train /
// eval); the rules (folder layout, what counts as done, the command lines) are policy/recipe.h's.
//
// Resuming: run the same command again. Demos already recorded are skipped by gos demos; a
// training stage continues from its last epoch's checkpoint (gos train --resume); a later stage's
// file older than the one it came from is made again. The recipe is stored in OUT/recipe.json,
// and a run that asks for another one is refused (one line naming the flag).
//
// `gos recipe --out OUT --status` prints where a folder stands (epochs, training time and the
// time left at its pace, results) from its files, and runs nothing.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "base/duration_text.h"
#include "base/error.h"
#include "base/file_io.h"
#include "base/text_file.h"
#include "cli/child_process.h"
#include "cli/flag_checks.h"
#include "cli/output_paths.h"
#include "cli/recipe_commands.h"
#include "cli/training_child.h"
#include "cli/verbs.h"
#include "policy/checkpoint.h"
#include "policy/model_config.h"
#include "policy/network.h"
#include "policy/recipe.h"
#include "policy/table.h"

namespace gos {
namespace {

namespace fs = std::filesystem;

struct RecipeArgs {
  fs::path out, demos;
  PolicyRecipe recipe;  // demos and config made absolute in MakeRecipe
  RecipeMachine machine;
  bool no_eval = false;
  bool status = false;
};

PolicyRecipe MakeRecipe(const RecipeArgs& args) {
  PolicyRecipe recipe = args.recipe;
  recipe.demos =
      fs::absolute(args.demos.empty() ? args.out / "demos" : args.demos).lexically_normal();
  if (!IsNamedModelConfig(recipe.config)) {
    recipe.config = fs::absolute(recipe.config).lexically_normal().string();
  }
  recipe.evaluate = !args.no_eval;
  return recipe;
}

void Run(const char* stage, const std::vector<std::string>& command) {
  std::fprintf(stderr, "gos recipe: %s: %s\n", stage, GosCommandLine(command).c_str());
  const int code = RunGosChild(command);
  if (code != 0) {
    throw std::runtime_error(std::string(stage) + ": gos " + command.front() + " exited with " +
                             std::to_string(code));
  }
}

double TrainSeconds(const fs::path& runs_path) {
  double seconds = 0;
  for (const TrainRun& run : ReadTrainRuns(runs_path)) seconds += run.seconds;
  return seconds;
}

void PrintResults(const fs::path& path, const char* variant) {
  const EvalResults results = ReadEvalResults(path);
  const SuccessStats stats = Aggregate(results.episodes);
  std::printf("gos recipe: %s: %d/%d = %.1f%% (95%% CI %.1f-%.1f%%) -> %s\n", variant,
              stats.successes, stats.episodes, 100 * stats.success_rate, 100 * stats.ci95_low,
              100 * stats.ci95_high, path.string().c_str());
}

// What a training checkpoint's last epoch recorded (training metadata "loss", "samples",
// "samples_per_s"); 0 where it recorded nothing.
struct LastEpoch {
  double loss = 0, samples = 0, samples_per_s = 0;
};

LastEpoch ReadLastEpoch(const fs::path& checkpoint, ModelVariant variant) {
  const LoadedCheckpoint loaded = LoadCheckpoint(checkpoint, variant);
  const nlohmann::json training = nlohmann::json::parse(loaded.meta.training_json, nullptr, false);
  const auto number = [](const nlohmann::json& object, const char* key) {
    return object.is_object() && object.contains(key) && object[key].is_number()
               ? object[key].get<double>()
               : 0.0;
  };
  LastEpoch last;
  if (training.is_object() && training.contains("loss")) {
    last.loss = number(training["loss"], "total");
  }
  last.samples = number(training, "samples");
  last.samples_per_s = number(training, "samples_per_s");
  return last;
}

// "2/5 network: 12/24 epochs (loss 3.19, 27.7 samples/s), trained 5:18:44 in 4 processes; about
// 3:00:00 left at that speed". The time left is the last epoch's (samples / samples_per_s per
// epoch): earlier epochs' pace counts first-epoch caching and pauses.
void PrintTrainingStatus(const char* stage, const fs::path& checkpoint, const fs::path& runs_path,
                         int epochs_done, int epochs, ModelVariant variant) {
  char buffer[96];
  std::string line = std::string("  ") + stage + ": " + std::to_string(epochs_done) + "/" +
                     std::to_string(epochs) + " epochs";
  const LastEpoch last = epochs_done > 0 ? ReadLastEpoch(checkpoint, variant) : LastEpoch{};
  if (last.loss > 0 && last.samples_per_s > 0) {
    std::snprintf(buffer, sizeof buffer, " (loss %.2f, %.1f samples/s)", last.loss,
                  last.samples_per_s);
    line += buffer;
  } else if (last.loss > 0) {
    std::snprintf(buffer, sizeof buffer, " (loss %.2f)", last.loss);
    line += buffer;
  }
  const std::vector<TrainRun> runs = ReadTrainRuns(runs_path);
  if (!runs.empty()) {
    double seconds = 0;
    for (const TrainRun& run : runs) seconds += run.seconds;
    line += ", trained " + FormatDuration(seconds) + " in " + std::to_string(runs.size()) +
            (runs.size() == 1 ? " process" : " processes");
  }
  if (epochs_done >= epochs) {
    line += "; done";
  } else if (last.samples > 0 && last.samples_per_s > 0) {
    const double epoch_s = last.samples / last.samples_per_s;
    line += "; about " + FormatDuration((epochs - epochs_done) * epoch_s) + " left at that speed";
  }
  std::printf("%s\n", line.c_str());
}

// "5/5 eval canonical: 33/150 = 22.0% (95% CI 16.1-29.3%)", or how far an interrupted sweep got
// (`held` episodes of `expected`), or "not yet" (a stale file is named on the line above).
void PrintEvalStatus(const fs::path& path, const char* variant, bool done, int held, int expected) {
  std::printf("  5/5 eval %s: ", variant);
  if (!done && held == 0) {
    std::printf("not yet\n");
    return;
  }
  const SuccessStats stats = Aggregate(ReadEvalResults(path).episodes);
  if (!done) {
    std::printf("%d of %d episodes so far (%d successes); resumes\n", held, expected,
                stats.successes);
    return;
  }
  std::printf("%d/%d = %.1f%% (95%% CI %.1f-%.1f%%)\n", stats.successes, stats.episodes,
              100 * stats.success_rate, 100 * stats.ci95_low, 100 * stats.ci95_high);
}

int PrintRecipeStatus(const fs::path& out) {
  const PolicyRecipePaths paths = RecipePaths(out);
  if (!fs::exists(paths.recipe)) {
    throw InputError(out.string() + ": no recipe.json, not a gos recipe folder (gos recipe --out " +
                     out.string() + " starts one)");
  }
  const PolicyRecipe recipe = ParsePolicyRecipe(ReadTextFile(paths.recipe), paths.recipe.string());
  const ModelVariant variant = ParseModelVariant(recipe.model);
  const ModelConfig config = LoadModelConfigFlag(recipe.config);
  const bool has_anchor_stage = config.anchor_head > 0 && recipe.anchor_epochs > 0;
  const PolicyRecipeState state = InspectRecipe(out, recipe, has_anchor_stage);
  std::printf("gos recipe: %s: %s %s on %s, demos %s\n", out.string().c_str(), recipe.model.c_str(),
              config.name.c_str(), recipe.task.c_str(), recipe.demos.string().c_str());
  if (!state.problem.empty()) std::printf("  to be made again: %s\n", state.problem.c_str());
  PrintTrainingStatus("2/5 network", paths.network, paths.network_runs, state.network_epochs,
                      recipe.epochs, variant);
  if (has_anchor_stage) {
    PrintTrainingStatus("3/5 anchor head", paths.anchor, paths.anchor_runs,
                        state.anchor_stale ? 0 : state.anchor_epochs, recipe.anchor_epochs,
                        variant);
  } else {
    std::printf("  3/5 anchor head: none in this recipe\n");
  }
  std::printf("  4/5 export: %s\n",
              state.exported ? (paths.policy.string() + " current").c_str() : "not yet");
  if (recipe.evaluate) {
    const int tasks = static_cast<int>(TaskNamesOf(recipe.task).size());
    PrintEvalStatus(paths.canonical, "canonical", state.canonical_done, state.canonical_held,
                    tasks * recipe.canonical_episodes);
    PrintEvalStatus(paths.challenging, "challenging", state.challenging_done,
                    state.challenging_held, tasks * recipe.challenging_episodes);
  } else {
    std::printf("  5/5 eval: not in this recipe (--no-eval)\n");
  }
  std::printf("  %s\n",
              state.finished(recipe) ? "finished" : "not finished: run the recipe again to go on");
  return 0;
}

int RunRecipe(const RecipeArgs& args) {
  if (args.status) return PrintRecipeStatus(args.out);
  const PolicyRecipe recipe = MakeRecipe(args);
  const ModelVariant variant = ParseModelVariant(recipe.model);
  const ModelConfig config = LoadModelConfigFlag(recipe.config);
  Policy(variant, config, 0);  // InputError: this model cannot be built with this config
  TaskNamesOf(recipe.task);
  CheckRecipeEvaluationIsHeldOut(recipe);
  const bool has_anchor_head = config.anchor_head > 0;
  const bool has_anchor_stage = has_anchor_head && recipe.anchor_epochs > 0;
  if (recipe.anchor_epochs > 0 && !has_anchor_head) {
    std::fprintf(stderr, "gos recipe: note: config %s has no anchor head: no anchor stage\n",
                 config.name.c_str());
  }

  PrepareOutputFolder(args.out);
  const PolicyRecipePaths paths = RecipePaths(args.out);
  if (fs::exists(paths.recipe)) {
    const PolicyRecipe stored =
        ParsePolicyRecipe(ReadTextFile(paths.recipe), paths.recipe.string());
    const std::string difference = PolicyRecipeDifference(stored, recipe);
    if (!difference.empty()) {
      throw InputError(paths.recipe.string() + " holds another recipe: " + difference +
                       " (run it with the same recipe, or choose another --out)");
    }
  }
  WriteTextFileAtomically(paths.recipe, PolicyRecipeJson(recipe));

  PolicyRecipeState state = InspectRecipe(args.out, recipe, has_anchor_stage);
  if (!state.problem.empty()) {
    std::fprintf(stderr, "gos recipe: redoing %s\n", state.problem.c_str());
  }
  // 1. Demos (skipped episode by episode by gos demos; not needed once both trainings are done).
  if (!(state.network_done && state.anchor_done)) {
    CreateOutputDirectory(recipe.demos);
    for (const std::vector<std::string>& command : RecipeDemoCommands(recipe, args.machine)) {
      Run("1/5 demos", command);
    }
  } else {
    std::fprintf(stderr, "gos recipe: 1/5 demos: the trainings are done; skipped\n");
  }
  // 2. Every parameter, from scratch.
  if (!state.network_done) {
    const std::vector<std::string> command = RecipeNetworkCommand(
        recipe, paths, args.machine, has_anchor_head, /*resume=*/state.network_epochs > 0);
    std::fprintf(stderr, "gos recipe: 2/5 network: %s\n", GosCommandLine(command).c_str());
    RunTrainingChild(command, paths.network, paths.network_runs, state.network_epochs,
                     "2/5 network");
    state = InspectRecipe(args.out, recipe, has_anchor_stage);
    if (!state.network_done) {
      throw std::runtime_error("2/5 network: gos train ended before epoch " +
                               std::to_string(recipe.epochs));
    }
  } else {
    std::fprintf(stderr, "gos recipe: 2/5 network: %d epochs trained; skipped\n",
                 state.network_epochs);
  }
  // 3. The anchor head alone on the frozen network.
  if (has_anchor_stage && !state.anchor_done) {
    if (state.anchor_stale) {  // trained on an older network.ckpt
      fs::remove(paths.anchor);
      fs::remove(paths.anchor_runs);
      state.anchor_epochs = 0;
    }
    const std::vector<std::string> command =
        RecipeAnchorCommand(recipe, paths, args.machine, /*resume=*/state.anchor_epochs > 0);
    std::fprintf(stderr, "gos recipe: 3/5 anchor head: %s\n", GosCommandLine(command).c_str());
    RunTrainingChild(command, paths.anchor, paths.anchor_runs, state.anchor_epochs,
                     "3/5 anchor head");
    state = InspectRecipe(args.out, recipe, has_anchor_stage);
    if (!state.anchor_done) {
      throw std::runtime_error("3/5 anchor head: gos train ended before epoch " +
                               std::to_string(recipe.anchor_epochs));
    }
  } else {
    std::fprintf(stderr, "gos recipe: 3/5 anchor head: %s\n",
                 has_anchor_stage ? "trained; skipped" : "none in this recipe");
  }
  // 4. The weights without the optimizer state (a third of the size; --resume refuses it).
  if (!state.exported) {
    const fs::path& source = ExportedFrom(paths, has_anchor_stage);
    const LoadedCheckpoint loaded = LoadCheckpoint(source, variant);
    CheckpointMeta meta;
    meta.training_json = loaded.meta.training_json;
    SaveCheckpoint(paths.policy, loaded.policy, meta);
    std::fprintf(stderr, "gos recipe: 4/5 export: %s -> %s\n", source.string().c_str(),
                 paths.policy.string().c_str());
    state = InspectRecipe(args.out, recipe, has_anchor_stage);
  } else {
    std::fprintf(stderr, "gos recipe: 4/5 export: %s is current; skipped\n",
                 paths.policy.string().c_str());
  }
  // 5. Held-out evaluation of both variants.
  if (recipe.evaluate) {
    const std::pair<Variant, bool> sweeps[] = {{Variant::kCanonical, state.canonical_done},
                                               {Variant::kChallenging, state.challenging_done}};
    for (const auto& [sweep, done] : sweeps) {
      const std::vector<std::string> command = RecipeEvalCommand(recipe, paths, sweep);
      const fs::path results = command.back();
      if (done) {
        std::fprintf(stderr, "gos recipe: 5/5 eval: %s holds the sweep; skipped\n",
                     results.string().c_str());
        continue;
      }
      // Results of an earlier policy.ckpt are stale; an interrupted run of this one resumes.
      std::error_code error;
      if (fs::exists(results) &&
          fs::last_write_time(results, error) < fs::last_write_time(paths.policy, error)) {
        fs::remove(results);
      }
      Run("5/5 eval", command);
    }
  }
  const double network_s = TrainSeconds(paths.network_runs);
  const double anchor_s = has_anchor_stage ? TrainSeconds(paths.anchor_runs) : 0.0;
  std::printf("gos recipe: finished -> %s; training %s (network %d epochs %s%s; h:mm:ss)\n",
              paths.policy.string().c_str(), FormatDuration(network_s + anchor_s).c_str(),
              recipe.epochs, FormatDuration(network_s).c_str(),
              has_anchor_stage ? (", anchor head " + std::to_string(recipe.anchor_epochs) +
                                  " epochs " + FormatDuration(anchor_s))
                                     .c_str()
                               : "");
  if (recipe.evaluate) {
    PrintResults(paths.canonical, "canonical");
    PrintResults(paths.challenging, "challenging");
  }
  return 0;
}

VerbRunner AddRecipeFlags(CLI::App* command) {
  const auto args = std::make_shared<RecipeArgs>();
  PolicyRecipe& recipe = args->recipe;
  command->add_option("--out", args->out, "recipe folder: checkpoints, policy.ckpt, results")
      ->required();
  command->add_option("--demos", args->demos,
                      "dataset folder the demos are recorded into (default: OUT/demos; episodes "
                      "already there are kept)");
  command->add_option("--task", recipe.task, "task name, or all")->capture_default_str();
  command->add_option("--size", recipe.camera_size_px, "camera width and height, px")
      ->capture_default_str()
      ->check(CLI::Range(8, 4096));
  command->add_option("--every", recipe.every, "gos demos --every (physics steps, 240 Hz)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000000));
  command
      ->add_option("--demo-scale", recipe.demo_scale,
                   "scales the demo sets (canonical 100 + 60 perturbed + 200, challenging_train "
                   "30 per task; each at least 1)")
      ->capture_default_str()
      ->check(CLI::Range(1e-6, 1000.0));
  command->add_option("--model", recipe.model, "default, clip, vlm, sam, merge, prune or gos")
      ->capture_default_str();
  command
      ->add_option("--config", recipe.config,
                   NamedModelConfigList() + ", or a JSON file of config fields")
      ->capture_default_str();
  command->add_option("--epochs", recipe.epochs, "epochs of the whole network, from scratch")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  command
      ->add_option("--anchor-epochs", recipe.anchor_epochs,
                   "epochs of the anchor head alone afterwards (configs with one); 0: none")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  command->add_option("--batch", recipe.batch, "samples per step")
      ->capture_default_str()
      ->check(CLI::Range(1, 65536));
  command->add_option("--seed", recipe.seed, "training seed (the anchor stage uses seed + 1)")
      ->capture_default_str();
  command->add_flag("--no-eval", args->no_eval, "stop after the export");
  command->add_flag("--status", args->status,
                    "print where OUT stands (epochs, training time, time left, results) from its "
                    "files and exit; runs nothing, reads the recipe from OUT/recipe.json");
  command->add_option("--eval-episodes", recipe.canonical_episodes, "canonical episodes per task")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  command
      ->add_option("--eval-challenging-episodes", recipe.challenging_episodes,
                   "challenging episodes per task")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  command->add_option("--eval-seed", recipe.eval_seed, "first held-out evaluation seed")
      ->capture_default_str();
  command->add_option("--max-steps", recipe.max_steps, "keyframe steps per evaluation episode")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  command->add_option("--jobs", args->machine.jobs, "gos demos worker processes")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  command->add_option("--threads", args->machine.threads, "LibTorch threads for training")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  command->add_option("--cache-mb", args->machine.cache_mb, "gos train --cache-mb")
      ->capture_default_str()
      ->check(CLI::Range(0, 1 << 24));
  return [args] { return RunRecipe(*args); };
}

}  // namespace

Verb RecipeVerb() {
  return {"recipe",
          "the training recipe as one command: demos, the network from scratch, the anchor "
          "head, export, held-out evaluation; resumable",
          AddRecipeFlags};
}

}  // namespace gos
