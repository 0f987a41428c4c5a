// `gos golden` run as a user's CI would: identical sets pass, a one-pixel change fails beyond the
// tolerance and passes within it, the diff images and report.html are written, bad input is
// one line each with exit 2, --update accepts the actual set, --junit is read by junitparser.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "engine/image_io.h"
#include "tests/cli/run_gos.h"
#include "tests/support/files.h"
#include "tests/support/junit_reader.h"
#include "tests/support/subprocess.h"
#include "tests/support/temp_dir.h"

namespace gos {
namespace {

namespace fs = std::filesystem;
using gos::testing::ExpectOneLineError;
using gos::testing::RunGos;
using gos::testing::RunResult;

PngImage Rgb(int width, int height) {
  PngImage image{width, height, 3, 8, {}};
  for (int i = 0; i < width * height * 3; ++i) image.samples.push_back(uint16_t((i * 5) % 256));
  return image;
}

PngImage Seg(int width, int height) {
  PngImage image{width, height, 1, 16, {}};
  for (int i = 0; i < width * height; ++i) image.samples.push_back(uint16_t(i % 3 == 0 ? 0 : 4000));
  return image;
}

// Two copies of a `gos render`-like set: front_rgb.png, front_seg.png and cameras.json.
class GoldenCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const fs::path& root : {expected(), actual()}) {
      fs::create_directories(root);
      WritePng(root / "front_rgb.png", Rgb(16, 12));
      WritePng(root / "front_seg.png", Seg(16, 12));
      dir_.Write(fs::relative(root / "cameras.json", dir_.path()).string(), "{}");
    }
  }
  fs::path expected() const { return dir_.path() / "expected"; }
  fs::path actual() const { return dir_.path() / "actual"; }
  fs::path report() const { return dir_.path() / "report"; }
  std::string Sets() const {
    return "golden --expected " + expected().string() + " --actual " + actual().string() +
           " --report " + report().string();
  }
  // Changes one pixel of actual/front_rgb.png by 20 in its red channel (238 -> 218).
  void ChangeOnePixel() {
    PngImage image = Rgb(16, 12);
    ASSERT_EQ(image.samples[3 * 50], 238);
    image.samples[3 * 50] = uint16_t(image.samples[3 * 50] - 20);
    WritePng(actual() / "front_rgb.png", image);
  }

  gos::testing::TempDir dir_;
};

TEST_F(GoldenCliTest, IdenticalSetsPass) {
  const RunResult result = RunGos(Sets());
  EXPECT_EQ(result.exit_code, 0) << result.stdout_text << result.stderr_text;
  EXPECT_NE(result.stdout_text.find("2 image(s): 2 match, 0 differ, 0 bad input"),
            std::string::npos)
      << result.stdout_text;
  EXPECT_EQ(result.stderr_text, "");
  EXPECT_FALSE(fs::exists(report() / "report.html")) << "no report when everything matches";
}

TEST_F(GoldenCliTest, OnePixelBeyondToleranceFailsWithDiffImagesAndReport) {
  ChangeOnePixel();
  const RunResult result = RunGos(Sets());
  EXPECT_EQ(result.exit_code, 1) << result.stdout_text << result.stderr_text;
  EXPECT_NE(result.stdout_text.find("front_rgb.png differs: 1 of 192 pixels"), std::string::npos)
      << result.stdout_text;
  EXPECT_NE(result.stdout_text.find("report " + (report() / "report.html").string()),
            std::string::npos);
  for (const char* file :
       {"front_rgb_expected.png", "front_rgb_actual.png", "front_rgb_diff.png", "report.html"}) {
    EXPECT_TRUE(fs::exists(report() / file)) << file;
  }
  const PngImage diff = ReadPng(report() / "front_rgb_diff.png");
  EXPECT_EQ(diff.at(50 % 16, 50 / 16, 0), 255);
  EXPECT_EQ(diff.at(50 % 16, 50 / 16, 1), 0);
  const std::string html = gos::testing::ReadFile(report() / "report.html");
  EXPECT_NE(html.find("<h2>front_rgb.png</h2>"), std::string::npos);
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);
}

TEST_F(GoldenCliTest, OnePixelWithinTolerancePasses) {
  ChangeOnePixel();
  const RunResult by_channel = RunGos(Sets() + " --max-channel-diff 20");
  EXPECT_EQ(by_channel.exit_code, 0) << by_channel.stdout_text << by_channel.stderr_text;
  const RunResult by_fraction = RunGos(Sets() + " --max-diff-fraction 0.01");  // 1/192 = 0.0052
  EXPECT_EQ(by_fraction.exit_code, 0) << by_fraction.stdout_text << by_fraction.stderr_text;
  const RunResult just_beyond = RunGos(Sets() + " --max-channel-diff 19");
  EXPECT_EQ(just_beyond.exit_code, 1) << just_beyond.stdout_text;
}

TEST_F(GoldenCliTest, MismatchedSizesAreOneLineBadInput) {
  WritePng(actual() / "front_seg.png", Seg(16, 13));
  const RunResult result = RunGos(Sets());
  EXPECT_EQ(result.exit_code, 2);
  ExpectOneLineError(result, (actual() / "front_seg.png").string() +
                                 ": 16x13 gray 16-bit, expected 16x12 gray 16-bit");
}

TEST_F(GoldenCliTest, MissingFilesAreOneLineBadInputEach) {
  fs::remove(actual() / "front_rgb.png");
  const RunResult missing_actual = RunGos(Sets());
  EXPECT_EQ(missing_actual.exit_code, 2);
  ExpectOneLineError(missing_actual, (actual() / "front_rgb.png").string() + ": missing");

  WritePng(actual() / "front_rgb.png", Rgb(16, 12));
  WritePng(actual() / "back_rgb.png", Rgb(16, 12));
  const RunResult missing_expected = RunGos(Sets());
  EXPECT_EQ(missing_expected.exit_code, 2);
  ExpectOneLineError(missing_expected, (expected() / "back_rgb.png").string() + ": missing");

  const RunResult no_folder =
      RunGos("golden --expected " + (dir_.path() / "nope").string() + " --actual " +
             actual().string() + " --report " + report().string());
  EXPECT_EQ(no_folder.exit_code, 2);
  ExpectOneLineError(no_folder, (dir_.path() / "nope").string() + ": no such file or folder");
}

TEST_F(GoldenCliTest, NonPngIsOneLineBadInput) {
  dir_.Write("actual/front_rgb.png", "GIF89a: not a PNG at all");
  const RunResult result = RunGos(Sets());
  EXPECT_EQ(result.exit_code, 2);
  ExpectOneLineError(result, (actual() / "front_rgb.png").string() + ": not a PNG");

  const RunResult file_root =
      RunGos("golden --expected " + (expected() / "cameras.json").string() + " --actual " +
             (actual() / "cameras.json").string() + " --report " + report().string());
  EXPECT_EQ(file_root.exit_code, 2);
  ExpectOneLineError(file_root, (expected() / "cameras.json").string() + ": not a PNG");
}

TEST_F(GoldenCliTest, BadFlagsAreRefused) {
  ExpectOneLineError(RunGos(Sets() + " --max-diff-fraction 2"), "--max-diff-fraction");
  ExpectOneLineError(RunGos(Sets() + " --max-channel-diff 70000"), "--max-channel-diff");
  ExpectOneLineError(RunGos(Sets() + " --junit " + (dir_.path() / "no/such/j.xml").string()),
                     "--junit");
}

TEST_F(GoldenCliTest, UpdateAcceptsTheActualSet) {
  ChangeOnePixel();
  WritePng(actual() / "left_rgb.png", Rgb(4, 4));
  const RunResult update = RunGos(Sets() + " --update");
  EXPECT_EQ(update.exit_code, 0) << update.stderr_text;
  EXPECT_NE(update.stdout_text.find("accepted 3 image(s)"), std::string::npos)
      << update.stdout_text;
  EXPECT_EQ(gos::testing::ReadFile(expected() / "front_rgb.png"),
            gos::testing::ReadFile(actual() / "front_rgb.png"));
  const RunResult again = RunGos(Sets());
  EXPECT_EQ(again.exit_code, 0) << again.stdout_text << again.stderr_text;
}

TEST_F(GoldenCliTest, JunitHasOneCasePerImageReadByJunitparser) {
  ChangeOnePixel();
  WritePng(actual() / "front_seg.png", Seg(8, 8));  // bad input: an error case
  WritePng(expected() / "wrist_rgb.png", Rgb(16, 12));
  WritePng(actual() / "wrist_rgb.png", Rgb(16, 12));
  const fs::path junit = dir_.path() / "golden.xml";
  const RunResult result = RunGos(Sets() + " --junit " + junit.string());
  EXPECT_EQ(result.exit_code, 2) << "bad input outranks a mismatch";
  const nlohmann::json read = gos::testing::ReadJunitWithJunitparser(junit);
  ASSERT_TRUE(read.is_object());
  gos::testing::ExpectJunitCountsMatch(read);
  EXPECT_EQ(read["stated"]["tests"], 3);
  EXPECT_EQ(read["stated"]["failures"], 1);
  EXPECT_EQ(read["stated"]["errors"], 1);
  ASSERT_EQ(read["suites"].size(), 1u);
  const auto& cases = read["suites"][0]["cases"];
  ASSERT_EQ(cases.size(), 3u);
  EXPECT_EQ(cases[0]["name"], "front_rgb.png");
  EXPECT_EQ(cases[0]["kind"], "failure");
  EXPECT_NE(cases[0]["message"].get<std::string>().find("1 of 192 pixels"), std::string::npos);
  EXPECT_EQ(cases[1]["name"], "front_seg.png");
  EXPECT_EQ(cases[1]["kind"], "error");
  EXPECT_EQ(cases[2]["name"], "wrist_rgb.png");
  EXPECT_EQ(cases[2]["kind"], "passed");
}

}  // namespace
}  // namespace gos
