// gos demos: records expert demonstrations into a dataset folder (scenes/dataset_recording.h:
// resumable, in one process or in --jobs worker processes), one progress line per episode.
// With --policy the checkpoint's actions are executed and the expert labels every state
// (DAgger): the states a policy reaches, with the expert's way on from each.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "base/duration_text.h"
#include "base/error.h"
#include "cli/episode_policy.h"
#include "cli/flag_checks.h"
#include "cli/verbs.h"
#include "policy/evaluation.h"
#include "scenes/dataset_recording.h"
#include "scenes/task.h"

namespace gos {
namespace {

using Clock = std::chrono::steady_clock;

struct DemosArgs {
  std::string task;  // a task name or "all"
  std::string variant = "canonical";
  int episodes = 0;  // per task, seeds seed .. seed + episodes - 1
  uint64_t seed = 0;
  std::filesystem::path out;
  int every = 0;       // also an observation every K physics steps; 0 = keyframes only
  double perturb = 0;  // probability of a perturbed action (scenes/expert.h)
  double perturb_position_m = 0.03;
  double perturb_rotation_rad = 0.15;
  int jobs = 1;  // worker processes
  int size_px = 192;
  std::filesystem::path policy;  // a checkpoint executing the actions; empty: the expert
  int policy_steps = 12;         // keyframe actions per policy-driven episode
};

// The --policy checkpoint, loaded on the first episode of the process that records it (a
// --jobs worker: LibTorch and EGL are set up after the fork), and its action source.
struct PolicyDriver {
  std::filesystem::path checkpoint;
  int camera_size_px = 192;
  EpisodePolicy loaded;
  std::unique_ptr<PolicyActionSource> source;

  ExecutedActionChooser ForEpisode(const TaskScene& task_scene) {
    if (!source) {
      loaded = LoadEpisodePolicy(checkpoint);
      if (loaded.trained_camera_size_px > 0 && loaded.trained_camera_size_px != camera_size_px) {
        throw InputError(checkpoint.string() + ": trained on " +
                         std::to_string(loaded.trained_camera_size_px) + " px demos, not --size " +
                         std::to_string(camera_size_px));
      }
      source = std::make_unique<PolicyActionSource>(*loaded.policy);
    }
    source->BeginEpisode(task_scene);
    return [this](const TaskScene& scene, int action_index,
                  const KeyframeAction&) -> std::optional<KeyframeAction> {
      std::optional<ProposedAction> proposed = source->NextAction(scene, action_index);
      if (!proposed) return std::nullopt;
      return proposed->action;
    };
  }
};

// One stderr line per episode, with the elapsed time and an ETA from the episodes recorded so
// far in this run (skipped ones cost nothing).
class Progress : public DatasetRecordingObserver {
 public:
  void Planned(int total, int to_record) override {
    total_ = total;
    to_record_ = to_record;
    start_ = Clock::now();
  }

  void Skipped(const DemoEpisode& episode) override {
    ++done_;
    std::fprintf(stderr, "gos demos: [%d/%d] %s %s seed %llu: skipped (finished earlier, %s)\n",
                 done_, total_, episode.task.c_str(), VariantName(episode.variant),
                 static_cast<unsigned long long>(episode.seed),
                 episode.success ? "success" : "failure");
  }

  void Recorded(const DemoEpisode& episode, double seconds) override {
    ++done_;
    ++recorded_;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    const double eta = elapsed / recorded_ * (to_record_ - recorded_);
    const std::string outcome = episode.success ? "success" : "FAILURE (" + episode.reason + ")";
    std::fprintf(stderr,
                 "gos demos: [%d/%d] %s %s seed %llu: %s, %zu keyframes, %.1f s; elapsed %s, "
                 "ETA %s\n",
                 done_, total_, episode.task.c_str(), VariantName(episode.variant),
                 static_cast<unsigned long long>(episode.seed), outcome.c_str(),
                 episode.keyframes.size(), seconds, FormatDuration(elapsed).c_str(),
                 FormatDuration(eta).c_str());
  }

  double elapsed_s() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  int total_ = 0;
  int to_record_ = 0;
  int done_ = 0;
  int recorded_ = 0;
  Clock::time_point start_ = Clock::now();
};

int RunDemos(const DemosArgs& args) {
  DatasetRecordingPlan plan;
  plan.tasks = TaskNamesOf(args.task);
  plan.variant = ParseVariant(args.variant);
  if (args.episodes < 1) throw InputError("--episodes must be at least 1");
  CheckSeedRange(args.seed, args.episodes);
  plan.out = args.out;
  plan.episodes = args.episodes;
  plan.first_seed = args.seed;
  plan.options.camera_size_px = args.size_px;
  plan.options.every = args.every;
  plan.options.perturbation.probability = args.perturb;
  plan.options.perturbation.position_m = args.perturb_position_m;
  plan.options.perturbation.rotation_rad = args.perturb_rotation_rad;
  plan.jobs = args.jobs;
  if (!args.policy.empty()) {
    if (args.perturb > 0) throw InputError("--policy and --perturb cannot be combined");
    const auto driver = std::make_shared<PolicyDriver>();
    driver->checkpoint = args.policy;
    driver->camera_size_px = args.size_px;
    plan.options.policy = args.policy.filename().string();
    plan.options.choose_for_episode = [driver](const TaskScene& task_scene) {
      return driver->ForEpisode(task_scene);
    };
    plan.options.policy_run.max_actions = args.policy_steps;
    plan.options.policy_run.tolerance = kPolicyStepTolerance;
    plan.options.policy_run.stop_when_knocked = true;
    plan.options.policy_run.stop_when_repeated = true;
  }
  Progress progress;
  const DatasetRecordingReport report = RecordDataset(plan, &progress);
  std::printf("gos demos: %zu episodes (%zu recorded, %zu skipped), %d successful, in %s -> %s\n",
              report.episodes, report.recorded, report.skipped, report.successes,
              FormatDuration(progress.elapsed_s()).c_str(), args.out.c_str());
  return 0;
}

VerbRunner AddDemosFlags(CLI::App* command) {
  const auto args = std::make_shared<DemosArgs>();
  command->add_option("--task", args->task, "task name, or all")->required();
  command->add_option("--variant", args->variant, "canonical, challenging or challenging_train")
      ->capture_default_str();
  command->add_option("--episodes", args->episodes, "episodes per task")
      ->required()
      ->check(CLI::Range(1, 1000000));
  command->add_option("--seed", args->seed, "first seed (seeds S .. S+N-1)")->capture_default_str();
  command->add_option("--out", args->out, "dataset folder")->required();
  command
      ->add_option("--every", args->every,
                   "also an observation every K physics steps (240 Hz); 0 = keyframes only")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000000));
  command->add_option("--jobs", args->jobs, "worker processes")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  command
      ->add_option("--perturb", args->perturb,
                   "probability that an executed action is perturbed; every observation is then "
                   "labelled with the expert's correction from its state (DART); 0 = the plan")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  command
      ->add_option("--perturb-position", args->perturb_position_m,
                   "standard deviation of a perturbed target per axis, m")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.5));
  command
      ->add_option("--perturb-rotation", args->perturb_rotation_rad,
                   "standard deviation of a perturbed target's turn, rad")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 3.2));
  command->add_option("--size", args->size_px, "camera width and height, px")
      ->capture_default_str()
      ->check(CLI::Range(8, 4096));
  command
      ->add_option("--policy", args->policy,
                   "checkpoint whose actions are executed, every state labelled with the "
                   "expert's next keyframe from it (DAgger); kept for training even when the "
                   "episode fails")
      ->check(CLI::ExistingFile);
  command
      ->add_option("--policy-steps", args->policy_steps,
                   "keyframe actions per --policy episode (it also ends at success, an "
                   "unreachable pose, a knocked constraint object, or a repeated action)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  return [args] { return RunDemos(*args); };
}

}  // namespace

Verb DemosVerb() {
  return {"demos",
          "record scripted expert demonstrations (keyframes + observations) into a dataset",
          AddDemosFlags};
}

}  // namespace gos
