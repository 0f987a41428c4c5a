// The coarse-to-fine second pass's windows (policy/fine_pass.h): where the window lies, that
// its camera sees every world point at the same image content as the full view, and that its
// segments are found again inside it.
#include "policy/fine_pass.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "base/error.h"
#include "policy/backproject.h"

namespace gos {
namespace {

// 192 px, looking down +z from the origin (identity pose).
Camera FullCamera() {
  Camera camera;
  camera.name = "front";
  camera.width = camera.height = 192;
  camera.fx = camera.fy = 160.0;
  camera.cx = camera.cy = 96.0;
  return camera;
}

// A frame whose RGB encodes the pixel (r = u, g = v), depth 1 m, with two rectangular parts.
RgbdFrame CodedFrame() {
  RgbdFrame frame;
  frame.width = frame.height = 192;
  const size_t pixels = 192 * 192;
  frame.rgb.resize(pixels * 3);
  frame.depth_m.assign(pixels, 1.0f);
  frame.part_id.assign(pixels, 1);  // part 1: the background wall
  for (int v = 0; v < 192; ++v) {
    for (int u = 0; u < 192; ++u) {
      const size_t i = static_cast<size_t>(v) * 192 + u;
      frame.rgb[i * 3] = static_cast<uint8_t>(u);
      frame.rgb[i * 3 + 1] = static_cast<uint8_t>(v);
      frame.rgb[i * 3 + 2] = 7;
      if (u >= 120 && u < 132 && v >= 100 && v < 106) frame.part_id[i] = 2;  // a small handle
    }
  }
  return frame;
}

// World point seen at full-resolution pixel centre (u, v) at 1 m.
Eigen::Vector3d PointAt(const Camera& camera, double u, double v) {
  return BackProjectPixel(camera, u, v, 1.0);
}

ViewSegmenter PartsSegmenter() {
  ViewSegmenter segmenter;
  segmenter.source = SegmentSource::kParts;
  segmenter.parts = {{1, "room/wall", "room", "static"}, {2, "oven/handle", "oven", "goal"}};
  return segmenter;
}

TEST(FinePassTest, WindowIsCentredOnTheProjectionAndStaysInsideTheImage) {
  const Camera camera = FullCamera();
  EXPECT_EQ(FineWindow(camera, 2, PointAt(camera, 100, 80)),
            (std::array<int, 4>{52, 32, 148, 128}));
  EXPECT_EQ(FineWindow(camera, 2, PointAt(camera, 100.5, 80.5)),  // 52.5 rounds away from 0
            (std::array<int, 4>{53, 33, 149, 129}));
  // Near the border the window moves inside rather than reading outside the image.
  EXPECT_EQ(FineWindow(camera, 2, PointAt(camera, 5.5, 190.5)),
            (std::array<int, 4>{0, 96, 96, 192}));
  // Zoom 4: a quarter as wide.
  EXPECT_EQ(FineWindow(camera, 4, PointAt(camera, 96, 96)), (std::array<int, 4>{72, 72, 120, 120}));
  // Behind the camera: the image's centre; far outside: clamped, no overflow.
  EXPECT_EQ(FineWindow(camera, 2, Eigen::Vector3d(0, 0, -1)),
            (std::array<int, 4>{48, 48, 144, 144}));
  EXPECT_EQ(FineWindow(camera, 2, Eigen::Vector3d(1e12, -1e12, 1e-3)),
            (std::array<int, 4>{96, 0, 192, 96}));
  EXPECT_THROW(FineWindow(camera, 5, Eigen::Vector3d(0, 0, 1)), InputError);
  Camera wide = camera;
  wide.width = 256;
  EXPECT_THROW(FineWindow(wide, 2, Eigen::Vector3d(0, 0, 1)), InputError);
}

TEST(FinePassTest, TheWindowsCameraSeesEveryPointAtTheSameContent) {
  const Camera camera = FullCamera();
  const RgbdFrame frame = CodedFrame();
  const Eigen::Vector3d center_W = PointAt(camera, 110.5, 90.5);
  // 96 px window, shrunk to 48 px: each fine pixel is the mean of a 2 x 2 block.
  const PolicyView view = MakeFineView(camera, frame, center_W, 2, 48, PartsSegmenter());
  ASSERT_EQ(view.frame.width, 48);
  ASSERT_EQ(view.camera.width, 48);
  EXPECT_TRUE(view.frame.part_id.empty());  // dropped, as in a training sample
  EXPECT_EQ(view.camera.fx, camera.fx / 2);
  for (const auto& [u, v] :
       {std::pair{70.5, 50.5}, std::pair{110.5, 90.5}, std::pair{150.5, 130.5}}) {
    const Eigen::Vector3d p_W = PointAt(camera, u, v);
    double x = 0, y = 0;
    ASSERT_TRUE(ProjectToHeatmap(view.camera, view.camera.width, p_W, &x, &y));
    const int col = static_cast<int>(x), row = static_cast<int>(y);
    ASSERT_GE(col, 0);
    ASSERT_LT(col, 48);
    const size_t i = static_cast<size_t>(row) * 48 + col;
    // The block mean of the coded colours is within a pixel of (u, v).
    EXPECT_NEAR(view.frame.rgb[i * 3], u, 1.0) << u << ", " << v;
    EXPECT_NEAR(view.frame.rgb[i * 3 + 1], v, 1.0) << u << ", " << v;
  }
  // The window [63, 43, 159, 139) holds the handle (120-132 x 100-106, so 57-69 x 57-63 in
  // it): found again there, its box in the shrunk window's pixels ("any pixel of the block").
  const auto handle = std::find_if(view.segments.begin(), view.segments.end(),
                                   [](const Segment& s) { return s.name == "oven/handle"; });
  ASSERT_NE(handle, view.segments.end());
  EXPECT_EQ(handle->bbox_px, (std::array<int, 4>{28, 28, 35, 32}));
  EXPECT_NEAR(handle->centroid_W.z(), 1.0, 1e-6);
}

TEST(FinePassTest, BadWindowsAreOneLineErrors) {
  const Camera camera = FullCamera();
  const RgbdFrame frame = CodedFrame();
  // 96 px windows cannot be shrunk to 40 px.
  EXPECT_THROW(MakeFineView(camera, frame, Eigen::Vector3d(0, 0, 1), 2, 40, PartsSegmenter()),
               InputError);
  RgbdFrame no_parts = frame;
  no_parts.part_id.clear();
  EXPECT_THROW(MakeFineView(camera, no_parts, Eigen::Vector3d(0, 0, 1), 2, 48, PartsSegmenter()),
               InputError);
  // Without segments (the grid variants) part ids are not needed.
  EXPECT_NO_THROW(MakeFineView(camera, no_parts, Eigen::Vector3d(0, 0, 1), 2, 48, {}));
  RgbdFrame small = frame;
  small.width = 96;
  EXPECT_THROW(MakeFineView(camera, small, Eigen::Vector3d(0, 0, 1), 2, 48, {}), InputError);
}

TEST(FinePassTest, CameraSizesThatGiveNoWindowOfTheNetworksSizeAreRefused) {
  EXPECT_NO_THROW(CheckFinePassCameraSize(192, 2, 96));
  EXPECT_NO_THROW(CheckFinePassCameraSize(384, 2, 96));  // 192 px windows, shrunk 2x
  EXPECT_THROW(CheckFinePassCameraSize(96, 2, 96), InputError);
  EXPECT_THROW(CheckFinePassCameraSize(200, 2, 96), InputError);
  try {
    CheckFinePassCameraSize(128, 2, 96);
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("render at 192 px"), std::string::npos)
        << error.what();
  }
}

TEST(FinePassTest, JitterIsDeterministicBoundedAndOfTheRequestedSpread) {
  EXPECT_EQ(FineWindowJitter(3, 0.04), FineWindowJitter(3, 0.04));
  EXPECT_NE(FineWindowJitter(3, 0.04), FineWindowJitter(4, 0.04));
  EXPECT_EQ(FineWindowJitter(3, 0), Eigen::Vector3d::Zero());
  double sum_squares = 0;
  const int draws = 3000;
  for (int i = 0; i < draws; ++i) {
    const Eigen::Vector3d offset = FineWindowJitter(static_cast<uint64_t>(i), 0.04);
    EXPECT_LE(offset.cwiseAbs().maxCoeff(), 0.12 + 1e-12);
    sum_squares += offset.squaredNorm();
  }
  EXPECT_NEAR(std::sqrt(sum_squares / (3 * draws)), 0.04, 0.003);
}

}  // namespace
}  // namespace gos
