// gos record: one closed-loop episode (a policy, or the scripted expert) recorded for people
// (studio/episode_recorder.h): DIR/frames/step_NNN.png, DIR/episode.mp4, DIR/trace.json and
// DIR/snapshot.html, with a progress line per step.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include <CLI/CLI.hpp>

#include "base/duration_text.h"
#include "base/error.h"
#include "cli/episode_policy.h"
#include "cli/flag_checks.h"
#include "cli/output_paths.h"
#include "cli/verbs.h"
#include "scenes/task.h"
#include "studio/episode_recorder.h"
#include "studio/video.h"

namespace gos {
namespace {

struct RecordArgs {
  std::filesystem::path checkpoint;  // the policy; or --expert
  bool expert = false;               // roll out the scripted expert instead
  std::string task;
  std::string variant = "canonical";
  uint64_t seed = 0;
  std::filesystem::path out;  // DIR/frames/*.png, episode.mp4, trace.json, snapshot.html
  bool frames_only = false;   // skip the video and the HTML
  int size_px = 0;  // camera size; 0: a policy's demos' size (else 192), 96 for the expert
  int max_steps = 25;
  int block = -1;       // block whose groups the frames show; -1: the last
  int fps = 2;          // debug (keyframe) frames per second of video
  int motion_fps = 10;  // frames per simulated second while the arm moves (0: none)
  std::string segments = "parts";
};

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// What an earlier recording left in `out` (its frames, video, trace, page and a killed run's
// partial video), removed before this one writes anything: the folder then holds one run,
// complete or, after a kill, a consistent part. Other files are left alone.
void RemoveEarlierRecording(const std::filesystem::path& out) {
  std::error_code error;
  for (const char* name : {"episode.mp4", "trace.json", "snapshot.html"}) {
    std::filesystem::remove(out / name, error);
  }
  const auto ours = [](const std::string& name, const std::string& prefix,
                       const std::string& suffix) {
    return name.size() >= prefix.size() + suffix.size() && name.starts_with(prefix) &&
           name.ends_with(suffix);
  };
  std::vector<std::filesystem::path> stale;
  for (const auto& entry : std::filesystem::directory_iterator(out, error)) {
    if (ours(entry.path().filename().string(), kPartialVideoPrefix, ".mp4")) {
      stale.push_back(entry.path());
    }
  }
  for (const auto& entry : std::filesystem::directory_iterator(out / "frames", error)) {
    if (ours(entry.path().filename().string(), "step_", ".png")) stale.push_back(entry.path());
  }
  for (const std::filesystem::path& path : stale) std::filesystem::remove(path, error);
}

int RunRecord(const RecordArgs& args) {
  // Everything that can be refused is refused before the episode starts.
  CheckCheckpointOrExpert(args.checkpoint, args.expert);
  EpisodeRecordingOptions options;
  options.variant = ParseVariant(args.variant);
  options.task = FindTask(args.task)->name();
  CheckSegmentsFlag(args.segments);
  std::unique_ptr<Policy> policy;
  int trained_px = 0;  // the camera size of the checkpoint's demos (0: it does not say)
  if (!args.expert) {
    EpisodePolicy loaded = LoadEpisodePolicy(args.checkpoint);
    trained_px = loaded.trained_camera_size_px;
    policy = std::move(loaded.policy);
  }
  PrepareOutputFolder(args.out, "frames");
  RemoveEarlierRecording(args.out);
  const Clock::time_point start = Clock::now();

  options.seed = args.seed;
  options.out = args.out;
  options.frames_only = args.frames_only;
  // A policy renders at its demos' size unless --size says otherwise; the expert at its own.
  options.camera_size_px =
      policy ? EpisodeCameraSizePx("record", args.size_px, trained_px) : args.size_px;
  options.max_steps = args.max_steps;
  options.block = args.block;
  options.fps = args.fps;
  options.motion_fps = args.motion_fps;
  options.segments = args.segments;
  options.on_step = [&](int step, const std::string& status) {
    std::fprintf(stderr, "gos record: step %d: %s; elapsed %s\n", step + 1, status.c_str(),
                 FormatDuration(SecondsSince(start)).c_str());
  };
  std::fprintf(stderr, "gos record: %s on %s %s seed %llu, up to %d steps -> %s\n",
               policy ? ModelVariantName(policy->variant()) : "expert", options.task.c_str(),
               VariantName(options.variant), static_cast<unsigned long long>(args.seed),
               args.max_steps, args.out.c_str());
  const EpisodeRecording recording = RecordEpisode(policy.get(), options);
  const EvalEpisodeResult& result = recording.result;
  if (recording.frames == 0) {
    throw InputError("gos record: the episode ended before its first step (" + result.reason + ")");
  }
  char video[96] = "";
  if (!args.frames_only) {
    std::snprintf(video, sizeof(video),
                  ", episode.mp4 (%.1f s at %d fps, %d frames of motion), snapshot.html",
                  static_cast<double>(recording.video_frames) /
                      (args.motion_fps > 0 ? args.motion_fps : args.fps),
                  args.motion_fps > 0 ? args.motion_fps : args.fps, recording.motion_frames);
  }
  std::printf("gos record: %s after %d steps (%s): %zu frames%s in %.1f s -> %s\n",
              result.success ? "success" : "failure", result.steps, result.reason.c_str(),
              recording.frames, video, SecondsSince(start), args.out.c_str());
  return 0;
}

VerbRunner AddRecordFlags(CLI::App* command) {
  const auto args = std::make_shared<RecordArgs>();
  CLI::Option* checkpoint =
      command->add_option("--checkpoint", args->checkpoint, "the policy (gos train)");
  command->add_flag("--expert", args->expert, "roll out the scripted expert instead of a policy")
      ->excludes(checkpoint);
  command->add_option("--task", args->task, "task name")->required();
  command->add_option("--variant", args->variant, "canonical, challenging or challenging_train")
      ->capture_default_str();
  command->add_option("--seed", args->seed, "scene seed")->capture_default_str();
  command->add_option("--out", args->out, "output folder")->required();
  command->add_flag("--frames-only", args->frames_only,
                    "write the frames and the trace only (no video, no HTML)");
  command
      ->add_option("--size", args->size_px,
                   "camera width and height, px (default with a checkpoint: the size of its "
                   "demos, else 192, segmented there and shrunk to its image size as in "
                   "training; 96 with --expert)")
      ->check(CLI::Range(8, 4096));
  command->add_option("--max-steps", args->max_steps, "keyframe steps at most")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  command
      ->add_option("--block", args->block,
                   "block whose token groups the frames show (0 = before the first block; "
                   "default: the last)")
      ->check(CLI::Range(0, 1000));
  command->add_option("--fps", args->fps, "keyframe (debug) frames per second of video")
      ->capture_default_str()
      ->check(CLI::Range(1, 60));
  command
      ->add_option("--motion-fps", args->motion_fps,
                   "frames per simulated second of the arm's motion between keyframes, rendered "
                   "headless (0: one frame after each action only)")
      ->capture_default_str()
      ->check(CLI::Range(0, 60));
  command->add_option("--segments", args->segments, "segment source: parts or auto")
      ->capture_default_str();
  return [args] { return RunRecord(*args); };
}

}  // namespace

Verb RecordVerb() {
  return {"record",
          "roll out a policy (or the scripted expert) in a task scene and write debug frames, an "
          "H.264 video, the episode's trace and an HTML snapshot",
          AddRecordFlags};
}

}  // namespace gos
