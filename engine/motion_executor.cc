#include "engine/motion_executor.h"

#include <algorithm>
#include <cmath>

#include "base/error.h"
#include "engine/panda.h"

namespace gos {

namespace {

double RotationAngle(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  return Eigen::AngleAxisd(R_a.transpose() * R_b).angle();
}

}  // namespace

MotionExecutor::MotionExecutor(PandaRobot* panda, std::function<void()> step,
                               const MotionOptions& options)
    : panda_(panda), step_(std::move(step)), options_(options) {
  GOS_CHECK(panda_ != nullptr && step_);
}

MotionResult MotionExecutor::MoveTcpLinear(const Eigen::Isometry3d& X_WorldTcp_goal) {
  MotionResult result;
  if (!X_WorldTcp_goal.matrix().allFinite()) {
    result.failure = "non-finite target pose";
    return result;
  }
  const SerialChain& arm = panda_->arm();
  const Eigen::Isometry3d X_BaseWorld = panda_->X_WorldBase().inverse();
  // The goal must be reachable before anything moves (restarts allowed).
  const IkResult goal = arm.SolveIk(X_BaseWorld * X_WorldTcp_goal, panda_->arm_positions());
  if (!goal.success) {
    result.failure = "unreachable pose";
    result.position_error_m = goal.position_error_m;
    result.rotation_error_rad = goal.rotation_error_rad;
    return result;
  }
  // Interpolate the commanded TCP from where the arm is commanded now.
  const Eigen::Isometry3d X_WorldTcp_start = panda_->X_WorldTcp();
  const Eigen::Vector3d p_start = X_WorldTcp_start.translation();
  const Eigen::Vector3d p_goal = X_WorldTcp_goal.translation();
  const Eigen::Quaterniond q_start(X_WorldTcp_start.linear());
  const Eigen::Quaterniond q_goal(X_WorldTcp_goal.linear());
  const double distance = (p_goal - p_start).norm();
  const double angle = RotationAngle(X_WorldTcp_start.linear(), X_WorldTcp_goal.linear());
  const double dt = 1.0 / 240.0;
  const double duration =
      std::max(distance / options_.tcp_speed_mps, angle / options_.tcp_angular_speed_radps);
  const int steps = std::max(1, static_cast<int>(std::ceil(duration / dt)));

  IkOptions tracking;
  tracking.max_restarts = 0;  // stay on the branch of the previous solution
  Eigen::VectorXd q_seed = panda_->arm_positions();
  bool tracked_last = false;
  for (int s = 1; s <= steps; ++s) {
    // Smooth start and stop (cubic ease) so that the arm does not jerk objects.
    const double t = static_cast<double>(s) / steps;
    const double eased = t * t * (3 - 2 * t);
    Eigen::Isometry3d X_WorldTcp = Eigen::Isometry3d::Identity();
    X_WorldTcp.translation() = p_start + (p_goal - p_start) * eased;
    X_WorldTcp.linear() = q_start.slerp(eased, q_goal).toRotationMatrix();
    IkResult ik = arm.SolveIk(X_BaseWorld * X_WorldTcp, q_seed, tracking);
    // If tracking fails on the way (rare: near a singularity), head for the goal solution.
    const Eigen::VectorXd& q_target = ik.success ? ik.q : goal.q;
    tracked_last = ik.success;
    panda_->SetArmTargets(q_target);
    q_seed = q_target;
    step_();
    ++result.steps;
  }
  // End on the tracked branch: the separately solved goal may be another IK branch, and
  // switching to it at the end would swing the arm in place.
  if (!tracked_last) panda_->SetArmTargets(goal.q);
  const Eigen::Isometry3d X_WorldTcp_now = panda_->X_WorldTcp();
  result.position_error_m = (X_WorldTcp_now.translation() - p_goal).norm();
  result.rotation_error_rad = RotationAngle(X_WorldTcp_now.linear(), X_WorldTcp_goal.linear());
  result.reached = true;
  return result;
}

MotionResult MotionExecutor::Execute(const KeyframeAction& action) {
  MotionResult result = MoveTcpLinear(action.X_WorldTcp);
  if (!result.failure.empty()) return result;
  // Let the arm arrive and stop (PerAct's keyframes are where the arm stops).
  for (int s = 0; s < options_.max_settle_steps; ++s) {
    const Eigen::Vector3d error =
        panda_->X_WorldTcp().translation() - action.X_WorldTcp.translation();
    if (error.norm() < 0.002 && panda_->arm_speed() < options_.settle_arm_speed_radps) break;
    step_();
    ++result.steps;
  }
  if (action.gripper_open != panda_->gripper_commanded_open()) {
    panda_->SetGripperOpen(action.gripper_open);
    for (int s = 0; s < options_.gripper_steps; ++s) {
      step_();
      ++result.steps;
    }
  }
  const Eigen::Isometry3d X_WorldTcp_now = panda_->X_WorldTcp();
  result.position_error_m = (X_WorldTcp_now.translation() - action.X_WorldTcp.translation()).norm();
  result.rotation_error_rad = RotationAngle(X_WorldTcp_now.linear(), action.X_WorldTcp.linear());
  result.reached = result.position_error_m <= options_.reached_position_tolerance_m &&
                   result.rotation_error_rad <= options_.reached_rotation_tolerance_rad;
  if (!result.reached) {
    result.failure = "did not reach the pose (off by " +
                     std::to_string(static_cast<int>(result.position_error_m * 1000 + 0.5)) +
                     " mm)";
  }
  return result;
}

}  // namespace gos
