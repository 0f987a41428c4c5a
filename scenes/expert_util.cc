#include "scenes/expert_util.h"

#include <algorithm>

namespace gos {

namespace {

constexpr double kClearanceM = 0.05;

bool SegmentHits(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                 const std::vector<WorldBox>& obstacles) {
  for (const WorldBox& box : obstacles) {
    if (box.IntersectsSegment(a, b)) return true;
  }
  return false;
}

bool PathHits(const std::vector<Eigen::Vector3d>& points, const std::vector<WorldBox>& obstacles) {
  for (size_t i = 1; i < points.size(); ++i) {
    if (SegmentHits(points[i - 1], points[i], obstacles)) return true;
  }
  return false;
}

KeyframeAction Waypoint(const Eigen::Vector3d& p_W, const Eigen::Matrix3d& R_W, bool gripper_open) {
  Eigen::Isometry3d X_WorldTcp = Eigen::Isometry3d::Identity();
  X_WorldTcp.linear() = R_W;
  X_WorldTcp.translation() = p_W;
  return MakeKeyframeAction(X_WorldTcp, gripper_open, false);
}

}  // namespace

KeyframeAction MakeKeyframeAction(const Eigen::Isometry3d& X_WorldTcp, bool gripper_open,
                                  bool ignore_collisions) {
  KeyframeAction action;
  action.X_WorldTcp = X_WorldTcp;
  action.gripper_open = gripper_open;
  action.ignore_collisions = ignore_collisions;
  return action;
}

Eigen::Isometry3d TcpPose(const Eigen::Vector3d& p_W, const Eigen::Vector3d& approach_W,
                          const Eigen::Vector3d& fingers_W) {
  const Eigen::Vector3d z = approach_W.normalized();
  Eigen::Vector3d y = fingers_W - fingers_W.dot(z) * z;
  if (y.norm() < 1e-6) y = z.unitOrthogonal();
  y.normalize();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = y.cross(z);
  X.linear().col(1) = y;
  X.linear().col(2) = z;
  X.translation() = p_W;
  return X;
}

std::vector<KeyframeAction> InsertDetours(const Eigen::Isometry3d& X_WorldTcp_start,
                                          const std::vector<KeyframeAction>& plan,
                                          const std::vector<WorldBox>& obstacles) {
  std::vector<KeyframeAction> result;
  Eigen::Isometry3d previous = X_WorldTcp_start;
  bool gripper_open = true;
  for (const KeyframeAction& action : plan) {
    const Eigen::Vector3d a = previous.translation();
    const Eigen::Vector3d b = action.X_WorldTcp.translation();
    // A contact move of the closed hand (pulling a door, pressing a tongue) is not detoured:
    // while it holds a hinged part the hand follows the hinge, not this segment.
    const bool contact_move = !gripper_open && action.ignore_collisions;
    if (!contact_move && SegmentHits(a, b, obstacles)) {
      // Over the top: rise above the highest obstacle on the way, cross, then descend.
      double top = -1e9;
      for (const WorldBox& box : obstacles) {
        if (box.IntersectsSegment(a, b)) top = std::max(top, box.max_W.z());
      }
      const double z_clear = top + kClearanceM;
      const Eigen::Vector3d up_a(a.x(), a.y(), std::max(a.z(), z_clear));
      const Eigen::Vector3d up_b(b.x(), b.y(), std::max(b.z(), z_clear));
      if (!PathHits({a, up_a, up_b, b}, obstacles)) {
        if ((up_a - a).norm() > 1e-3)
          result.push_back(Waypoint(up_a, previous.linear(), gripper_open));
        result.push_back(Waypoint(up_b, action.X_WorldTcp.linear(), gripper_open));
      } else {
        // Around the side: pass the obstacles at a lateral offset, on the side nearer b.
        double y_side = 0;
        double best = 1e9;
        for (const double sign : {1.0, -1.0}) {
          double y = sign > 0 ? -1e9 : 1e9;
          for (const WorldBox& box : obstacles) {
            y = sign > 0 ? std::max(y, box.max_W.y() + kClearanceM)
                         : std::min(y, box.min_W.y() - kClearanceM);
          }
          const double cost = std::abs(y - a.y()) + std::abs(y - b.y());
          if (cost < best) {
            best = cost;
            y_side = y;
          }
        }
        const Eigen::Vector3d side_a(a.x(), y_side, a.z());
        const Eigen::Vector3d side_b(b.x(), y_side, b.z());
        result.push_back(Waypoint(side_a, previous.linear(), gripper_open));
        result.push_back(Waypoint(side_b, action.X_WorldTcp.linear(), gripper_open));
      }
    }
    result.push_back(action);
    previous = action.X_WorldTcp;
    gripper_open = action.gripper_open;
  }
  return result;
}

bool PlanHitsObstacles(const Eigen::Isometry3d& X_WorldTcp_start,
                       const std::vector<KeyframeAction>& plan,
                       const std::vector<WorldBox>& obstacles) {
  std::vector<Eigen::Vector3d> points = {X_WorldTcp_start.translation()};
  for (const KeyframeAction& action : plan) points.push_back(action.X_WorldTcp.translation());
  return PathHits(points, obstacles);
}

}  // namespace gos
