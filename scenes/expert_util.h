// Pieces shared by the scripted experts.
#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "engine/motion_executor.h"
#include "scenes/task.h"

namespace gos {

// An action: go to X_WorldTcp, then set the gripper.
KeyframeAction MakeKeyframeAction(const Eigen::Isometry3d& X_WorldTcp, bool gripper_open,
                                  bool ignore_collisions = false);

// A TCP pose at p_W with the gripper's approach axis (TCP z) along approach_W and the finger
// axis (TCP y) as close as possible to fingers_W.
Eigen::Isometry3d TcpPose(const Eigen::Vector3d& p_W, const Eigen::Vector3d& approach_W,
                          const Eigen::Vector3d& fingers_W);

// Returns `plan` with detour keyframes inserted wherever the straight TCP path (starting at
// start_W) would pass through an obstacle: over the top when possible, else around the side.
// Contact moves of the closed hand (ignore_collisions with the gripper closed before it) are
// left as they are.
std::vector<KeyframeAction> InsertDetours(const Eigen::Isometry3d& X_WorldTcp_start,
                                          const std::vector<KeyframeAction>& plan,
                                          const std::vector<WorldBox>& obstacles);

// True when any straight segment of the plan (from start) passes through an obstacle.
bool PlanHitsObstacles(const Eigen::Isometry3d& X_WorldTcp_start,
                       const std::vector<KeyframeAction>& plan,
                       const std::vector<WorldBox>& obstacles);

}  // namespace gos
