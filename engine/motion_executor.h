// Executes keyframe actions on a Panda: a straight line of the TCP in Cartesian space (IK at
// every physics step, seeded with the previous solution) -- or, while the hand holds a part
// that moves about one joint (a door, a lid, a knob), the path that joint allows
// (engine/held_joint_path.h) -- then a settle until the arm stops, then the gripper command
// and a settle until the fingers stop. An action ends when both have settled: that is where
// a keyframe's observation is taken (one settle rule for the executor and the recorded
// keyframes). Used by the scripted experts, demo replay and policy evaluation.
#pragma once

#include <functional>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/held_joint_path.h"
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
  double tcp_speed_mps = 0.3;              // along the straight line
  double tcp_angular_speed_radps = 1.2;    // the slower of the two sets the duration
  int gripper_steps = 72;                  // 0.3 s at 240 Hz for the fingers to move
  int max_settle_steps = 120;              // wait at most 0.5 s for the arm to stop
  double settle_arm_speed_radps = 0.05;    // norm of the 7 joint speeds that counts as stopped
  int max_finger_settle_steps = 72;        // after gripper_steps, wait at most 0.3 s more
  double settle_finger_speed_mps = 0.002;  // both fingers slower than this: stopped
  double reached_position_tolerance_m = 0.01;
  double reached_rotation_tolerance_rad = 0.05;
};

struct MotionResult {
  bool reached = false;
  std::string failure;  // empty when reached: "unreachable pose", "did not reach ..."
  int steps = 0;
  double position_error_m = 0;    // from the goal below, at the end
  double rotation_error_rad = 0;  // from the goal below, at the end
  // The pose the move went for: the action's target, or with a held joint the nearest pose
  // on its path (then off_path_m is the target's distance from it, position only).
  Eigen::Isometry3d X_WorldTcp_goal = Eigen::Isometry3d::Identity();
  bool followed_held_joint = false;
  double off_path_m = 0;
};

class MotionExecutor {
 public:
  // `step` advances the simulation one physics step (the scene's step, which also runs the
  // grasp rule); `panda` must belong to the world that `step` advances.
  MotionExecutor(PandaRobot* panda, std::function<void()> step, const MotionOptions& options = {});

  // Moves to the action's pose (along the held joint's path when the hand holds a part that
  // moves about one joint), then sets the gripper and waits. Returns failure "unreachable
  // pose" without moving when IK finds no solution for the goal.
  MotionResult Execute(const KeyframeAction& action);

  // The move only (no gripper change, no settle): along the held joint's path if any, else a
  // straight line.
  MotionResult MoveTcp(const Eigen::Isometry3d& X_WorldTcp_goal);
  // Along the straight line only.
  MotionResult MoveTcpLinear(const Eigen::Isometry3d& X_WorldTcp_goal);

  const MotionOptions& options() const { return options_; }

 private:
  MotionResult MoveAlongHeldJoint(const HeldJointPath& path,
                                  const Eigen::Isometry3d& X_WorldTcp_target);
  // Tracks pose_at(t), t in [0, 1] eased, by IK at every physics step; the duration follows
  // from the path's length and turn.
  MotionResult TrackPath(const std::function<Eigen::Isometry3d(double)>& pose_at,
                         const Eigen::Isometry3d& X_WorldTcp_goal, double distance_m,
                         double angle_rad);

  PandaRobot* panda_;
  std::function<void()> step_;
  MotionOptions options_;
};

}  // namespace gos
