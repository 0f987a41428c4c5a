#include "policy/backproject.h"

#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "scenes/camera_rig.h"

namespace gos {
namespace {

std::vector<Camera> TestRig(int size_px) {
  Eigen::Isometry3d X_WorldHand = Eigen::Isometry3d::Identity();
  X_WorldHand.translation() = Eigen::Vector3d(0.3, 0.0, 1.3);
  X_WorldHand.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return MakeCameraRig(size_px, X_WorldHand);
}

// A heatmap [size * size] with a Gaussian peak (sigma in cells) at heatmap coordinates (x, y).
std::vector<float> PeakedHeatmap(int size, double x, double y, double sigma) {
  std::vector<float> heatmap(size * size);
  double total = 0;
  for (int row = 0; row < size; ++row) {
    for (int col = 0; col < size; ++col) {
      const double dx = col + 0.5 - x, dy = row + 0.5 - y;
      heatmap[row * size + col] =
          static_cast<float>(std::exp(-(dx * dx + dy * dy) / (2 * sigma * sigma)));
      total += heatmap[row * size + col];
    }
  }
  for (float& value : heatmap) value = static_cast<float>(value / total);
  return heatmap;
}

TEST(BackProjectTest, ProjectionAgreesWithTheEnginesBackProjection) {
  const Camera camera = TestRig(96)[0];
  const Eigen::Vector3d p_W = BackProjectPixel(camera, 30.5, 61.5, 1.2);
  double x = 0, y = 0;
  ASSERT_TRUE(ProjectToHeatmap(camera, 48, p_W, &x, &y));
  EXPECT_NEAR(x, 30.5 / 2, 1e-9);
  EXPECT_NEAR(y, 61.5 / 2, 1e-9);
  // Behind the camera.
  const Eigen::Vector3d behind_W = camera.X_WorldCamera * Eigen::Vector3d(0, 0, -1);
  EXPECT_FALSE(ProjectToHeatmap(camera, 48, behind_W, &x, &y));
}

TEST(BackProjectTest, SampleIsBilinearBetweenCellCentresAndZeroOutside) {
  std::vector<float> heatmap = {0, 1, 2, 3};  // 2 x 2
  EXPECT_NEAR(SampleHeatmap(heatmap, 2, 0.5, 0.5), 0.0, 1e-12);
  EXPECT_NEAR(SampleHeatmap(heatmap, 2, 1.5, 1.5), 3.0, 1e-12);
  EXPECT_NEAR(SampleHeatmap(heatmap, 2, 1.0, 1.0), 1.5, 1e-12);
  EXPECT_EQ(SampleHeatmap(heatmap, 2, 0.2, 1.0), 0.0);
  EXPECT_EQ(SampleHeatmap(heatmap, 2, 1.0, 1.9), 0.0);
}

TEST(BackProjectTest, PeakedHeatmapsReturnTheirPointWithinOneGridCell) {
  const std::vector<Camera> rig = TestRig(96);
  const std::vector<Camera> cameras(rig.begin(), rig.begin() + 5);  // the wrist excluded
  const WorkspaceBox box;
  const int size = 48, grid = 32;
  const Eigen::Vector3d cell = (box.max_W - box.min_W) / grid;
  for (const Eigen::Vector3d& p_W :
       {Eigen::Vector3d(0.31, -0.12, 0.97), Eigen::Vector3d(0.05, 0.3, 0.80),
        Eigen::Vector3d(0.6, -0.4, 1.3)}) {
    std::vector<std::vector<float>> heatmaps;
    for (const Camera& camera : cameras) {
      double x = 0, y = 0;
      ASSERT_TRUE(ProjectToHeatmap(camera, size, p_W, &x, &y));
      heatmaps.push_back(PeakedHeatmap(size, x, y, 1.0));
    }
    const BackProjection result = BackProjectHeatmaps(cameras, heatmaps, size, box, grid);
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_LE(std::abs(result.target_W[axis] - p_W[axis]), cell[axis])
          << "axis " << axis << " point " << p_W.transpose() << " got "
          << result.target_W.transpose();
    }
    EXPECT_GT(result.score, 0);
  }
}

TEST(BackProjectTest, RefinementRecoversAKnownTargetWithin5mmFromLabelShapedHeatmaps) {
  // Heatmaps shaped like the training label (sigma 1.5 cells) at each view's projection: the
  // grid alone is off by up to a cell (2.8 x 3.4 x 2.5 cm), the refinement within 5 mm.
  const std::vector<Camera> rig = TestRig(96);
  const std::vector<Camera> cameras(rig.begin(), rig.begin() + 5);
  const WorkspaceBox box;
  const int size = 48, grid = 32;
  for (const Eigen::Vector3d& p_W :
       {Eigen::Vector3d(0.313, -0.127, 0.971), Eigen::Vector3d(0.052, 0.301, 0.803),
        Eigen::Vector3d(0.604, -0.397, 1.288), Eigen::Vector3d(0.25, 0.02, 1.1)}) {
    std::vector<std::vector<float>> heatmaps;
    for (const Camera& camera : cameras) {
      double x = 0, y = 0;
      ASSERT_TRUE(ProjectToHeatmap(camera, size, p_W, &x, &y));
      heatmaps.push_back(PeakedHeatmap(size, x, y, 1.5));
    }
    const BackProjection coarse = BackProjectHeatmaps(cameras, heatmaps, size, box, grid);
    const BackProjection fine = RefineBackProjection(cameras, heatmaps, size, box, grid, coarse);
    EXPECT_LT((fine.target_W - p_W).norm(), 0.005)
        << "point " << p_W.transpose() << " coarse " << coarse.target_W.transpose() << " fine "
        << fine.target_W.transpose();
    EXPECT_LE((fine.target_W - p_W).norm(), (coarse.target_W - p_W).norm() + 1e-9);
  }
}

TEST(BackProjectTest, BicubicSampleInterpolatesAndIsZeroOutside) {
  std::vector<float> heatmap(16);
  for (int i = 0; i < 16; ++i) heatmap[i] = static_cast<float>(i % 4 + 4 * (i / 4));  // linear
  // Catmull-Rom reproduces a linear ramp exactly away from the border.
  EXPECT_NEAR(SampleHeatmapBicubic(heatmap, 4, 2.0, 2.0), 7.5, 1e-9);
  EXPECT_NEAR(SampleHeatmapBicubic(heatmap, 4, 1.5, 2.5), 9.0, 1e-9);
  EXPECT_EQ(SampleHeatmapBicubic(heatmap, 4, 0.2, 2.0), 0.0);
}

TEST(BackProjectTest, ArgmaxPixelIsTheHighestCellsCentre) {
  const Camera camera = TestRig(96)[0];
  std::vector<float> heatmap(48 * 48, 0.0f);
  heatmap[10 * 48 + 7] = 1.0f;
  const std::array<double, 2> pixel = HeatmapArgmaxPixel(heatmap, 48, camera);
  EXPECT_DOUBLE_EQ(pixel[0], 15.0);  // (7 + 0.5) * 2
  EXPECT_DOUBLE_EQ(pixel[1], 21.0);
}

}  // namespace
}  // namespace gos
