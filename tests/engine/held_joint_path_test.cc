#include "engine/held_joint_path.h"

#include <cmath>
#include <memory>
#include <numbers>

#include <gtest/gtest.h>

#include "engine/physics_world.h"

namespace gos {
namespace {

// A door hinged about z at x = 0.5, its handle 0.4 m from the hinge; a lamp with two joints;
// a box with only a fixed joint.
constexpr char kBodiesUrdf[] = R"(<?xml version="1.0"?>
<robot name="cabinet">
  <link name="frame">
    <inertial><mass value="5"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision>
  </link>
  <link name="door">
    <inertial><origin xyz="0 0.2 0"/><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0 0.2 0"/><geometry><box size="0.02 0.4 0.3"/></geometry></collision>
  </link>
  <link name="handle">
    <inertial><mass value="0.1"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><box size="0.02 0.02 0.1"/></geometry></collision>
  </link>
  <link name="flap">
    <inertial><mass value="0.1"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><box size="0.05 0.05 0.01"/></geometry></collision>
  </link>
  <link name="badge">
    <inertial><mass value="0.1"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><box size="0.05 0.05 0.01"/></geometry></collision>
  </link>
  <joint name="hinge" type="revolute">
    <parent link="frame"/><child link="door"/>
    <origin xyz="0.5 0 0.2" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.2" upper="1.8" effort="10" velocity="1"/>
  </joint>
  <joint name="handle_mount" type="fixed">
    <parent link="door"/><child link="handle"/><origin xyz="0.03 0.4 0"/>
  </joint>
  <joint name="flap_hinge" type="revolute">
    <parent link="handle"/><child link="flap"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="badge_mount" type="fixed">
    <parent link="frame"/><child link="badge"/><origin xyz="0 0 0.1"/>
  </joint>
</robot>
)";

struct Cabinet {
  PhysicsWorld world;
  std::shared_ptr<const RobotModel> model =
      std::make_shared<const RobotModel>(ParseUrdfString(kBodiesUrdf, "cabinet.urdf", ".", "."));
  BodyId body = -1;

  explicit Cabinet(bool fixed_base = true) {
    BodyOptions options;
    options.fixed_base = fixed_base;
    options.X_WorldRoot.translation() = Eigen::Vector3d(0.1, -0.2, 0.75);
    body = world.AddBody(model, options);
  }
  int Link(const char* name) const { return model->FindLink(name); }
  // The grasp: the TCP pointing into the handle, 2 cm in front of it.
  Eigen::Isometry3d GraspAtHandle() const {
    Eigen::Isometry3d X_HandleTcp = Eigen::Isometry3d::Identity();
    X_HandleTcp.translation() = Eigen::Vector3d(0.02, 0, 0);
    X_HandleTcp.linear() =
        Eigen::AngleAxisd(-std::numbers::pi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
    return world.GetLinkPose(body, Link("handle")) * X_HandleTcp;
  }
};

TEST(HeldJointPathTest, TheHandleFollowsTheHingeFromWhereItIsHeld) {
  Cabinet cabinet;
  const Eigen::Isometry3d X_WorldTcp = cabinet.GraspAtHandle();
  const std::optional<HeldJointPath> path =
      FindHeldJointPath(cabinet.world, cabinet.body, cabinet.Link("handle"), X_WorldTcp);
  ASSERT_TRUE(path.has_value());
  EXPECT_EQ(cabinet.model->joints[path->joint].name, "hinge");
  EXPECT_DOUBLE_EQ(path->q_min, -0.2);
  EXPECT_DOUBLE_EQ(path->q_max, 1.8);
  EXPECT_TRUE(path->X_WorldTcpAt(path->q_start).isApprox(X_WorldTcp, 1e-9));
  // At q the TCP has turned by q about the hinge's vertical axis through (0.6, -0.2, 0.95).
  const double q = 0.9;
  const Eigen::Vector3d hinge_W(0.6, -0.2, 0.95);
  const Eigen::AngleAxisd turn(q, Eigen::Vector3d::UnitZ());
  const Eigen::Isometry3d X_expected =
      Eigen::Translation3d(hinge_W) * turn * Eigen::Translation3d(-hinge_W) * X_WorldTcp;
  EXPECT_TRUE(path->X_WorldTcpAt(q).isApprox(X_expected, 1e-9));
}

TEST(HeldJointPathTest, TheNearestJointPositionOfATargetOnOrOffThePath) {
  Cabinet cabinet;
  const std::optional<HeldJointPath> path = FindHeldJointPath(
      cabinet.world, cabinet.body, cabinet.Link("handle"), cabinet.GraspAtHandle());
  ASSERT_TRUE(path.has_value());
  for (const double q : {0.0, 0.37, 1.1, 1.8}) {
    EXPECT_NEAR(NearestJointPosition(*path, path->X_WorldTcpAt(q)), q, 1e-4) << q;
  }
  // A target 3 cm above the path still picks its angle; one beyond the limit picks the limit.
  Eigen::Isometry3d above = path->X_WorldTcpAt(0.7);
  above.translation().z() += 0.03;
  EXPECT_NEAR(NearestJointPosition(*path, above), 0.7, 1e-3);
  EXPECT_NEAR(NearestJointPosition(*path, path->X_WorldTcpAt(1.8) * Eigen::Translation3d(0, 0, 0)),
              1.8, 1e-4);
  // The gripper's half-turn about its approach is the same grasp.
  const Eigen::Isometry3d twin =
      path->X_WorldTcpAt(0.5) * Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ());
  EXPECT_NEAR(NearestJointPosition(*path, twin), 0.5, 1e-3);
}

TEST(HeldJointPathTest, OnlyOneMovableJointOnAFixedBaseMakesAPath) {
  Cabinet cabinet;
  const Eigen::Isometry3d X = cabinet.GraspAtHandle();
  // The flap hangs on two movable joints (its own and the door's).
  EXPECT_FALSE(FindHeldJointPath(cabinet.world, cabinet.body, cabinet.Link("flap"), X));
  // The badge and the frame do not move at all.
  EXPECT_FALSE(FindHeldJointPath(cabinet.world, cabinet.body, cabinet.Link("badge"), X));
  EXPECT_FALSE(FindHeldJointPath(cabinet.world, cabinet.body, 0, X));
  EXPECT_FALSE(FindHeldJointPath(cabinet.world, cabinet.body, 99, X));
  // A free-floating body moves with the hand along any line.
  Cabinet loose(/*fixed_base=*/false);
  EXPECT_FALSE(FindHeldJointPath(loose.world, loose.body, loose.Link("handle"), X));
}

TEST(HeldJointPathTest, GripperSymmetricAngleCountsTheHalfTurnAsTheSameGrasp) {
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Matrix3d half_turn =
      Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_NEAR(GripperSymmetricAngle(R, R * half_turn), 0.0, 1e-9);
  const Eigen::Matrix3d tilted = R * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX());
  EXPECT_NEAR(GripperSymmetricAngle(R, tilted), 0.3, 1e-9);
  EXPECT_NEAR(GripperSymmetricAngle(R, tilted * half_turn), 0.3, 1e-9);
}

}  // namespace
}  // namespace gos
