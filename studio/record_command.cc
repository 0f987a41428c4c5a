// gos record: one closed-loop episode (a policy, or the scripted expert) recorded for people:
// DIR/frames/step_NNN.png (ComposeDebugFrame), DIR/episode.mp4 (H.264), DIR/trace.json (every
// step, schema 2) and DIR/snapshot.html; an earlier recording's files there are removed first.
// Every file appears atomically; the frames and the trace are written as the episode runs, so an
// interrupted run keeps the steps it finished.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "base/duration_text.h"
#include "base/error.h"
#include "base/file_io.h"
#include "engine/egl_context.h"
#include "engine/image_io.h"
#include "engine/renderer.h"
#include "policy/checkpoint.h"
#include "policy/evaluation.h"
#include "policy/observation.h"
#include "scenes/task.h"
#include "studio/commands.h"
#include "studio/output_paths.h"
#include "studio/overlay.h"
#include "studio/snapshot.h"

namespace gos {
namespace {

constexpr int kExpertImageSizePx = 96;   // the small config's image size
constexpr int kExpertMaxSegments = 20;   // as many as the policy's tokens
constexpr double kHoldLastFrameS = 2.0;  // the video shows the outcome this long

// The scripted expert, plus the observation it acted on (the expert reads the simulator, not
// the cameras): rendered and segmented as the policy would see it, for the frames and trace.
class ObservedExpertSource : public ActionSource {
 public:
  explicit ObservedExpertSource(std::string segment_source)
      : segment_source_(std::move(segment_source)) {}

  void BeginEpisode(const TaskScene& task_scene) override {
    expert_.BeginEpisode(task_scene);
    renderer_.reset();
    if (!context_) context_ = EglContext::Create();
    renderer_ = Renderer::Create(task_scene.scene->render_model(), context_);
  }

  std::optional<ProposedAction> NextAction(const TaskScene& task_scene, int step) override {
    std::optional<ProposedAction> proposed = expert_.NextAction(task_scene, step);
    if (!proposed) return proposed;
    SegmentOptions segment_options;
    segment_options.max_segments = kExpertMaxSegments;
    sample_ = MakePolicySample(*task_scene.scene, task_scene, ModelVariant::kGos, segment_source_,
                               *renderer_, segment_options);
    proposed->sample = &sample_;
    return proposed;
  }

  std::string name() const override { return kExpertTraceModel; }

 private:
  ExpertActionSource expert_;
  std::string segment_source_;
  std::shared_ptr<EglContext> context_;
  std::unique_ptr<Renderer> renderer_;
  PolicySample sample_;
};

std::string StatusText(const EvalStep& step) {
  if (step.check.success) return "success: " + step.check.reason;
  if (!step.motion.reached) {
    return "step " + std::to_string(step.step) + ": " + step.motion.failure;
  }
  return "running: " + step.check.reason;
}

std::filesystem::path FramePath(const std::filesystem::path& out, int step) {
  char name[32];
  std::snprintf(name, sizeof(name), "step_%03d.png", step);
  return out / "frames" / name;
}

void WriteFrame(const std::filesystem::path& path, const RgbImage& frame) {
  WritePng8Rgb(path, frame.width, frame.height, frame.rgb.data());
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
    if (ours(entry.path().filename().string(), ".episode.partial-", ".mp4")) {
      stale.push_back(entry.path());
    }
  }
  for (const auto& entry : std::filesystem::directory_iterator(out / "frames", error)) {
    if (ours(entry.path().filename().string(), "step_", ".png")) stale.push_back(entry.path());
  }
  for (const std::filesystem::path& path : stale) std::filesystem::remove(path, error);
}

// H.264 in MP4 through OpenCV's FFmpeg backend, into a temporary file renamed at the end.
// Throws InputError naming the codec when this OpenCV cannot encode it.
void WriteVideo(const std::filesystem::path& path, const std::vector<RgbImage>& frames, int fps) {
  GOS_CHECK(!frames.empty());
  const std::filesystem::path partial =
      path.parent_path() / (".episode.partial-" + std::to_string(::getpid()) + ".mp4");
  const int width = frames[0].width;
  const int height = frames[0].height;
  cv::VideoWriter writer;
  const bool opened =
      writer.open(partial.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'),
                  fps, cv::Size(width, height), /*isColor=*/true);
  if (!opened) {
    std::filesystem::remove(partial);
    throw InputError(path.string() +
                     ": video codec H.264 (avc1) is not available in OpenCV's FFmpeg backend "
                     "(install libavcodec59 with libx264; or use --frames-only)");
  }
  const int hold = std::max(1, static_cast<int>(kHoldLastFrameS * fps));
  cv::Mat bgr(height, width, CV_8UC3);
  for (size_t i = 0; i < frames.size(); ++i) {
    const RgbImage& frame = frames[i];
    GOS_CHECK(frame.width == width && frame.height == height);
    const cv::Mat rgb(height, width, CV_8UC3, const_cast<uint8_t*>(frame.rgb.data()));
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    const int repeats = i + 1 == frames.size() ? hold : 1;
    for (int r = 0; r < repeats; ++r) writer.write(bgr);
  }
  writer.release();
  std::error_code error;
  std::filesystem::rename(partial, path, error);
  if (error) {
    std::filesystem::remove(partial);
    throw InputError(path.string() + ": cannot write (" + error.message() + ")");
  }
}

}  // namespace

int RunRecord(const RecordArgs& args) {
  // Everything that can be refused is refused before the episode starts.
  if (args.checkpoint.empty() == !args.expert) {
    throw InputError("give exactly one of --checkpoint and --expert");
  }
  const Variant variant = ParseVariant(args.variant);
  const std::string task = FindTask(args.task)->name();
  if (args.segments != "parts" && args.segments != "auto") {
    throw InputError("--segments: unknown source '" + args.segments + "' (known: parts, auto)");
  }
  std::unique_ptr<Policy> policy;
  if (!args.expert) {
    policy = std::make_unique<Policy>(std::move(LoadCheckpoint(args.checkpoint).policy));
  }
  PrepareOutputFolder(args.out, "frames");
  RemoveEarlierRecording(args.out);
  const auto start = std::chrono::steady_clock::now();

  std::unique_ptr<ActionSource> source;
  if (policy) {
    PolicySourceOptions source_options;
    source_options.segments = args.segments;
    source_options.record_blocks = true;
    source = std::make_unique<PolicyActionSource>(*policy, source_options);
  } else {
    source = std::make_unique<ObservedExpertSource>(args.segments);
  }
  const std::string segment_source =
      policy ? SegmentSourceFor(policy->variant(), args.segments) : args.segments;

  EvalOptions options;
  options.max_steps = args.max_steps;
  options.scene.camera_size_px = args.size_px > 0 ? args.size_px
                                 : policy         ? policy->config().image_size_px
                                                  : kExpertImageSizePx;
  EpisodeTrace trace;
  std::vector<FrameCaption> captions;
  std::vector<RgbImage> frames;
  const std::filesystem::path trace_path = args.out / "trace.json";
  std::string language;
  options.on_step = [&](const TaskScene& task_scene, const EvalStep& step) {
    Trace step_trace;
    const ProposedAction& proposed = step.proposed;
    GOS_CHECK(proposed.sample != nullptr);
    if (proposed.output != nullptr) {
      FillTrace(*policy, *proposed.sample, *proposed.output, &step_trace);
    } else {
      step_trace.model = kExpertTraceModel;
      step_trace.language = proposed.sample->language;
      step_trace.views = TraceViewsOfSample(*proposed.sample, kExpertMaxSegments);
      const KeyframeAction& action = proposed.action;
      const Eigen::Quaterniond q_WorldTcp(action.X_WorldTcp.linear());
      step_trace.action.target_W = action.X_WorldTcp.translation();
      step_trace.action.quaternion_xyzw =
          Eigen::Vector4d(q_WorldTcp.x(), q_WorldTcp.y(), q_WorldTcp.z(), q_WorldTcp.w());
      step_trace.action.euler_xyz_deg =
          action.X_WorldTcp.linear().eulerAngles(0, 1, 2) * (180.0 / M_PI);
      step_trace.action.gripper_open = action.gripper_open;
      step_trace.action.ignore_collisions = action.ignore_collisions;
    }
    step_trace.task = task;
    step_trace.variant = VariantName(variant);
    step_trace.seed = args.seed;
    step_trace.step = step.step;
    step_trace.segment_source = segment_source;
    language = step_trace.language;
    trace.steps.push_back(std::move(step_trace));

    captions.push_back({task, language, step.step, StatusText(step)});
    frames.push_back(ComposeDebugFrame(trace.steps.back(), args.block, captions.back()));
    WriteFrame(FramePath(args.out, step.step), frames.back());
    WriteTrace(trace_path, trace);  // kept current: an interrupted run keeps its steps
    (void)task_scene;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!args.quiet) {
      std::fprintf(stderr, "gos record: step %d: %s; elapsed %s\n", step.step + 1,
                   captions.back().status.c_str(), FormatDuration(elapsed).c_str());
    }
  };

  if (!args.quiet) {
    std::fprintf(stderr, "gos record: %s on %s %s seed %llu, up to %d steps -> %s\n",
                 policy ? ModelVariantName(policy->variant()) : "expert", task.c_str(),
                 VariantName(variant), static_cast<unsigned long long>(args.seed), args.max_steps,
                 args.out.c_str());
  }
  const EvalEpisodeResult result =
      RunEvalEpisode(EvalEpisodeSpec{task, variant, args.seed}, *source, options);
  if (trace.steps.empty()) {
    throw InputError("gos record: the episode ended before its first step (" + result.reason + ")");
  }

  // The last frame says how the episode ended.
  trace.outcome = TraceOutcome{result.success, result.reason, result.steps};
  captions.back().status = (result.success ? "success: " : "failed: ") + result.reason;
  frames.back() = ComposeDebugFrame(trace.steps.back(), args.block, captions.back());
  WriteFrame(FramePath(args.out, trace.steps.back().step), frames.back());
  WriteTrace(trace_path, trace);
  if (!args.frames_only) {
    WriteVideo(args.out / "episode.mp4", frames, args.fps);
    WriteSnapshot(args.out / "snapshot.html", trace);
  }
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (args.quiet) return 0;
  std::printf("gos record: %s after %d steps (%s): %zu frames%s in %.1f s -> %s\n",
              result.success ? "success" : "failure", result.steps, result.reason.c_str(),
              frames.size(), args.frames_only ? "" : ", episode.mp4, snapshot.html", elapsed,
              args.out.c_str());
  return 0;
}

}  // namespace gos
