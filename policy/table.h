// Table 1 of the seed paper on our tasks (issue 13), torch-free: every row (model variant)
// trained with one recipe and evaluated on the same held-out seeds in both variants. This file
// holds the rules; `gos table` (cli/table_verb.cc) runs the processes and studio/table_plot.h
// draws the plot.
//
//   1. The paper's numbers, for the side-by-side.
//   2. The recipe: what every row shares (data, config, training schedule, evaluation sweep);
//      recipe.json in the table folder, compared on every run.
//   3. A row's files and its state: what is done, what is left (the resume rule).
//   4. The results: table1.json and TABLE1.md.
//
// The table folder:
//   OUT/recipe.json                      the recipe (section 2)
//   OUT/<row>/model.ckpt                 gos train --out (every epoch, atomically)
//   OUT/<row>/train_runs.json            wall time of each training process (section 3)
//   OUT/<row>/canonical.json             gos eval results (policy/evaluation.h), and
//   OUT/<row>/challenging.json
//   OUT/<row>/bench.json                 GFLOPs, forward ms, tokens per view
//   OUT/table1.json, OUT/TABLE1.md, OUT/table1.png
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "policy/evaluation.h"
#include "policy/model_config.h"

namespace gos {

// ---- 1. The paper ---------------------------------------------------------------------------

// One row of the paper's Table 1: mean success over its tasks (%), canonical and challenging,
// and GFLOPs.
struct PaperTableRow {
  ModelVariant model;
  const char* label;  // "DEFAULT", "CLIP", "VLM", "SAM", "OURS-M", "OURS-P", "OURS-GOS"
  double canonical_percent, challenging_percent, gflops;
};
const std::vector<PaperTableRow>& PaperTable1();
const PaperTableRow& PaperRowOf(ModelVariant model);

// ---- 2. The recipe ----------------------------------------------------------------------------

struct TableRecipe {
  std::filesystem::path data;    // absolute
  std::string config = "small";  // a NamedModelConfigList() name or a JSON file (absolute)
  // gos train's schedule, the same for every row.
  int epochs = 3;  // docs/TABLE1.md: seven rows in 8 hours of two cores
  int batch = 16;
  uint64_t seed = 0;
  std::string tasks;  // gos train --tasks ("" = every task in the data)
  // gos eval's sweep, the same held-out seeds for every row.
  std::string eval_tasks = "all";
  int canonical_episodes = 30;    // per task
  int challenging_episodes = 20;  // per task
  uint64_t eval_seed = 0;         // seeds eval_seed .. eval_seed + episodes - 1 (held out)
  int eval_size_px = 192;
  int max_steps = 25;
  bool operator==(const TableRecipe&) const = default;
};

std::string TableRecipeJson(const TableRecipe& recipe);
// Throws InputError("<source_name>: ...") for bad JSON or a missing or mistyped field.
TableRecipe ParseTableRecipe(const std::string& text, const std::string& source_name);
// The first field in which two recipes differ, as "--epochs 8, not 2"; "" when equal.
std::string RecipeDifference(const TableRecipe& stored, const TableRecipe& requested);

// ---- 3. A row ---------------------------------------------------------------------------------

struct TableRowPaths {
  std::filesystem::path dir, checkpoint, train_runs, canonical, challenging, bench;
};
TableRowPaths RowPaths(const std::filesystem::path& table_dir, ModelVariant model);

// One training process of a row: the epochs it started and ended at, and the wall seconds it
// took up to its last checkpoint (a killed process keeps the time of the epochs it saved).
struct TrainRun {
  int from_epoch = 0, to_epoch = 0;
  double seconds = 0;
};
std::vector<TrainRun> ReadTrainRuns(const std::filesystem::path& path);  // [] when missing
void WriteTrainRuns(const std::filesystem::path& path, const std::vector<TrainRun>& runs);

// What a row's benchmark measured (bench.json).
struct RowBench {
  double gflops = 0;           // CountFlops at tokens_per_view (rounded)
  double forward_ms = 0;       // median Infer() of one sample (BenchPolicyForward)
  double tokens_per_view = 0;  // mean over the measured samples' views (default/clip: the grid)
  int threads = 0;
};
std::string RowBenchJson(const RowBench& bench);
std::optional<RowBench> ReadRowBench(const std::filesystem::path& path);  // nullopt: missing/bad

// Where a row stands, from its files. `problem` says why a file present was not accepted.
struct TableRowState {
  int trained_epochs = 0;       // from the checkpoint; 0 when there is none
  bool trained = false;         // trained_epochs >= recipe.epochs
  bool canonical_done = false;  // results present, of this row, with every planned episode
  bool challenging_done = false;
  bool bench_done = false;
  std::string problem;
  bool finished() const { return trained && canonical_done && challenging_done && bench_done; }
};
// Reads the checkpoint's training state (LoadCheckpoint: it must load and hold `model`, else
// its InputError "<checkpoint>: ..." is thrown: the user moves the file aside or chooses
// another folder), the results files (ReadEvalResults; the episodes must be exactly
// PlanEvalEpisodes of the recipe for that variant, written after the checkpoint; a file that
// is not is named in `problem` and its variant run again) and bench.json.
TableRowState InspectRow(const std::filesystem::path& table_dir, ModelVariant model,
                         const TableRecipe& recipe);

// ---- 4. Results -------------------------------------------------------------------------------

inline constexpr const char* kTable1Format = "gos-table1-1";

struct TableVariantResult {
  std::vector<std::pair<std::string, SuccessStats>> tasks;  // in the sweep's task order
  SuccessStats overall;                                     // all episodes (Wilson interval)
  double mean_task_rate = 0;  // the paper's average: the tasks' rates, unweighted
};

struct TableRowResult {
  ModelVariant model = ModelVariant::kGos;
  bool finished = false;  // false: the row is listed with what it has
  int trained_epochs = 0;
  RowBench bench;
  double train_samples_per_s = 0;  // the last epoch's (the checkpoint's training state)
  double train_wall_s = 0;         // the sum over TrainRuns
  std::optional<TableVariantResult> canonical, challenging;
};

// The row's results from its files (what InspectRow accepted).
TableRowResult CollectRow(const std::filesystem::path& table_dir, ModelVariant model,
                          const TableRecipe& recipe);

// table1.json: {"format", "recipe", "machine", "rows": [{"model", "label", "finished",
// "trained_epochs", "gflops", "forward_ms", "tokens_per_view", "train": {"samples_per_s",
// "wall_s"}, "canonical" | "challenging": {"tasks": {task: S}, "overall": S,
// "mean_task_success_rate"} | null, "paper": {"canonical", "challenging", "gflops"}}]} where
// S = {"episodes", "successes", "success_rate", "ci95": [low, high]}.
std::string Table1Json(const TableRecipe& recipe, const std::vector<TableRowResult>& rows,
                       const std::string& machine);
// TABLE1.md: the paper's layout (one line per row; per task and mean success for canonical and
// challenging, GFLOPs) with the paper's numbers beside ours, then the cost per row.
std::string Table1Markdown(const TableRecipe& recipe, const std::vector<TableRowResult>& rows,
                           const std::string& machine);

}  // namespace gos
