// gos diagnose: closed-loop episodes like gos eval, with the scripted expert's reference at
// every step, written as DIR/diagnosis.json and a self-contained DIR/report.html
// (policy/diagnosis.h). Shards like gos eval (--shard I/N into the same --out): each writes
// DIR/shard_I_of_N.json after every episode and resumes from it; whichever finishes last
// writes the merged diagnosis and the report.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "base/duration_text.h"
#include "cli/episode_policy.h"
#include "cli/flag_checks.h"
#include "cli/output_paths.h"
#include "cli/sweep_flags.h"
#include "cli/verbs.h"
#include "policy/checkpoint.h"
#include "policy/diagnosis.h"
#include "scenes/task.h"

namespace gos {
namespace {

struct DiagnoseArgs {
  std::filesystem::path checkpoint;  // the policy; or --expert
  bool expert = false;
  EpisodeSweepFlags sweep;  // --task, --variant, --episodes, --seed, --max-steps, --segments
  std::string shard = "0/1";
  std::filesystem::path out;  // a folder
  int size_px = 0;  // rendered size (0: the checkpoint's demos', PolicyCameraSizePx); views
                    // are shrunk to the network's after segments
};

// Per task: successes and the causes of failure, one line each.
void PrintCauses(const DiagnosisResults& results) {
  std::map<std::string, std::map<std::string, int>> causes;
  std::map<std::string, int> episodes;
  for (const DiagnosedEpisode& episode : results.episodes) {
    ++causes[episode.result.task][episode.cause];
    ++episodes[episode.result.task];
  }
  for (const auto& [task, counts] : causes) {
    std::string line;
    for (const auto& [cause, count] : counts) {
      line += (line.empty() ? "" : ", ") + cause + " " + std::to_string(count);
    }
    std::fprintf(stderr, "gos diagnose: %s (%d episodes): %s\n", task.c_str(), episodes[task],
                 line.c_str());
  }
}

int RunDiagnose(const DiagnoseArgs& args) {
  const Shard shard = ParseShard(args.shard);
  const Variant variant = ParseVariant(args.sweep.variant);
  const std::vector<std::string> tasks = TaskNamesOf(args.sweep.task);
  CheckSegmentsFlag(args.sweep.segments);
  CheckCheckpointOrExpert(args.checkpoint, args.expert);
  PrepareOutputFolder(args.out);

  std::unique_ptr<Policy> policy;
  std::unique_ptr<ActionSource> source;
  DiagnoseRunOptions options;
  int trained_px = 0;
  if (args.expert) {
    source = std::make_unique<ExpertActionSource>();
    options.model = "expert";
  } else {
    EpisodePolicy loaded = LoadEpisodePolicy(args.checkpoint);
    trained_px = loaded.trained_camera_size_px;
    policy = std::move(loaded.policy);
    PolicySourceOptions source_options;
    source_options.segments = args.sweep.segments;
    source = std::make_unique<PolicyActionSource>(*policy, source_options);
    options.model = ModelVariantName(policy->variant());
    options.checkpoint = args.checkpoint.string();
  }
  options.out_dir = args.out;
  options.shard = shard;
  options.eval.max_steps = args.sweep.max_steps;
  options.eval.scene.camera_size_px = EpisodeCameraSizePx("diagnose", args.size_px, trained_px);
  const auto start = std::chrono::steady_clock::now();
  options.on_episode = [&](int done, int total, const DiagnosedEpisode& episode) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const EvalEpisodeResult& r = episode.result;
    std::fprintf(stderr,
                 "gos diagnose: %d/%d %s %s seed %llu: %s (%s), first failing step %d; "
                 "ETA %s\n",
                 done, total, r.task.c_str(), VariantName(r.variant),
                 static_cast<unsigned long long>(r.seed), episode.cause.c_str(), r.reason.c_str(),
                 episode.first_failing_step,
                 FormatDuration(elapsed / done * (total - done)).c_str());
  };
  const std::vector<EvalEpisodeSpec> plan =
      PlanEvalEpisodes(tasks, variant, args.sweep.episodes, args.sweep.seed);
  std::fprintf(stderr, "gos diagnose: %s on %zu episode(s) of %zu (shard %s), %s\n",
               options.model.c_str(), SelectShard(plan, shard).size(), plan.size(),
               args.shard.c_str(), VariantName(variant));
  bool wrote_report = false;
  const DiagnosisResults results = RunDiagnosis(plan, *source, options, &wrote_report);
  PrintCauses(results);
  if (wrote_report) {
    std::printf("gos diagnose: %s and %s\n", (args.out / "diagnosis.json").c_str(),
                (args.out / "report.html").c_str());
  } else {
    std::printf("gos diagnose: shard %s done; the report follows when every shard is\n",
                args.shard.c_str());
  }
  return 0;
}

VerbRunner AddDiagnoseFlags(CLI::App* command) {
  const auto args = std::make_shared<DiagnoseArgs>();
  CLI::Option* checkpoint =
      command->add_option("--checkpoint", args->checkpoint, "the policy (gos train)");
  command
      ->add_flag("--expert", args->expert,
                 "instead of a policy: the scripted expert (its errors are zero by design)")
      ->excludes(checkpoint);
  command
      ->add_option("--shard", args->shard,
                   "I/N: run only episodes I, I+N, ... into the same --out; the last shard to "
                   "finish writes the report")
      ->capture_default_str();
  command->add_option("--out", args->out, "output folder (diagnosis.json, report.html)")
      ->required();
  command
      ->add_option("--size", args->size_px,
                   "camera width and height, px (segments at this size, then the views are "
                   "shrunk to the network's; default: the size of the checkpoint's demos, else "
                   "192)")
      ->check(CLI::Range(8, 4096));
  AddEpisodeSweepFlags(command, &args->sweep);
  return [args] { return RunDiagnose(*args); };
}

}  // namespace

Verb DiagnoseVerb() {
  return {"diagnose",
          "closed-loop episodes with the scripted expert's reference at every step: errors, "
          "executor results, stuck runs and causes of failure in diagnosis.json and report.html",
          AddDiagnoseFlags};
}

}  // namespace gos
