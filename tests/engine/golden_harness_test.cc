// Self-test of the golden-image harness (tests/support/golden.h), in a temporary golden folder
// so that the project's goldens are never touched.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include "tests/support/golden.h"

namespace gos::testing {
namespace {

namespace fs = std::filesystem;

PngImage Gradient(int width, int height) {
  PngImage image{width, height, 3, 8, {}};
  image.samples.resize(image.num_samples());
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      for (int c = 0; c < 3; ++c) {
        image.samples[(size_t(y) * width + x) * 3 + c] = uint16_t((x * 8 + y * 3 + c * 50) % 256);
      }
    }
  }
  return image;
}

class GoldenHarnessTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const fs::path root = fs::temp_directory_path() /
                          ("gos_golden_test_" + std::to_string(::getpid()) + "_" +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root);
    paths_.golden_dir = root / "golden";
    paths_.output_dir = root / "output";
    fs::create_directories(paths_.golden_dir);
    ::unsetenv("UPDATE_GOLDEN");
  }
  void TearDown() override { ::unsetenv("UPDATE_GOLDEN"); }

  GoldenPaths paths_;
};

TEST_F(GoldenHarnessTest, MissingGoldenFailsWithInstructions) {
  const GoldenResult result = CheckImageAgainstGolden("nothing", Gradient(8, 8), {}, paths_);
  EXPECT_FALSE(result.passed);
  EXPECT_TRUE(result.golden_missing);
  EXPECT_NE(result.message.find("UPDATE_GOLDEN=1"), std::string::npos) << result.message;
  EXPECT_TRUE(fs::exists(paths_.output_dir / "nothing_actual.png"));
}

TEST_F(GoldenHarnessTest, UpdateWritesThenIdenticalPasses) {
  const PngImage image = Gradient(32, 16);
  ::setenv("UPDATE_GOLDEN", "1", 1);
  const GoldenResult update = CheckImageAgainstGolden("gradient", image, {}, paths_);
  EXPECT_TRUE(update.passed);
  EXPECT_TRUE(update.updated);
  ASSERT_TRUE(fs::exists(paths_.golden_dir / "gradient.png"));
  EXPECT_EQ(ReadPng(paths_.golden_dir / "gradient.png").samples, image.samples);
  ::unsetenv("UPDATE_GOLDEN");

  const GoldenResult same = CheckImageAgainstGolden("gradient", image, {}, paths_);
  EXPECT_TRUE(same.passed) << same.message;
  EXPECT_EQ(same.differing_pixels, 0u);
  ExpectImageMatchesGolden("gradient", image, {}, paths_);
  EXPECT_FALSE(fs::exists(paths_.output_dir / "report.html")) << "no report when all pass";
}

TEST_F(GoldenHarnessTest, PerturbationBeyondToleranceFailsWithArtefacts) {
  const PngImage golden = Gradient(20, 10);
  WritePng(paths_.golden_dir / "perturbed.png", golden);
  PngImage actual = golden;
  // 10 of 200 pixels off by 30 in one channel: 5%.
  for (int i = 0; i < 10; ++i) {
    uint16_t& sample = actual.samples[size_t(i * 17) * 3 + 1];
    sample = sample >= 128 ? sample - 30 : sample + 30;
  }
  // Within tolerance: small difference allowed, or enough pixels allowed.
  EXPECT_TRUE(CompareImages(golden, actual, {30, 0.0}).passed);
  EXPECT_TRUE(CompareImages(golden, actual, {0, 0.05}).passed);
  // Beyond it.
  const GoldenResult result = CheckImageAgainstGolden("perturbed", actual, {29, 0.04}, paths_);
  EXPECT_FALSE(result.passed);
  EXPECT_EQ(result.differing_pixels, 10u);
  EXPECT_DOUBLE_EQ(result.differing_fraction, 0.05);
  EXPECT_EQ(result.max_channel_difference, 30);
  EXPECT_NE(result.message.find("10 of 200 pixels"), std::string::npos) << result.message;
  for (const char* suffix : {"_expected.png", "_actual.png", "_diff.png"}) {
    EXPECT_TRUE(fs::exists(paths_.output_dir / (std::string("perturbed") + suffix))) << suffix;
  }
  // The diff marks exactly the differing pixels in red.
  const PngImage diff = ReadPng(paths_.output_dir / "perturbed_diff.png");
  int red = 0;
  for (size_t p = 0; p < 200; ++p)
    red += diff.samples[p * 3] == 255 && diff.samples[p * 3 + 1] == 0;
  EXPECT_EQ(red, 10);
  // The report lists it, with escaped text.
  std::ifstream report(paths_.output_dir / "report.html");
  const std::string html((std::istreambuf_iterator<char>(report)), {});
  EXPECT_NE(html.find("perturbed_diff.png"), std::string::npos);

  // The gtest wrapper turns the mismatch into a (non-fatal) test failure.
  EXPECT_NONFATAL_FAILURE(ExpectImageMatchesGolden("perturbed", actual, {29, 0.04}, paths_),
                          "10 of 200 pixels");
}

TEST_F(GoldenHarnessTest, ReportEscapesNames) {
  const PngImage image = Gradient(4, 4);
  CheckImageAgainstGolden("a<b>&c", image, {}, paths_);  // missing golden: a report entry
  std::ifstream report(paths_.output_dir / "report.html");
  const std::string html((std::istreambuf_iterator<char>(report)), {});
  EXPECT_NE(html.find("a&lt;b&gt;&amp;c"), std::string::npos);
  EXPECT_EQ(html.find("<h2>a<b>"), std::string::npos);
}

TEST_F(GoldenHarnessTest, SixteenBitAndFormatMismatch) {
  PngImage depth{16, 8, 1, 16, {}};
  depth.samples.resize(depth.num_samples());
  for (size_t i = 0; i < depth.samples.size(); ++i) depth.samples[i] = uint16_t(800 + i * 3);
  WritePng(paths_.golden_dir / "depth.png", depth);
  EXPECT_TRUE(CheckImageAgainstGolden("depth", depth, {}, paths_).passed);
  PngImage off = depth;
  off.samples[5] += 2;  // 2 mm
  EXPECT_TRUE(CheckImageAgainstGolden("depth", off, {2, 0}, paths_).passed);
  const GoldenResult strict = CheckImageAgainstGolden("depth", off, {1, 0}, paths_);
  EXPECT_FALSE(strict.passed);
  EXPECT_EQ(strict.differing_pixels, 1u);
  EXPECT_TRUE(fs::exists(paths_.output_dir / "depth_actual_view.png"));

  const GoldenResult wrong_size = CheckImageAgainstGolden("depth", Gradient(16, 8), {}, paths_);
  EXPECT_FALSE(wrong_size.passed);
  EXPECT_TRUE(wrong_size.format_mismatch);
}

}  // namespace
}  // namespace gos::testing
