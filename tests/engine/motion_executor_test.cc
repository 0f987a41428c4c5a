#include <gtest/gtest.h>

#include "engine/motion_executor.h"
#include "engine/panda.h"
#include "engine/panda_robot.h"
#include "engine/physics_world.h"

namespace gos {
namespace {

struct PandaOnly {
  PhysicsWorld world;
  PandaRobot panda{&world,
                   std::make_shared<const RobotModel>(LoadUrdfFile(DefaultPandaUrdfPath()))};
};

TEST(MotionExecutorTest, MovesTheTcpAlongAStraightLineAndStops) {
  PandaOnly setup;
  int steps = 0;
  double max_deviation_m = 0;
  const Eigen::Isometry3d start = setup.panda.X_WorldTcp();
  KeyframeAction action;
  action.X_WorldTcp = start;
  action.X_WorldTcp.translation() += Eigen::Vector3d(0.15, 0.1, -0.2);
  const Eigen::Vector3d a = start.translation(), b = action.X_WorldTcp.translation();
  MotionExecutor executor(&setup.panda, [&] {
    setup.world.Step();
    ++steps;
    // Distance of the TCP from the line a-b.
    const Eigen::Vector3d p = setup.panda.X_WorldTcp().translation();
    const Eigen::Vector3d d = (b - a).normalized();
    max_deviation_m = std::max(max_deviation_m, ((p - a) - (p - a).dot(d) * d).norm());
  });
  const MotionResult result = executor.Execute(action);
  EXPECT_TRUE(result.reached) << result.failure;
  EXPECT_LT(result.position_error_m, 0.005);
  EXPECT_LT(result.rotation_error_rad, 0.02);
  EXPECT_EQ(result.steps, steps);
  EXPECT_LT(max_deviation_m, 0.01);
  EXPECT_LT(setup.world.GetJointVelocities(setup.panda.body()).head(7).norm(), 0.05);
}

TEST(MotionExecutorTest, GripperCommandTakesEffectAtTheGoal) {
  PandaOnly setup;
  MotionExecutor executor(&setup.panda, [&] { setup.world.Step(); });
  KeyframeAction action;
  action.X_WorldTcp = setup.panda.X_WorldTcp();
  action.gripper_open = false;
  EXPECT_TRUE(executor.Execute(action).reached);
  EXPECT_FALSE(setup.panda.gripper_commanded_open());
  EXPECT_LT(setup.panda.finger_positions().sum(), 0.005);
}

TEST(MotionExecutorTest, UnreachablePoseEndsWithoutMoving) {
  PandaOnly setup;
  int steps = 0;
  MotionExecutor executor(&setup.panda, [&] {
    setup.world.Step();
    ++steps;
  });
  KeyframeAction action;
  action.X_WorldTcp = setup.panda.X_WorldTcp();
  action.X_WorldTcp.translation() += Eigen::Vector3d(2.0, 0, 0);  // 2 m beyond reach
  const MotionResult result = executor.Execute(action);
  EXPECT_FALSE(result.reached);
  EXPECT_EQ(result.failure, "unreachable pose");
  EXPECT_EQ(steps, 0);
}

}  // namespace
}  // namespace gos
