// gos demos: records expert demonstrations into a dataset folder (scenes/dataset_recording.h:
// resumable, in one process or in --jobs worker processes); and gos render --task: a task's
// first observation.
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "base/duration_text.h"
#include "base/error.h"
#include "engine/renderer.h"
#include "scenes/dataset_recording.h"
#include "scenes/observation_io.h"
#include "scenes/task_scene.h"
#include "studio/commands.h"

namespace gos {

namespace {

using Clock = std::chrono::steady_clock;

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

}  // namespace

int RunDemos(const DemosArgs& args) {
  DatasetRecordingPlan plan;
  if (args.task == "all") {
    for (const auto& task : AllTasks()) plan.tasks.push_back(task->name());
  } else {
    plan.tasks.push_back(FindTask(args.task)->name());
  }
  plan.variant = ParseVariant(args.variant);
  if (args.episodes < 1) throw InputError("--episodes must be at least 1");
  plan.out = args.out;
  plan.episodes = args.episodes;
  plan.first_seed = args.seed;
  plan.options.camera_size_px = args.size_px;
  plan.options.every = args.every;
  plan.jobs = args.jobs;
  Progress progress;
  const DatasetRecordingReport report = RecordDataset(plan, &progress);
  std::printf("gos demos: %zu episodes (%zu recorded, %zu skipped), %d successful, in %s -> %s\n",
              report.episodes, report.recorded, report.skipped, report.successes,
              FormatDuration(progress.elapsed_s()).c_str(), args.out.c_str());
  return 0;
}

int RunRenderTask(const RenderArgs& args) {
  SceneOptions options;
  options.camera_size_px = args.size_px;
  options.robot_urdf = args.robot_urdf;
  options.robot_root = args.robot_root;
  const TaskScene task_scene =
      MakeTaskScene(args.task, ParseVariant(args.variant), args.seed, options);
  const Scene& scene = *task_scene.scene;
  const std::unique_ptr<Renderer> renderer = Renderer::Create(scene.render_model());
  RenderPose pose;
  scene.CalcRenderPose(&pose);
  const std::vector<Camera> cameras = scene.Cameras();
  std::vector<RgbdFrame> frames;
  renderer->Render(pose, cameras, &frames);
  WriteObservation(args.out, cameras, frames, *scene.render_model());
  std::printf("gos render: %s %s seed %llu (\"%s\"), %zu cameras at %dx%d px -> %s\n",
              args.task.c_str(), args.variant.c_str(), static_cast<unsigned long long>(args.seed),
              task_scene.episode.language_goal.c_str(), cameras.size(), args.size_px, args.size_px,
              args.out.c_str());
  return 0;
}

}  // namespace gos
