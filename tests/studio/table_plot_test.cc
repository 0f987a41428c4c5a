// table1.png (studio/table_plot.h): each row with results is drawn in its colour where its
// GFLOPs and success put it; a row without results is left out.
#include "studio/table_plot.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "engine/image_io.h"
#include "tests/support/temp_dir.h"

namespace gos {
namespace {

using Rgb = std::array<uint8_t, 3>;
constexpr Rgb kSamColour = {255, 127, 14};  // the plot's colours, in the paper's row order
constexpr Rgb kGosColour = {214, 39, 40};
constexpr Rgb kDefaultColour = {140, 140, 140};

TableVariantResult Rate(double mean_task_rate) {
  TableVariantResult result;
  result.mean_task_rate = mean_task_rate;
  return result;
}

TableRowResult Row(ModelVariant model, double gflops, std::optional<double> canonical,
                   std::optional<double> challenging) {
  TableRowResult row;
  row.model = model;
  row.finished = canonical.has_value();
  row.bench.gflops = gflops;
  if (canonical) row.canonical = Rate(*canonical);
  if (challenging) row.challenging = Rate(*challenging);
  return row;
}

// The extent of `colour`'s pixels left of the legend (x < image width - 150).
struct Extent {
  int count = 0, min_x = 1 << 30, max_x = -1, min_y = 1 << 30, max_y = -1;
};
Extent ExtentOf(const RgbImage& image, const Rgb& colour) {
  Extent extent;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width - 150; ++x) {
      const uint8_t* p = &image.rgb[(static_cast<size_t>(y) * image.width + x) * 3];
      if (p[0] != colour[0] || p[1] != colour[1] || p[2] != colour[2]) continue;
      ++extent.count;
      extent.min_x = std::min(extent.min_x, x);
      extent.max_x = std::max(extent.max_x, x);
      extent.min_y = std::min(extent.min_y, y);
      extent.max_y = std::max(extent.max_y, y);
    }
  }
  return extent;
}

TEST(TablePlotTest, RowsSitAtTheirGflopsAndSuccess) {
  const std::vector<TableRowResult> rows = {
      Row(ModelVariant::kDefault, 0.292, std::nullopt, std::nullopt),  // not trained: left out
      Row(ModelVariant::kSam, 3.02, 0.30, std::nullopt),
      Row(ModelVariant::kGos, 0.684, 0.60, 0.20),
  };
  const RgbImage image = DrawTable1Plot(rows, 720, 480);
  ASSERT_EQ(image.width, 720);
  ASSERT_EQ(image.height, 480);
  ASSERT_EQ(image.rgb.size(), 720u * 480u * 3u);

  const Extent gos = ExtentOf(image, kGosColour);
  const Extent sam = ExtentOf(image, kSamColour);
  EXPECT_EQ(ExtentOf(image, kDefaultColour).count, 0) << "a row without results is drawn";
  ASSERT_GT(gos.count, 50);
  ASSERT_GT(sam.count, 50);
  // Fewer GFLOPs: further left (log scale, 0.684 against 3.02).
  EXPECT_LT(gos.min_x + 40, sam.min_x);
  // Higher success: higher up. gos's canonical 60% is above sam's 30%; its challenging 20% is
  // below, so gos's marks span more of the height than sam's (no challenging marker).
  EXPECT_LT(gos.min_y + 40, sam.min_y);
  EXPECT_GT(gos.max_y, sam.max_y + 20);
  const int gos_height = gos.max_y - gos.min_y;
  EXPECT_GT(gos_height, 100) << "canonical 60% to challenging 20% of a ~400 px axis";
}

TEST(TablePlotTest, WritesAPngOfThePlot) {
  testing::TempDir dir;
  const std::filesystem::path path = dir.path() / "table1.png";
  const std::vector<TableRowResult> rows = {Row(ModelVariant::kGos, 0.684, 0.41, 0.28)};
  WriteTable1Plot(path, rows);
  const PngImage png = ReadPng(path);
  const RgbImage drawn = DrawTable1Plot(rows);
  EXPECT_EQ(png.width, drawn.width);
  EXPECT_EQ(png.height, drawn.height);
  EXPECT_EQ(png.channels, 3);
  EXPECT_EQ(png.bit_depth, 8);
  ASSERT_EQ(png.samples.size(), drawn.rgb.size());
  EXPECT_TRUE(std::equal(drawn.rgb.begin(), drawn.rgb.end(), png.samples.begin()));
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().filename(), "table1.png") << "a temporary file was left";
  }
}

}  // namespace
}  // namespace gos
