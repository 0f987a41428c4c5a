#include "studio/video.h"

#include <unistd.h>

#include <algorithm>
#include <string>
#include <system_error>
#include <utility>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "base/error.h"

namespace gos {

struct VideoStream::Writer {
  cv::VideoWriter video;
  cv::Mat bgr;
  int width = 0, height = 0;
};

VideoStream::VideoStream(std::filesystem::path path, int fps)
    : path_(std::move(path)),
      partial_(path_.parent_path() / (kPartialVideoPrefix + std::to_string(::getpid()) + ".mp4")),
      fps_(fps) {
  GOS_CHECK(fps_ > 0);
}

VideoStream::~VideoStream() {
  if (writer_) {
    writer_->video.release();
    std::error_code ignored;
    std::filesystem::remove(partial_, ignored);
  }
}

void VideoStream::Append(const RgbImage& frame, int repeats) {
  if (!writer_) {
    auto writer = std::make_unique<Writer>();
    writer->width = frame.width;
    writer->height = frame.height;
    const bool opened = writer->video.open(partial_.string(), cv::CAP_FFMPEG,
                                           cv::VideoWriter::fourcc('a', 'v', 'c', '1'), fps_,
                                           cv::Size(frame.width, frame.height), /*isColor=*/true);
    if (!opened) {
      std::filesystem::remove(partial_);
      throw InputError(path_.string() +
                       ": video codec H.264 (avc1) is not available in OpenCV's FFmpeg backend "
                       "(install libavcodec59 with libx264; or use --frames-only)");
    }
    writer->bgr.create(frame.height, frame.width, CV_8UC3);
    writer_ = std::move(writer);
  }
  GOS_CHECK(frame.width == writer_->width && frame.height == writer_->height);
  const cv::Mat rgb(frame.height, frame.width, CV_8UC3, const_cast<uint8_t*>(frame.rgb.data()));
  cv::cvtColor(rgb, writer_->bgr, cv::COLOR_RGB2BGR);
  for (int r = 0; r < std::max(1, repeats); ++r) writer_->video.write(writer_->bgr);
  frames_written_ += std::max(1, repeats);
  last_ = frame;
}

void VideoStream::Finish() {
  GOS_CHECK(writer_ && last_);
  // The last frame held (one period of it is already written).
  const int hold = std::max(1, static_cast<int>(kHoldLastFrameS * fps_));
  if (hold > 1) Append(*last_, hold - 1);
  writer_->video.release();
  writer_.reset();
  std::error_code error;
  std::filesystem::rename(partial_, path_, error);
  if (error) {
    std::filesystem::remove(partial_);
    throw InputError(path_.string() + ": cannot write (" + error.message() + ")");
  }
}

void WriteVideo(const std::filesystem::path& path, const std::vector<RgbImage>& frames, int fps) {
  GOS_CHECK(!frames.empty());
  VideoStream stream(path, fps);
  for (const RgbImage& frame : frames) stream.Append(frame);
  stream.Finish();
}

}  // namespace gos
