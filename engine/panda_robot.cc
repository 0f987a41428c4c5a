#include "engine/panda_robot.h"

#include <cmath>
#include <stdexcept>

#include "base/error.h"
#include "engine/panda.h"

namespace gos {

namespace {

int RequireLink(const RobotModel& model, const char* name) {
  const int link = model.FindLink(name);
  if (link < 0) {
    throw InputError(model.urdf_file.string() + ": not a Panda: link '" + name + "' missing");
  }
  return link;
}

int RequirePosition(const RobotModel& model, const char* joint) {
  const int position = model.PositionIndex(joint);
  if (position < 0) {
    throw InputError(model.urdf_file.string() + ": not a Panda: joint '" + joint + "' missing");
  }
  return position;
}

const RobotModel& Checked(const std::shared_ptr<const RobotModel>& model) {
  GOS_CHECK(model != nullptr);
  RequireLink(*model, kPandaBaseLink);
  RequireLink(*model, kPandaHandLink);
  return *model;
}

}  // namespace

PandaRobot::PandaRobot(PhysicsWorld* world, std::shared_ptr<const RobotModel> model,
                       const PandaOptions& options)
    : world_(world), model_(model), options_(options), arm_(MakePandaArmChain(Checked(model))) {
  GOS_CHECK(world_ != nullptr);
  hand_link_ = RequireLink(*model_, kPandaHandLink);
  left_finger_link_ = RequireLink(*model_, kPandaLeftFingerLink);
  right_finger_link_ = RequireLink(*model_, kPandaRightFingerLink);
  for (const char* joint : kPandaArmJointNames) {
    arm_position_indices_.push_back(RequirePosition(*model_, joint));
  }
  left_finger_position_ = RequirePosition(*model_, kPandaLeftFingerJoint);
  right_finger_position_ = RequirePosition(*model_, kPandaRightFingerJoint);

  BodyOptions body_options;
  body_options.name = options.name;
  body_options.X_WorldRoot = options.X_WorldBase;
  body_options.fixed_base = true;
  body_options.lateral_friction = 1.0;
  body_ = world_->AddBody(model_, body_options);
  world_->SetMotorMaxForce(body_, left_finger_position_, options.finger_max_force_n);
  world_->SetMotorMaxForce(body_, right_finger_position_, options.finger_max_force_n);
  // Both fingers open along their own axes, so equal positions = symmetric (ratio -1).
  world_->AddGearConstraint(body_, left_finger_position_, right_finger_position_, -1.0,
                            options.finger_max_force_n * 5);
  q_targets_ = Eigen::VectorXd::Zero(model_->num_positions());
  Reset(PandaReadyPose(), /*gripper_open=*/true);
}

void PandaRobot::Reset(const Eigen::VectorXd& q_arm, bool gripper_open) {
  if (q_arm.size() != kPandaArmJoints || !q_arm.allFinite()) {
    throw std::invalid_argument("panda: reset needs 7 finite joint positions");
  }
  if (grasp_constraint_ >= 0) {
    world_->RemoveConstraint(grasp_constraint_);
    grasp_constraint_ = -1;
    grasped_.reset();
  }
  Eigen::VectorXd q = world_->GetJointPositions(body_);
  for (int i = 0; i < kPandaArmJoints; ++i) q[arm_position_indices_[i]] = q_arm[i];
  const double finger = gripper_open ? kPandaFingerTravelM : 0.0;
  q[left_finger_position_] = finger;
  q[right_finger_position_] = finger;
  world_->SetJointPositions(body_, q);
  q_targets_ = q;
  world_->SetJointTargets(body_, q_targets_);
  gripper_open_ = gripper_open;
}

void PandaRobot::SetArmTargets(const Eigen::VectorXd& q_arm) {
  if (q_arm.size() != kPandaArmJoints) {
    throw std::invalid_argument("panda: arm targets need 7 values, got " +
                                std::to_string(q_arm.size()));
  }
  for (int i = 0; i < kPandaArmJoints; ++i) {
    if (!std::isfinite(q_arm[i])) {
      throw std::invalid_argument("panda: arm target for joint " + std::to_string(i + 1) +
                                  " is not finite");
    }
  }
  for (int i = 0; i < kPandaArmJoints; ++i) {
    q_targets_[arm_position_indices_[i]] = std::clamp(q_arm[i], arm_.lower()[i], arm_.upper()[i]);
  }
  world_->SetJointTargets(body_, q_targets_);
}

void PandaRobot::SetGripperOpen(bool open) {
  gripper_open_ = open;
  const double finger = open ? kPandaFingerTravelM : 0.0;
  q_targets_[left_finger_position_] = finger;
  q_targets_[right_finger_position_] = finger;
  world_->SetJointTargets(body_, q_targets_);
}

Eigen::VectorXd PandaRobot::arm_positions() const {
  const Eigen::VectorXd q = world_->GetJointPositions(body_);
  Eigen::VectorXd q_arm(kPandaArmJoints);
  for (int i = 0; i < kPandaArmJoints; ++i) q_arm[i] = q[arm_position_indices_[i]];
  return q_arm;
}

double PandaRobot::arm_speed() const {
  const Eigen::VectorXd v = world_->GetJointVelocities(body_);
  double sum = 0;
  for (int index : arm_position_indices_) sum += v[index] * v[index];
  return std::sqrt(sum);
}

Eigen::Vector2d PandaRobot::finger_positions() const {
  const Eigen::VectorXd q = world_->GetJointPositions(body_);
  return Eigen::Vector2d(q[left_finger_position_], q[right_finger_position_]);
}

Eigen::Isometry3d PandaRobot::X_WorldHand() const { return world_->GetLinkPose(body_, hand_link_); }
Eigen::Isometry3d PandaRobot::X_WorldTcp() const { return X_WorldHand() * PandaX_HandTcp(); }
Eigen::Isometry3d PandaRobot::X_WorldBase() const { return world_->GetRootPose(body_); }

void PandaRobot::AddGraspable(const GraspablePart& part) {
  // The root of a fixed body cannot move: welding it would silently pin the hand.
  if (part.link == 0 && world_->body_fixed_base(part.body)) {
    throw std::invalid_argument("panda: the root link of fixed body '" +
                                world_->body_name(part.body) + "' cannot be graspable");
  }
  for (const GraspablePart& existing : graspables_) {
    if (existing == part) return;
  }
  graspables_.push_back(part);
}

void PandaRobot::UpdateGrasp() {
  if (gripper_open_) {
    if (grasp_constraint_ >= 0) {
      world_->RemoveConstraint(grasp_constraint_);
      grasp_constraint_ = -1;
      grasped_.reset();
    }
    return;
  }
  if (grasped_) return;
  for (const GraspablePart& part : graspables_) {
    const bool touching = world_->InContact(body_, left_finger_link_, part.body, part.link) ||
                          world_->InContact(body_, right_finger_link_, part.body, part.link);
    if (!touching) continue;
    grasp_constraint_ = world_->AddFixedConstraint(body_, hand_link_, part.body, part.link,
                                                   options_.grasp_max_force_n);
    grasped_ = part;
    return;
  }
}

}  // namespace gos
