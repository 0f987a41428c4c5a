#include "studio/episode_recorder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "base/error.h"
#include "engine/egl_context.h"
#include "engine/image_io.h"
#include "engine/renderer.h"
#include "policy/influence.h"
#include "policy/observation.h"
#include "policy/trace.h"
#include "studio/overlay.h"
#include "studio/snapshot.h"
#include "studio/video.h"

namespace gos {
namespace {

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

// The expert's step as a trace: its views without a network, and the keyframe it acted on.
Trace ExpertStepTrace(const ProposedAction& proposed) {
  Trace trace;
  trace.model = kExpertTraceModel;
  trace.language = proposed.sample->language;
  trace.views = TraceViewsOfSample(*proposed.sample, kExpertMaxSegments);
  const KeyframeAction& action = proposed.action;
  const Eigen::Quaterniond q_WorldTcp(action.X_WorldTcp.linear());
  trace.action.target_W = action.X_WorldTcp.translation();
  trace.action.quaternion_xyzw =
      Eigen::Vector4d(q_WorldTcp.x(), q_WorldTcp.y(), q_WorldTcp.z(), q_WorldTcp.w());
  trace.action.euler_xyz_deg = action.X_WorldTcp.linear().eulerAngles(0, 1, 2) * (180.0 / M_PI);
  trace.action.gripper_open = action.gripper_open;
  trace.action.ignore_collisions = action.ignore_collisions;
  return trace;
}

// What the episode has written so far, step by step.
class Recording {
 public:
  Recording(const Policy* policy, const EpisodeRecordingOptions& options)
      : policy_(policy),
        options_(options),
        segment_source_(policy ? SegmentSourceFor(policy->variant(), options.segments)
                               : options.segments),
        trace_path_(options.out / "trace.json") {}

  // EvalOptions::on_step: the step's trace, its frame, the trace file kept current (an
  // interrupted run keeps its steps).
  void AddStep(const TaskScene& task_scene, const EvalStep& step) {
    const ProposedAction& proposed = step.proposed;
    GOS_CHECK(proposed.sample != nullptr);
    Trace step_trace;
    if (proposed.output != nullptr) {
      FillTrace(*policy_, *proposed.sample, *proposed.output, &step_trace);
    } else {
      step_trace = ExpertStepTrace(proposed);
    }
    step_trace.task = options_.task;
    step_trace.variant = VariantName(options_.variant);
    step_trace.seed = options_.seed;
    step_trace.step = step.step;
    step_trace.segment_source = segment_source_;
    step_trace.result = StepResultForTrace(step);
    const std::string language = step_trace.language;
    trace_.steps.push_back(std::move(step_trace));

    captions_.push_back({options_.task, language, step.step, StatusText(step)});
    frames_.push_back(ComposeDebugFrame(trace_.steps.back(), options_.block, captions_.back()));
    WriteFrame(FramePath(options_.out, step.step), frames_.back());
    if (!options_.frames_only) {
      // The previous step's frames go to the video; this step's wait for its outcome.
      FlushPendingFrames();
      pending_.push_back({frames_.back(), DebugFrameRepeats()});
      for (size_t i = 0; i < motion_views_.size(); ++i) {
        char label[48];
        std::snprintf(label, sizeof(label), "moving, +%.1f s",
                      static_cast<double>(i + 1) / options_.motion_fps);
        pending_.push_back(
            {ComposeMotionFrame(trace_.steps.back(), motion_views_[i], captions_.back(), label),
             1});
      }
      motion_frames_ += static_cast<int>(motion_views_.size());
      motion_views_.clear();
      pending_.push_back({ComposeMotionFrame(trace_.steps.back(), RenderScene(task_scene),
                                             captions_.back(), "after the action"),
                          1});
    }
    WriteTrace(trace_path_, trace_);
    // The pass's cameras and proprio, for re-running it from the trace (gos influence).
    inputs_.steps.push_back(StepInputOfSample(*proposed.sample, step.step));
    WriteEpisodeInputs(options_.out / "inputs.json", inputs_);
    if (options_.on_step) options_.on_step(step.step, captions_.back().status);
  }

  // The outcome on the last frame and in the trace; then the video and the snapshot.
  void Finish(const EvalEpisodeResult& result) {
    trace_.outcome = TraceOutcome{result.success, result.reason, result.steps};
    captions_.back().status = (result.success ? "success: " : "failed: ") + result.reason;
    frames_.back() = ComposeDebugFrame(trace_.steps.back(), options_.block, captions_.back());
    WriteFrame(FramePath(options_.out, trace_.steps.back().step), frames_.back());
    WriteTrace(trace_path_, trace_);
    if (!options_.frames_only) {
      // Per step: the keyframe's debug frame, the executor's motion, then the scene as the
      // action left it (the last step's: the episode's final state, captioned with the outcome).
      GOS_CHECK(!pending_.empty());
      pending_.front().frame = frames_.back();
      pending_.back().frame =
          ComposeMotionFrame(trace_.steps.back(), last_render_, captions_.back(), "final state");
      FlushPendingFrames();
      video_->Finish();
      WriteSnapshot(options_.out / "snapshot.html", trace_);
    }
  }

  size_t num_frames() const { return frames_.size(); }
  int motion_frames() const { return motion_frames_; }
  int video_frames() const { return video_ ? video_->frames_written() : 0; }

  // EvalOptions::on_physics_step: the cameras every 240 / motion_fps physics steps while the
  // executor moves (the video's motion frames).
  void AddPhysicsStep(const TaskScene& task_scene, int physics_steps) {
    if (options_.frames_only || options_.motion_fps <= 0) return;
    const int stride = std::max(1, kPhysicsHz / options_.motion_fps);
    if (physics_steps % stride == 0) motion_views_.push_back(RenderScene(task_scene));
  }

 private:
  const Policy* policy_;
  const EpisodeRecordingOptions& options_;
  const std::string segment_source_;
  const std::filesystem::path trace_path_;
  EpisodeTrace trace_;
  EpisodeInputs inputs_;
  // The task scene's cameras now, as images (for the frames after each action).
  std::vector<RgbImage> RenderScene(const TaskScene& task_scene) {
    const Scene& scene = *task_scene.scene;
    if (!renderer_) renderer_ = Renderer::Create(scene.render_model());
    RenderPose pose;
    scene.CalcRenderPose(&pose);
    renderer_->Render(pose, scene.Cameras(), &rendered_);
    last_render_.clear();
    for (const RgbdFrame& frame : rendered_) {
      last_render_.push_back({frame.width, frame.height, frame.rgb});
    }
    return last_render_;
  }

  static constexpr int kPhysicsHz = 240;

  // The video's rate: motion_fps with motion frames (a debug frame then lasts 1 / fps s), else
  // fps (one frame per step and one after it).
  int VideoFps() const { return options_.motion_fps > 0 ? options_.motion_fps : options_.fps; }
  int DebugFrameRepeats() const {
    return options_.motion_fps > 0
               ? std::max(1, static_cast<int>(std::lround(static_cast<double>(options_.motion_fps) /
                                                          options_.fps)))
               : 1;
  }
  void FlushPendingFrames() {
    if (!video_) video_.emplace(options_.out / "episode.mp4", VideoFps());
    for (const PendingFrame& pending : pending_) video_->Append(pending.frame, pending.repeats);
    pending_.clear();
  }

  std::vector<FrameCaption> captions_;
  std::vector<RgbImage> frames_;
  // The video, written as the episode runs; the last step's frames wait for its outcome.
  struct PendingFrame {
    RgbImage frame;
    int repeats = 1;
  };
  std::optional<VideoStream> video_;
  std::vector<PendingFrame> pending_;
  std::vector<std::vector<RgbImage>> motion_views_;  // the step in progress: cameras while moving
  int motion_frames_ = 0;
  std::unique_ptr<Renderer> renderer_;
  std::vector<RgbdFrame> rendered_;
  std::vector<RgbImage> last_render_;
};

}  // namespace

EpisodeRecording RecordEpisode(const Policy* policy, const EpisodeRecordingOptions& options) {
  std::unique_ptr<ActionSource> source;
  if (policy) {
    PolicySourceOptions source_options;
    source_options.segments = options.segments;
    source_options.record_blocks = true;
    source = std::make_unique<PolicyActionSource>(*policy, source_options);
  } else {
    source = std::make_unique<ObservedExpertSource>(options.segments);
  }
  EvalOptions eval_options;
  eval_options.max_steps = options.max_steps;
  eval_options.reference = true;  // every step's result (the expert's reference) in the trace
  // A policy sees what it was trained on: renders at the demos' size, segmented there, then
  // shrunk to its image size (policy/observation.h).
  eval_options.scene.camera_size_px = options.camera_size_px > 0 ? options.camera_size_px
                                      : policy                   ? kPolicyRenderSizePx
                                                                 : kExpertImageSizePx;
  Recording recording(policy, options);
  eval_options.on_step = [&](const TaskScene& task_scene, const EvalStep& step) {
    recording.AddStep(task_scene, step);
  };
  eval_options.on_physics_step = [&](const TaskScene& task_scene, int physics_steps) {
    recording.AddPhysicsStep(task_scene, physics_steps);
  };
  EpisodeRecording result;
  result.result = RunEvalEpisode(EvalEpisodeSpec{options.task, options.variant, options.seed},
                                 *source, eval_options);
  result.frames = recording.num_frames();
  if (result.frames > 0) recording.Finish(result.result);
  result.motion_frames = recording.motion_frames();
  result.video_frames = recording.video_frames();
  return result;
}

}  // namespace gos
