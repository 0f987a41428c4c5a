// studio/golden.h: image sets compared file by file (8-bit RGB and 16-bit depth and ids), the bad
// input each named on one line, the report and its artefacts, --update's accept. The two-image
// comparison is also exercised through the test harness (tests/engine/golden_harness_test.cc).
#include "studio/golden.h"

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "base/error.h"
#include "tests/support/files.h"
#include "tests/support/temp_dir.h"

namespace gos {
namespace {

namespace fs = std::filesystem;

PngImage Rgb(int width, int height, int seed = 0) {
  PngImage image{width, height, 3, 8, {}};
  for (int i = 0; i < width * height; ++i) {
    for (int c = 0; c < 3; ++c) image.samples.push_back(uint16_t((i * 7 + c * 60 + seed) % 256));
  }
  return image;
}

PngImage Depth(int width, int height) {
  PngImage image{width, height, 1, 16, {}};
  for (int i = 0; i < width * height; ++i) image.samples.push_back(uint16_t(700 + i * 5));
  return image;
}

// expected/ and actual/ each with a.png (RGB), sub/depth.png (16-bit) and a non-PNG file.
class GoldenSetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const fs::path& root : {expected(), actual()}) {
      fs::create_directories(root / "sub");
      WritePng(root / "a.png", Rgb(8, 6));
      WritePng(root / "sub" / "depth.png", Depth(8, 6));
      dir_.Write(fs::relative(root / "cameras.json", dir_.path()).string(), "{}");
    }
  }
  fs::path expected() const { return dir_.path() / "expected"; }
  fs::path actual() const { return dir_.path() / "actual"; }

  const GoldenImageResult& Image(const GoldenSetResult& result, const std::string& name) {
    for (const GoldenImageResult& image : result.images) {
      if (image.name == name) return image;
    }
    ADD_FAILURE() << "no image " << name;
    static const GoldenImageResult none;
    return none;
  }

  gos::testing::TempDir dir_;
};

TEST_F(GoldenSetTest, IdenticalSetsMatchAndOtherFilesAreIgnored) {
  EXPECT_EQ(ListImageSet(expected()), (std::vector<std::string>{"a.png", "sub/depth.png"}));
  const GoldenSetResult result = CompareImageSets(expected(), actual(), {});
  ASSERT_EQ(result.images.size(), 2u);
  EXPECT_TRUE(result.AllPassed());
  EXPECT_FALSE(result.HasBadInput());
}

TEST_F(GoldenSetTest, OnePixelBeyondToleranceDiffersAndWithinItMatches) {
  PngImage changed = Rgb(8, 6);
  changed.samples[3 * 10 + 1] = uint16_t((changed.samples[3 * 10 + 1] + 9) % 256);  // one pixel
  WritePng(actual() / "a.png", changed);
  const GoldenSetResult strict = CompareImageSets(expected(), actual(), {0, 0.0});
  EXPECT_EQ(Image(strict, "a.png").status, GoldenImageResult::Status::kDiffers);
  EXPECT_EQ(Image(strict, "a.png").comparison.differing_pixels, 1u);
  EXPECT_EQ(Image(strict, "a.png").comparison.max_channel_difference, 9);
  EXPECT_EQ(Image(strict, "sub/depth.png").status, GoldenImageResult::Status::kPassed);
  EXPECT_FALSE(strict.AllPassed());
  EXPECT_FALSE(strict.HasBadInput());
  // Within the channel tolerance, or within the fraction (1 of 48 pixels).
  EXPECT_TRUE(CompareImageSets(expected(), actual(), {9, 0.0}).AllPassed());
  EXPECT_TRUE(CompareImageSets(expected(), actual(), {0, 1.0 / 48}).AllPassed());
  EXPECT_FALSE(CompareImageSets(expected(), actual(), {8, 1.0 / 49}).AllPassed());
}

TEST_F(GoldenSetTest, SixteenBitDifferencesCountInMillimetres) {
  PngImage depth = Depth(8, 6);
  depth.samples[0] += 300;  // far beyond 255: 16-bit units are kept
  WritePng(actual() / "sub" / "depth.png", depth);
  const GoldenSetResult result = CompareImageSets(expected(), actual(), {299, 0.0});
  EXPECT_EQ(Image(result, "sub/depth.png").status, GoldenImageResult::Status::kDiffers);
  EXPECT_EQ(Image(result, "sub/depth.png").comparison.max_channel_difference, 300);
  EXPECT_TRUE(CompareImageSets(expected(), actual(), {300, 0.0}).AllPassed());
}

TEST_F(GoldenSetTest, BadInputIsOneLineNamingTheFile) {
  WritePng(actual() / "a.png", Rgb(9, 6));                 // size differs
  fs::remove(actual() / "sub" / "depth.png");              // missing on the actual side
  WritePng(actual() / "new.png", Rgb(2, 2));               // missing on the expected side
  dir_.Write("expected/broken.png", "this is not a PNG");  // not a PNG
  dir_.Write("actual/broken.png", "nor this");
  const GoldenSetResult result = CompareImageSets(expected(), actual(), {});
  ASSERT_EQ(result.images.size(), 4u);
  EXPECT_TRUE(result.HasBadInput());
  for (const GoldenImageResult& image : result.images) {
    EXPECT_EQ(image.status, GoldenImageResult::Status::kBadInput) << image.name;
    EXPECT_EQ(image.problem.find('\n'), std::string::npos) << image.problem;
  }
  EXPECT_EQ(Image(result, "a.png").problem, (actual() / "a.png").string() +
                                                ": 9x6 RGB 8-bit, expected 8x6 RGB 8-bit (" +
                                                (expected() / "a.png").string() + ")");
  EXPECT_EQ(Image(result, "sub/depth.png")
                .problem.rfind((actual() / "sub/depth.png").string() + ": missing", 0),
            0u);
  EXPECT_NE(Image(result, "new.png").problem.find("--update accepts it"), std::string::npos);
  EXPECT_EQ(Image(result, "broken.png")
                .problem.rfind((expected() / "broken.png").string() + ": not a PNG", 0),
            0u)
      << Image(result, "broken.png").problem;
}

TEST_F(GoldenSetTest, AMissingOrEmptySetIsRefusedAsAWhole) {
  const GoldenSetResult missing = CompareImageSets(dir_.path() / "nowhere", actual(), {});
  EXPECT_EQ(missing.problem, (dir_.path() / "nowhere").string() + ": no such file or folder");
  fs::create_directories(dir_.path() / "empty");
  const GoldenSetResult empty = CompareImageSets(expected(), dir_.path() / "empty", {});
  EXPECT_EQ(empty.problem, (dir_.path() / "empty").string() + ": holds no PNG images");
  EXPECT_TRUE(empty.HasBadInput());
}

TEST_F(GoldenSetTest, TwoFilesCompareAsOneImage) {
  EXPECT_TRUE(CompareImageSets(expected() / "a.png", actual() / "a.png", {}).AllPassed());
  const GoldenSetResult mixed = CompareImageSets(expected(), actual() / "a.png", {});
  EXPECT_NE(mixed.problem.find("give two folders or two files"), std::string::npos);
}

TEST_F(GoldenSetTest, ReportHasTheArtefactsAndInlinesThem) {
  PngImage depth = Depth(8, 6);
  depth.samples[7] = 0;
  WritePng(actual() / "sub" / "depth.png", depth);
  const GoldenSetResult result = CompareImageSets(expected(), actual(), {});
  const fs::path report_dir = dir_.path() / "report";
  const fs::path report = WriteGoldenSetReport(report_dir, result);
  EXPECT_EQ(report, report_dir / "report.html");
  for (const char* file :
       {"sub__depth_expected.png", "sub__depth_actual.png", "sub__depth_expected_view.png",
        "sub__depth_actual_view.png", "sub__depth_diff.png"}) {
    EXPECT_TRUE(fs::exists(report_dir / file)) << file;
  }
  // The raw artefacts keep the exact 16-bit values.
  EXPECT_EQ(ReadPng(report_dir / "sub__depth_actual.png").samples, depth.samples);
  const PngImage diff = ReadPng(report_dir / "sub__depth_diff.png");
  EXPECT_EQ(diff.at(7, 0, 0), 255);
  EXPECT_EQ(diff.at(7, 0, 1), 0);
  const std::string html = gos::testing::ReadFile(report);
  EXPECT_NE(html.find("sub/depth.png"), std::string::npos);
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos) << "self-contained";
  EXPECT_EQ(html.find("src=\"sub__"), std::string::npos) << "no links to files";
  EXPECT_NE(html.find("1 differ, 0 bad input, 1 match"), std::string::npos);
}

TEST_F(GoldenSetTest, AcceptCopiesTheActualSetAndRemovesStaleImages) {
  WritePng(actual() / "a.png", Rgb(8, 6, 5));
  fs::create_directories(actual() / "more");
  WritePng(actual() / "more" / "b.png", Rgb(3, 3));
  WritePng(expected() / "stale.png", Rgb(2, 2));
  EXPECT_EQ(AcceptImageSet(actual(), expected()), 3u);
  EXPECT_FALSE(fs::exists(expected() / "stale.png"));
  EXPECT_TRUE(fs::exists(expected() / "cameras.json")) << "only PNGs are touched";
  EXPECT_TRUE(CompareImageSets(expected(), actual(), {}).AllPassed());
  EXPECT_EQ(gos::testing::ReadFile(expected() / "more" / "b.png"),
            gos::testing::ReadFile(actual() / "more" / "b.png"));
}

TEST_F(GoldenSetTest, AcceptRefusesANonPngBeforeWritingAnything) {
  WritePng(actual() / "a.png", Rgb(8, 6, 5));
  dir_.Write("actual/zzz.png", "not a PNG");
  EXPECT_THROW(AcceptImageSet(actual(), expected()), InputError);
  EXPECT_TRUE(
      CompareImageSets(expected() / "a.png", dir_.path() / "expected" / "a.png", {}).AllPassed());
  EXPECT_EQ(ReadPng(expected() / "a.png").samples, Rgb(8, 6).samples) << "unchanged";
}

}  // namespace
}  // namespace gos
