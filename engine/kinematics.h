// Rigid-body kinematics of a gos::RobotModel with Eigen, independent of Bullet: forward
// kinematics of every link, and for one serial chain (base link -> tip link + a fixed tool
// offset) the tool pose, its geometric Jacobian and damped-least-squares inverse kinematics
// with joint limits and seeded random restarts.
//
// Frames: link frames are the URDF link frames (not the inertial frames). Spatial velocities
// and Jacobian rows follow Drake's order: rows 0-2 angular velocity, rows 3-5 linear velocity
// of the tool origin, both expressed in the base frame.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/robot_model.h"

namespace gos {

// Forward kinematics for the whole tree of a RobotModel. Cheap to copy; keeps no reference to
// the model.
class KinematicTree {
 public:
  explicit KinematicTree(const RobotModel& model);

  int num_links() const { return static_cast<int>(link_parent_joint_.size()); }
  int num_positions() const { return num_positions_; }

  // Poses of every link frame in the root link frame.
  // q: [num_positions()], in RobotModel::movable_joints order (rad for revolute and continuous,
  // m for prismatic). X_RootLink: resized to [num_links()], indexed like RobotModel::links.
  // Throws std::invalid_argument when q has the wrong size.
  void CalcLinkPoses(const Eigen::VectorXd& q, std::vector<Eigen::Isometry3d>* X_RootLink) const;

 private:
  struct Joint {
    JointType type;
    int parent_link;
    int child_link;
    int position_index;  // into q; -1 for fixed joints
    Eigen::Isometry3d X_ParentJoint;
    Eigen::Vector3d axis;  // unit, joint frame
  };
  std::vector<Joint> joints_;           // parents before children
  std::vector<int> link_parent_joint_;  // [links], -1 for the root
  int num_positions_ = 0;
};

// Options for SerialChain::SolveIk.
struct IkOptions {
  double position_tolerance_m = 1e-4;
  double rotation_tolerance_rad = 1e-3;
  int max_iterations_per_try = 200;
  // Tries after the first, each from a configuration sampled uniformly within the limits.
  int max_restarts = 30;
  // Metres of position error that weigh as much as one radian of rotation error in the
  // damped least-squares cost (about the length of a Panda forearm link).
  double rotation_weight_m = 0.2;
  // Levenberg-Marquardt damping (squared, in the weighted task space): starts here, shrinks
  // after a step that lowers the error, grows after one that does not.
  double initial_damping = 1e-3;
  // Largest joint motion of one step, rad (or m); longer steps are scaled down.
  double max_step = 0.5;
  // Fraction of the way to mid-range that each step moves the joints, projected into the
  // Jacobian's null space so the task is unaffected (0 disables it). It acts only while the
  // error exceeds 100x the tolerances, so it never slows the final convergence.
  double null_space_gain = 0.05;
};

// Outcome of SerialChain::SolveIk. `q` is always within the limits; when `success` is false it
// holds the best configuration found.
struct IkResult {
  bool success = false;
  Eigen::VectorXd q;  // [num_joints()]
  double position_error_m = 0;
  double rotation_error_rad = 0;
  int iterations = 0;  // over all tries
  int restarts = 0;    // tries after the first
};

// The movable joints on the path from `base_link` down to `tip_link`, plus a fixed tool frame
// on the tip. Fixed joints on the path are folded into constant transforms. Cheap to copy;
// keeps no reference to the model.
class SerialChain {
 public:
  // Largest number of movable joints in a chain: the hot loops use stack storage of this size.
  static constexpr int kMaxJoints = 12;

  // Throws InputError("<urdf file>: kinematic chain <base> -> <tip>: <problem>") when a link is
  // missing, `base_link` is not an ancestor of `tip_link`, or the chain has no movable joint or
  // more than kMaxJoints. A continuous joint
  // gets limits (-inf, inf); IK samples its restarts within [-pi, pi].
  SerialChain(const RobotModel& model, const std::string& base_link, const std::string& tip_link,
              const Eigen::Isometry3d& X_TipTool = Eigen::Isometry3d::Identity());

  int num_joints() const { return num_joints_; }
  // Names of the chain's joints, base to tip, and their indices into the model's q.
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  const std::vector<int>& position_indices() const { return position_indices_; }
  const Eigen::VectorXd& lower() const { return lower_; }  // [num_joints()]
  const Eigen::VectorXd& upper() const { return upper_; }  // [num_joints()]
  const Eigen::Isometry3d& X_TipTool() const { return X_TipTool_; }

  // Pose of the tool frame in the base link frame. q: [num_joints()], chain order.
  Eigen::Isometry3d CalcToolPose(const Eigen::VectorXd& q) const;

  // Geometric Jacobian of the tool origin in the base frame: [6, num_joints()], rows 0-2 the
  // angular velocity, rows 3-5 the linear velocity of the tool origin per unit joint rate.
  Eigen::Matrix<double, 6, Eigen::Dynamic> CalcJacobian(const Eigen::VectorXd& q) const;

  // Damped-least-squares IK toward X_BaseTool_desired, starting from q_seed (clamped into the
  // limits), then from up to options.max_restarts uniformly sampled configurations; the samples
  // are a deterministic function of `seed`. Every iterate is clamped into the limits.
  IkResult SolveIk(const Eigen::Isometry3d& X_BaseTool_desired, const Eigen::VectorXd& q_seed,
                   const IkOptions& options = {}, uint64_t seed = 0) const;

  // True when every entry of q lies within [lower(), upper()] (with `slack`).
  bool WithinLimits(const Eigen::VectorXd& q, double slack = 0) const;

 private:
  using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxJoints, 1>;
  using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxJoints>;
  struct Joint {
    bool prismatic;
    // Pose of this joint's frame (at zero position) in the previous joint's moved frame (the
    // base frame for the first joint).
    Eigen::Isometry3d X_PreviousJoint;
    Eigen::Vector3d axis;  // unit, joint frame
  };

  // Tool pose and, when J is not null, the Jacobian; no heap allocation.
  Eigen::Isometry3d CalcToolPoseAndJacobian(const Eigen::Ref<const Eigen::VectorXd>& q,
                                            Jacobian* J) const;
  // One damped-least-squares try from q (in and out); returns its iteration count.
  int RunIkTry(const Eigen::Isometry3d& X_BaseTool_desired, const IkOptions& options,
               JointVector* q, double* position_error_m, double* rotation_error_rad) const;

  int num_joints_ = 0;
  std::vector<Joint> joints_;
  Eigen::Isometry3d X_LastJointTool_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_TipTool_ = Eigen::Isometry3d::Identity();
  std::vector<std::string> joint_names_;
  std::vector<int> position_indices_;
  Eigen::VectorXd lower_, upper_;
};

// Rotation error of R_actual against R_desired, in rad (the angle of R_desired * R_actual^T).
double RotationAngleBetween(const Eigen::Matrix3d& R_desired, const Eigen::Matrix3d& R_actual);

}  // namespace gos
