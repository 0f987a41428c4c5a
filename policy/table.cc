#include "policy/table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <tuple>

#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/file_io.h"
#include "base/text_file.h"
#include "policy/checkpoint.h"
#include "policy/json_fields.h"
#include "policy/training.h"
#include "scenes/task.h"

namespace gos {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// "all" or "a,b,c" -> task names (unknown ones refused by FindTask).
std::vector<std::string> SweepTasks(const std::string& tasks) {
  std::vector<std::string> names;
  if (tasks == "all") {
    for (const auto& task : AllTasks()) names.push_back(task->name());
    return names;
  }
  std::stringstream stream(tasks);
  std::string name;
  while (std::getline(stream, name, ',')) names.push_back(FindTask(name)->name());
  return names;
}

std::string Percent(double rate) {
  char text[16];
  std::snprintf(text, sizeof(text), "%.1f", 100.0 * rate);
  return text;
}

std::string Fixed(double value, int digits) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.*f", digits, value);
  return text;
}

std::string Duration(double seconds) {
  char text[32];
  if (seconds >= 3600) {
    std::snprintf(text, sizeof(text), "%.1f h", seconds / 3600);
  } else if (seconds >= 60) {
    std::snprintf(text, sizeof(text), "%.1f min", seconds / 60);
  } else {
    std::snprintf(text, sizeof(text), "%.0f s", seconds);
  }
  return text;
}

Json StatsJson(const SuccessStats& stats) {
  return {{"episodes", stats.episodes},
          {"successes", stats.successes},
          {"success_rate", stats.success_rate},
          {"ci95", {stats.ci95_low, stats.ci95_high}}};
}

std::vector<EvalEpisodeSpec> PlanOf(const TableRecipe& recipe, Variant variant) {
  return PlanEvalEpisodes(
      SweepTasks(recipe.eval_tasks), variant,
      variant == Variant::kCanonical ? recipe.canonical_episodes : recipe.challenging_episodes,
      recipe.eval_seed);
}

// "" when the results file is this row's complete sweep for `variant`, else why not.
std::string ResultsProblem(const fs::path& path, const fs::path& checkpoint, ModelVariant model,
                           const TableRecipe& recipe, Variant variant) {
  if (!fs::exists(path)) return "missing";
  EvalResults results;
  try {
    results = ReadEvalResults(path);
  } catch (const InputError& error) {
    return error.what();
  }
  if (results.model != ModelVariantName(model)) return "holds model " + results.model;
  if (results.max_steps != recipe.max_steps || results.camera_size_px != recipe.eval_size_px) {
    return "another max_steps or camera size than the recipe's";
  }
  if (!HoldsThePlan(results, PlanOf(recipe, variant))) return "not the recipe's episodes";
  std::error_code error;
  if (fs::exists(checkpoint) &&
      fs::last_write_time(path, error) < fs::last_write_time(checkpoint, error)) {
    return "older than the checkpoint";
  }
  return "";
}

TableVariantResult VariantResultOf(const EvalResults& results, const TableRecipe& recipe) {
  TableVariantResult result;
  result.overall = Aggregate(results.episodes);
  double rate_sum = 0;
  const std::vector<std::string> tasks = SweepTasks(recipe.eval_tasks);
  for (const std::string& task : tasks) {
    std::vector<EvalEpisodeResult> of_task;
    for (const EvalEpisodeResult& episode : results.episodes) {
      if (episode.task == task) of_task.push_back(episode);
    }
    result.tasks.emplace_back(task, Aggregate(of_task));
    rate_sum += result.tasks.back().second.success_rate;
  }
  result.mean_task_rate = tasks.empty() ? 0.0 : rate_sum / tasks.size();
  return result;
}

Json VariantJson(const std::optional<TableVariantResult>& result) {
  if (!result) return nullptr;
  Json tasks = Json::object();
  for (const auto& [task, stats] : result->tasks) tasks[task] = StatsJson(stats);
  return {{"tasks", tasks},
          {"overall", StatsJson(result->overall)},
          {"mean_task_success_rate", result->mean_task_rate}};
}

}  // namespace

// ---- 1. The paper -------------------------------------------------------------------------------

const std::vector<PaperTableRow>& PaperTable1() {
  static const std::vector<PaperTableRow> rows = {
      {ModelVariant::kDefault, "DEFAULT", 16.6, 11.7, 31.4},
      {ModelVariant::kClip, "CLIP", 19.2, 12.5, 31.4},
      {ModelVariant::kVlm, "VLM", 24.2, 13.3, 66.0},
      {ModelVariant::kSam, "SAM", 19.6, 17.3, 124.0},
      {ModelVariant::kMerge, "OURS-M", 32.5, 27.7, 41.4},
      {ModelVariant::kPrune, "OURS-P", 37.2, 22.2, 41.3},
      {ModelVariant::kGos, "OURS-GOS", 41.1, 28.5, 41.4},
  };
  return rows;
}

const PaperTableRow& PaperRowOf(ModelVariant model) {
  for (const PaperTableRow& row : PaperTable1()) {
    if (row.model == model) return row;
  }
  GOS_CHECK(false);
  return PaperTable1().front();
}

// ---- 2. The recipe ------------------------------------------------------------------------------

std::string TableRecipeJson(const TableRecipe& recipe) {
  Json json;
  json["data"] = recipe.data.string();
  json["config"] = recipe.config;
  json["epochs"] = recipe.epochs;
  json["batch"] = recipe.batch;
  json["seed"] = recipe.seed;
  json["tasks"] = recipe.tasks;
  json["eval_tasks"] = recipe.eval_tasks;
  json["canonical_episodes"] = recipe.canonical_episodes;
  json["challenging_episodes"] = recipe.challenging_episodes;
  json["eval_seed"] = recipe.eval_seed;
  json["eval_size_px"] = recipe.eval_size_px;
  json["max_steps"] = recipe.max_steps;
  return json.dump(2) + "\n";
}

TableRecipe ParseTableRecipe(const std::string& text, const std::string& source_name) {
  const JsonFields fields(text, source_name);
  TableRecipe recipe;
  recipe.data = fields.Text("data");
  recipe.config = fields.Text("config");
  recipe.epochs = static_cast<int>(fields.NonNegativeInt("epochs"));
  recipe.batch = static_cast<int>(fields.NonNegativeInt("batch"));
  recipe.seed = static_cast<uint64_t>(fields.NonNegativeInt("seed"));
  recipe.tasks = fields.Text("tasks");
  recipe.eval_tasks = fields.Text("eval_tasks");
  recipe.canonical_episodes = static_cast<int>(fields.NonNegativeInt("canonical_episodes"));
  recipe.challenging_episodes = static_cast<int>(fields.NonNegativeInt("challenging_episodes"));
  recipe.eval_seed = static_cast<uint64_t>(fields.NonNegativeInt("eval_seed"));
  recipe.eval_size_px = static_cast<int>(fields.NonNegativeInt("eval_size_px"));
  recipe.max_steps = static_cast<int>(fields.NonNegativeInt("max_steps"));
  return recipe;
}

std::string RecipeDifference(const TableRecipe& stored, const TableRecipe& requested) {
  const auto differ = [](const std::string& flag, const auto& was, const auto& now) {
    std::ostringstream text;
    text << flag << " " << was << ", not " << now;
    return text.str();
  };
  if (stored.data != requested.data) return differ("--data", stored.data, requested.data);
  if (stored.config != requested.config) return differ("--config", stored.config, requested.config);
  if (stored.epochs != requested.epochs) return differ("--epochs", stored.epochs, requested.epochs);
  if (stored.batch != requested.batch) return differ("--batch", stored.batch, requested.batch);
  if (stored.seed != requested.seed) return differ("--seed", stored.seed, requested.seed);
  if (stored.tasks != requested.tasks) return differ("--tasks", stored.tasks, requested.tasks);
  if (stored.eval_tasks != requested.eval_tasks) {
    return differ("--eval-tasks", stored.eval_tasks, requested.eval_tasks);
  }
  if (stored.canonical_episodes != requested.canonical_episodes) {
    return differ("--eval-episodes", stored.canonical_episodes, requested.canonical_episodes);
  }
  if (stored.challenging_episodes != requested.challenging_episodes) {
    return differ("--eval-challenging-episodes", stored.challenging_episodes,
                  requested.challenging_episodes);
  }
  if (stored.eval_seed != requested.eval_seed) {
    return differ("--eval-seed", stored.eval_seed, requested.eval_seed);
  }
  if (stored.eval_size_px != requested.eval_size_px) {
    return differ("--eval-size", stored.eval_size_px, requested.eval_size_px);
  }
  if (stored.max_steps != requested.max_steps) {
    return differ("--max-steps", stored.max_steps, requested.max_steps);
  }
  return "";
}

// ---- 3. A row -----------------------------------------------------------------------------------

TableRowPaths RowPaths(const fs::path& table_dir, ModelVariant model) {
  TableRowPaths paths;
  paths.dir = table_dir / ModelVariantName(model);
  paths.checkpoint = paths.dir / "model.ckpt";
  paths.train_runs = paths.dir / "train_runs.json";
  paths.canonical = paths.dir / "canonical.json";
  paths.challenging = paths.dir / "challenging.json";
  paths.bench = paths.dir / "bench.json";
  return paths;
}

std::vector<TrainRun> ReadTrainRuns(const fs::path& path) {
  std::vector<TrainRun> runs;
  if (!fs::exists(path)) return runs;
  const Json json = Json::parse(ReadTextFile(path), nullptr, false);
  if (!json.is_array()) return runs;  // rewritten by the next run
  // An entry of another shape (a hand edit) is skipped like a file that does not parse; the
  // next run rewrites the file.
  const auto integer = [](const Json& entry, const char* key) {
    return entry.contains(key) && entry[key].is_number_integer();
  };
  for (const Json& entry : json) {
    if (!entry.is_object() || !entry.value("seconds", Json()).is_number() ||
        !integer(entry, "from_epoch") || !integer(entry, "to_epoch")) {
      continue;
    }
    runs.push_back({entry.at("from_epoch").get<int>(), entry.at("to_epoch").get<int>(),
                    entry.at("seconds").get<double>()});
  }
  return runs;
}

void WriteTrainRuns(const fs::path& path, const std::vector<TrainRun>& runs) {
  Json json = Json::array();
  for (const TrainRun& run : runs) {
    json.push_back(
        {{"from_epoch", run.from_epoch}, {"to_epoch", run.to_epoch}, {"seconds", run.seconds}});
  }
  WriteTextFileAtomically(path, json.dump(2) + "\n");
}

std::string RowBenchJson(const RowBench& bench) {
  Json json;
  json["gflops"] = bench.gflops;
  json["forward_ms"] = bench.forward_ms;
  json["tokens_per_view"] = bench.tokens_per_view;
  json["threads"] = bench.threads;
  return json.dump(2) + "\n";
}

std::optional<RowBench> ReadRowBench(const fs::path& path) {
  if (!fs::exists(path)) return std::nullopt;
  const Json json = Json::parse(ReadTextFile(path), nullptr, false);
  if (!json.is_object()) return std::nullopt;
  for (const char* key : {"gflops", "forward_ms", "tokens_per_view", "threads"}) {
    if (!json.contains(key) || !json.at(key).is_number()) return std::nullopt;
  }
  RowBench bench;
  bench.gflops = json.at("gflops").get<double>();
  bench.forward_ms = json.at("forward_ms").get<double>();
  bench.tokens_per_view = json.at("tokens_per_view").get<double>();
  bench.threads = json.at("threads").get<int>();
  return bench;
}

TableRowState InspectRow(const fs::path& table_dir, ModelVariant model, const TableRecipe& recipe) {
  const TableRowPaths paths = RowPaths(table_dir, model);
  TableRowState state;
  if (fs::exists(paths.checkpoint)) {
    const LoadedCheckpoint loaded = LoadCheckpoint(paths.checkpoint, model);
    TrainerOptions stored;
    state.trained_epochs =
        ParseTrainingState(loaded.meta.training_json, paths.checkpoint.string(), &stored).epoch;
  }
  state.trained = state.trained_epochs >= recipe.epochs;
  const auto results_done = [&](const fs::path& path, Variant variant) {
    if (!state.trained) return false;
    const std::string problem = ResultsProblem(path, paths.checkpoint, model, recipe, variant);
    if (!problem.empty() && problem != "missing") {
      state.problem += (state.problem.empty() ? "" : "; ") + path.string() + ": " + problem;
    }
    return problem.empty();
  };
  state.canonical_done = results_done(paths.canonical, Variant::kCanonical);
  state.challenging_done = results_done(paths.challenging, Variant::kChallenging);
  state.bench_done = ReadRowBench(paths.bench).has_value();
  return state;
}

// ---- 4. Results ---------------------------------------------------------------------------------

TableRowResult CollectRow(const fs::path& table_dir, ModelVariant model,
                          const TableRecipe& recipe) {
  const TableRowPaths paths = RowPaths(table_dir, model);
  const TableRowState state = InspectRow(table_dir, model, recipe);
  TableRowResult row;
  row.model = model;
  row.finished = state.finished();
  row.trained_epochs = state.trained_epochs;
  if (const std::optional<RowBench> bench = ReadRowBench(paths.bench)) row.bench = *bench;
  if (state.trained_epochs > 0) {
    const Json training =
        Json::parse(LoadCheckpoint(paths.checkpoint).meta.training_json, nullptr, false);
    if (training.is_object() && training.contains("samples_per_s") &&
        training.at("samples_per_s").is_number()) {
      row.train_samples_per_s = training.at("samples_per_s").get<double>();
    }
  }
  for (const TrainRun& run : ReadTrainRuns(paths.train_runs)) row.train_wall_s += run.seconds;
  if (state.canonical_done)
    row.canonical = VariantResultOf(ReadEvalResults(paths.canonical), recipe);
  if (state.challenging_done) {
    row.challenging = VariantResultOf(ReadEvalResults(paths.challenging), recipe);
  }
  return row;
}

std::string Table1Json(const TableRecipe& recipe, const std::vector<TableRowResult>& rows,
                       const std::string& machine) {
  Json json;
  json["format"] = kTable1Format;
  json["recipe"] = Json::parse(TableRecipeJson(recipe));
  json["machine"] = machine;
  json["rows"] = Json::array();
  for (const TableRowResult& row : rows) {
    const PaperTableRow& paper = PaperRowOf(row.model);
    Json entry;
    entry["model"] = ModelVariantName(row.model);
    entry["label"] = paper.label;
    entry["finished"] = row.finished;
    entry["trained_epochs"] = row.trained_epochs;
    entry["gflops"] = row.bench.gflops;
    entry["forward_ms"] = row.bench.forward_ms;
    entry["tokens_per_view"] = row.bench.tokens_per_view;
    entry["train"] = {{"samples_per_s", row.train_samples_per_s}, {"wall_s", row.train_wall_s}};
    entry["canonical"] = VariantJson(row.canonical);
    entry["challenging"] = VariantJson(row.challenging);
    entry["paper"] = {{"canonical", paper.canonical_percent / 100.0},
                      {"challenging", paper.challenging_percent / 100.0},
                      {"gflops", paper.gflops}};
    json["rows"].push_back(entry);
  }
  return json.dump(2) + "\n";
}

std::string Table1Markdown(const TableRecipe& recipe, const std::vector<TableRowResult>& rows,
                           const std::string& machine) {
  const std::vector<std::string> tasks = SweepTasks(recipe.eval_tasks);
  std::ostringstream md;
  md << "# Table 1 on our tasks\n\n"
     << "Written by `gos table` (policy/table.h). Every row: the same data (`"
     << recipe.data.string() << "`), config `" << recipe.config << "`, " << recipe.epochs
     << " epochs at batch " << recipe.batch << ", seed " << recipe.seed
     << "; evaluated closed-loop on the same held-out "
     << "seeds (" << recipe.eval_seed << " on), " << recipe.canonical_episodes << " canonical and "
     << recipe.challenging_episodes << " challenging episodes per task, " << recipe.eval_size_px
     << " px cameras, up to " << recipe.max_steps
     << " keyframe steps. Success in %; the mean is over the tasks, with the 95% Wilson "
        "interval of all the variant's episodes. The paper's columns are its Table 1 (RLBench "
        "tasks, its own training budget); ours are measured here.\n\n";
  md << "Machine: " << machine << "\n";
  for (const Variant variant : {Variant::kCanonical, Variant::kChallenging}) {
    const bool canonical = variant == Variant::kCanonical;
    md << "\n## " << (canonical ? "Canonical" : "Challenging") << "\n\n| Method | GFLOPs |";
    for (const std::string& task : tasks) md << " " << task << " |";
    md << " mean [95% CI] | paper mean | paper GFLOPs |\n|---|---|";
    for (size_t i = 0; i < tasks.size(); ++i) md << "---|";
    md << "---|---|---|\n";
    for (const TableRowResult& row : rows) {
      const PaperTableRow& paper = PaperRowOf(row.model);
      const std::optional<TableVariantResult>& result = canonical ? row.canonical : row.challenging;
      md << "| " << paper.label << " (`" << ModelVariantName(row.model) << "`) | "
         << (row.bench.gflops > 0 ? Fixed(row.bench.gflops, 3) : "-") << " |";
      for (size_t i = 0; i < tasks.size(); ++i) {
        md << " " << (result ? Percent(result->tasks[i].second.success_rate) : "-") << " |";
      }
      if (result) {
        md << " " << Percent(result->mean_task_rate) << " [" << Percent(result->overall.ci95_low)
           << "-" << Percent(result->overall.ci95_high) << "] |";
      } else {
        md << " not run |";
      }
      md << " " << Fixed(canonical ? paper.canonical_percent : paper.challenging_percent, 1)
         << " | " << Fixed(paper.gflops, 1) << " |\n";
    }
  }
  md << "\n## Cost\n\n| Method | GFLOPs | tokens per view | forward ms | training samples/s | "
        "training wall time | epochs |\n|---|---|---|---|---|---|---|\n";
  for (const TableRowResult& row : rows) {
    // A figure not measured yet (a row not benched or not trained) is "-", not 0.
    const auto measured = [](double value, int digits) {
      return value > 0 ? Fixed(value, digits) : std::string("-");
    };
    md << "| " << PaperRowOf(row.model).label << " | " << measured(row.bench.gflops, 3) << " | "
       << measured(row.bench.tokens_per_view, 1) << " | " << measured(row.bench.forward_ms, 1)
       << " | " << measured(row.train_samples_per_s, 1) << " | "
       << (row.train_wall_s > 0 ? Duration(row.train_wall_s) : std::string("-")) << " | "
       << row.trained_epochs << "/" << recipe.epochs << " |\n";
  }
  md << "\nGFLOPs are analytic (`gos flops`), at the tokens per view measured on the data (the "
        "segments a row's source gives, at most max_segments; default and clip: the grid); "
        "forward ms is one sample's Infer() (BenchPolicyForward); training samples/s is the last "
        "epoch's.\n";
  return md.str();
}

}  // namespace gos
