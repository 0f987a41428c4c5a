#include "studio/frame_text.h"

#include <opencv2/imgproc.hpp>

namespace gos {

namespace {

constexpr int kFont = cv::FONT_HERSHEY_PLAIN;

double FontScale(TextSize size) { return size == TextSize::kSmall ? 0.7 : 0.9; }

}  // namespace

std::string PrintableAscii(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  int continuation_bytes_left = 0;  // of the UTF-8 sequence being replaced
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (continuation_bytes_left > 0 && (byte & 0xc0) == 0x80) {
      --continuation_bytes_left;
      continue;
    }
    continuation_bytes_left = 0;
    if (byte >= 0x20 && byte <= 0x7e) {
      out += c;
      continue;
    }
    out += '?';
    if ((byte & 0xe0) == 0xc0) continuation_bytes_left = 1;
    if ((byte & 0xf0) == 0xe0) continuation_bytes_left = 2;
    if ((byte & 0xf8) == 0xf0) continuation_bytes_left = 3;
  }
  return out;
}

int TextWidthPx(const std::string& text, TextSize size) {
  const std::string printable = PrintableAscii(text);
  if (printable.empty()) return 0;
  int baseline = 0;
  return cv::getTextSize(printable, kFont, FontScale(size), 1, &baseline).width;
}

std::string FitText(const std::string& text, int max_width_px, TextSize size) {
  const std::string printable = PrintableAscii(text);
  if (TextWidthPx(printable, size) <= max_width_px) return printable;
  // Binary search over the prefix length: the width grows with it.
  size_t fits = 0, too_long = printable.size();  // prefix lengths
  if (TextWidthPx("..", size) > max_width_px) return "";
  while (too_long - fits > 1) {
    const size_t middle = (fits + too_long) / 2;
    if (TextWidthPx(printable.substr(0, middle) + "..", size) <= max_width_px) {
      fits = middle;
    } else {
      too_long = middle;
    }
  }
  return printable.substr(0, fits) + "..";
}

void DrawText(RgbImage* image, int x, int baseline_y, const std::string& text,
              const std::array<uint8_t, 3>& colour, TextSize size) {
  const std::string printable = PrintableAscii(text);
  if (printable.empty() || image->width <= 0 || image->height <= 0) return;
  // A header over the image's pixels; the channel order is ours (RGB), OpenCV does not care.
  cv::Mat pixels(image->height, image->width, CV_8UC3, image->rgb.data());
  cv::putText(pixels, printable, cv::Point(x, baseline_y), kFont, FontScale(size),
              cv::Scalar(colour[0], colour[1], colour[2]), 1, cv::LINE_8);
}

}  // namespace gos
