// The CLIP stand-in (policy/relevance.h): a map as coarse as CLIP ViT-B/32's 7 x 7 patches that
// covers the goal parts and nothing far from them.
#include "policy/relevance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "base/error.h"
#include "engine/image_io.h"
#include "tests/support/temp_dir.h"

namespace gos {
namespace {

constexpr int kPx = 96;
constexpr uint32_t kHandle = 7, kDoor = 8, kDistractor = 9;

// A frame with part ids: the oven's handle (a 12 x 6 px bar) and door (20 x 16 px) near the
// top left, a distractor at the bottom right, the rest background (0).
RgbdFrame FrameWithParts() {
  RgbdFrame frame;
  frame.width = frame.height = kPx;
  frame.part_id.assign(kPx * kPx, 0);
  const auto fill = [&](int x0, int y0, int x1, int y1, uint32_t id) {
    for (int y = y0; y < y1; ++y) {
      for (int x = x0; x < x1; ++x) frame.part_id[y * kPx + x] = id;
    }
  };
  fill(10, 30, 30, 46, kDoor);
  fill(14, 24, 26, 30, kHandle);
  fill(70, 70, 90, 90, kDistractor);
  return frame;
}

const std::vector<SegmentInfo> kParts = {{kHandle, "oven/handle", "oven", "goal"},
                                         {kDoor, "oven/door", "oven", "goal"},
                                         {kDistractor, "jar/lid", "jar", "distractor"}};
const std::vector<std::string> kGoal = {"oven/door", "oven/handle"};

TEST(RelevanceTest, TheMapIsTheUpsampledSevenBySevenGrid) {
  const RgbdFrame frame = FrameWithParts();
  const std::vector<float> coarse = CoarseGoalRelevance(frame, kParts, kGoal);
  ASSERT_EQ(coarse.size(), static_cast<size_t>(kClipPatchGrid * kClipPatchGrid));
  EXPECT_FLOAT_EQ(*std::max_element(coarse.begin(), coarse.end()), 1.0f);
  const std::vector<float> map = GoalRelevanceMap(frame, kParts, kGoal);
  ASSERT_EQ(map.size(), static_cast<size_t>(kPx * kPx));
  EXPECT_EQ(map, UpsampleRelevance(coarse, kClipPatchGrid, kPx, kPx));
  // As coarse as the grid: moving the handle by a pixel inside its cells changes the map by
  // far less than the map's range (a pixel-accurate mask would flip pixels from 0 to 1).
  RgbdFrame moved = frame;
  for (int x = 14; x < 26; ++x) moved.part_id[24 * kPx + x] = 0;
  for (int x = 14; x < 26; ++x) moved.part_id[30 * kPx + x] = kHandle;
  const std::vector<float> moved_map = GoalRelevanceMap(moved, kParts, kGoal);
  float largest_change = 0;
  for (size_t i = 0; i < map.size(); ++i) {
    largest_change = std::max(largest_change, std::abs(map[i] - moved_map[i]));
  }
  EXPECT_LT(largest_change, 0.2f);
}

TEST(RelevanceTest, ItCoversTheGoalPartsAndNothingFarFromThem) {
  const RgbdFrame frame = FrameWithParts();
  const std::vector<float> map = GoalRelevanceMap(frame, kParts, kGoal);
  double goal_sum = 0;
  int goal_pixels = 0;
  for (int i = 0; i < kPx * kPx; ++i) {
    const uint32_t id = frame.part_id[i];
    if (id == kHandle || id == kDoor) {
      EXPECT_GE(map[i], 0.4f) << "goal pixel " << i % kPx << ", " << i / kPx;
      goal_sum += map[i];
      ++goal_pixels;
    }
    if (id == kDistractor) {
      EXPECT_EQ(map[i], 0.0f) << "distractor pixel " << i;
    }
    EXPECT_GE(map[i], 0.0f);
    EXPECT_LE(map[i], 1.0f);
  }
  EXPECT_GE(goal_sum / goal_pixels, 0.7);
  // Blurred: the cells around the goal get some relevance, unlike a pixel-accurate mask.
  EXPECT_GT(map[40 * kPx + 40], 0.0f);
}

TEST(RelevanceTest, NoGoalPartGivesZerosAndNoPartIdsGiveNoMap) {
  RgbdFrame frame = FrameWithParts();
  const std::vector<float> none = GoalRelevanceMap(frame, kParts, {"fridge/door"});
  ASSERT_EQ(none.size(), static_cast<size_t>(kPx * kPx));
  EXPECT_EQ(*std::max_element(none.begin(), none.end()), 0.0f);
  frame.part_id.clear();
  EXPECT_TRUE(GoalRelevanceMap(frame, kParts, kGoal).empty());
}

// A user's map: the view's size, or a whole multiple averaged down; 8 or 16 bits.
TEST(RelevanceTest, AUsersMapIsReadAtTheViewsSize) {
  gos::testing::TempDir dir;
  PngImage big{8, 4, 1, 8, std::vector<uint16_t>(32, 0)};
  for (int x = 0; x < 4; ++x) big.samples[x] = 255;  // the top row's left half
  WritePng(dir.path() / "front.png", big);
  // 8 x 4 -> 4 x 2: the top-left 2 x 2 boxes hold two 255s each.
  const std::vector<float> half = ReadRelevanceMap(dir.path() / "front.png", 4, 2);
  EXPECT_EQ(half, (std::vector<float>{0.5f, 0.5f, 0, 0, 0, 0, 0, 0}));
  const std::vector<float> same = ReadRelevanceMap(dir.path() / "front.png", 8, 4);
  EXPECT_EQ(same[0], 1.0f);
  EXPECT_EQ(same[4], 0.0f);
  PngImage deep{2, 2, 1, 16, {65535, 0, 0, 32768}};
  WritePng(dir.path() / "deep.png", deep);
  const std::vector<float> sixteen = ReadRelevanceMap(dir.path() / "deep.png", 2, 2);
  EXPECT_FLOAT_EQ(sixteen[0], 1.0f);
  EXPECT_NEAR(sixteen[3], 0.5, 1e-4);

  const auto error_of = [](const std::filesystem::path& path, int w, int h) {
    try {
      ReadRelevanceMap(path, w, h);
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string();
  };
  const std::string missing = (dir.path() / "left.png").string();
  EXPECT_EQ(error_of(missing, 4, 2), missing + ": no relevance map (one grayscale PNG per camera)");
  const std::string front = (dir.path() / "front.png").string();
  EXPECT_EQ(error_of(front, 3, 2),
            front + ": 8x4 px is not the view's 3x2 or a whole multiple of it");
  EXPECT_EQ(error_of(front, 8, 2),
            front + ": 8x4 px is not the view's 8x2 or a whole multiple of it");
  PngImage rgb{2, 2, 3, 8, std::vector<uint16_t>(12, 9)};
  WritePng(dir.path() / "rgb.png", rgb);
  EXPECT_EQ(
      error_of(dir.path() / "rgb.png", 2, 2),
      (dir.path() / "rgb.png").string() + ": a relevance map is one channel (grayscale), not 3");
}

}  // namespace
}  // namespace gos
