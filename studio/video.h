// Debug videos: frames (studio/overlay.h) -> H.264 in MP4 through OpenCV's FFmpeg backend.
#pragma once

#include <filesystem>
#include <vector>

#include "studio/overlay.h"

namespace gos {

// The video shows the last frame (the outcome) this long.
inline constexpr double kHoldLastFrameS = 2.0;

// WriteVideo's temporary file in the video's folder: PREFIX PID ".mp4" (a killed run leaves it).
inline constexpr char kPartialVideoPrefix[] = ".episode.partial-";

// Writes `frames` (all of one size, at least one) at `fps`, the last held kHoldLastFrameS,
// into a temporary file (kPartialVideoPrefix) in path's folder renamed to `path` at the end. Throws
// InputError naming the codec when this OpenCV cannot encode H.264, or naming `path` when it cannot
// be written.
void WriteVideo(const std::filesystem::path& path, const std::vector<RgbImage>& frames, int fps);

}  // namespace gos
