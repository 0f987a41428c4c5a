// `gos studio --headless` as a user runs it (the script and the 3D panel alone:
// tests/studio/studio_test.cc): captures that follow the blocks and repeat exactly, a checkpoint
// run once, a golden of one frame, and one-line errors before anything is written.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "engine/image_io.h"
#include "policy/checkpoint.h"
#include "policy/model_config.h"
#include "policy/network.h"
#include "policy/trace.h"
#include "tests/cli/run_gos.h"
#include "tests/support/golden.h"
#include "tests/support/subprocess.h"
#include "tests/support/temp_dir.h"

namespace gos {
namespace {

namespace fs = std::filesystem;
using gos::testing::ExpectOneLineError;
using gos::testing::RunGos;
using gos::testing::RunResult;
using gos::testing::TempDir;

// One open_oven trace for all the tests here, written by the gos under test (gos infer, a few
// seconds) into the build's test output folder and reused until that gos is rebuilt: ctest
// runs each test in its own process, and they need not each pay for it.
const fs::path& OpenOvenTrace() {
  static const fs::path path = [] {
    const fs::path trace = fs::path(GOS_TEST_OUTPUT_DIR) / "cli" / "open_oven_challenging_0.json";
    std::error_code error;
    if (fs::exists(trace, error) &&
        fs::last_write_time(trace, error) >= fs::last_write_time(GOS_BINARY, error)) {
      return trace;
    }
    fs::create_directories(trace.parent_path());
    const RunResult result = RunGos(
        "infer --task open_oven --variant challenging --seed 0 --model gos --config small "
        "--trace " +
        trace.string());
    EXPECT_EQ(result.exit_code, 0) << result.stderr_text;
    return trace;
  }();
  return path;
}

constexpr int kWidth = 1280, kHeight = 800;  // gos studio's default size

// Runs `script` from `working_dir` when given (the toolbar shows the trace's path as the script
// names it: a golden must not show a machine's folders).
RunResult RunStudioScript(const TempDir& dir, const std::string& script, const fs::path& out,
                          const fs::path& working_dir = "") {
  const fs::path script_path = dir.Write("script.txt", script);
  return RunGos("studio --headless --script " + script_path.string() + " --out " + out.string() +
                    " --width " + std::to_string(kWidth) + " --height " + std::to_string(kHeight),
                working_dir.empty() ? "" : "cd " + working_dir.string() + " &&");
}

size_t DifferingPixels(const PngImage& a, const PngImage& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_EQ(a.channels, b.channels);
  if (a.samples.size() != b.samples.size()) return a.samples.size();
  size_t differing = 0;
  for (size_t i = 0; i < a.samples.size(); i += a.channels) {
    bool same = true;
    for (int c = 0; c < a.channels; ++c) same &= a.samples[i + c] == b.samples[i + c];
    differing += !same;
  }
  return differing;
}

TEST(StudioCliTest, HeadlessCapturesFollowTheBlocksAndRepeatExactly) {
  const EpisodeTrace trace = ReadTrace(OpenOvenTrace());
  const int last = static_cast<int>(trace.steps[0].views[0].blocks.size());
  ASSERT_GT(last, 0);
  TempDir dir;
  const fs::path out = dir.path() / "captures";
  const RunResult result =
      RunStudioScript(dir,
                      "load " + OpenOvenTrace().string() +
                          "\nblock 0\ncapture first\n"
                          "block " +
                          std::to_string(last) + "\ncapture last\nblock 0\ncapture again\n",
                      out);
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  EXPECT_NE(result.stdout_text.find("3 captures of 1280x800 px"), std::string::npos)
      << result.stdout_text;
  const PngImage first = ReadPng(out / "first.png");
  const PngImage last_block = ReadPng(out / "last.png");
  const PngImage again = ReadPng(out / "again.png");
  EXPECT_EQ(first.width, kWidth);
  EXPECT_EQ(first.height, kHeight);
  EXPECT_EQ(first.channels, 3);
  EXPECT_EQ(first.bit_depth, 8);
  // 20 tokens against 4: the views, the 3D points and the token table all change.
  EXPECT_GT(DifferingPixels(first, last_block), static_cast<size_t>(kWidth * kHeight / 20));
  // The UI is a function of the selection: the same selection draws the same pixels, whatever
  // was shown before.
  EXPECT_EQ(DifferingPixels(first, again), 0u);
}

// --checkpoint runs the policy once (gos infer) and opens the result: the same frame as
// loading the trace that `gos infer` writes for that checkpoint and scene.
TEST(StudioCliTest, CheckpointRunsThePolicyOnceAndShowsItsTrace) {
  TempDir dir;
  const fs::path checkpoint = dir.path() / "untrained.ckpt";
  SaveCheckpoint(checkpoint, Policy(ModelVariant::kGos, SmallConfig(), 0));
  const fs::path trace = dir.path() / "infer.json";
  ASSERT_EQ(RunGos("infer --checkpoint " + checkpoint.string() +
                   " --task open_oven --variant challenging --seed 0 --trace " + trace.string())
                .exit_code,
            0);
  const fs::path script = dir.Write("s.txt", "block 2\nview left\ncapture c\n");
  const std::string size = " --width 640 --height 480";
  const RunResult from_checkpoint =
      RunGos("studio --headless --checkpoint " + checkpoint.string() +
             " --task open_oven --variant challenging --seed 0 --script " + script.string() +
             " --out " + (dir.path() / "a").string() + size);
  ASSERT_EQ(from_checkpoint.exit_code, 0) << from_checkpoint.stderr_text;
  const fs::path script_b =
      dir.Write("t.txt", "load " + trace.string() + "\nblock 2\nview left\ncapture c\n");
  const RunResult from_trace = RunGos("studio --headless --script " + script_b.string() +
                                      " --out " + (dir.path() / "b").string() + size);
  ASSERT_EQ(from_trace.exit_code, 0) << from_trace.stderr_text;
  // The toolbar names the source (checkpoint vs trace path); the rest of the frame is equal.
  const PngImage a = ReadPng(dir.path() / "a" / "c.png");
  const PngImage b = ReadPng(dir.path() / "b" / "c.png");
  EXPECT_LT(DifferingPixels(a, b), static_cast<size_t>(640 * 40)) << "more than the toolbar";
  ExpectOneLineError(RunGos("studio --headless --checkpoint " + checkpoint.string() + " --script " +
                            script.string() + " --out " + (dir.path() / "c").string()),
                     "--task");
}

TEST(StudioCliTest, FrameOfOpenOvenMatchesGolden) {
  TempDir dir;
  const fs::path out = dir.path() / "captures";
  const RunResult result = RunStudioScript(
      dir, "load " + OpenOvenTrace().filename().string() + "\nblock 3\nview front\ncapture frame\n",
      out, OpenOvenTrace().parent_path());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  // Tolerance. ImGui builds its triangles on the CPU (ProggyClean, the built-in font, rasterised
  // by stb_truetype into the atlas; a fixed layout; no clock, no mouse), so on one Mesa the frame
  // is bit-identical run to run (measured, and the test above). Another machine may differ in
  // llvmpipe's rounding with another SIMD width (a level or two on antialiased edges and blended
  // text), in the views' own pixels (rendered by llvmpipe in gos infer) and in the network's
  // floats (threads, SIMD), which can change the last digit of an attention in the token table
  // or shift a 3D point. 40 levels absorb the shading noise, 1% of the pixels (10k) a few
  // relabelled numbers and moved points. Measured on this frame: the next block (one token
  // pruned) changes 2.9% of the pixels by more than 40 levels, another selected view 7.2%, the
  // rgb overlay 16%; a moved panel far more.
  gos::testing::ExpectImageMatchesGolden("studio_frame_open_oven", ReadPng(out / "frame.png"),
                                         gos::testing::Tolerance{40, 0.01});
}

TEST(StudioCliTest, ABadScriptLineFailsBeforeAnythingIsWritten) {
  TempDir dir;
  const fs::path out = dir.path() / "captures";
  // A capture comes before the bad line: the script is checked whole first.
  RunResult result =
      RunStudioScript(dir, "load " + OpenOvenTrace().string() + "\ncapture early\n\nzoom 2\n", out);
  ExpectOneLineError(result, "script.txt:4: unknown command 'zoom'");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_FALSE(fs::exists(out));

  result =
      RunStudioScript(dir, "load " + OpenOvenTrace().string() + "\ncapture early\nblock 8\n", out);
  ExpectOneLineError(result, "script.txt:3: block 8 is out of range: the step has 7 blocks");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_FALSE(fs::exists(out));

  result = RunStudioScript(dir, "view front\n", out);
  ExpectOneLineError(result, "script.txt:1: no trace loaded yet");
  EXPECT_FALSE(fs::exists(out));
}

TEST(StudioCliTest, BadInputIsAOneLineError) {
  TempDir dir;
  const fs::path out = dir.path() / "captures";
  const fs::path missing = dir.path() / "missing.json";
  // A trace that is not there, from the script and from --trace: the message names the file.
  RunResult result = RunStudioScript(dir, "\nload " + missing.string() + "\ncapture a\n", out);
  ExpectOneLineError(result, "script.txt:2: " + missing.string());
  EXPECT_EQ(result.exit_code, 2);
  const fs::path script = dir.Write("ok.txt", "capture a\n");
  result = RunGos("studio --headless --trace " + missing.string() + " --script " + script.string() +
                  " --out " + out.string());
  ExpectOneLineError(result, missing.string());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_FALSE(fs::exists(out));

  // An output folder that cannot be made (under a regular file: root cannot either).
  const fs::path file = dir.Write("plain_file", "x");
  result = RunGos("studio --headless --trace " + OpenOvenTrace().string() + " --script " +
                  script.string() + " --out " + (file / "captures").string());
  ExpectOneLineError(result, (file / "captures").string());
  EXPECT_EQ(result.exit_code, 2);

  // --headless without a script; no display without --headless.
  ExpectOneLineError(RunGos("studio --headless --out " + out.string()),
                     "--headless needs --script FILE and --out DIR");
  ExpectOneLineError(
      RunGos("studio --trace " + OpenOvenTrace().string(), "DISPLAY= WAYLAND_DISPLAY="),
      "use --headless --script FILE --out DIR");
}

}  // namespace
}  // namespace gos
