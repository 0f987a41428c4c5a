#include "engine/held_joint_path.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace gos {

namespace {

// The child frame's motion relative to the joint frame at position q.
Eigen::Isometry3d JointMotion(JointType type, const Eigen::Vector3d& axis, double q) {
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  if (type == JointType::kPrismatic) {
    motion.translation() = q * axis;
  } else if (type != JointType::kFixed) {
    motion.linear() = Eigen::AngleAxisd(q, axis).toRotationMatrix();
  }
  return motion;
}

double PoseCost(const HeldJointPath& path, double q, const Eigen::Isometry3d& X_WorldTcp_target) {
  const Eigen::Isometry3d X = path.X_WorldTcpAt(q);
  const double position = (X.translation() - X_WorldTcp_target.translation()).norm();
  const double rotation = GripperSymmetricAngle(X.linear(), X_WorldTcp_target.linear());
  return position + kHeldPathMetresPerRadian * rotation;
}

}  // namespace

Eigen::Isometry3d HeldJointPath::X_WorldTcpAt(double q) const {
  return X_WorldJointZero * JointMotion(type, axis_Joint, q) * X_JointTcp;
}

double GripperSymmetricAngle(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  const Eigen::Matrix3d R_b_turned =
      R_b * Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return std::min(Eigen::AngleAxisd(R_a.transpose() * R_b).angle(),
                  Eigen::AngleAxisd(R_a.transpose() * R_b_turned).angle());
}

std::optional<HeldJointPath> FindHeldJointPath(const PhysicsWorld& world, BodyId body, int link,
                                               const Eigen::Isometry3d& X_WorldTcp) {
  if (!world.body_fixed_base(body)) return std::nullopt;
  const RobotModel& model = world.body_model(body);
  if (link < 0 || link >= static_cast<int>(model.links.size())) return std::nullopt;
  int movable = -1;
  // Walk up to the root; links are stored parents first, so this ends.
  for (int l = link; model.links[l].parent_joint >= 0;) {
    const int j = model.links[l].parent_joint;
    if (model.joints[j].is_movable()) {
      if (movable >= 0) return std::nullopt;  // two movable joints: not a one-joint path
      movable = j;
    }
    l = model.joints[j].parent_link;
  }
  if (movable < 0) return std::nullopt;
  const JointSpec& joint = model.joints[movable];
  HeldJointPath path;
  path.body = body;
  path.joint = movable;
  path.position_index = model.PositionIndex(joint.name);
  path.type = joint.type;
  path.axis_Joint = joint.axis;
  path.q_start = world.GetJointPositions(body)[path.position_index];
  if (joint.type == JointType::kContinuous) {
    path.q_min = path.q_start - std::numbers::pi;
    path.q_max = path.q_start + std::numbers::pi;
  } else {
    path.q_min = joint.lower;
    path.q_max = joint.upper;
  }
  path.X_WorldJointZero = world.GetLinkPose(body, joint.parent_link) * joint.X_ParentJoint;
  const Eigen::Isometry3d X_WorldChild =
      path.X_WorldJointZero * JointMotion(joint.type, joint.axis, path.q_start);
  path.X_JointTcp = X_WorldChild.inverse() * X_WorldTcp;
  return path;
}

double NearestJointPosition(const HeldJointPath& path, const Eigen::Isometry3d& X_WorldTcp_target) {
  if (!(path.q_max > path.q_min)) return path.q_start;
  constexpr int kSamples = 361;
  double best_q = path.q_start;
  double best_cost = PoseCost(path, best_q, X_WorldTcp_target);
  int best_sample = -1;
  const double spacing = (path.q_max - path.q_min) / (kSamples - 1);
  for (int i = 0; i < kSamples; ++i) {
    const double q = path.q_min + spacing * i;
    const double cost = PoseCost(path, q, X_WorldTcp_target);
    if (cost < best_cost) {
      best_cost = cost;
      best_q = q;
      best_sample = i;
    }
  }
  if (best_sample < 0) return best_q;  // staying put is best
  // Golden-section search in the bracket around the best sample.
  double a = std::max(path.q_min, best_q - spacing), b = std::min(path.q_max, best_q + spacing);
  const double ratio = (std::sqrt(5.0) - 1) / 2;
  double c = b - ratio * (b - a), d = a + ratio * (b - a);
  double cost_c = PoseCost(path, c, X_WorldTcp_target),
         cost_d = PoseCost(path, d, X_WorldTcp_target);
  for (int iteration = 0; iteration < 40; ++iteration) {
    if (cost_c < cost_d) {
      b = d;
      d = c;
      cost_d = cost_c;
      c = b - ratio * (b - a);
      cost_c = PoseCost(path, c, X_WorldTcp_target);
    } else {
      a = c;
      c = d;
      cost_c = cost_d;
      d = a + ratio * (b - a);
      cost_d = PoseCost(path, d, X_WorldTcp_target);
    }
  }
  const double refined = 0.5 * (a + b);
  return PoseCost(path, refined, X_WorldTcp_target) < best_cost ? refined : best_q;
}

}  // namespace gos
