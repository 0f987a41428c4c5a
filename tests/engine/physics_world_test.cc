#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "engine/kinematics.h"
#include "engine/panda.h"
#include "engine/panda_robot.h"
#include "engine/physics_world.h"
#include "engine/robot_model.h"

namespace gos {
namespace {

std::shared_ptr<const RobotModel> LoadPanda() {
  return std::make_shared<const RobotModel>(LoadUrdfFile(DefaultPandaUrdfPath()));
}

// A chain whose inertial frames are offset and rotated, with every joint type.
constexpr const char* kOffsetInertiaUrdf = R"(<?xml version="1.0"?>
<robot name="offsets">
  <link name="base"><inertial><origin xyz="0.01 0.02 0.03" rpy="0.1 0.2 0.3"/><mass value="1"/>
    <inertia ixx="0.01" ixy="0.001" ixz="0" iyy="0.02" iyz="0.002" izz="0.03"/></inertial></link>
  <link name="a"><inertial><origin xyz="0 0.1 0.2" rpy="0.4 -0.3 0.2"/><mass value="0.7"/>
    <inertia ixx="0.003" ixy="0.0005" ixz="0.0002" iyy="0.004" iyz="0" izz="0.005"/></inertial></link>
  <link name="b"><inertial><origin xyz="0.05 0 0" rpy="0 0.5 0"/><mass value="0.4"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.0015"/></inertial></link>
  <link name="c"><inertial><mass value="0.2"/>
    <inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0004"/></inertial></link>
  <link name="d"/>
  <joint name="j_rev" type="revolute"><parent link="base"/><child link="a"/>
    <origin xyz="0.1 0 0.2" rpy="0.3 0 0.1"/><axis xyz="0 0.6 0.8"/>
    <limit lower="-2" upper="2" effort="5" velocity="1"/></joint>
  <joint name="j_pri" type="prismatic"><parent link="a"/><child link="b"/>
    <origin xyz="0 0.3 0" rpy="0 0.2 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.2" upper="0.2" effort="5" velocity="1"/></joint>
  <joint name="j_con" type="continuous"><parent link="b"/><child link="c"/>
    <origin xyz="0.1 0.1 0" rpy="0 0 0.7"/><axis xyz="0 0 1"/></joint>
  <joint name="j_fix" type="fixed"><parent link="c"/><child link="d"/>
    <origin xyz="0 0 0.15" rpy="0.5 0 0"/></joint>
</robot>)";

Eigen::Isometry3d SomeBasePose() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(-0.3, 0.1, 0.75);
  return X;
}

// Largest distance between Bullet's link frames and Eigen FK, over position and orientation
// (orientation error scaled to metres at 1 m).
double MaxFkDisagreement(const PhysicsWorld& world, BodyId body, const RobotModel& model,
                         const Eigen::VectorXd& q, const Eigen::Isometry3d& X_WorldRoot) {
  std::vector<Eigen::Isometry3d> X_RootLink;
  KinematicTree(model).CalcLinkPoses(q, &X_RootLink);
  double worst = 0;
  for (int l = 0; l < static_cast<int>(model.links.size()); ++l) {
    const Eigen::Isometry3d expected = X_WorldRoot * X_RootLink[l];
    const Eigen::Isometry3d actual = world.GetLinkPose(body, l);
    worst = std::max(worst, (expected.translation() - actual.translation()).norm());
    worst = std::max(worst, (expected.linear() - actual.linear()).norm());
  }
  return worst;
}

TEST(PhysicsWorldTest, PandaLinkPosesAgreeWithForwardKinematics) {
  const auto panda = LoadPanda();
  PhysicsWorld world;
  BodyOptions options;
  options.X_WorldRoot = SomeBasePose();
  const BodyId body = world.AddBody(panda, options);
  std::mt19937_64 rng(7);
  const SerialChain arm = MakePandaArmChain(*panda);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q(panda->num_positions());
    for (int p = 0; p < q.size(); ++p) {
      const JointSpec& joint = panda->joints[panda->movable_joints[p]];
      q[p] = std::uniform_real_distribution<double>(joint.lower, joint.upper)(rng);
    }
    world.SetJointPositions(body, q);
    EXPECT_LT(MaxFkDisagreement(world, body, *panda, q, options.X_WorldRoot), 1e-6);
  }
}

TEST(PhysicsWorldTest, OffsetRotatedInertiasAndEveryJointTypeAgreeWithFk) {
  const auto model = std::make_shared<const RobotModel>(
      ParseUrdfString(kOffsetInertiaUrdf, "offsets.urdf", "/tmp", "/tmp"));
  for (const bool fixed_base : {true, false}) {
    PhysicsWorld world;
    BodyOptions options;
    options.fixed_base = fixed_base;
    options.X_WorldRoot = SomeBasePose();
    const BodyId body = world.AddBody(model, options);
    EXPECT_LT(MaxFkDisagreement(world, body, *model, Eigen::VectorXd::Zero(3), options.X_WorldRoot),
              1e-9);
    const Eigen::Vector3d q(0.7, -0.1, 2.5);
    world.SetJointPositions(body, q);
    EXPECT_LT(MaxFkDisagreement(world, body, *model, q, options.X_WorldRoot), 1e-6);
    // Continuous and prismatic joints move the way the URDF says.
    EXPECT_NEAR(world.GetJointPositions(body)[2], 2.5, 1e-12);
  }
}

TEST(PhysicsWorldTest, FloatingBodyFallsAndFixedBodyStays) {
  const auto model = std::make_shared<const RobotModel>(
      ParseUrdfString(kOffsetInertiaUrdf, "offsets.urdf", "/tmp", "/tmp"));
  PhysicsWorld world;
  BodyOptions floating;
  floating.fixed_base = false;
  const BodyId falling = world.AddBody(model, floating);
  BodyOptions fixed;
  fixed.name = "fixed";
  const BodyId anchored = world.AddBody(model, fixed);
  world.Step(240);  // 1 s
  EXPECT_NEAR(world.GetRootPose(falling).translation().z(), -0.5 * 9.81, 0.05);
  EXPECT_NEAR(world.GetRootPose(anchored).translation().norm(), 0.0, 1e-12);
  EXPECT_NEAR(world.time_s(), 1.0, 1e-9);
}

TEST(PhysicsWorldTest, MotorsTrackTargetsWithinLimits) {
  const auto panda = LoadPanda();
  PhysicsWorld world;
  PandaRobot robot(&world, panda);
  Eigen::VectorXd target = PandaReadyPose();
  target[0] += 0.4;
  target[3] += 0.3;
  target[5] -= 0.2;
  robot.SetArmTargets(target);
  world.Step(480);
  EXPECT_LT((robot.arm_positions() - target).cwiseAbs().maxCoeff(), 0.01);

  // A target outside the limits is clamped; the joint stays inside.
  Eigen::VectorXd beyond = target;
  beyond[3] = 0.5;  // joint 4 upper limit is -0.0698
  robot.SetArmTargets(beyond);
  world.Step(480);
  EXPECT_LT(robot.arm_positions()[3], -0.0698 + 0.005);
}

TEST(PhysicsWorldTest, JointLimitConstraintHoldsAgainstGravity) {
  // A horizontal arm on a hinge limited to [-0.3, 0.3] rad, no motor: gravity pushes it onto
  // the lower limit, where it must stop.
  const auto model =
      std::make_shared<const RobotModel>(ParseUrdfString(R"(<?xml version="1.0"?>
<robot name="hinge">
  <link name="base"/>
  <link name="arm"><inertial><origin xyz="0.3 0 0"/><mass value="1"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="hinge" type="revolute"><parent link="base"/><child link="arm"/>
    <axis xyz="0 -1 0"/><limit lower="-0.3" upper="0.3" effort="1" velocity="1"/></joint>
</robot>)",
                                                         "hinge.urdf", "/tmp", "/tmp"));
  PhysicsWorld world;
  BodyOptions options;
  options.motors_enabled = false;
  const BodyId body = world.AddBody(model, options);
  world.Step(480);
  EXPECT_NEAR(world.GetJointPositions(body)[0], -0.3, 0.01);
}

TEST(PhysicsWorldTest, NonFiniteTargetsAndPositionsAreRejected) {
  const auto panda = LoadPanda();
  PhysicsWorld world;
  PandaRobot robot(&world, panda);
  const Eigen::VectorXd before = robot.arm_positions();
  Eigen::VectorXd bad = PandaReadyPose();
  bad[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(robot.SetArmTargets(bad), std::invalid_argument);
  bad[2] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(robot.SetArmTargets(bad), std::invalid_argument);
  EXPECT_THROW(robot.SetArmTargets(Eigen::VectorXd::Zero(6)), std::invalid_argument);
  Eigen::VectorXd q_all = world.GetJointPositions(robot.body());
  q_all[0] = std::nan("");
  EXPECT_THROW(world.SetJointPositions(robot.body(), q_all), std::invalid_argument);
  EXPECT_THROW(world.SetJointTargets(robot.body(), q_all), std::invalid_argument);
  // The previous targets stay: the arm holds its pose.
  world.Step(240);
  EXPECT_LT((robot.arm_positions() - before).cwiseAbs().maxCoeff(), 0.01);
  EXPECT_EQ(world.counters().non_finite_state_resets, 0);
}

}  // namespace
}  // namespace gos

namespace gos {
namespace {

TEST(PhysicsWorldTest, RootOfAFixedBodyCannotBeGraspable) {
  PhysicsWorld world;
  PandaRobot robot(&world,
                   std::make_shared<const RobotModel>(LoadUrdfFile(DefaultPandaUrdfPath())));
  const auto model =
      std::make_shared<const RobotModel>(ParseUrdfString(R"(<?xml version="1.0"?>
<robot name="block"><link name="body"><inertial><mass value="0.1"/>
  <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial></link></robot>)",
                                                         "block.urdf", "/tmp", "/tmp"));
  BodyOptions fixed;
  fixed.name = "fixed_block";
  const BodyId fixed_block = world.AddBody(model, fixed);
  EXPECT_THROW(robot.AddGraspable({fixed_block, 0}), std::invalid_argument);
  BodyOptions loose;
  loose.name = "loose_block";
  loose.fixed_base = false;
  const BodyId loose_block = world.AddBody(model, loose);
  EXPECT_NO_THROW(robot.AddGraspable({loose_block, 0}));
}

}  // namespace
}  // namespace gos
