// gos eval: closed-loop evaluation of a checkpoint, or of the scripted expert, in the
// simulator; gos eval-merge (eval_merge_verb.cc) joins shards. The loop, the shards, the
// aggregates and the results.json layout are in policy/evaluation.h.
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

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "base/duration_text.h"
#include "base/error.h"
#include "cli/episode_policy.h"
#include "cli/eval_junit.h"
#include "cli/eval_summary.h"
#include "cli/flag_checks.h"
#include "cli/output_paths.h"
#include "cli/sweep_flags.h"
#include "cli/verbs.h"
#include "policy/checkpoint.h"
#include "policy/evaluation.h"
#include "scenes/task.h"

namespace gos {
namespace {

struct EvalArgs {
  std::filesystem::path checkpoint;  // the policy; or --expert
  bool expert = false;               // the scripted expert's plan through the same loop
  EpisodeSweepFlags sweep;      // --task, --variant, --episodes, --seed, --max-steps, --segments
  std::string shard = "0/1";    // I/N: every N-th episode from the I-th (policy/evaluation.h)
  std::filesystem::path out;    // results.json
  int size_px = 0;              // camera size; 0: the checkpoint's demos' (PolicyCameraSizePx)
  bool oracle = false;          // the expert's reference through the policy's decoding
  double oracle_noise_m = 0;    // with --oracle: noise on the decoded target
  std::filesystem::path junit;  // JUnit XML, one test case per episode; empty: none
};

// The policy of --checkpoint (kept in *policy; the camera size of its demos in *trained_px, 0
// when it does not say), or the scripted expert; names it in *results.
std::unique_ptr<ActionSource> MakeActionSource(const EvalArgs& args,
                                               std::unique_ptr<Policy>* policy, int* trained_px,
                                               EvalResults* results) {
  *trained_px = 0;
  if (args.expert) {
    results->model = "expert";
    return std::make_unique<ExpertActionSource>();
  }
  if (args.oracle) {
    results->model = "oracle";
    OracleOptions options;
    options.noise_m = args.oracle_noise_m;
    options.seed = args.sweep.seed;
    return std::make_unique<OracleActionSource>(options);
  }
  EpisodePolicy loaded = LoadEpisodePolicy(args.checkpoint);
  *trained_px = loaded.trained_camera_size_px;
  *policy = std::move(loaded.policy);
  PolicySourceOptions source_options;
  source_options.segments = args.sweep.segments;
  results->model = ModelVariantName((*policy)->variant());
  results->config = (*policy)->config().name;
  return std::make_unique<PolicyActionSource>(**policy, source_options);
}

// An unfinished results file of the same sweep at `out`: its episodes (to be skipped). Refuses
// a file of another run; a finished one is redone.
std::vector<EvalEpisodeResult> ResumableEpisodes(const std::filesystem::path& out,
                                                 const EvalResults& mine) {
  if (!std::filesystem::exists(out)) return {};
  EvalResults previous;
  try {
    previous = ReadEvalResults(out);
  } catch (const InputError&) {
    return {};  // not ours or broken: overwritten
  }
  if (previous.complete) return {};
  if (previous.model != mine.model || previous.config != mine.config ||
      previous.checkpoint != mine.checkpoint || previous.shard != mine.shard ||
      previous.max_steps != mine.max_steps || previous.camera_size_px != mine.camera_size_px) {
    throw InputError(out.string() +
                     ": holds an unfinished run of another sweep (model, checkpoint, shard, "
                     "max steps or size differ); use another --out");
  }
  return previous.episodes;
}

// The episodes in order, one progress line each, into results->episodes; the file at `out`
// rewritten (complete: false) after each, so that a killed run resumes per episode.
void RunEpisodes(const std::vector<EvalEpisodeSpec>& episodes, ActionSource& source,
                 const EvalOptions& options, const std::filesystem::path& out,
                 const std::vector<EvalEpisodeResult>& done, EvalResults* results) {
  const auto start = std::chrono::steady_clock::now();
  int successes = 0;
  results->complete = false;
  for (size_t i = 0; i < episodes.size(); ++i) {
    const EvalEpisodeSpec& spec = episodes[i];
    const auto previous = std::find_if(done.begin(), done.end(), [&](const EvalEpisodeResult& e) {
      return e.task == spec.task && e.variant == spec.variant && e.seed == spec.seed;
    });
    if (previous != done.end()) {
      results->episodes.push_back(*previous);
      if (previous->success) ++successes;
      continue;
    }
    results->episodes.push_back(RunEvalEpisode(spec, source, options));
    WriteEvalResults(out, *results);
    const EvalEpisodeResult& episode = results->episodes.back();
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
}

int RunEval(const EvalArgs& args) {
  // Everything that can be refused is refused before the first episode.
  const Shard shard = ParseShard(args.shard);
  const Variant variant = ParseVariant(args.sweep.variant);
  const std::vector<std::string> tasks = TaskNamesOf(args.sweep.task);
  CheckSegmentsFlag(args.sweep.segments);
  if (args.oracle) {
    if (!args.checkpoint.empty() || args.expert) {
      throw InputError("--oracle replaces --checkpoint and --expert; give only one of them");
    }
  } else {
    CheckCheckpointOrExpert(args.checkpoint, args.expert);
  }
  CheckSeedRange(args.sweep.seed, args.sweep.episodes);
  CheckWritableOutputFile(args.out);
  if (!args.junit.empty()) CheckWritableOutputFile(args.junit, "--junit");

  EvalResults results;
  results.checkpoint = args.checkpoint.string();
  results.shard = std::to_string(shard.index) + "/" + std::to_string(shard.count);
  results.sweep = EvalSweep{tasks, variant, args.sweep.episodes, args.sweep.seed};
  results.max_steps = args.sweep.max_steps;
  std::unique_ptr<Policy> policy;
  int trained_px = 0;
  const std::unique_ptr<ActionSource> source =
      MakeActionSource(args, &policy, &trained_px, &results);
  results.camera_size_px = EpisodeCameraSizePx("eval", args.size_px, trained_px);
  if (args.size_px > 0 && trained_px > 0 && args.size_px != trained_px) {
    std::fprintf(stderr,
                 "gos eval: note: cameras at %d px, the checkpoint was trained on %d px demos\n",
                 args.size_px, trained_px);
  }

  EvalOptions options;
  options.max_steps = args.sweep.max_steps;
  options.scene.camera_size_px = results.camera_size_px;
  const std::vector<EvalEpisodeSpec> episodes =
      SelectShard(PlanEvalEpisodes(tasks, variant, args.sweep.episodes, args.sweep.seed), shard);
  const std::vector<EvalEpisodeResult> done = ResumableEpisodes(args.out, results);
  std::fprintf(stderr, "gos eval: %s on %zu episode(s) (shard %s), %s, up to %d steps each\n",
               results.model.c_str(), episodes.size(), results.shard.c_str(), VariantName(variant),
               args.sweep.max_steps);
  RunEpisodes(episodes, *source, options, args.out, done, &results);
  results.complete = true;
  if (const auto* policy_source = dynamic_cast<const PolicyActionSource*>(source.get())) {
    for (const std::string& warning : policy_source->warnings()) {
      std::fprintf(stderr, "gos eval: warning: %s\n", warning.c_str());
    }
  }
  WriteEvalResults(args.out, results);
  if (!args.junit.empty()) WriteEvalJunit(args.junit, results);
  PrintEvalSummary("eval", results, args.out);
  return 0;
}

VerbRunner AddEvalFlags(CLI::App* command) {
  const auto args = std::make_shared<EvalArgs>();
  CLI::Option* checkpoint =
      command->add_option("--checkpoint", args->checkpoint, "the policy (gos train)");
  command
      ->add_flag("--expert", args->expert,
                 "instead of a policy: the scripted expert's plan through the same loop")
      ->excludes(checkpoint);
  command->add_flag("--oracle", args->oracle,
                    "instead of a policy: the expert's reference encoded as the network's outputs "
                    "(label heatmaps, rotation bins) and decoded as a policy's are: the ceiling "
                    "of the decoding");
  command
      ->add_option("--oracle-noise", args->oracle_noise_m,
                   "with --oracle: Gaussian noise on the decoded target, m per axis")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  command
      ->add_option("--shard", args->shard,
                   "I/N: run only episodes I, I+N, I+2N, ... of the sweep (0 <= I < N); join "
                   "the shards with gos eval-merge")
      ->capture_default_str();
  command->add_option("--out", args->out, "results JSON to write")->required();
  command
      ->add_option("--size", args->size_px,
                   "camera width and height, px (default: the size of the checkpoint's demos, "
                   "else 192)")
      ->check(CLI::Range(8, 4096));
  AddEpisodeSweepFlags(command, &args->sweep);
  command->add_option("--junit", args->junit, "JUnit XML file: one test case per episode");
  return [args] { return RunEval(*args); };
}

}  // namespace

Verb EvalVerb() {
  return {"eval",
          "closed-loop evaluation in the simulator (up to --max-steps keyframe steps per episode); "
          "writes per-episode results and success rates with 95% Wilson intervals as JSON",
          AddEvalFlags};
}

}  // namespace gos
