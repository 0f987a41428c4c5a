// The path a hand must follow while it holds a part that moves about one joint: a door's
// handle (hinge), a knob (continuous joint), a lid's handle, a drawer (prismatic). The grasp
// is a weld, so the TCP stays fixed in the moving link's frame: X_WorldTcp(q) =
// X_WorldJoint(q) * X_JointTcp. The motion executor moves the joint position q from where it is
// to the position whose TCP pose is closest to the commanded target (so the hand follows the
// hinge compliantly instead of cutting a chord through it), which lets one keyframe action
// open a door, as in RLBench, where a chain of straight segments needed one keyframe per chord.
#pragma once

#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/physics_world.h"
#include "engine/robot_model.h"

namespace gos {

struct HeldJointPath {
  BodyId body = -1;
  int joint = -1;           // index into RobotModel::joints: the one movable joint
  int position_index = -1;  // into the body's q
  JointType type = JointType::kRevolute;
  double q_start = 0;           // joint position when the path was made
  double q_min = 0, q_max = 0;  // the range searched: limits; q_start +- pi if continuous
  Eigen::Vector3d axis_Joint = Eigen::Vector3d::UnitZ();  // unit, joint frame
  // The joint frame at q = 0, world (the parent links are fixed, so it does not move).
  Eigen::Isometry3d X_WorldJointZero = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_JointTcp = Eigen::Isometry3d::Identity();  // the grasp, child frame

  // The TCP pose, world, with the joint at q.
  Eigen::Isometry3d X_WorldTcpAt(double q) const;
};

// The path of the TCP while it holds (body, link): found when the body has a fixed base and
// exactly one movable joint lies between `link` and the root (every other joint on the way is
// fixed); nullopt otherwise (a free object such as a cup moves with the hand along any line).
std::optional<HeldJointPath> FindHeldJointPath(const PhysicsWorld& world, BodyId body, int link,
                                               const Eigen::Isometry3d& X_WorldTcp);

// Weight of rotation against translation when comparing TCP poses: 0.1 m per radian, i.e. a
// 10 deg error weighs like 1.7 cm.
inline constexpr double kHeldPathMetresPerRadian = 0.1;

// The joint position within [q_min, q_max] whose TCP pose is nearest X_WorldTcp_target
// (position error plus kHeldPathMetresPerRadian x rotation error; the rotation is compared
// under the gripper's half-turn symmetry about its approach axis, TCP z). Dense samples, then
// a golden-section refinement: deterministic.
double NearestJointPosition(const HeldJointPath& path, const Eigen::Isometry3d& X_WorldTcp_target);

// The rotation angle between two TCP orientations, rad, counting the gripper's half-turn
// about its approach axis (TCP z) as the same grasp.
double GripperSymmetricAngle(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b);

}  // namespace gos
