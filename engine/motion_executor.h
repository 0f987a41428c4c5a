// Executes keyframe actions on a Panda: a straight line of the TCP in Cartesian space (IK at
// every physics step, seeded with the previous solution), then the gripper command, then a
// settle until the arm stops. Used by the scripted experts, demo replay and policy evaluation.
#pragma once

#include <functional>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/panda_robot.h"

namespace gos {

// One action: where the TCP should go (world frame) and the gripper state once there.
struct KeyframeAction {
  Eigen::Isometry3d X_WorldTcp = Eigen::Isometry3d::Identity();
  bool gripper_open = true;
  // RVT/PerAct's flag: the motion may touch things (pulling a handle); recorded, not enforced.
  bool ignore_collisions = false;
};

struct MotionOptions {
  double tcp_speed_mps = 0.3;            // along the straight line
  double tcp_angular_speed_radps = 1.2;  // the slower of the two sets the duration
  int gripper_steps = 72;                // 0.3 s at 240 Hz for the fingers to move
  int max_settle_steps = 120;            // wait at most 0.5 s for the arm to stop
  double settle_arm_speed_radps = 0.05;  // norm of the 7 joint speeds that counts as stopped
  double reached_position_tolerance_m = 0.01;
  double reached_rotation_tolerance_rad = 0.05;
};

struct MotionResult {
  bool reached = false;
  std::string failure;  // empty when reached: "unreachable pose", "did not reach ..."
  int steps = 0;
  double position_error_m = 0;
  double rotation_error_rad = 0;
};

class MotionExecutor {
 public:
  // `step` advances the simulation one physics step (the scene's step, which also runs the
  // grasp rule); `panda` must belong to the world that `step` advances.
  MotionExecutor(PandaRobot* panda, std::function<void()> step, const MotionOptions& options = {});

  // Moves to the action's pose, then sets the gripper and waits. Returns failure
  // "unreachable pose" without moving when IK finds no solution for the goal.
  MotionResult Execute(const KeyframeAction& action);

  // Moves along the straight line only (no gripper change, no settle).
  MotionResult MoveTcpLinear(const Eigen::Isometry3d& X_WorldTcp_goal);

  const MotionOptions& options() const { return options_; }

 private:
  PandaRobot* panda_;
  std::function<void()> step_;
  MotionOptions options_;
};

}  // namespace gos
