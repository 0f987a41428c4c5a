// Keyframes of a full-rate expert trajectory by PerAct's rule: a step is a keyframe when the
// commanded gripper state changes or the arm comes to a stop after moving, plus the last step.
//
// PerAct runs at 20 Hz and debounces stops with a 4-frame buffer; at 240 Hz we use hysteresis
// instead (a stop counts only after some joint moved faster than `moving_speed_radps` since the
// previous keyframe), and a stop that the gripper change right after it (with no arm motion in
// between) makes redundant is replaced by that change: "not two adjacent".
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace gos {

// The robot's state after one physics step.
struct TrajectoryStep {
  Eigen::Isometry3d X_WorldTcp = Eigen::Isometry3d::Identity();
  bool gripper_open = true;                                    // commanded
  Eigen::Vector2d finger_positions = Eigen::Vector2d::Zero();  // m, 0 = closed
  Eigen::Matrix<double, 9, 1> joint_positions =                // 7 arm + 2 fingers, rad / m
      Eigen::Matrix<double, 9, 1>::Zero();
  Eigen::Matrix<double, 7, 1> arm_speeds = Eigen::Matrix<double, 7, 1>::Zero();  // rad/s
};

struct KeyframeOptions {
  double stopped_speed_radps = 0.02;  // every arm joint slower than this: stopped
  double moving_speed_radps = 0.1;    // some arm joint faster than this: moving
};

enum class KeyframeReason { kGripper, kStopped, kLast };

struct KeyframeIndex {
  int step = 0;  // index into the trajectory
  KeyframeReason reason = KeyframeReason::kStopped;
};

// Keyframes of `trajectory` (index 0 is the first step after the start state, never a
// keyframe unless it is also the last), in increasing order; empty for an empty trajectory.
std::vector<KeyframeIndex> ExtractKeyframes(const std::vector<TrajectoryStep>& trajectory,
                                            const KeyframeOptions& options = {});

}  // namespace gos
