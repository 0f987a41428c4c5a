#include "engine/kinematics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "base/error.h"

namespace gos {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// Motion of a joint frame for position q: rotation about or translation along `axis`.
Eigen::Isometry3d JointMotion(JointType type, const Eigen::Vector3d& axis, double q) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  switch (type) {
    case JointType::kRevolute:
    case JointType::kContinuous:
      X.linear() = Eigen::AngleAxisd(q, axis).toRotationMatrix();
      break;
    case JointType::kPrismatic:
      X.translation() = q * axis;
      break;
    case JointType::kFixed:
      break;
  }
  return X;
}

int FindLinkIndex(const RobotModel& model, const std::string& name) {
  for (size_t i = 0; i < model.links.size(); ++i) {
    if (model.links[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int PositionIndexOfJoint(const RobotModel& model, int joint_index) {
  for (size_t i = 0; i < model.movable_joints.size(); ++i) {
    if (model.movable_joints[i] == joint_index) return static_cast<int>(i);
  }
  return -1;
}

// Rotation vector (axis * angle, angle in [0, pi]) of R; robust near 0 and pi.
Eigen::Vector3d RotationVector(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond quaternion(R);
  if (quaternion.w() < 0) quaternion.coeffs() = -quaternion.coeffs();
  const Eigen::Vector3d v = quaternion.vec();
  const double sin_half = v.norm();
  if (sin_half < 1e-12) return 2.0 * v;  // small-angle limit
  return (2.0 * std::atan2(sin_half, quaternion.w()) / sin_half) * v;
}

// Uniform double in [0, 1) from 53 random bits: identical on every platform, unlike
// std::uniform_real_distribution.
double UniformUnit(uint64_t* state) {
  // splitmix64
  uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

}  // namespace

double RotationAngleBetween(const Eigen::Matrix3d& R_desired, const Eigen::Matrix3d& R_actual) {
  return RotationVector(R_desired * R_actual.transpose()).norm();
}

// ---------------------------------------------------------------------------------------------
// KinematicTree

KinematicTree::KinematicTree(const RobotModel& model)
    : link_parent_joint_(model.links.size(), -1), num_positions_(model.num_positions()) {
  joints_.reserve(model.joints.size());
  for (size_t j = 0; j < model.joints.size(); ++j) {
    const JointSpec& spec = model.joints[j];
    GOS_CHECK(spec.parent_link >= 0 && spec.parent_link < num_links());
    GOS_CHECK(spec.child_link >= 0 && spec.child_link < num_links());
    // Parents before children lets CalcLinkPoses run in one forward pass.
    GOS_CHECK(spec.parent_link < spec.child_link);
    const int position_index = PositionIndexOfJoint(model, static_cast<int>(j));
    GOS_CHECK(spec.is_movable() == (position_index >= 0));
    joints_.push_back(Joint{spec.type, spec.parent_link, spec.child_link, position_index,
                            spec.X_ParentJoint, spec.axis.normalized()});
    link_parent_joint_[spec.child_link] = static_cast<int>(j);
  }
}

void KinematicTree::CalcLinkPoses(const Eigen::VectorXd& q,
                                  std::vector<Eigen::Isometry3d>* X_RootLink) const {
  GOS_CHECK(X_RootLink != nullptr);
  if (q.size() != num_positions_) {
    throw std::invalid_argument("KinematicTree::CalcLinkPoses: q has " + std::to_string(q.size()) +
                                " entries, the model has " + std::to_string(num_positions_) +
                                " positions");
  }
  X_RootLink->resize(link_parent_joint_.size());
  (*X_RootLink)[0].setIdentity();
  for (const Joint& joint : joints_) {
    const double q_joint = joint.position_index >= 0 ? q[joint.position_index] : 0.0;
    (*X_RootLink)[joint.child_link] = (*X_RootLink)[joint.parent_link] * joint.X_ParentJoint *
                                      JointMotion(joint.type, joint.axis, q_joint);
  }
}

// ---------------------------------------------------------------------------------------------
// SerialChain

SerialChain::SerialChain(const RobotModel& model, const std::string& base_link,
                         const std::string& tip_link, const Eigen::Isometry3d& X_TipTool)
    : X_TipTool_(X_TipTool) {
  const int base = FindLinkIndex(model, base_link);
  const int tip = FindLinkIndex(model, tip_link);
  const std::string where = (model.urdf_file.empty() ? model.name : model.urdf_file.string()) +
                            ": kinematic chain " + base_link + " -> " + tip_link;
  if (base < 0) throw InputError(where + ": no link named '" + base_link + "'");
  if (tip < 0) throw InputError(where + ": no link named '" + tip_link + "'");

  // Walk up from the tip to the base, then reverse to base-to-tip order.
  std::vector<int> path_joints;
  for (int link = tip; link != base;) {
    const int joint = model.links[link].parent_joint;
    if (joint < 0) {
      throw InputError(where + ": '" + base_link + "' is not an ancestor of '" + tip_link + "'");
    }
    path_joints.push_back(joint);
    link = model.joints[joint].parent_link;
  }
  std::reverse(path_joints.begin(), path_joints.end());

  // Fold fixed joints into the constant transform before the next movable joint.
  Eigen::Isometry3d X_accumulated = Eigen::Isometry3d::Identity();
  std::vector<double> lower, upper;
  for (const int j : path_joints) {
    const JointSpec& spec = model.joints[j];
    X_accumulated = X_accumulated * spec.X_ParentJoint;
    if (!spec.is_movable()) continue;
    joints_.push_back(
        Joint{spec.type == JointType::kPrismatic, X_accumulated, spec.axis.normalized()});
    X_accumulated.setIdentity();
    joint_names_.push_back(spec.name);
    position_indices_.push_back(PositionIndexOfJoint(model, j));
    const bool limited = spec.has_limits();
    lower.push_back(limited ? spec.lower : -std::numeric_limits<double>::infinity());
    upper.push_back(limited ? spec.upper : std::numeric_limits<double>::infinity());
  }
  X_LastJointTool_ = X_accumulated * X_TipTool;
  num_joints_ = static_cast<int>(joints_.size());
  if (num_joints_ == 0) throw InputError(where + ": the chain has no movable joint");
  if (num_joints_ > kMaxJoints) {
    throw InputError(where + ": the chain has " + std::to_string(num_joints_) +
                     " movable joints, at most " + std::to_string(kMaxJoints) + " are supported");
  }
  lower_ = Eigen::Map<Eigen::VectorXd>(lower.data(), num_joints_);
  upper_ = Eigen::Map<Eigen::VectorXd>(upper.data(), num_joints_);
}

bool SerialChain::WithinLimits(const Eigen::VectorXd& q, double slack) const {
  if (q.size() != num_joints_) return false;
  for (int i = 0; i < num_joints_; ++i) {
    if (!(q[i] >= lower_[i] - slack && q[i] <= upper_[i] + slack)) return false;
  }
  return true;
}

Eigen::Isometry3d SerialChain::CalcToolPoseAndJacobian(const Eigen::Ref<const Eigen::VectorXd>& q,
                                                       Jacobian* J) const {
  // Joint origins and axes in the base frame, for the Jacobian columns.
  Eigen::Vector3d p_BJ[kMaxJoints];  // NOLINT: fixed-size scratch, no allocation
  Eigen::Vector3d a_B[kMaxJoints];   // NOLINT
  Eigen::Isometry3d X_BJ = Eigen::Isometry3d::Identity();
  for (int i = 0; i < num_joints_; ++i) {
    const Joint& joint = joints_[i];
    X_BJ = X_BJ * joint.X_PreviousJoint;
    p_BJ[i] = X_BJ.translation();
    a_B[i] = X_BJ.linear() * joint.axis;
    if (joint.prismatic) {
      X_BJ.translation() += q[i] * a_B[i];
    } else {
      X_BJ.linear() = X_BJ.linear() * Eigen::AngleAxisd(q[i], joint.axis).toRotationMatrix();
    }
  }
  const Eigen::Isometry3d X_BaseTool = X_BJ * X_LastJointTool_;
  if (J != nullptr) {
    J->resize(6, num_joints_);
    const Eigen::Vector3d p_BTool = X_BaseTool.translation();
    for (int i = 0; i < num_joints_; ++i) {
      if (joints_[i].prismatic) {
        J->col(i) << Eigen::Vector3d::Zero(), a_B[i];
      } else {
        J->col(i) << a_B[i], a_B[i].cross(p_BTool - p_BJ[i]);
      }
    }
  }
  return X_BaseTool;
}

Eigen::Isometry3d SerialChain::CalcToolPose(const Eigen::VectorXd& q) const {
  GOS_CHECK(q.size() == num_joints_);
  return CalcToolPoseAndJacobian(q, nullptr);
}

Eigen::Matrix<double, 6, Eigen::Dynamic> SerialChain::CalcJacobian(const Eigen::VectorXd& q) const {
  GOS_CHECK(q.size() == num_joints_);
  Jacobian J;
  CalcToolPoseAndJacobian(q, &J);
  return J;
}

namespace {

// Weighted task-space error [rotation * weight; position] of X against X_desired, and its
// squared norm.
struct PoseError {
  Vector6d e;
  double cost;
  double position_m;
  double rotation_rad;
};

PoseError CalcPoseError(const Eigen::Isometry3d& X_desired, const Eigen::Isometry3d& X,
                        double rotation_weight_m) {
  PoseError error;
  const Eigen::Vector3d e_rotation = RotationVector(X_desired.linear() * X.linear().transpose());
  const Eigen::Vector3d e_position = X_desired.translation() - X.translation();
  error.e << rotation_weight_m * e_rotation, e_position;
  error.cost = error.e.squaredNorm();
  error.position_m = e_position.norm();
  error.rotation_rad = e_rotation.norm();
  return error;
}

}  // namespace

int SerialChain::RunIkTry(const Eigen::Isometry3d& X_BaseTool_desired, const IkOptions& options,
                          JointVector* q_inout, double* position_error_m,
                          double* rotation_error_rad) const {
  const int n = num_joints_;
  const double w = options.rotation_weight_m;
  JointVector& q = *q_inout;
  Jacobian J(6, n);
  PoseError error = CalcPoseError(X_BaseTool_desired, CalcToolPoseAndJacobian(q, &J), w);
  J.topRows<3>() *= w;  // weighted Jacobian: rows match error.e

  const auto converged = [&](const PoseError& e) {
    return e.position_m <= options.position_tolerance_m &&
           e.rotation_rad <= options.rotation_tolerance_rad;
  };

  double damping = options.initial_damping;
  double best_cost = error.cost;
  int iterations_since_progress = 0;
  int iteration = 0;
  JointVector dq(n), q_new(n), null_pull(n);
  Jacobian J_active(6, n), J_new(6, n);
  Eigen::Matrix<bool, Eigen::Dynamic, 1, 0, kMaxJoints, 1> frozen(n);
  for (; iteration < options.max_iterations_per_try && !converged(error); ++iteration) {
    // Damped least squares with joints that would cross a limit frozen at that limit and the
    // rest re-solved for the remaining error (a few passes at most).
    // The pull only acts far from the goal: near it, it would fight the final convergence.
    const bool pull_to_middle =
        options.null_space_gain > 0 && (error.position_m > 100 * options.position_tolerance_m ||
                                        error.rotation_rad > 100 * options.rotation_tolerance_rad);
    frozen.setConstant(false);
    Vector6d e_remaining = error.e;
    dq.setZero();
    for (int pass = 0; pass < 3; ++pass) {
      J_active = J;
      for (int i = 0; i < n; ++i) {
        if (frozen[i]) J_active.col(i).setZero();
      }
      Matrix6d A = J_active * J_active.transpose();
      A.diagonal().array() += damping;
      const Eigen::LDLT<Matrix6d> ldlt(A);
      JointVector step = J_active.transpose() * ldlt.solve(e_remaining);
      // Null-space pull toward mid-range, projected so that it leaves the task untouched.
      if (pull_to_middle) {
        for (int i = 0; i < n; ++i) {
          const double range = upper_[i] - lower_[i];
          null_pull[i] = (frozen[i] || !std::isfinite(range))
                             ? 0.0
                             : options.null_space_gain * (0.5 * (lower_[i] + upper_[i]) - q[i]);
        }
        step += null_pull - J_active.transpose() * ldlt.solve(J_active * null_pull);
      }
      bool newly_frozen = false;
      for (int i = 0; i < n; ++i) {
        if (frozen[i]) continue;
        const double target = q[i] + step[i];
        if (target > upper_[i] || target < lower_[i]) {
          frozen[i] = true;
          newly_frozen = true;
          dq[i] = std::clamp(target, lower_[i], upper_[i]) - q[i];
          e_remaining -= J.col(i) * dq[i];
        }
      }
      if (!newly_frozen || pass == 2) {
        for (int i = 0; i < n; ++i) {
          if (!frozen[i]) dq[i] = step[i];
        }
        break;
      }
    }
    const double largest = dq.cwiseAbs().maxCoeff();
    if (largest > options.max_step) dq *= options.max_step / largest;
    q_new = (q + dq).cwiseMax(lower_).cwiseMin(upper_);

    const PoseError error_new =
        CalcPoseError(X_BaseTool_desired, CalcToolPoseAndJacobian(q_new, &J_new), w);
    if (error_new.cost < error.cost) {
      q = q_new;
      error = error_new;
      J = J_new;
      J.topRows<3>() *= w;
      damping = std::max(damping * 0.3, 1e-9);
    } else {
      damping = std::min(damping * 10.0, 1e6);
    }
    // A try that stops making progress is in a local minimum (or at the limits): restart.
    if (error.cost < 0.9 * best_cost) {
      best_cost = error.cost;
      iterations_since_progress = 0;
    } else if (++iterations_since_progress > 20) {
      ++iteration;
      break;
    }
  }
  *position_error_m = error.position_m;
  *rotation_error_rad = error.rotation_rad;
  return iteration;
}

IkResult SerialChain::SolveIk(const Eigen::Isometry3d& X_BaseTool_desired,
                              const Eigen::VectorXd& q_seed, const IkOptions& options,
                              uint64_t seed) const {
  if (q_seed.size() != num_joints_) {
    throw std::invalid_argument("SerialChain::SolveIk: q_seed has " +
                                std::to_string(q_seed.size()) + " entries, the chain has " +
                                std::to_string(num_joints_) + " joints");
  }
  const int n = num_joints_;
  IkResult result;
  result.q.resize(n);
  double best_score = std::numeric_limits<double>::infinity();
  uint64_t rng_state = seed;
  JointVector q = q_seed.cwiseMax(lower_).cwiseMin(upper_);
  for (int attempt = 0; attempt <= options.max_restarts; ++attempt) {
    if (attempt > 0) {
      for (int i = 0; i < n; ++i) {
        const double lo = std::isfinite(lower_[i]) ? lower_[i] : -std::numbers::pi;
        const double hi = std::isfinite(upper_[i]) ? upper_[i] : std::numbers::pi;
        q[i] = lo + (hi - lo) * UniformUnit(&rng_state);
      }
    }
    double position_error_m = 0, rotation_error_rad = 0;
    result.iterations +=
        RunIkTry(X_BaseTool_desired, options, &q, &position_error_m, &rotation_error_rad);
    const double score = position_error_m / options.position_tolerance_m +
                         rotation_error_rad / options.rotation_tolerance_rad;
    if (score < best_score) {
      best_score = score;
      result.q = q;
      result.position_error_m = position_error_m;
      result.rotation_error_rad = rotation_error_rad;
    }
    result.restarts = attempt;
    if (position_error_m <= options.position_tolerance_m &&
        rotation_error_rad <= options.rotation_tolerance_rad) {
      result.success = true;
      break;
    }
  }
  return result;
}

}  // namespace gos
