#include "policy/segments.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "base/error.h"
#include "engine/renderer.h"
#include "scenes/task_scene.h"

namespace gos {
namespace {

// A synthetic camera looking down +z from the origin (identity pose), square pixels.
Camera SmallCamera(int width, int height) {
  Camera camera;
  camera.name = "test";
  camera.width = width;
  camera.height = height;
  camera.fx = camera.fy = 20.0;
  camera.cx = width / 2.0;
  camera.cy = height / 2.0;
  return camera;
}

RgbdFrame EmptyFrame(int width, int height) {
  RgbdFrame frame;
  frame.width = width;
  frame.height = height;
  const size_t pixels = static_cast<size_t>(width) * height;
  frame.rgb.assign(pixels * 3, 0);
  frame.depth_m.assign(pixels, 0.0f);
  frame.part_id.assign(pixels, 0);
  return frame;
}

void FillRect(RgbdFrame* frame, int u0, int v0, int u1, int v1, uint32_t part_id, float depth_m) {
  for (int v = v0; v < v1; ++v) {
    for (int u = u0; u < u1; ++u) {
      frame->part_id[v * frame->width + u] = part_id;
      frame->depth_m[v * frame->width + u] = depth_m;
    }
  }
}

int CountMask(const Segment& segment) {
  return static_cast<int>(std::count(segment.mask.begin(), segment.mask.end(), 1));
}

TEST(SegmentsTest, SourceNamesRoundTripAndUnknownIsRefused) {
  for (const SegmentSource source :
       {SegmentSource::kParts, SegmentSource::kAuto, SegmentSource::kVlm}) {
    EXPECT_EQ(ParseSegmentSource(SegmentSourceName(source)), source);
  }
  try {
    ParseSegmentSource("sam");
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_STREQ(error.what(), "unknown segment source 'sam' (known: parts, auto, vlm)");
  }
}

// 40x30 frame: part 7 in two separate rectangles (two segments), part 3 in one large
// rectangle, part 9 in a 2x2 speck (below min_area_px = 5, so dropped).
class SegmentsSyntheticTest : public ::testing::Test {
 protected:
  static constexpr int kWidth = 40, kHeight = 30;
  SegmentsSyntheticTest()
      : camera_(SmallCamera(kWidth, kHeight)), frame_(EmptyFrame(kWidth, kHeight)) {
    FillRect(&frame_, 0, 0, 10, 10, 7, 2.0f);    // 100 px, depth 2 m
    FillRect(&frame_, 20, 20, 30, 26, 7, 1.0f);  // 60 px
    FillRect(&frame_, 12, 0, 40, 5, 3, 1.5f);    // 140 px
    FillRect(&frame_, 35, 25, 37, 27, 9, 1.0f);  // 4 px: dropped
    // Part 3's region has a few pixels without depth: they count for the area and the box,
    // not for the centroid.
    frame_.depth_m[0 * kWidth + 39] = 0.0f;
    frame_.depth_m[1 * kWidth + 39] = 0.0f;
    parts_ = {{7, "oven/door", "oven", "goal"}, {9, "cup/body", "cup", "goal"}};
    options_.min_area_px = 5;
  }
  Camera camera_;
  RgbdFrame frame_;
  std::vector<SegmentInfo> parts_;
  SegmentOptions options_;
};

TEST_F(SegmentsSyntheticTest, SplitsRanksNamesAndDropsSmallRegions) {
  const std::vector<Segment> segments = ExtractPartSegments(camera_, frame_, parts_, options_);
  ASSERT_EQ(segments.size(), 3u);
  // Largest first: part 3 (140), part 7's first region (100), part 7's second region (60).
  EXPECT_EQ(segments[0].part_id, 3u);
  EXPECT_EQ(segments[0].name, "part_3");  // not in the list
  EXPECT_EQ(segments[0].area_px, 140);
  EXPECT_EQ(segments[0].bbox_px, (std::array<int, 4>{12, 0, 40, 5}));
  EXPECT_EQ(segments[1].part_id, 7u);
  EXPECT_EQ(segments[1].name, "oven/door");
  EXPECT_EQ(segments[1].area_px, 100);
  EXPECT_EQ(segments[1].bbox_px, (std::array<int, 4>{0, 0, 10, 10}));
  EXPECT_EQ(segments[2].part_id, 7u);
  EXPECT_EQ(segments[2].area_px, 60);
  EXPECT_EQ(segments[2].bbox_px, (std::array<int, 4>{20, 20, 30, 26}));
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(segments[i].id, i);
    ASSERT_EQ(segments[i].mask.size(), static_cast<size_t>(kWidth * kHeight));
    EXPECT_EQ(CountMask(segments[i]), segments[i].area_px);
  }
  EXPECT_EQ(segments[2].mask[22 * kWidth + 25], 1);
  EXPECT_EQ(segments[2].mask[5 * kWidth + 5], 0);
}

TEST_F(SegmentsSyntheticTest, CentroidIsTheMeanOfBackProjectedPixelsWithDepth) {
  const std::vector<Segment> segments = ExtractPartSegments(camera_, frame_, parts_, options_);
  ASSERT_EQ(segments.size(), 3u);
  // Part 7's second region: u in [20, 30), v in [20, 26) at 1 m. Pixel centres (u + 0.5)
  // average to 25 and 23; x = (25 - cx) / fx * z, y = (23 - cy) / fy * z.
  const Eigen::Vector3d expected_W((25.0 - 20.0) / 20.0, (23.0 - 15.0) / 20.0, 1.0);
  EXPECT_LT((segments[2].centroid_W - expected_W).norm(), 1e-9) << segments[2].centroid_W;
  // Part 3's region: 138 of its 140 pixels have depth 1.5 m; the two at u = 39 do not.
  // Mean u centre over the valid pixels: (5 * sum(12.5..39.5) - 2 * 39.5) / 138.
  double sum_u = 0, sum_v = 0;
  for (int v = 0; v < 5; ++v) {
    for (int u = 12; u < 40; ++u) {
      if (u == 39 && v < 2) continue;
      sum_u += u + 0.5, sum_v += v + 0.5;
    }
  }
  const Eigen::Vector3d expected_3_W((sum_u / 138 - 20.0) / 20.0 * 1.5,
                                     (sum_v / 138 - 15.0) / 20.0 * 1.5, 1.5);
  EXPECT_LT((segments[0].centroid_W - expected_3_W).norm(), 1e-9) << segments[0].centroid_W;

  // The centroid is in the world: a posed camera (turned 90 degrees about its z, moved)
  // moves it along.
  Camera posed = camera_;
  posed.X_WorldCamera =
      Eigen::Translation3d(1, 2, 3) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  const std::vector<Segment> posed_segments = ExtractPartSegments(posed, frame_, parts_, options_);
  const Eigen::Vector3d expected_posed_W(1 - expected_W.y(), 2 + expected_W.x(), 3 + 1.0);
  EXPECT_LT((posed_segments[2].centroid_W - expected_posed_W).norm(), 1e-9);
}

TEST_F(SegmentsSyntheticTest, NoDepthGivesNanCentroid) {
  // Depth 0 means no hit; NaN and negative values (real sensors) count as none too.
  std::fill(frame_.depth_m.begin(), frame_.depth_m.end(), 0.0f);
  frame_.depth_m[22 * kWidth + 25] = std::numeric_limits<float>::quiet_NaN();
  frame_.depth_m[22 * kWidth + 26] = -1.0f;
  const std::vector<Segment> segments = ExtractPartSegments(camera_, frame_, parts_, options_);
  ASSERT_EQ(segments.size(), 3u);
  for (const Segment& segment : segments) {
    EXPECT_TRUE(segment.centroid_W.array().isNaN().all()) << segment.centroid_W;
  }
}

// One colour everywhere: a slanted plane (1/z linear in v, as on a floor: z from 2 m to 1.3 m,
// steps of 2-4 cm between rows) with a frontal box at 0.8 m in front of it. The only edge is
// the depth discontinuity; the slanted plane's row steps are not edges.
TEST(SegmentsAutoSyntheticTest, SplitsAtDepthEdgesWithoutColourEdgesAndKeepsSlantedPlanes) {
  constexpr int kWidth = 40, kHeight = 30;
  const Camera camera = SmallCamera(kWidth, kHeight);
  RgbdFrame frame = EmptyFrame(kWidth, kHeight);
  std::fill(frame.rgb.begin(), frame.rgb.end(), 128);
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const bool in_box = u >= 10 && u < 25 && v >= 8 && v < 20;
      frame.depth_m[v * kWidth + u] = in_box ? 0.8f : static_cast<float>(1.0 / (0.5 + 0.01 * v));
    }
  }
  frame.part_id.clear();
  const std::vector<Segment> segments = ExtractAutoSegments(camera, frame);
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_EQ(segments[0].area_px, kWidth * kHeight - 15 * 12);  // the plane
  EXPECT_EQ(segments[1].area_px, 15 * 12);                     // the box, exactly
  EXPECT_EQ(segments[1].bbox_px, (std::array<int, 4>{10, 8, 25, 20}));
  EXPECT_NEAR(segments[1].centroid_W.z(), 0.8, 1e-6);
}

TEST_F(SegmentsSyntheticTest, DiagonalPixelsAreConnectedAndTiesBreakByPartIdThenPosition) {
  RgbdFrame frame = EmptyFrame(kWidth, kHeight);
  // Part 5: two 3x3 blocks touching only at a corner: one 8-connected region of 18 px.
  FillRect(&frame, 0, 0, 3, 3, 5, 1.0f);
  FillRect(&frame, 3, 3, 6, 6, 5, 1.0f);
  // Two more regions of 18 px, both of part 4: at the bottom and at the top right. Equal
  // areas rank by part id, then by the first pixel in raster order.
  FillRect(&frame, 10, 25, 16, 28, 4, 1.0f);
  FillRect(&frame, 30, 0, 36, 3, 4, 1.0f);
  const std::vector<Segment> segments = ExtractPartSegments(camera_, frame, {}, options_);
  ASSERT_EQ(segments.size(), 3u);
  EXPECT_EQ(segments[0].part_id, 4u);
  EXPECT_EQ(segments[0].bbox_px, (std::array<int, 4>{30, 0, 36, 3}));  // first in raster order
  EXPECT_EQ(segments[1].part_id, 4u);
  EXPECT_EQ(segments[1].bbox_px, (std::array<int, 4>{10, 25, 16, 28}));
  EXPECT_EQ(segments[2].part_id, 5u);
  EXPECT_EQ(segments[2].area_px, 18);
  EXPECT_EQ(segments[2].bbox_px, (std::array<int, 4>{0, 0, 6, 6}));
}

TEST_F(SegmentsSyntheticTest, MaxSegmentsKeepsTheLargestAndDefaultMinAreaIsFourPixels) {
  options_.max_segments = 2;
  std::vector<Segment> segments = ExtractPartSegments(camera_, frame_, parts_, options_);
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_EQ(segments[0].area_px, 140);
  EXPECT_EQ(segments[1].area_px, 100);
  // 0.05% of 1200 px is under 4: the default minimum is 4, which keeps the 2x2 speck.
  segments = ExtractPartSegments(camera_, frame_, parts_, SegmentOptions{});
  ASSERT_EQ(segments.size(), 4u);
  EXPECT_EQ(segments[3].name, "cup/body");
  EXPECT_EQ(segments[3].area_px, 4);
}

TEST_F(SegmentsSyntheticTest, FilterGoalSegmentsKeepsNamedOnesAndRenumbers) {
  const std::vector<Segment> segments = ExtractPartSegments(camera_, frame_, parts_, options_);
  const std::vector<Segment> goal = FilterGoalSegments(segments, {"oven/door", "oven/handle"});
  ASSERT_EQ(goal.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(goal[i].id, i);
    EXPECT_EQ(goal[i].name, "oven/door");
    EXPECT_EQ(goal[i].mask, segments[i + 1].mask);
  }
  EXPECT_TRUE(FilterGoalSegments(segments, {}).empty());
}

TEST_F(SegmentsSyntheticTest, ExtractSegmentsDispatchesPerView) {
  RgbdFrame other = EmptyFrame(kWidth, kHeight);
  FillRect(&other, 0, 0, 8, 8, 9, 1.0f);
  const std::vector<Camera> cameras = {camera_, camera_};
  const std::vector<RgbdFrame> frames = {frame_, other};
  const auto parts =
      ExtractSegments(SegmentSource::kParts, cameras, frames, parts_, {"cup/body"}, options_);
  ASSERT_EQ(parts.size(), 2u);
  EXPECT_EQ(parts[0].size(), 3u);
  ASSERT_EQ(parts[1].size(), 1u);
  EXPECT_EQ(parts[1][0].name, "cup/body");
  const auto vlm =
      ExtractSegments(SegmentSource::kVlm, cameras, frames, parts_, {"cup/body"}, options_);
  ASSERT_EQ(vlm.size(), 2u);
  EXPECT_TRUE(vlm[0].empty());  // the 4 px cup speck is below min_area 5
  ASSERT_EQ(vlm[1].size(), 1u);
  EXPECT_EQ(vlm[1][0].id, 0);
  // vlm filters before it limits: a goal segment ranked below max_segments is still found.
  SegmentOptions one = options_;
  one.max_segments = 1;
  const auto vlm_one =
      ExtractSegments(SegmentSource::kVlm, {camera_}, {frame_}, parts_, {"oven/door"}, one);
  ASSERT_EQ(vlm_one[0].size(), 1u);
  EXPECT_EQ(vlm_one[0][0].name, "oven/door");
  EXPECT_EQ(vlm_one[0][0].area_px, 100);
  const auto automatic =
      ExtractSegments(SegmentSource::kAuto, cameras, frames, parts_, {}, options_);
  EXPECT_EQ(automatic.size(), 2u);
}

// Expects InputError with exactly `message`.
template <typename Call>
void ExpectInputError(Call call, const std::string& message) {
  try {
    call();
    ADD_FAILURE() << "expected InputError: " << message;
  } catch (const InputError& error) {
    EXPECT_EQ(error.what(), message);
  }
}

TEST_F(SegmentsSyntheticTest, BadFramesAreRefusedWithAClearMessage) {
  ExpectInputError([&] { ExtractPartSegments(camera_, RgbdFrame{}, parts_); },
                   "camera 'test': empty frame (0x0)");
  ExpectInputError([&] { ExtractAutoSegments(SmallCamera(20, 30), frame_); },
                   "camera 'test': frame is 40x30 but the camera is 20x30");
  RgbdFrame short_depth = frame_;
  short_depth.depth_m.resize(10);
  ExpectInputError([&] { ExtractPartSegments(camera_, short_depth, parts_); },
                   "camera 'test': depth has 10 values (expected 1200 for 40x30)");
  RgbdFrame no_ids = frame_;
  no_ids.part_id.clear();
  ExpectInputError([&] { ExtractPartSegments(camera_, no_ids, parts_); },
                   "camera 'test': part_id has 0 values (expected 1200 for 40x30)");
  EXPECT_NO_THROW(ExtractAutoSegments(camera_, no_ids));  // auto never reads part ids
  RgbdFrame no_rgb = frame_;
  no_rgb.rgb.clear();
  ExpectInputError([&] { ExtractAutoSegments(camera_, no_rgb); },
                   "camera 'test': rgb has 0 values (expected 3600 for 40x30)");
  ExpectInputError(
      [&] {
        ExtractSegments(SegmentSource::kParts, {camera_, camera_}, {frame_}, parts_, {});
      },
      "segments: 2 cameras but 1 frames");
  SegmentOptions none;
  none.max_segments = 0;
  ExpectInputError([&] { ExtractPartSegments(camera_, frame_, parts_, none); },
                   "segment options: max_segments must be at least 1 (got 0)");
}

// ---------------------------------------------------------------------------------------------
// A rendered task scene: open_oven, canonical, seed 0, at 128 px. The front camera looks at
// the oven's back (the door faces the robot), so the goal parts are checked in the overhead
// view, which sees the handle and the door.

class SegmentsRenderedTest : public ::testing::Test {
 protected:
  static constexpr int kSizePx = 128;
  struct View {
    Camera camera;
    RgbdFrame frame;
  };
  struct Scene {
    View front, overhead;
    std::vector<SegmentInfo> parts;
    std::vector<std::string> goal_part_names;
  };

  static void SetUpTestSuite() {
    SceneOptions options;
    options.camera_size_px = kSizePx;
    const TaskScene task_scene = MakeTaskScene("open_oven", Variant::kCanonical, 0, options);
    const auto renderer = Renderer::Create(task_scene.scene->render_model());
    RenderPose pose;
    task_scene.scene->CalcRenderPose(&pose);
    const std::vector<Camera> cameras = task_scene.scene->Cameras();
    ASSERT_EQ(cameras[0].name, "front");
    ASSERT_EQ(cameras[4].name, "overhead");
    std::vector<RgbdFrame> frames;
    renderer->Render(pose, {cameras[0], cameras[4]}, &frames);
    scene_ = new Scene{{cameras[0], frames[0]}, {cameras[4], frames[1]}, {}, {}};
    for (const RenderPart& part : task_scene.scene->render_model()->parts) {
      scene_->parts.push_back({part.id, part.name, part.object, part.role});
    }
    scene_->goal_part_names = task_scene.task->GoalPartNames();
  }
  static void TearDownTestSuite() {
    delete scene_;
    scene_ = nullptr;
  }

  static Scene* scene_;
};

SegmentsRenderedTest::Scene* SegmentsRenderedTest::scene_ = nullptr;

// Index of the segment holding each pixel, -1 where none does; segments must not overlap.
std::vector<int> SegmentOfPixel(const std::vector<Segment>& segments, size_t pixels) {
  std::vector<int> owner(pixels, -1);
  for (const Segment& segment : segments) {
    for (size_t pixel = 0; pixel < pixels; ++pixel) {
      if (!segment.mask[pixel]) continue;
      EXPECT_EQ(owner[pixel], -1) << "segments overlap at pixel " << pixel;
      owner[pixel] = segment.id;
    }
  }
  return owner;
}

double CoveredFraction(const std::vector<int>& owner) {
  const auto covered = std::count_if(owner.begin(), owner.end(), [](int id) { return id >= 0; });
  return static_cast<double>(covered) / owner.size();
}

TEST_F(SegmentsRenderedTest, GoalPartsOfTheOvenAreNamedPartSegments) {
  const View& view = scene_->overhead;
  const std::vector<Segment> segments = ExtractPartSegments(view.camera, view.frame, scene_->parts);
  EXPECT_LE(segments.size(), 20u);
  EXPECT_GE(segments.size(), 15u);  // table, floor, oven parts and knobs, arm links, apple
  std::set<std::string> names;
  for (const Segment& segment : segments) {
    names.insert(segment.name);
    EXPECT_EQ(segment.name.rfind("part_", 0), std::string::npos) << segment.name;
    EXPECT_GE(segment.area_px, 5);  // 0.03% of 128 x 128, rounded up
    EXPECT_FALSE(segment.centroid_W.array().isNaN().any()) << segment.name;
  }
  for (size_t i = 1; i < segments.size(); ++i) {
    EXPECT_GE(segments[i - 1].area_px, segments[i].area_px);
  }
  EXPECT_TRUE(names.count("oven/handle")) << "oven/handle is not among the part segments";
  EXPECT_TRUE(names.count("oven/door")) << "oven/door is not among the part segments";
  EXPECT_TRUE(names.count("table/top"));

  // vlm: only the goal parts, renumbered.
  const auto vlm = ExtractSegments(SegmentSource::kVlm, {view.camera}, {view.frame}, scene_->parts,
                                   scene_->goal_part_names);
  ASSERT_EQ(vlm.size(), 1u);
  ASSERT_GE(vlm[0].size(), 2u);
  std::set<std::string> vlm_names;
  for (size_t i = 0; i < vlm[0].size(); ++i) {
    EXPECT_EQ(vlm[0][i].id, static_cast<int>(i));
    vlm_names.insert(vlm[0][i].name);
  }
  EXPECT_EQ(vlm_names, (std::set<std::string>{"oven/door", "oven/handle"}));

  // The handle sticks out of the door towards the robot: its centroid lies within a few cm of
  // the door's and, seen from above, both are near the table top height (0.75 m) plus the
  // oven's height (under 0.5 m).
  Eigen::Vector3d handle_W = Eigen::Vector3d::Zero(), door_W = Eigen::Vector3d::Zero();
  for (const Segment& segment : vlm[0]) {
    if (segment.name == "oven/handle" && handle_W.isZero()) handle_W = segment.centroid_W;
    if (segment.name == "oven/door" && door_W.isZero()) door_W = segment.centroid_W;
  }
  EXPECT_LT((handle_W - door_W).norm(), 0.3) << handle_W.transpose() << " / " << door_W.transpose();
  EXPECT_GT(handle_W.z(), 0.75);
  EXPECT_LT(handle_W.z(), 1.25);
}

TEST_F(SegmentsRenderedTest, AutoSegmentsCoverTheImage) {
  const View& view = scene_->front;
  const size_t pixels = static_cast<size_t>(kSizePx) * kSizePx;
  SegmentOptions all;
  all.max_segments = 100000;
  const std::vector<Segment> every = ExtractAutoSegments(view.camera, view.frame, all);
  const std::vector<Segment> top20 = ExtractAutoSegments(view.camera, view.frame);
  // Every region of the minimum area or more is a segment, so with no limit only slivers
  // that touch nothing on the same surface are left out (measured: 99.9% covered). The 20
  // largest should still hold most of the image: the room, the table, the oven's faces, the
  // arm's links (measured: 98%).
  EXPECT_GE(CoveredFraction(SegmentOfPixel(every, pixels)), 0.95);
  EXPECT_GE(CoveredFraction(SegmentOfPixel(top20, pixels)), 0.80);
  ASSERT_EQ(top20.size(), 20u);
  EXPECT_GT(every.size(), 20u);
  for (size_t i = 0; i < top20.size(); ++i) {
    EXPECT_EQ(top20[i].id, static_cast<int>(i));
    EXPECT_EQ(top20[i].part_id, 0u);
    EXPECT_EQ(top20[i].name, "");
    EXPECT_EQ(CountMask(top20[i]), top20[i].area_px);
    EXPECT_EQ(top20[i].mask, every[i].mask);  // the limit keeps the largest
    if (i > 0) {
      EXPECT_GE(top20[i - 1].area_px, top20[i].area_px);
    }
  }
}

TEST_F(SegmentsRenderedTest, AutoSegmentsFollowDepthEdges) {
  const View& view = scene_->front;
  const size_t pixels = static_cast<size_t>(kSizePx) * kSizePx;
  SegmentOptions all;
  all.max_segments = 100000;
  const std::vector<int> owner =
      SegmentOfPixel(ExtractAutoSegments(view.camera, view.frame, all), pixels);
  // Occlusion boundaries: 4-neighbours more than 5 cm apart in depth on different parts (the
  // test reads the renderer's part ids as ground truth; the algorithm does not). Same-part
  // pairs are left out on purpose: the floor and the table top, seen at a grazing angle, step
  // 2-8 cm between rows on one smooth surface, and should stay one segment. Measured: 98% of
  // the ~750 boundary pairs separated; required: 90%.
  // Control: 4-neighbours on one part within 5 mm of each other (one smooth surface) mostly
  // share a segment; measured 2.4% split, allowed 10% (segments are not single pixels).
  const std::vector<float>& depth_m = view.frame.depth_m;
  const std::vector<uint32_t>& part_id = view.frame.part_id;
  int boundary_pairs = 0, boundary_separated = 0, smooth_pairs = 0, smooth_split = 0;
  for (int v = 0; v < kSizePx; ++v) {
    for (int u = 0; u < kSizePx; ++u) {
      const int a = v * kSizePx + u;
      for (const int b : {u + 1 < kSizePx ? a + 1 : -1, v + 1 < kSizePx ? a + kSizePx : -1}) {
        if (b < 0 || depth_m[a] <= 0 || depth_m[b] <= 0) continue;
        const float step_m = std::abs(depth_m[a] - depth_m[b]);
        if (step_m > 0.05f && part_id[a] != part_id[b]) {
          ++boundary_pairs;
          if (owner[a] < 0 || owner[b] < 0 || owner[a] != owner[b]) ++boundary_separated;
        } else if (step_m < 0.005f && part_id[a] == part_id[b]) {
          ++smooth_pairs;
          if (owner[a] != owner[b]) ++smooth_split;
        }
      }
    }
  }
  ASSERT_GT(boundary_pairs, 300);
  ASSERT_GT(smooth_pairs, 5000);
  EXPECT_GE(boundary_separated, 0.90 * boundary_pairs)
      << boundary_separated << " of " << boundary_pairs << " boundary pairs separated";
  EXPECT_LE(smooth_split, 0.10 * smooth_pairs)
      << smooth_split << " of " << smooth_pairs << " smooth pairs split";
}

TEST_F(SegmentsRenderedTest, AutoSegmentsNeverReadPartIdsAndAreDeterministic) {
  const View& view = scene_->front;
  const std::vector<Segment> segments = ExtractAutoSegments(view.camera, view.frame);
  RgbdFrame without_ids = view.frame;
  without_ids.part_id.clear();
  const std::vector<Segment> again = ExtractAutoSegments(view.camera, without_ids);
  ASSERT_EQ(again.size(), segments.size());
  for (size_t i = 0; i < segments.size(); ++i) {
    EXPECT_EQ(again[i].mask, segments[i].mask);
    EXPECT_EQ(again[i].bbox_px, segments[i].bbox_px);
    EXPECT_EQ(again[i].centroid_W, segments[i].centroid_W);
  }
}

}  // namespace
}  // namespace gos
