// Debug videos: frames (studio/overlay.h) -> H.264 in MP4 through OpenCV's FFmpeg backend.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "studio/overlay.h"

namespace gos {

// The video shows the last frame (the outcome) this long.
inline constexpr double kHoldLastFrameS = 2.0;

// WriteVideo's temporary file in the video's folder: PREFIX PID ".mp4" (a killed run leaves it).
inline constexpr char kPartialVideoPrefix[] = ".episode.partial-";

// A video written as its frames come (a recording's motion frames do not all fit in memory):
// frames of one size go into a temporary file (kPartialVideoPrefix) in path's folder, which
// Finish() holds on its last frame for kHoldLastFrameS and renames to `path`. A stream
// destroyed unfinished removes its temporary file. Throws InputError naming the codec when
// this OpenCV cannot encode H.264 (at the first Append), or naming `path` when it cannot be
// written.
class VideoStream {
 public:
  VideoStream(std::filesystem::path path, int fps);
  ~VideoStream();
  VideoStream(const VideoStream&) = delete;
  VideoStream& operator=(const VideoStream&) = delete;

  // `frame` shown for `repeats` frame periods (at least 1).
  void Append(const RgbImage& frame, int repeats = 1);
  // Needs at least one frame.
  void Finish();
  int frames_written() const { return frames_written_; }

 private:
  struct Writer;
  std::filesystem::path path_, partial_;
  int fps_;
  int frames_written_ = 0;
  std::unique_ptr<Writer> writer_;
  std::optional<RgbImage> last_;  // held by Finish
};

// Writes `frames` (all of one size, at least one) at `fps` through a VideoStream.
void WriteVideo(const std::filesystem::path& path, const std::vector<RgbImage>& frames, int fps);

}  // namespace gos
