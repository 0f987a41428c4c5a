#include "studio/table_plot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include <opencv2/imgproc.hpp>

#include "base/file_io.h"
#include "engine/image_io.h"
#include "studio/frame_text.h"

namespace gos {

namespace {

using Colour = std::array<uint8_t, 3>;  // RGB

constexpr Colour kInk = {40, 40, 40};
constexpr Colour kGrid = {225, 225, 225};
// One colour per row, in the paper's order (default .. gos).
constexpr Colour kRowColours[] = {{140, 140, 140}, {31, 119, 180}, {148, 103, 189}, {255, 127, 14},
                                  {44, 160, 44},   {23, 190, 207}, {214, 39, 40}};

cv::Scalar Cv(const Colour& c) { return cv::Scalar(c[0], c[1], c[2]); }

struct Axes {
  int left = 64, right = 0, top = 36, bottom = 0;  // plot area in pixels
  double log_min = 0, log_max = 1;                 // log10 GFLOPs at left and right
  int X(double gflops) const {
    const double t = (std::log10(gflops) - log_min) / (log_max - log_min);
    return left + static_cast<int>(std::lround(t * (right - left)));
  }
  int Y(double rate) const { return bottom - static_cast<int>(std::lround(rate * (bottom - top))); }
};

std::string TickText(double value) {
  char text[16];
  std::snprintf(text, sizeof(text), value < 1 ? "%.2g" : "%.0f", value);
  return text;
}

}  // namespace

RgbImage DrawTable1Plot(const std::vector<TableRowResult>& rows, int width_px, int height_px) {
  RgbImage image;
  image.width = width_px;
  image.height = height_px;
  image.rgb.assign(static_cast<size_t>(width_px) * height_px * 3, 255);
  cv::Mat canvas(height_px, width_px, CV_8UC3, image.rgb.data());

  Axes axes;
  axes.right = width_px - 150;  // room for the legend
  axes.bottom = height_px - 48;
  double low = 1e9, high = 0;
  for (const TableRowResult& row : rows) {
    if (row.bench.gflops <= 0) continue;
    low = std::min(low, row.bench.gflops);
    high = std::max(high, row.bench.gflops);
  }
  if (high <= 0) low = high = 1;
  axes.log_min = std::floor(std::log10(low) * 2) / 2 - 0.1;
  axes.log_max = std::ceil(std::log10(high) * 2) / 2 + 0.1;

  // Grid, ticks and labels: y every 10 %, x at 1, 2, 5 x 10^k.
  for (int percent = 0; percent <= 100; percent += 10) {
    const int y = axes.Y(percent / 100.0);
    cv::line(canvas, {axes.left, y}, {axes.right, y}, Cv(kGrid), 1);
    const std::string text = std::to_string(percent);
    DrawText(&image, axes.left - 6 - TextWidthPx(text, TextSize::kSmall), y + 4, text, kInk,
             TextSize::kSmall);
  }
  for (int decade = static_cast<int>(std::floor(axes.log_min)); decade <= axes.log_max; ++decade) {
    for (const double mantissa : {1.0, 2.0, 5.0}) {
      const double value = mantissa * std::pow(10.0, decade);
      const double position = std::log10(value);
      if (position < axes.log_min || position > axes.log_max) continue;
      const int x = axes.X(value);
      cv::line(canvas, {x, axes.top}, {x, axes.bottom}, Cv(kGrid), 1);
      const std::string text = TickText(value);
      DrawText(&image, x - TextWidthPx(text, TextSize::kSmall) / 2, axes.bottom + 14, text, kInk,
               TextSize::kSmall);
    }
  }
  cv::rectangle(canvas, {axes.left, axes.top}, {axes.right, axes.bottom}, Cv(kInk), 1);
  DrawText(&image, axes.left, 22, "Table 1: success against GFLOPs (log scale)", kInk,
           TextSize::kLarge);
  const std::string x_label = "GFLOPs per forward pass";
  DrawText(&image, (axes.left + axes.right - TextWidthPx(x_label, TextSize::kSmall)) / 2,
           height_px - 14, x_label, kInk, TextSize::kSmall);
  DrawText(&image, 6, axes.top - 8, "success %", kInk, TextSize::kSmall);

  // Markers.
  int legend_y = axes.top + 8;
  for (const TableRowResult& row : rows) {
    if (row.bench.gflops <= 0 || (!row.canonical && !row.challenging)) continue;
    const Colour colour = kRowColours[static_cast<int>(row.model) % 7];
    const int x = axes.X(row.bench.gflops);
    const std::string label = PaperRowOf(row.model).label;
    if (row.canonical && row.challenging) {
      cv::line(canvas, {x, axes.Y(row.canonical->mean_task_rate)},
               {x, axes.Y(row.challenging->mean_task_rate)}, Cv(colour), 1);
    }
    if (row.canonical) {
      const int y = axes.Y(row.canonical->mean_task_rate);
      cv::circle(canvas, {x, y}, 6, Cv(colour), cv::FILLED);
      DrawText(&image, x + 9, y + 4, label, colour, TextSize::kSmall);
    }
    if (row.challenging) {
      const int y = axes.Y(row.challenging->mean_task_rate);
      cv::rectangle(canvas, {x - 5, y - 5}, {x + 5, y + 5}, Cv(colour), 2);
    }
    DrawText(&image, axes.right + 14, legend_y, label, colour, TextSize::kSmall);
    legend_y += 16;
  }
  // Which marker is which.
  legend_y += 12;
  cv::circle(canvas, {axes.right + 19, legend_y - 4}, 5, Cv(kInk), cv::FILLED);
  DrawText(&image, axes.right + 30, legend_y, "canonical", kInk, TextSize::kSmall);
  legend_y += 16;
  cv::rectangle(canvas, {axes.right + 14, legend_y - 9}, {axes.right + 24, legend_y + 1}, Cv(kInk),
                2);
  DrawText(&image, axes.right + 30, legend_y, "challenging", kInk, TextSize::kSmall);
  return image;
}

void WriteTable1Plot(const std::filesystem::path& path, const std::vector<TableRowResult>& rows) {
  const RgbImage image = DrawTable1Plot(rows);
  WriteFileAtomically(path, [&](const std::filesystem::path& temporary) {
    WritePng8Rgb(temporary, image.width, image.height, image.rgb.data());
  });
}

}  // namespace gos
