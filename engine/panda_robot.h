// A Panda in a PhysicsWorld: arm position control, coupled gripper, and grasp attachment.
//
// As in RLBench, a closed gripper that touches a registered graspable part welds it to the
// hand; opening the gripper releases it. UpdateGrasp() runs that rule and must be called after
// each physics step (Scene::Step does).
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/kinematics.h"
#include "engine/physics_world.h"
#include "engine/robot_model.h"

namespace gos {

struct PandaOptions {
  std::string name = "panda";
  Eigen::Isometry3d X_WorldBase = Eigen::Isometry3d::Identity();
  double finger_max_force_n = 20.0;  // small, so a closing gripper does not crush or launch
  double grasp_max_force_n = 400.0;  // strength of the grasp weld
};

struct GraspablePart {
  BodyId body = -1;
  int link = 0;  // RobotModel link index (0 = root)
  bool operator==(const GraspablePart&) const = default;
};

class PandaRobot {
 public:
  // Adds the Panda (fixed base) to `world`; the model must be the shipped Panda or a
  // franka_description tree with the same link and joint names. Throws InputError otherwise.
  PandaRobot(PhysicsWorld* world, std::shared_ptr<const RobotModel> model,
             const PandaOptions& options = {});

  BodyId body() const { return body_; }
  const PhysicsWorld& world() const { return *world_; }
  const RobotModel& model() const { return *model_; }
  const SerialChain& arm() const { return arm_; }
  int hand_link() const { return hand_link_; }
  int left_finger_link() const { return left_finger_link_; }
  int right_finger_link() const { return right_finger_link_; }

  // Teleports the arm ([7], rad) and the fingers, zeroing velocities; targets follow.
  void Reset(const Eigen::VectorXd& q_arm, bool gripper_open);
  // Position targets for the 7 arm joints. Throws std::invalid_argument on NaN/inf or a wrong
  // size (nothing changes then).
  void SetArmTargets(const Eigen::VectorXd& q_arm);
  void SetGripperOpen(bool open);
  bool gripper_commanded_open() const { return gripper_open_; }

  Eigen::VectorXd arm_positions() const;     // [7]
  Eigen::Vector2d finger_positions() const;  // [left, right], m, 0 = closed
  double arm_speed() const;                  // norm of the 7 arm joint speeds, rad/s
  Eigen::Isometry3d X_WorldHand() const;
  Eigen::Isometry3d X_WorldTcp() const;
  Eigen::Isometry3d X_WorldBase() const;

  void AddGraspable(const GraspablePart& part);
  // Attach on close + contact, release on open. Call after each physics step.
  void UpdateGrasp();
  std::optional<GraspablePart> grasped() const { return grasped_; }

 private:
  PhysicsWorld* world_;
  std::shared_ptr<const RobotModel> model_;
  PandaOptions options_;
  BodyId body_ = -1;
  SerialChain arm_;
  std::vector<int> arm_position_indices_;  // [7] into the model's q
  int left_finger_position_ = -1, right_finger_position_ = -1;
  int hand_link_ = -1, left_finger_link_ = -1, right_finger_link_ = -1;
  bool gripper_open_ = true;
  std::vector<GraspablePart> graspables_;
  std::optional<GraspablePart> grasped_;
  ConstraintId grasp_constraint_ = -1;
  Eigen::VectorXd q_targets_;  // [model positions]
};

}  // namespace gos
