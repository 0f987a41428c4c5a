// Bullet Featherstone simulation of articulated bodies imported from RobotModel.
//
// Each body is one btMultiBody: the root link is the base (fixed or floating), every other
// link a multibody link whose Bullet frame is the link's principal inertial frame. Movable
// joints get a limit constraint (revolute, prismatic) and a btMultiBodyJointMotor used for
// position control. All Bullet types stay in physics_world.cc.
//
// Stages of Step(): motor targets => constraint rows; contacts + constraints => velocities;
// velocities => positions (semi-implicit Euler at 240 Hz).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/robot_model.h"

namespace gos {

using BodyId = int;
using ConstraintId = int;

struct PhysicsOptions {
  double time_step_s = 1.0 / 240.0;
  Eigen::Vector3d gravity_W{0, 0, -9.81};
  int solver_iterations = 30;
};

struct BodyOptions {
  std::string name;  // unique in the world; defaults to the model's name
  Eigen::Isometry3d X_WorldRoot = Eigen::Isometry3d::Identity();  // URDF root link frame
  bool fixed_base = true;
  double lateral_friction = 0.9;
  double rolling_friction = 0.0;
  double restitution = 0.0;
  // Position-motor gains per movable joint (Bullet's kp/kd on position and velocity error,
  // dimensionless) and the motor force/torque cap: the URDF effort limit when given, else
  // default_max_force (N or Nm).
  double motor_position_gain = 0.2;
  double motor_velocity_gain = 1.0;
  double default_max_force = 10.0;
  bool motors_enabled = true;
  bool self_collision = false;
};

// A contact point between two links, from Bullet's manifolds.
struct ContactPoint {
  BodyId body_a = -1, body_b = -1;
  int link_a = -1, link_b = -1;  // RobotModel link index (root = 0)
  Eigen::Vector3d p_W_on_a, p_W_on_b;
  double distance_m = 0;  // negative when penetrating
  double normal_impulse = 0;
};

struct PhysicsCounters {
  int64_t steps = 0;
  int64_t non_finite_state_resets = 0;  // numerical trouble is counted, not thrown (as MuJoCo)
};

class PhysicsWorld {
 public:
  explicit PhysicsWorld(const PhysicsOptions& options = {});
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  // Adds a body. The model must outlive the world (shared ownership makes that automatic).
  // Throws InputError when a floating base has no mass or a name is taken.
  BodyId AddBody(std::shared_ptr<const RobotModel> model, const BodyOptions& options);

  int num_bodies() const;
  const RobotModel& body_model(BodyId body) const;
  const std::string& body_name(BodyId body) const;
  bool body_fixed_base(BodyId body) const;
  BodyId FindBody(const std::string& name) const;  // -1 when absent

  // Teleports the joints (q in RobotModel::movable_joints order) and zeroes velocities.
  // Throws std::invalid_argument on a wrong size or a non-finite value.
  void SetJointPositions(BodyId body, const Eigen::VectorXd& q);
  Eigen::VectorXd GetJointPositions(BodyId body) const;
  Eigen::VectorXd GetJointVelocities(BodyId body) const;

  // Position-motor targets. Throws std::invalid_argument on a wrong size or a non-finite
  // value; the previous target stays.
  void SetJointTargets(BodyId body, const Eigen::VectorXd& q_target);
  void SetJointTarget(BodyId body, int position_index, double q_target);
  // Caps one motor's force (N) or torque (Nm).
  void SetMotorMaxForce(BodyId body, int position_index, double max_force);

  Eigen::Isometry3d GetRootPose(BodyId body) const;  // X_WorldRoot (URDF root link frame)
  void SetRootPose(BodyId body, const Eigen::Isometry3d& X_WorldRoot);  // zeroes base velocity
  // URDF link frame of model link `link` in the world.
  Eigen::Isometry3d GetLinkPose(BodyId body, int link) const;

  // Welds (body_b, link_b) to (body_a, link_a) at their current relative pose.
  ConstraintId AddFixedConstraint(BodyId body_a, int link_a, BodyId body_b, int link_b,
                                  double max_force);
  // Couples two movable joints of one body: v_a + ratio * v_b = 0 (ratio -1: equal motion).
  ConstraintId AddGearConstraint(BodyId body, int position_index_a, int position_index_b,
                                 double ratio, double max_force);
  void RemoveConstraint(ConstraintId constraint);

  void Step(int steps = 1);
  double time_s() const;
  double time_step_s() const;
  const PhysicsCounters& counters() const;

  // Contacts from the last step (distance <= 0.5 mm).
  std::vector<ContactPoint> Contacts() const;
  bool InContact(BodyId body_a, int link_a, BodyId body_b, int link_b) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gos
