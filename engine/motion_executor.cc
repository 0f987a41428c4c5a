#include "engine/motion_executor.h"

#include <algorithm>
#include <cmath>

#include "base/error.h"
#include "engine/held_joint_path.h"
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

MotionResult MotionExecutor::MoveTcp(const Eigen::Isometry3d& X_WorldTcp_goal) {
  if (const std::optional<GraspablePart> held = panda_->grasped()) {
    if (std::optional<HeldJointPath> path =
            FindHeldJointPath(panda_->world(), held->body, held->link, panda_->X_WorldTcp())) {
      if (X_WorldTcp_goal.matrix().allFinite()) return MoveAlongHeldJoint(*path, X_WorldTcp_goal);
    }
  }
  return MoveTcpLinear(X_WorldTcp_goal);
}

MotionResult MotionExecutor::MoveTcpLinear(const Eigen::Isometry3d& X_WorldTcp_goal) {
  const Eigen::Isometry3d X_WorldTcp_start = panda_->X_WorldTcp();
  const Eigen::Vector3d p_start = X_WorldTcp_start.translation();
  const Eigen::Vector3d p_goal = X_WorldTcp_goal.translation();
  const Eigen::Quaterniond q_start(X_WorldTcp_start.linear());
  const Eigen::Quaterniond q_goal(X_WorldTcp_goal.linear());
  const auto pose_at = [&](double t) {
    Eigen::Isometry3d X_WorldTcp = Eigen::Isometry3d::Identity();
    X_WorldTcp.translation() = p_start + (p_goal - p_start) * t;
    X_WorldTcp.linear() = q_start.slerp(t, q_goal).toRotationMatrix();
    return X_WorldTcp;
  };
  return TrackPath(pose_at, X_WorldTcp_goal, (p_goal - p_start).norm(),
                   RotationAngle(X_WorldTcp_start.linear(), X_WorldTcp_goal.linear()));
}

MotionResult MotionExecutor::MoveAlongHeldJoint(const HeldJointPath& path,
                                                const Eigen::Isometry3d& X_WorldTcp_target) {
  const double q_goal = NearestJointPosition(path, X_WorldTcp_target);
  const Eigen::Isometry3d X_WorldTcp_goal = path.X_WorldTcpAt(q_goal);
  // The path's length: the TCP's arc (sampled) and its turn.
  constexpr int kLengthSamples = 32;
  double distance = 0;
  for (int i = 1; i <= kLengthSamples; ++i) {
    const double q_a = path.q_start + (q_goal - path.q_start) * (i - 1) / kLengthSamples;
    const double q_b = path.q_start + (q_goal - path.q_start) * i / kLengthSamples;
    distance +=
        (path.X_WorldTcpAt(q_b).translation() - path.X_WorldTcpAt(q_a).translation()).norm();
  }
  const double angle =
      RotationAngle(path.X_WorldTcpAt(path.q_start).linear(), X_WorldTcp_goal.linear());
  MotionResult result = TrackPath(
      [&](double t) { return path.X_WorldTcpAt(path.q_start + (q_goal - path.q_start) * t); },
      X_WorldTcp_goal, distance, angle);
  result.followed_held_joint = true;
  result.off_path_m = (X_WorldTcp_target.translation() - X_WorldTcp_goal.translation()).norm();
  return result;
}

MotionResult MotionExecutor::TrackPath(const std::function<Eigen::Isometry3d(double)>& pose_at,
                                       const Eigen::Isometry3d& X_WorldTcp_goal, double distance_m,
                                       double angle_rad) {
  MotionResult result;
  result.X_WorldTcp_goal = X_WorldTcp_goal;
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
  const double dt = 1.0 / 240.0;
  const double duration =
      std::max(distance_m / options_.tcp_speed_mps, angle_rad / options_.tcp_angular_speed_radps);
  const int steps = std::max(1, static_cast<int>(std::ceil(duration / dt)));

  IkOptions tracking;
  tracking.max_restarts = 0;  // stay on the branch of the previous solution
  Eigen::VectorXd q_seed = panda_->arm_positions();
  bool tracked_last = false;
  for (int s = 1; s <= steps; ++s) {
    // Smooth start and stop (cubic ease) so that the arm does not jerk objects.
    const double t = static_cast<double>(s) / steps;
    const double eased = t * t * (3 - 2 * t);
    IkResult ik = arm.SolveIk(X_BaseWorld * pose_at(eased), q_seed, tracking);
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
  result.position_error_m = (X_WorldTcp_now.translation() - X_WorldTcp_goal.translation()).norm();
  result.rotation_error_rad = RotationAngle(X_WorldTcp_now.linear(), X_WorldTcp_goal.linear());
  result.reached = true;
  return result;
}

MotionResult MotionExecutor::Execute(const KeyframeAction& action) {
  MotionResult result = MoveTcp(action.X_WorldTcp);
  if (!result.failure.empty()) return result;
  const Eigen::Isometry3d X_WorldTcp_goal = result.X_WorldTcp_goal;
  // Let the arm arrive and stop (PerAct's keyframes are where the arm stops).
  for (int s = 0; s < options_.max_settle_steps; ++s) {
    const Eigen::Vector3d error =
        panda_->X_WorldTcp().translation() - X_WorldTcp_goal.translation();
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
    // Then until the fingers stop (closed on a part or fully open): the observation after a
    // gripper action shows the fingers where evaluation will find them.
    Eigen::Vector2d fingers = panda_->finger_positions();
    for (int s = 0; s < options_.max_finger_settle_steps; ++s) {
      step_();
      ++result.steps;
      const Eigen::Vector2d now = panda_->finger_positions();
      const double speed = (now - fingers).cwiseAbs().maxCoeff() * 240.0;
      fingers = now;
      if (speed < options_.settle_finger_speed_mps) break;
    }
  }
  const Eigen::Isometry3d X_WorldTcp_now = panda_->X_WorldTcp();
  result.position_error_m = (X_WorldTcp_now.translation() - X_WorldTcp_goal.translation()).norm();
  result.rotation_error_rad = RotationAngle(X_WorldTcp_now.linear(), X_WorldTcp_goal.linear());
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
