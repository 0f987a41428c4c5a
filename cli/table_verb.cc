// gos table: the paper's Table 1 on our tasks (issue 13). Every row (--rows, default all seven)
// is trained with the same recipe (gos train: same data, epochs, batch, seed) and evaluated on
// the same held-out seeds in both variants (gos eval), each in its own child process; then
// table1.json, TABLE1.md and table1.png are written. The rules (folder layout, what counts as
// done, the results) are policy/table.h's; this file runs the processes.
//
// Resuming: run the same command again. A finished row (checkpoint trained to --epochs, both
// results files holding the recipe's episodes, bench.json) is skipped; an interrupted training
// continues from its last checkpoint (gos train --resume: PlanTrainingResume); an evaluation
// that did not finish is run again. The recipe is stored in OUT/recipe.json, and a run that
// asks for another recipe is refused (one line naming the flag).
//
// Rows as a Slurm job array (one row per job, then the table once they have all finished):
// docs/TABLE1.md, "On a cluster".
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "base/bench_support.h"
#include "base/error.h"
#include "base/file_io.h"
#include "base/text_file.h"
#include "cli/child_process.h"
#include "cli/flag_checks.h"
#include "cli/output_paths.h"
#include "cli/training_child.h"
#include "cli/verbs.h"
#include "policy/checkpoint.h"
#include "policy/flops.h"
#include "policy/model_config.h"
#include "policy/network.h"
#include "policy/table.h"
#include "policy/training.h"
#include "policy/training_data.h"
#include "scenes/dataset.h"
#include "scenes/task.h"
#include "studio/table_plot.h"

namespace gos {
namespace {

namespace fs = std::filesystem;

struct TableArgs {
  fs::path data, out;
  std::string rows = "default,clip,vlm,sam,merge,prune,gos";
  std::string config = "small";
  int epochs = 3, batch = 16;  // the budget of docs/TABLE1.md
  uint64_t seed = 0;
  std::string tasks;
  std::string eval_tasks = "all";
  int canonical_episodes = 30, challenging_episodes = 20;
  uint64_t eval_seed = 0;  // the project's reporting seeds (the demos start at 1000)
  int eval_size_px = 0;    // 0: the camera size of --data's demos (DemoCameraSizePx)
  int max_steps = 25;
  int threads = 2, cache_mb = 4096, forward_repeats = 20, token_samples = 24;
  bool summary_only = false;
};

std::vector<ModelVariant> ParseRows(const std::string& csv) {
  std::vector<ModelVariant> rows;
  std::stringstream stream(csv);
  std::string name;
  while (std::getline(stream, name, ',')) {
    if (name.empty()) throw InputError("--rows: empty row name in '" + csv + "'");
    ModelVariant row;
    try {
      row = ParseModelVariant(name);
    } catch (const InputError& error) {
      throw InputError(std::string("--rows: ") + error.what());
    }
    for (const ModelVariant seen : rows) {
      if (seen == row) throw InputError("--rows: '" + name + "' is listed twice");
    }
    rows.push_back(row);
  }
  if (rows.empty()) throw InputError("--rows: no rows");
  return rows;
}

// The evaluation must run on scenes the rows were not trained on: a (task, variant, seed) of
// the sweep that is a demo in --data (DIR/<task>/<variant>/episode_<seed>, the demos' layout)
// is refused. (The default seeds once started at 1000, the shipped demos' first seed.)
void CheckEvaluationIsHeldOut(const TableArgs& args) {
  const std::pair<Variant, int> sweeps[] = {{Variant::kCanonical, args.canonical_episodes},
                                            {Variant::kChallenging, args.challenging_episodes}};
  for (const std::string& task : TaskNamesOf(args.eval_tasks)) {
    for (const auto& [variant, episodes] : sweeps) {
      for (int i = 0; i < episodes; ++i) {
        const uint64_t seed = args.eval_seed + static_cast<uint64_t>(i);
        const fs::path demo = EpisodeDir(args.data, task, variant, seed);
        if (fs::exists(demo)) {
          throw InputError("--eval-seed " + std::to_string(args.eval_seed) + ": the " +
                           VariantName(variant) + " evaluation of " + task + " would run on " +
                           "training scenes (" + demo.string() +
                           " is a demo of --data); choose held-out seeds");
        }
      }
    }
  }
}

// The camera size of a demos folder: its first episode's (DIR/<task>/<variant>/episode_*/
// meta.json in path order; gos demos keeps one size per folder). The rows are evaluated at it
// unless --eval-size says otherwise: a policy sees segments as it was trained on them.
int DemoCameraSizePx(const fs::path& data) {
  std::vector<fs::path> metas;
  for (const fs::directory_entry& task : fs::directory_iterator(data)) {
    if (!task.is_directory()) continue;
    for (const fs::directory_entry& variant : fs::directory_iterator(task.path())) {
      if (!variant.is_directory()) continue;
      for (const fs::directory_entry& episode : fs::directory_iterator(variant.path())) {
        if (fs::exists(episode.path() / "meta.json")) metas.push_back(episode.path() / "meta.json");
      }
    }
  }
  if (metas.empty()) {
    throw InputError("--data " + data.string() + ": no episodes (<task>/<variant>/episode_*/" +
                     "meta.json); give --eval-size or a folder of gos demos");
  }
  const fs::path first = *std::min_element(metas.begin(), metas.end());
  return ParseDemoEpisodeJson(ReadTextFile(first), first.string()).camera_size_px;
}

// The recipe the flags ask for; refused when OUT/recipe.json holds another one.
TableRecipe CheckRecipe(const TableArgs& args) {
  TableRecipe recipe;
  recipe.data = fs::absolute(args.data).lexically_normal();
  const bool named_config = IsNamedModelConfig(args.config);
  recipe.config =
      named_config ? args.config : fs::absolute(args.config).lexically_normal().string();
  recipe.epochs = args.epochs;
  recipe.batch = args.batch;
  recipe.seed = args.seed;
  recipe.tasks = args.tasks;
  recipe.eval_tasks = args.eval_tasks;
  recipe.canonical_episodes = args.canonical_episodes;
  recipe.challenging_episodes = args.challenging_episodes;
  recipe.eval_seed = args.eval_seed;
  recipe.eval_size_px = args.eval_size_px > 0 ? args.eval_size_px : DemoCameraSizePx(args.data);
  recipe.max_steps = args.max_steps;
  const fs::path stored_path = args.out / "recipe.json";
  if (fs::exists(stored_path)) {
    const TableRecipe stored = ParseTableRecipe(ReadTextFile(stored_path), stored_path.string());
    const std::string difference = RecipeDifference(stored, recipe);
    if (!difference.empty()) {
      throw InputError(stored_path.string() + ": this table was started with " + difference +
                       " (run it with the same recipe, or choose another --out)");
    }
  }
  return recipe;
}

// 1. Training: gos train into the row's checkpoint (--resume when one exists), its wall time
// recorded after every epoch's checkpoint.
void TrainRow(const TableArgs& args, const TableRecipe& recipe, ModelVariant row,
              int trained_epochs) {
  const TableRowPaths paths = RowPaths(args.out, row);
  std::vector<std::string> command = {"train",
                                      "--data",
                                      recipe.data.string(),
                                      "--model",
                                      ModelVariantName(row),
                                      "--config",
                                      recipe.config,
                                      "--out",
                                      paths.checkpoint.string(),
                                      "--epochs",
                                      std::to_string(recipe.epochs),
                                      "--batch",
                                      std::to_string(recipe.batch),
                                      "--seed",
                                      std::to_string(recipe.seed),
                                      "--threads",
                                      std::to_string(args.threads),
                                      "--cache-mb",
                                      std::to_string(args.cache_mb)};
  if (!recipe.tasks.empty()) command.insert(command.end(), {"--tasks", recipe.tasks});
  if (trained_epochs > 0 || fs::exists(paths.checkpoint)) command.push_back("--resume");
  // Results of an earlier checkpoint are stale.
  fs::remove(paths.canonical);
  fs::remove(paths.challenging);

  std::fprintf(stderr, "gos table: %s: %s\n", ModelVariantName(row),
               GosCommandLine(command).c_str());
  RunTrainingChild(command, paths.checkpoint, paths.train_runs, trained_epochs,
                   ModelVariantName(row));
}

// 2. Evaluation of one variant: gos eval of the row's checkpoint on the recipe's seeds.
void EvaluateRow(const TableArgs& args, const TableRecipe& recipe, ModelVariant row,
                 Variant variant) {
  const TableRowPaths paths = RowPaths(args.out, row);
  const bool canonical = variant == Variant::kCanonical;
  EvalCommandSpec spec;
  spec.checkpoint = paths.checkpoint.string();
  spec.task = recipe.eval_tasks;
  spec.variant = VariantName(variant);
  spec.episodes = canonical ? recipe.canonical_episodes : recipe.challenging_episodes;
  spec.seed = recipe.eval_seed;
  spec.camera_size_px = recipe.eval_size_px;
  spec.max_steps = recipe.max_steps;
  spec.out = (canonical ? paths.canonical : paths.challenging).string();
  const std::vector<std::string> command = GosEvalCommand(spec);
  std::fprintf(stderr, "gos table: %s: %s\n", ModelVariantName(row),
               GosCommandLine(command).c_str());
  const int code = RunGosChild(command);
  if (code != 0) {
    throw std::runtime_error(std::string(ModelVariantName(row)) + ": gos eval exited with " +
                             std::to_string(code));
  }
}

// Tokens per view the row's network sees on this data: the grid for default and clip, else the
// mean over `samples` samples spread over the dataset.
double MeasureTokensPerView(const TableArgs& args, ModelVariant row, const ModelConfig& config) {
  if (!UsesSegments(row)) return GridTokensPerView(config);
  TrainingSetOptions options;
  options.sample = SampleOptionsFor(row, config);
  options.cache_bytes = 0;
  TrainingSet set(args.data, options);
  if (set.size() == 0) return config.max_segments;
  const size_t count = std::min<size_t>(set.size(), args.token_samples);
  double tokens = 0;
  int views = 0;
  for (size_t k = 0; k < count; ++k) {
    const auto sample = set.Get(k * set.size() / count);
    for (const PolicyView& view : sample->input.views) {
      tokens += std::min<size_t>(view.segments.size(), config.max_segments);
      ++views;
    }
  }
  return views > 0 ? tokens / views : 0.0;
}

// 3. GFLOPs at the measured tokens per view, and the forward time of one sample.
void BenchRow(const TableArgs& args, ModelVariant row, const ModelConfig& config) {
  RowBench bench;
  bench.tokens_per_view = MeasureTokensPerView(args, row, config);
  const int tokens = std::max(1, static_cast<int>(std::lround(bench.tokens_per_view)));
  bench.gflops = CountFlops(row, config, config.num_views, tokens).total_gflops;
  bench.threads = args.threads;
  bench.forward_ms =
      BenchPolicyForward(row, config, args.forward_repeats, args.threads, tokens).median_ms;
  const TableRowPaths paths = RowPaths(args.out, row);
  WriteTextFileAtomically(paths.bench, RowBenchJson(bench));
  std::fprintf(stderr, "gos table: %s: %.3f GFLOPs at %.1f tokens per view, forward %.1f ms\n",
               ModelVariantName(row), bench.gflops, bench.tokens_per_view, bench.forward_ms);
}

void RunRow(const TableArgs& args, const TableRecipe& recipe, ModelVariant row,
            const ModelConfig& config) {
  TableRowState state = InspectRow(args.out, row, recipe);
  const char* name = ModelVariantName(row);
  if (state.finished()) {
    std::fprintf(stderr, "gos table: %s: finished (checkpoint and results valid); skipped\n", name);
    return;
  }
  if (!state.problem.empty()) {
    std::fprintf(stderr, "gos table: %s: redoing %s\n", name, state.problem.c_str());
  }
  CreateOutputDirectory(RowPaths(args.out, row).dir);
  if (!state.trained) {
    TrainRow(args, recipe, row, state.trained_epochs);
    state = InspectRow(args.out, row, recipe);
    if (!state.trained) {
      throw std::runtime_error(std::string(name) + ": gos train ended before epoch " +
                               std::to_string(recipe.epochs));
    }
  }
  if (!state.bench_done) BenchRow(args, row, config);
  if (!state.canonical_done) EvaluateRow(args, recipe, row, Variant::kCanonical);
  if (!state.challenging_done) EvaluateRow(args, recipe, row, Variant::kChallenging);
}

std::string MachineText(int threads) {
  return CpuModelName() + ", " + std::to_string(std::thread::hardware_concurrency()) +
         " hardware threads, --threads " + std::to_string(threads) + ", load average " +
         LoadAverage() + " when the table was written";
}

void WriteTable(const TableArgs& args, const TableRecipe& recipe,
                const std::vector<ModelVariant>& rows) {
  std::vector<TableRowResult> results;
  for (const ModelVariant row : rows) results.push_back(CollectRow(args.out, row, recipe));
  const std::string machine = MachineText(args.threads);
  WriteTextFileAtomically(args.out / "table1.json", Table1Json(recipe, results, machine));
  WriteTextFileAtomically(args.out / "TABLE1.md", Table1Markdown(recipe, results, machine));
  WriteTable1Plot(args.out / "table1.png", results);
  int finished = 0;
  for (const TableRowResult& result : results) finished += result.finished ? 1 : 0;
  std::printf("gos table: %d of %zu rows finished -> %s (table1.json, TABLE1.md, table1.png)\n",
              finished, results.size(), args.out.string().c_str());
}

int RunTable(const TableArgs& args) {
  const std::vector<ModelVariant> rows = ParseRows(args.rows);
  const ModelConfig config = LoadModelConfigFlag(args.config);
  for (const ModelVariant row : rows) Policy(row, config, 0);  // InputError: not buildable
  try {
    TaskNamesOf(args.eval_tasks);
  } catch (const InputError& error) {
    throw InputError(std::string("--eval-tasks: ") + error.what());
  }
  if (!fs::is_directory(args.data)) {
    throw InputError("--data " + args.data.string() + ": no such dataset folder");
  }
  CheckEvaluationIsHeldOut(args);
  PrepareOutputFolder(args.out);
  const TableRecipe recipe = CheckRecipe(args);
  if (!args.summary_only) {
    WriteTextFileAtomically(args.out / "recipe.json", TableRecipeJson(recipe));
    for (const ModelVariant row : rows) RunRow(args, recipe, row, config);
  }
  WriteTable(args, recipe, rows);
  return 0;
}

VerbRunner AddTableFlags(CLI::App* command) {
  const auto args = std::make_shared<TableArgs>();
  command->add_option("--data", args->data, "dataset folder (gos demos), the same for every row")
      ->required();
  command->add_option("--out", args->out, "table folder: rows, table1.json, TABLE1.md, table1.png")
      ->required();
  command->add_option("--rows", args->rows, "rows to run, comma-separated")->capture_default_str();
  command
      ->add_option("--config", args->config,
                   NamedModelConfigList() + ", or a JSON file of config fields")
      ->capture_default_str();
  command->add_option("--epochs", args->epochs, "training epochs per row")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  command->add_option("--batch", args->batch, "samples per step")
      ->capture_default_str()
      ->check(CLI::Range(1, 65536));
  command->add_option("--seed", args->seed, "training seed (initialisation, order, augmentation)")
      ->capture_default_str();
  command->add_option("--tasks", args->tasks, "train on these tasks only, comma-separated");
  command->add_option("--eval-tasks", args->eval_tasks, "evaluated task, or all")
      ->capture_default_str();
  command->add_option("--eval-episodes", args->canonical_episodes, "canonical episodes per task")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  command
      ->add_option("--eval-challenging-episodes", args->challenging_episodes,
                   "challenging episodes per task")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  command->add_option("--eval-seed", args->eval_seed, "first held-out seed")->capture_default_str();
  command
      ->add_option("--eval-size", args->eval_size_px,
                   "camera size of the evaluation, px (default: the size of --data's demos)")
      ->check(CLI::Range(8, 4096));
  command->add_option("--max-steps", args->max_steps, "keyframe steps per evaluation episode")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  command->add_option("--threads", args->threads, "LibTorch threads (training, benchmark)")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  command->add_option("--cache-mb", args->cache_mb, "gos train --cache-mb")
      ->capture_default_str()
      ->check(CLI::Range(0, 1 << 24));
  command->add_option("--forward-repeats", args->forward_repeats, "timed forward passes per row")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  command->add_flag("--summary-only", args->summary_only,
                    "train and evaluate nothing: write the table of what the rows have");
  return [args] { return RunTable(*args); };
}

}  // namespace

Verb TableVerb() {
  return {"table",
          "the paper's Table 1: train every row with one recipe, evaluate both variants on the "
          "same seeds, write table1.json, TABLE1.md and table1.png; resumable",
          AddTableFlags};
}

}  // namespace gos
