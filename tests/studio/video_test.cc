// studio/video.h: the streamed video's frame count, its temporary file, and what an unfinished
// stream leaves (nothing).
#include "studio/video.h"

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/files.h"
#include "tests/support/temp_dir.h"

namespace gos {
namespace {

namespace fs = std::filesystem;

RgbImage Grey(uint8_t level) { return RgbImage{32, 16, std::vector<uint8_t>(32 * 16 * 3, level)}; }

int CountEntries(const fs::path& dir) {
  int count = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir)) ++count;
  return count;
}

TEST(VideoStreamTest, FramesRepeatAndTheLastIsHeld) {
  gos::testing::TempDir dir;
  const fs::path path = dir.path() / "v.mp4";
  VideoStream stream(path, 10);
  stream.Append(Grey(10), 5);
  stream.Append(Grey(200));
  EXPECT_EQ(stream.frames_written(), 6);
  EXPECT_FALSE(fs::exists(path)) << "the video appears only when finished";
  EXPECT_EQ(CountEntries(dir.path()), 1) << "its temporary file";
  stream.Finish();
  // The last frame held 2 s at 10 fps: 19 more periods.
  EXPECT_EQ(stream.frames_written(), 6 + 19);
  ASSERT_TRUE(fs::exists(path));
  EXPECT_EQ(gos::testing::ReadFile(path).substr(4, 4), "ftyp");
  EXPECT_EQ(CountEntries(dir.path()), 1) << "the temporary file was renamed";
}

TEST(VideoStreamTest, AnUnfinishedStreamLeavesNothing) {
  gos::testing::TempDir dir;
  {
    VideoStream stream(dir.path() / "v.mp4", 10);
    stream.Append(Grey(10));
    stream.Append(Grey(20));
  }
  EXPECT_EQ(CountEntries(dir.path()), 0);
}

}  // namespace
}  // namespace gos
