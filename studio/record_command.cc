// gos record: one closed-loop episode (a policy, or the scripted expert) recorded for people
// (studio/episode_recorder.h): DIR/frames/step_NNN.png, DIR/episode.mp4, DIR/trace.json and
// DIR/snapshot.html.
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "base/duration_text.h"
#include "base/error.h"
#include "policy/checkpoint.h"
#include "scenes/task.h"
#include "studio/commands.h"
#include "studio/episode_recorder.h"
#include "studio/output_paths.h"

namespace gos {

namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

int RunRecord(const RecordArgs& args) {
  // Everything that can be refused is refused before the episode starts.
  if (args.checkpoint.empty() == !args.expert) {
    throw InputError("give exactly one of --checkpoint and --expert");
  }
  EpisodeRecordingOptions options;
  options.variant = ParseVariant(args.variant);
  options.task = FindTask(args.task)->name();
  if (args.segments != "parts" && args.segments != "auto") {
    throw InputError("--segments: unknown source '" + args.segments + "' (known: parts, auto)");
  }
  std::unique_ptr<Policy> policy;
  if (!args.expert) {
    policy = std::make_unique<Policy>(std::move(LoadCheckpoint(args.checkpoint).policy));
  }
  PrepareOutputFolder(args.out, "frames");
  const Clock::time_point start = Clock::now();

  options.seed = args.seed;
  options.out = args.out;
  options.frames_only = args.frames_only;
  options.camera_size_px = args.size_px;
  options.max_steps = args.max_steps;
  options.block = args.block;
  options.fps = args.fps;
  options.segments = args.segments;
  if (!args.quiet) {
    options.on_step = [&](int step, const std::string& status) {
      std::fprintf(stderr, "gos record: step %d: %s; elapsed %s\n", step + 1, status.c_str(),
                   FormatDuration(SecondsSince(start)).c_str());
    };
    std::fprintf(stderr, "gos record: %s on %s %s seed %llu, up to %d steps -> %s\n",
                 policy ? ModelVariantName(policy->variant()) : "expert", options.task.c_str(),
                 VariantName(options.variant), static_cast<unsigned long long>(args.seed),
                 args.max_steps, args.out.c_str());
  }
  const EpisodeRecording recording = RecordEpisode(policy.get(), options);
  const EvalEpisodeResult& result = recording.result;
  if (recording.frames == 0) {
    throw InputError("gos record: the episode ended before its first step (" + result.reason + ")");
  }
  if (args.quiet) return 0;
  std::printf("gos record: %s after %d steps (%s): %zu frames%s in %.1f s -> %s\n",
              result.success ? "success" : "failure", result.steps, result.reason.c_str(),
              recording.frames, args.frames_only ? "" : ", episode.mp4, snapshot.html",
              SecondsSince(start), args.out.c_str());
  return 0;
}

}  // namespace gos
