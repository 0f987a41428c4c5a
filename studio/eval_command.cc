// gos eval (closed-loop evaluation of a checkpoint, or of the scripted expert, in the
// simulator) and gos eval-merge (joins shards). The loop, the shards, the aggregates and the
// results.json layout are in policy/evaluation.h.
//
// Episodes: for each task (--task all: the five, in the paper's order), seeds S .. S+N-1; in that
// order, --shard I/N keeps the episodes at positions I, I+N, I+2N, ... (0-based), so the N
// shards of a sweep hold every episode exactly once and each gets a mix of tasks. A failed
// episode is a result (exit 0); only bad input and broken systems exit non-zero.
//
// A sweep as a Slurm job array (10 jobs, 30 episodes per task, held-out seeds from 1000):
//
//   #!/bin/bash
//   #SBATCH --job-name=gos-eval
//   #SBATCH --array=0-9
//   #SBATCH --cpus-per-task=2
//   #SBATCH --time=01:00:00
//   export OMP_NUM_THREADS=$SLURM_CPUS_PER_TASK   # LibTorch's threads
//   I=$SLURM_ARRAY_TASK_ID; N=$SLURM_ARRAY_TASK_COUNT
//   CKPT=assets/policy/gos_small.ckpt   # the checkpoint to evaluate
//   SWEEP="--task all --variant canonical --episodes 30 --seed 1000"
//   gos eval --checkpoint $CKPT $SWEEP --shard $I/$N --out results/canonical_$I.json
//
// and once every job has finished (e.g. sbatch --dependency=afterok:<array job id>):
//
//   gos eval-merge results/canonical_*.json --out results/canonical.json
//
// Any other scheduler works the same way: run shard I/N anywhere, then merge the files.
// eval-merge refuses a set that is not all N shards of one sweep (each file records its sweep:
// tasks, variant, episodes, first seed) from one model, config and checkpoint path.

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "base/duration_text.h"
#include "base/error.h"
#include "policy/checkpoint.h"
#include "policy/evaluation.h"
#include "scenes/task.h"
#include "studio/commands.h"
#include "studio/output_paths.h"

namespace gos {

namespace {

void PrintSummary(const char* verb, const EvalResults& results, const std::filesystem::path& out) {
  const SuccessStats overall = Aggregate(results.episodes);
  std::printf(
      "gos %s: %d/%d episodes succeeded (%.1f%%, 95%% CI %.1f-%.1f%%), mean %.2f s per "
      "episode -> %s\n",
      verb, overall.successes, overall.episodes, 100 * overall.success_rate, 100 * overall.ci95_low,
      100 * overall.ci95_high, overall.mean_wall_s, out.c_str());
}

}  // namespace

int RunEval(const EvalArgs& args) {
  // Everything that can be refused is refused before the first episode.
  const Shard shard = ParseShard(args.shard);
  const Variant variant = ParseVariant(args.variant);
  std::vector<std::string> tasks;
  if (args.task == "all") {
    for (const auto& task : AllTasks()) tasks.push_back(task->name());
  } else {
    tasks.push_back(FindTask(args.task)->name());
  }
  if (args.segments != "parts" && args.segments != "auto") {
    throw InputError("--segments: unknown source '" + args.segments + "' (known: parts, auto)");
  }
  if (args.checkpoint.empty() == !args.expert) {
    throw InputError("give exactly one of --checkpoint and --expert");
  }
  CheckWritableOutputFile(args.out);

  EvalResults results;
  results.checkpoint = args.checkpoint.string();
  results.shard = std::to_string(shard.index) + "/" + std::to_string(shard.count);
  results.sweep = EvalSweep{tasks, variant, args.episodes, args.seed};
  results.max_steps = args.max_steps;
  results.camera_size_px = args.size_px;
  std::unique_ptr<Policy> policy;
  std::unique_ptr<ActionSource> source;
  if (args.expert) {
    source = std::make_unique<ExpertActionSource>();
    results.model = "expert";
  } else {
    policy = std::make_unique<Policy>(std::move(LoadCheckpoint(args.checkpoint).policy));
    PolicySourceOptions source_options;
    source_options.segments = args.segments;
    source = std::make_unique<PolicyActionSource>(*policy, source_options);
    results.model = ModelVariantName(policy->variant());
    results.config = policy->config().name;
  }

  EvalOptions options;
  options.max_steps = args.max_steps;
  options.scene.camera_size_px = args.size_px;
  const std::vector<EvalEpisodeSpec> episodes =
      SelectShard(PlanEvalEpisodes(tasks, variant, args.episodes, args.seed), shard);
  std::fprintf(stderr, "gos eval: %s on %zu episode(s) (shard %s), %s, up to %d steps each\n",
               results.model.c_str(), episodes.size(), results.shard.c_str(), VariantName(variant),
               args.max_steps);
  const auto start = std::chrono::steady_clock::now();
  int successes = 0;
  for (size_t i = 0; i < episodes.size(); ++i) {
    const EvalEpisodeSpec& spec = episodes[i];
    results.episodes.push_back(RunEvalEpisode(spec, *source, options));
    const EvalEpisodeResult& episode = results.episodes.back();
    if (episode.success) ++successes;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double eta = elapsed / (i + 1) * (episodes.size() - i - 1);
    std::fprintf(stderr,
                 "gos eval: %zu/%zu %s %s seed %llu: %s in %d steps, %.2f s (%s); %d/%zu "
                 "succeeded; ETA %s\n",
                 i + 1, episodes.size(), spec.task.c_str(), VariantName(spec.variant),
                 static_cast<unsigned long long>(spec.seed),
                 episode.success ? "success" : "failure", episode.steps, episode.wall_s,
                 episode.reason.c_str(), successes, i + 1, FormatDuration(eta).c_str());
  }
  if (const auto* policy_source = dynamic_cast<const PolicyActionSource*>(source.get())) {
    for (const std::string& warning : policy_source->warnings()) {
      std::fprintf(stderr, "gos eval: warning: %s\n", warning.c_str());
    }
  }
  WriteEvalResults(args.out, results);
  PrintSummary("eval", results, args.out);
  return 0;
}

int RunEvalMerge(const EvalMergeArgs& args) {
  if (args.inputs.empty()) throw InputError("eval-merge: no results files given");
  CheckWritableOutputFile(args.out);
  std::vector<EvalResults> parts;
  std::vector<std::string> names;
  for (const std::filesystem::path& input : args.inputs) {
    parts.push_back(ReadEvalResults(input));
    names.push_back(input.string());
  }
  const EvalResults merged = MergeEvalResults(parts, names);
  WriteEvalResults(args.out, merged);
  PrintSummary("eval-merge", merged, args.out);
  return 0;
}

}  // namespace gos
