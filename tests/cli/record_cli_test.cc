// `gos record` run as a user would: frames, an H.264 video, the episode's trace and the HTML
// snapshot; --frames-only; one-line errors for bad input.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "engine/image_io.h"
#include "policy/checkpoint.h"
#include "policy/model_config.h"
#include "policy/network.h"
#include "policy/trace.h"
#include "tests/cli/run_gos.h"
#include "tests/support/files.h"
#include "tests/support/subprocess.h"
#include "tests/support/temp_dir.h"

namespace gos {
namespace {

namespace fs = std::filesystem;
using gos::testing::ExpectOneLineError;
using gos::testing::RunGos;
using gos::testing::RunResult;

int CountPngs(const fs::path& dir) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(dir)) count += entry.path().extension() == ".png";
  return count;
}

TEST(RecordCliTest, ExpertEpisodeWritesFramesVideoTraceAndSnapshot) {
  gos::testing::TempDir dir;
  const fs::path out = dir.path() / "rec";
  const RunResult result =
      RunGos("record --expert --task open_grill --variant canonical --seed 0 --max-steps 3 --out " +
             out.string());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  EXPECT_NE(result.stderr_text.find("gos record: step 3:"), std::string::npos)
      << result.stderr_text;

  // The trace: 3 expert steps with label maps and images, and the outcome (3 steps are too few
  // to open the lid: the expert takes 10).
  const EpisodeTrace trace = ReadTrace(out / "trace.json");
  ASSERT_EQ(trace.steps.size(), 3u);
  ASSERT_TRUE(trace.outcome.has_value());
  EXPECT_FALSE(trace.outcome->success);
  EXPECT_EQ(trace.outcome->steps, 3);
  EXPECT_NE(trace.outcome->reason.find("no success after 3 steps"), std::string::npos)
      << trace.outcome->reason;
  for (const Trace& step : trace.steps) {
    EXPECT_EQ(step.model, kExpertTraceModel);
    ASSERT_EQ(step.views.size(), 6u);
    for (const TraceView& view : step.views) {
      EXPECT_TRUE(view.blocks.empty());
      EXPECT_EQ(view.labels.size(), static_cast<size_t>(view.width * view.height));
      EXPECT_FALSE(view.rgb_png.empty());
    }
  }
  // One frame per step, the same even size.
  ASSERT_EQ(CountPngs(out / "frames"), 3);
  const PngImage first = ReadPng(out / "frames" / "step_000.png");
  const PngImage last = ReadPng(out / "frames" / "step_002.png");
  EXPECT_EQ(first.width % 2, 0);
  EXPECT_EQ(first.height % 2, 0);
  EXPECT_EQ(last.width, first.width);
  EXPECT_EQ(last.height, first.height);
  EXPECT_NE(first.samples, last.samples) << "the arm moved between step 0 and step 2";

  // The video at 10 fps: per step its debug frame for 0.5 s (--fps 2), the arm's motion at 10
  // frames per simulated second, the scene after the action; the last frame held 2 s.
  double video_s = 0;
  int motion_frames = -1;
  const size_t at = result.stdout_text.find("episode.mp4 (");
  ASSERT_NE(at, std::string::npos) << result.stdout_text;
  ASSERT_EQ(std::sscanf(result.stdout_text.c_str() + at, "episode.mp4 (%lf s at 10 fps, %d frames",
                        &video_s, &motion_frames),
            2)
      << result.stdout_text;
  EXPECT_GT(motion_frames, 3) << "three moves of at least 0.1 s each";
  EXPECT_NEAR(video_s, (3 * 5 + motion_frames + 3 + 19) / 10.0, 1e-9);
  // An MP4 (ftyp box first) holding an H.264 track (the avc1 sample entry).
  const std::string video = gos::testing::ReadFile(out / "episode.mp4");
  ASSERT_GT(video.size(), 1000u);
  EXPECT_EQ(video.substr(4, 4), "ftyp");
  EXPECT_NE(video.find("avc1"), std::string::npos);
  const std::string html = gos::testing::ReadFile(out / "snapshot.html");
  EXPECT_NE(html.find("<html"), std::string::npos);
  // No temporary file is left behind.
  for (const auto& entry : fs::directory_iterator(out)) {
    EXPECT_EQ(entry.path().filename().string().find("partial"), std::string::npos) << entry.path();
  }

  // A second, shorter recording into the same folder leaves nothing of the first (its frames
  // 1 and 2, its video and page stood beside the new trace); other files stay.
  std::ofstream(out / "frames" / "notes.txt") << "mine";
  std::ofstream(out / ".episode.partial-1.mp4") << "killed";
  const RunResult again = RunGos(
      "record --expert --task open_oven --variant canonical --seed 1 --max-steps 1 "
      "--frames-only --out " +
      out.string());
  ASSERT_EQ(again.exit_code, 0) << again.stderr_text;
  EXPECT_EQ(CountPngs(out / "frames"), 1);
  EXPECT_EQ(ReadTrace(out / "trace.json").steps.size(), 1u);
  EXPECT_FALSE(fs::exists(out / "episode.mp4"));
  EXPECT_FALSE(fs::exists(out / "snapshot.html"));
  EXPECT_FALSE(fs::exists(out / ".episode.partial-1.mp4"));
  EXPECT_TRUE(fs::exists(out / "frames" / "notes.txt"));
  // Bad input refuses before anything is removed.
  ExpectOneLineError(RunGos("record --expert --task open_fridge --out " + out.string()),
                     "open_fridge");
  EXPECT_EQ(CountPngs(out / "frames"), 1);
}

TEST(RecordCliTest, PolicyEpisodeTracesItsBlocksAndFramesOnlySkipsVideoAndHtml) {
  gos::testing::TempDir dir;
  const fs::path checkpoint = dir.path() / "untrained.ckpt";
  SaveCheckpoint(checkpoint, Policy(ModelVariant::kGos, SmallConfig(), 0));
  const fs::path out = dir.path() / "rec";
  const RunResult result =
      RunGos("record --checkpoint " + checkpoint.string() +
             " --task open_oven --variant challenging --seed 0 --max-steps 2 --frames-only "
             "--out " +
             out.string());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const EpisodeTrace trace = ReadTrace(out / "trace.json");
  ASSERT_GE(trace.steps.size(), 1u);
  ASSERT_TRUE(trace.outcome.has_value());
  const Trace& step = trace.steps[0];
  EXPECT_EQ(step.model, "gos");
  EXPECT_EQ(step.variant, "challenging");
  for (const TraceView& view : step.views) {
    EXPECT_EQ(view.blocks.size(), 7u) << view.camera;
  }
  EXPECT_EQ(CountPngs(out / "frames"), static_cast<int>(trace.steps.size()));
  EXPECT_FALSE(fs::exists(out / "episode.mp4"));
  EXPECT_FALSE(fs::exists(out / "snapshot.html"));
}

// Issue 13: the studio opens a checkpoint of every Table 1 row (untrained small ones here).
TEST(RecordCliTest, EveryVariantsCheckpointRecords) {
  gos::testing::TempDir dir;
  for (const ModelVariant variant : kAllModelVariants) {
    const std::string name = ModelVariantName(variant);
    SCOPED_TRACE(name);
    const fs::path checkpoint = dir.path() / (name + ".ckpt");
    SaveCheckpoint(checkpoint, Policy(variant, SmallConfig(), 0));
    const fs::path out = dir.path() / name;
    const RunResult result =
        RunGos("record --checkpoint " + checkpoint.string() +
               " --task open_oven --variant canonical --seed 1 --max-steps 1 --frames-only --out " +
               out.string());
    ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
    const EpisodeTrace trace = ReadTrace(out / "trace.json");
    ASSERT_GE(trace.steps.size(), 1u);
    EXPECT_EQ(trace.steps[0].model, name);
    for (const TraceView& view : trace.steps[0].views) {
      EXPECT_EQ(view.blocks.size(), 7u) << view.camera;
    }
    EXPECT_EQ(CountPngs(out / "frames"), static_cast<int>(trace.steps.size()));
  }
}

TEST(RecordCliTest, BadInputIsOneLineAndNonZero) {
  gos::testing::TempDir dir;
  const std::string out = " --out " + (dir.path() / "rec").string();
  ExpectOneLineError(RunGos("record --task open_oven" + out),
                     "give exactly one of --checkpoint and --expert");
  ExpectOneLineError(RunGos("record --expert --task open_fridge" + out), "open_fridge");
  ExpectOneLineError(RunGos("record --expert --task open_oven --variant hard" + out), "hard");
  const fs::path not_checkpoint = dir.Write("bogus.ckpt", "not a checkpoint");
  ExpectOneLineError(
      RunGos("record --checkpoint " + not_checkpoint.string() + " --task open_oven" + out),
      not_checkpoint.string());
  const fs::path file = dir.Write("a_file", "x");
  ExpectOneLineError(RunGos("record --expert --task open_oven --out " + file.string()),
                     "is not a folder");
  ExpectOneLineError(RunGos("record --expert --task open_oven --out /proc/gos_record"), "--out");
  EXPECT_FALSE(fs::exists(dir.path() / "rec" / "trace.json"));
}

}  // namespace
}  // namespace gos
