// OrientedBox (scenes/task.h): the separating-axis overlap test with a gap, containment,
// segment crossing and the world-aligned bounds, against boxes whose answers are known.
#include <cmath>

#include <gtest/gtest.h>

#include "scenes/task.h"

namespace gos {
namespace {

constexpr double kPi = 3.14159265358979323846;

OrientedBox Box(const Eigen::Vector3d& centre, const Eigen::Vector3d& half, double yaw = 0) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = centre;
  return OrientedBox(X, half);
}

TEST(OrientedBoxTest, FromWorldBoxIsTheSameBox) {
  const WorldBox world{Eigen::Vector3d(0.1, -0.2, 0.75), Eigen::Vector3d(0.3, 0.2, 0.95)};
  const OrientedBox box(world);
  EXPECT_TRUE(box.X_WorldBox.translation().isApprox(Eigen::Vector3d(0.2, 0.0, 0.85)));
  EXPECT_TRUE(box.half_extent.isApprox(Eigen::Vector3d(0.1, 0.2, 0.1)));
  EXPECT_TRUE(box.Bounds().min_W.isApprox(world.min_W));
  EXPECT_TRUE(box.Bounds().max_W.isApprox(world.max_W));
}

TEST(OrientedBoxTest, InFrameTurnsWithTheFrame) {
  Eigen::Isometry3d X_WorldFrame = Eigen::Isometry3d::Identity();
  X_WorldFrame.linear() = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_WorldFrame.translation() = Eigen::Vector3d(1, 0, 0);
  // 0.4 long along the frame's x, i.e. along the world's y.
  const OrientedBox box = OrientedBox::InFrame(X_WorldFrame, Eigen::Vector3d(0, -0.1, 0),
                                               Eigen::Vector3d(0.4, 0.1, 0.2));
  const WorldBox bounds = box.Bounds();
  EXPECT_NEAR(bounds.min_W.x(), 0.9, 1e-9);
  EXPECT_NEAR(bounds.max_W.x(), 1.1, 1e-9);
  EXPECT_NEAR(bounds.min_W.y(), 0.0, 1e-9);
  EXPECT_NEAR(bounds.max_W.y(), 0.4, 1e-9);
  EXPECT_TRUE(box.Contains(Eigen::Vector3d(1.05, 0.35, 0.1)));
  EXPECT_FALSE(box.Contains(Eigen::Vector3d(1.15, 0.2, 0.1)));
}

TEST(OrientedBoxTest, TurnedBoxesApartWhereTheirBoundsOverlap) {
  // Two thin boards turned 45 deg, side by side along their normal: their world-aligned
  // bounds overlap widely, the boards themselves are 0.1 m apart.
  const Eigen::Vector3d half(0.02, 0.3, 0.1);
  const Eigen::Vector3d normal(std::cos(kPi / 4), std::sin(kPi / 4), 0);
  const OrientedBox a = Box(Eigen::Vector3d::Zero(), half, kPi / 4);
  const OrientedBox b = Box(0.14 * normal, half, kPi / 4);
  const WorldBox ba = a.Bounds(), bb = b.Bounds();
  EXPECT_LT(bb.min_W.x(), ba.max_W.x());  // the bounds overlap
  EXPECT_FALSE(a.Overlaps(b));
  EXPECT_FALSE(b.Overlaps(a));
  EXPECT_FALSE(a.Overlaps(b, 0.09));  // the gap between them is 0.10
  EXPECT_TRUE(a.Overlaps(b, 0.11));
  EXPECT_TRUE(a.Overlaps(Box(0.03 * normal, half, kPi / 4)));
}

TEST(OrientedBoxTest, EdgeToEdgeNeedsTheCrossAxes) {
  // A box turned 45 deg about x over one turned 45 deg about z: only an edge-edge axis
  // separates them when they nearly touch corner to corner.
  Eigen::Isometry3d X_a = Eigen::Isometry3d::Identity();
  X_a.linear() = Eigen::AngleAxisd(kPi / 4, Eigen::Vector3d::UnitX()).toRotationMatrix();
  Eigen::Isometry3d X_b = Eigen::Isometry3d::Identity();
  X_b.linear() = Eigen::AngleAxisd(kPi / 4, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d half = Eigen::Vector3d::Constant(0.1);
  // Edge of a along x at height 0.1414 (its top edge), edge of b along y at -0.1414 from
  // b's centre: they touch when b's centre is 0.2828 above a's.
  const double touch = 2 * 0.1 * std::sqrt(2.0);
  X_b.translation() = Eigen::Vector3d(0, 0, touch + 0.01);
  EXPECT_FALSE(OrientedBox(X_a, half).Overlaps(OrientedBox(X_b, half)));
  X_b.translation() = Eigen::Vector3d(0, 0, touch - 0.01);
  EXPECT_TRUE(OrientedBox(X_a, half).Overlaps(OrientedBox(X_b, half)));
}

TEST(OrientedBoxTest, SegmentCrossingInTheBoxFrame) {
  const OrientedBox board = Box(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.02, 0.3, 0.1), kPi / 4);
  // Along the board's normal through its middle: crosses.
  const Eigen::Vector3d normal(std::cos(kPi / 4), std::sin(kPi / 4), 0);
  EXPECT_TRUE(board.IntersectsSegment(-0.5 * normal, 0.5 * normal));
  // Along the normal, 5 cm beyond the board's end: misses it.
  const Eigen::Vector3d along_board(-std::sin(kPi / 4), std::cos(kPi / 4), 0);
  const Eigen::Vector3d beside = 0.35 * along_board;
  EXPECT_FALSE(board.IntersectsSegment(beside - 0.5 * normal, beside + 0.5 * normal));
  // Above it.
  EXPECT_FALSE(
      board.IntersectsSegment(Eigen::Vector3d(-0.5, 0, 0.2), Eigen::Vector3d(0.5, 0, 0.2)));
}

}  // namespace
}  // namespace gos
