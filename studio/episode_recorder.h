// One closed-loop episode (a policy, or the scripted expert) recorded for people, as
// `gos record` writes it into a folder OUT:
//   OUT/frames/step_NNN.png   one debug frame per step (ComposeDebugFrame, studio/overlay.h)
//   OUT/trace.json            every step's trace (schema 4, with its result) and the outcome
//   OUT/inputs.json           per step the pass's cameras and proprio (policy/influence.h), so
//                             that gos influence can re-run it from the trace
//   OUT/episode.mp4           the frames as H.264 (studio/video.h): per step its debug frame
//                             (1 / fps s), the cameras while the executor moves (motion_fps
//                             frames per simulated second), then the scene as the step's
//                             action left it (the last: the final state)
//   OUT/snapshot.html         the HTML snapshot of the trace (studio/snapshot.h)
// Every file appears atomically; the frames and the trace are written as the episode runs, so
// an interrupted run keeps the steps it finished. The last frame says how the episode ended.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "policy/evaluation.h"
#include "policy/network.h"
#include "scenes/task.h"

namespace gos {

// The expert's observations are rendered at the small config's image size and segmented into
// as many segments as the policy's tokens.
inline constexpr int kExpertImageSizePx = 96;
inline constexpr int kExpertMaxSegments = 20;

struct EpisodeRecordingOptions {
  std::string task;  // as FindTask names it
  Variant variant = Variant::kCanonical;
  uint64_t seed = 0;
  std::filesystem::path out;  // must exist, with out/frames (the caller checks it is writable)
  bool frames_only = false;   // write the frames and the trace only: no video, no HTML
  int camera_size_px = 0;     // 0: the policy's image size; kExpertImageSizePx for the expert
  int max_steps = 25;         // keyframe steps at most
  int block = -1;             // block whose token groups the frames show; -1: the last
  int fps = 2;                // debug (keyframe) frames per second of video
  // Frames per simulated second while the executor moves, rendered headless (0: none, one
  // frame after each action only). With motion the video runs at motion_fps.
  int motion_fps = 10;
  std::string segments = "parts";  // the requested segment source: parts | auto
  // Called after each step's frame and trace are on disk: the step (0-based) and its status
  // line ("running: ...", "success: ...", "step N: <motion failure>").
  std::function<void(int step, const std::string& status)> on_step;
};

struct EpisodeRecording {
  EvalEpisodeResult result;
  size_t frames = 0;      // 0: the episode ended before its first step, and nothing was written
  int motion_frames = 0;  // video frames of the executor's motion
  int video_frames = 0;   // frame periods in episode.mp4 (0 with frames_only)
};

// Records the episode of `policy`, or of the scripted expert when `policy` is null (its
// observations rendered and segmented as the policy would see them, for the frames and the
// trace). Throws InputError when the video cannot be encoded (studio/video.h).
EpisodeRecording RecordEpisode(const Policy* policy, const EpisodeRecordingOptions& options);

}  // namespace gos
