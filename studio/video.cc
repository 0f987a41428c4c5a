#include "studio/video.h"

#include <unistd.h>

#include <algorithm>
#include <string>
#include <system_error>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "base/error.h"

namespace gos {

void WriteVideo(const std::filesystem::path& path, const std::vector<RgbImage>& frames, int fps) {
  GOS_CHECK(!frames.empty());
  const std::filesystem::path partial =
      path.parent_path() / (kPartialVideoPrefix + std::to_string(::getpid()) + ".mp4");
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

}  // namespace gos
