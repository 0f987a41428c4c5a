// PhysicsWorld: RobotModel -> btMultiBody import and stepping.
//
// Sections: conversions | shapes | body import | state access | constraints | stepping.
#include "engine/physics_world.h"

#include <cmath>
#include <map>
#include <stdexcept>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyFixedConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyGearConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>
#include <Eigen/Eigenvalues>

#include "base/error.h"
#include "engine/mesh.h"

namespace gos {

// ---------------------------------------------------------------------------- conversions
namespace {

// Links without mass would make the articulated-body inertia singular; massless URDF links
// (flanges, TCP frames) get this floor, far below anything that matters dynamically.
constexpr double kMinLinkMass = 1e-3;
constexpr double kMinPrincipalInertia = 1e-6;
constexpr double kCollisionMargin = 0.001;

btVector3 ToBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d ToEigen(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

btMatrix3x3 ToBt(const Eigen::Matrix3d& m) {
  return btMatrix3x3(m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1),
                     m(2, 2));
}

btTransform ToBt(const Eigen::Isometry3d& X) {
  return btTransform(ToBt(Eigen::Matrix3d(X.linear())), ToBt(Eigen::Vector3d(X.translation())));
}

Eigen::Isometry3d ToEigen(const btTransform& X) {
  Eigen::Isometry3d result = Eigen::Isometry3d::Identity();
  const btMatrix3x3& basis = X.getBasis();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) result.linear()(r, c) = basis[r][c];
  }
  result.translation() = ToEigen(X.getOrigin());
  return result;
}

btQuaternion ToBtQuaternion(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return btQuaternion(q.x(), q.y(), q.z(), q.w());
}

// Principal inertial frame of a link (Bullet's link frame) in the URDF link frame, and the
// principal moments.
struct MassFrame {
  double mass = 0;
  Eigen::Vector3d principal_inertia = Eigen::Vector3d::Zero();
  Eigen::Isometry3d X_LinkCom = Eigen::Isometry3d::Identity();
};

MassFrame ComputeMassFrame(const LinkSpec& link, bool apply_floor) {
  MassFrame frame;
  frame.mass = link.mass_kg;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(link.inertia_kgm2);
  Eigen::Matrix3d axes = solver.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
  frame.principal_inertia = solver.eigenvalues();
  frame.X_LinkCom.linear() = link.X_LinkInertial.linear() * axes;
  frame.X_LinkCom.translation() = link.X_LinkInertial.translation();
  if (apply_floor) {
    frame.mass = std::max(frame.mass, kMinLinkMass);
    frame.principal_inertia = frame.principal_inertia.cwiseMax(kMinPrincipalInertia);
  }
  return frame;
}

}  // namespace

// ------------------------------------------------------------------------------ the world
struct PhysicsWorld::Impl {
  struct Body {
    std::shared_ptr<const RobotModel> model;
    std::string name;
    bool fixed_base = true;
    btMultiBody* multibody = nullptr;
    std::vector<Eigen::Isometry3d> X_LinkCom;    // [links]
    std::vector<int> bullet_link_of_position;    // [positions] -> Bullet link index
    std::vector<btMultiBodyJointMotor*> motors;  // [positions], may be null
    std::vector<double> motor_max_force;         // [positions]
    std::vector<btMultiBodyJointLimitConstraint*> limits;
    std::vector<btMultiBodyLinkCollider*> colliders;  // [links], may be null
    Eigen::VectorXd last_finite_q;
    double position_gain = 0.2, velocity_gain = 1.0;
    mutable bool kinematics_dirty = true;
  };

  PhysicsOptions options;
  btDefaultCollisionConfiguration collision_configuration;
  btCollisionDispatcher dispatcher{&collision_configuration};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
  std::vector<Body> bodies;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::map<ConstraintId, std::unique_ptr<btMultiBodyConstraint>> constraints;
  ConstraintId next_constraint = 0;
  PhysicsCounters counters;
  double time_s = 0;
  // Scratch for forwardKinematics, reused (no allocation per query once sized).
  mutable btAlignedObjectArray<btQuaternion> scratch_world_to_local;
  mutable btAlignedObjectArray<btVector3> scratch_local_origin;

  Impl(const PhysicsOptions& opts) : options(opts) {
    world = std::make_unique<btMultiBodyDynamicsWorld>(&dispatcher, &broadphase, &solver,
                                                       &collision_configuration);
    world->setGravity(ToBt(options.gravity_W));
    world->getSolverInfo().m_numIterations = options.solver_iterations;
    world->getSolverInfo().m_erp2 = 0.8;
  }

  ~Impl() {
    for (auto& [id, constraint] : constraints) world->removeMultiBodyConstraint(constraint.get());
    constraints.clear();
    for (Body& body : bodies) {
      for (auto* motor : body.motors) {
        if (motor) {
          world->removeMultiBodyConstraint(motor);
          delete motor;
        }
      }
      for (auto* limit : body.limits) {
        world->removeMultiBodyConstraint(limit);
        delete limit;
      }
      for (auto* collider : body.colliders) {
        if (collider) {
          world->removeCollisionObject(collider);
          delete collider;
        }
      }
      world->removeMultiBody(body.multibody);
      delete body.multibody;
    }
  }

  Body& GetBody(BodyId id) {
    if (id < 0 || id >= static_cast<int>(bodies.size())) {
      throw std::invalid_argument("physics: no body with id " + std::to_string(id));
    }
    return bodies[id];
  }
  const Body& GetBody(BodyId id) const { return const_cast<Impl*>(this)->GetBody(id); }

  void UpdateKinematics(const Body& body) const {
    if (!body.kinematics_dirty) return;
    body.multibody->forwardKinematics(scratch_world_to_local, scratch_local_origin);
    body.multibody->updateCollisionObjectWorldTransforms(scratch_world_to_local,
                                                         scratch_local_origin);
    body.kinematics_dirty = false;
  }

  // World pose of a link's Bullet (principal inertial) frame.
  btTransform ComPose(const Body& body, int link) const {
    UpdateKinematics(body);
    if (link == 0) return body.multibody->getBaseWorldTransform();
    return body.multibody->getLink(link - 1).m_cachedWorldTransform;
  }

  // ----------------------------------------------------------------------------- shapes
  btCollisionShape* MakeShape(const Geometry& geometry, const RobotModel& model) {
    std::unique_ptr<btCollisionShape> shape;
    switch (geometry.type) {
      case GeometryType::kBox:
        shape = std::make_unique<btBoxShape>(ToBt(Eigen::Vector3d(geometry.box_size_m / 2)));
        break;
      case GeometryType::kCylinder:
        shape = std::make_unique<btCylinderShapeZ>(
            btVector3(geometry.radius_m, geometry.radius_m, geometry.length_m / 2));
        break;
      case GeometryType::kSphere:
        shape = std::make_unique<btSphereShape>(geometry.radius_m);
        break;
      case GeometryType::kMesh: {
        // Collision meshes become convex hulls: cheap and robust for the objects we simulate.
        auto hull = std::make_unique<btConvexHullShape>();
        for (const MeshPiece& piece :
             LoadMeshFile(geometry.mesh_file, model.root_dir, geometry.mesh_scale)) {
          for (const Eigen::Vector3f& p : piece.mesh->positions) {
            hull->addPoint(btVector3(p.x(), p.y(), p.z()), false);
          }
        }
        if (hull->getNumPoints() < 4) {
          throw InputError(geometry.mesh_file.string() + ": collision mesh has too few vertices");
        }
        hull->recalcLocalAabb();
        hull->optimizeConvexHull();
        shape = std::move(hull);
        break;
      }
    }
    shape->setMargin(kCollisionMargin);
    shapes.push_back(std::move(shape));
    return shapes.back().get();
  }

  // A compound of the link's collision geometries, in the link's Bullet frame; null if none.
  btCollisionShape* MakeLinkShape(const LinkSpec& link, const Eigen::Isometry3d& X_LinkCom,
                                  const RobotModel& model) {
    if (link.collisions.empty()) return nullptr;
    auto compound = std::make_unique<btCompoundShape>(false, link.collisions.size());
    for (const CollisionSpec& collision : link.collisions) {
      btCollisionShape* child = MakeShape(collision.geometry, model);
      compound->addChildShape(ToBt(X_LinkCom.inverse() * collision.X_LinkGeometry), child);
    }
    compound->setMargin(kCollisionMargin);
    shapes.push_back(std::move(compound));
    return shapes.back().get();
  }
};

PhysicsWorld::PhysicsWorld(const PhysicsOptions& options)
    : impl_(std::make_unique<Impl>(options)) {}

PhysicsWorld::~PhysicsWorld() = default;

// ------------------------------------------------------------------------------ body import
BodyId PhysicsWorld::AddBody(std::shared_ptr<const RobotModel> model_ptr,
                             const BodyOptions& options) {
  GOS_CHECK(model_ptr != nullptr);
  const RobotModel& model = *model_ptr;
  const std::string name = options.name.empty() ? model.name : options.name;
  if (FindBody(name) >= 0) {
    throw InputError(model.urdf_file.string() + ": a body named '" + name + "' already exists");
  }
  if (!options.X_WorldRoot.matrix().allFinite()) {
    throw std::invalid_argument("physics: non-finite pose for body '" + name + "'");
  }
  const BodyId id = static_cast<BodyId>(impl_->bodies.size());
  Impl::Body body;
  body.model = model_ptr;
  body.name = name;
  body.fixed_base = options.fixed_base;
  body.position_gain = options.motor_position_gain;
  body.velocity_gain = options.motor_velocity_gain;

  const int num_links = static_cast<int>(model.links.size());
  std::vector<MassFrame> mass_frames(num_links);
  for (int l = 0; l < num_links; ++l) {
    const bool is_fixed_root = (l == 0 && options.fixed_base);
    mass_frames[l] = ComputeMassFrame(model.links[l], /*apply_floor=*/!is_fixed_root);
    body.X_LinkCom.push_back(mass_frames[l].X_LinkCom);
  }
  if (!options.fixed_base && !(model.links[0].mass_kg > 0)) {
    throw InputError(model.urdf_file.string() + ": link '" + model.links[0].name +
                     "' is the base of a floating body and needs a positive mass");
  }

  const MassFrame& root = mass_frames[0];
  auto* multibody =
      new btMultiBody(num_links - 1, options.fixed_base ? 0.0 : root.mass,
                      options.fixed_base ? btVector3(0, 0, 0) : ToBt(root.principal_inertia),
                      options.fixed_base, /*canSleep=*/false);
  multibody->setBaseWorldTransform(ToBt(options.X_WorldRoot * root.X_LinkCom));
  body.bullet_link_of_position.assign(model.num_positions(), -1);

  for (int l = 1; l < num_links; ++l) {
    const JointSpec& joint = model.joints[model.links[l].parent_joint];
    const int parent = joint.parent_link;
    const Eigen::Isometry3d& X_ParentCom = mass_frames[parent].X_LinkCom;
    const Eigen::Isometry3d& X_ChildCom = mass_frames[l].X_LinkCom;
    // Orientation of the child's Bullet frame in the parent's Bullet frame at q = 0.
    const Eigen::Matrix3d R_ParentComChildCom =
        X_ParentCom.linear().transpose() * joint.X_ParentJoint.linear() * X_ChildCom.linear();
    const btQuaternion rot_parent_to_this = ToBtQuaternion(R_ParentComChildCom.transpose());
    const Eigen::Vector3d parent_com_to_pivot =
        X_ParentCom.inverse() * Eigen::Vector3d(joint.X_ParentJoint.translation());
    const Eigen::Vector3d pivot_to_com = X_ChildCom.linear().transpose() * X_ChildCom.translation();
    const Eigen::Vector3d axis_in_com = X_ChildCom.linear().transpose() * joint.axis;
    const double mass = mass_frames[l].mass;
    const btVector3 inertia = ToBt(mass_frames[l].principal_inertia);
    const int bullet_link = l - 1;
    const int bullet_parent = parent - 1;
    switch (joint.type) {
      case JointType::kRevolute:
      case JointType::kContinuous:
        multibody->setupRevolute(bullet_link, mass, inertia, bullet_parent, rot_parent_to_this,
                                 ToBt(axis_in_com), ToBt(parent_com_to_pivot), ToBt(pivot_to_com),
                                 !options.self_collision);
        break;
      case JointType::kPrismatic:
        multibody->setupPrismatic(bullet_link, mass, inertia, bullet_parent, rot_parent_to_this,
                                  ToBt(axis_in_com), ToBt(parent_com_to_pivot), ToBt(pivot_to_com),
                                  !options.self_collision);
        break;
      case JointType::kFixed:
        multibody->setupFixed(bullet_link, mass, inertia, bullet_parent, rot_parent_to_this,
                              ToBt(parent_com_to_pivot), ToBt(pivot_to_com));
        break;
    }
    const int position = model.PositionIndex(joint.name);
    if (position >= 0) body.bullet_link_of_position[position] = bullet_link;
  }
  multibody->finalizeMultiDof();
  multibody->setHasSelfCollision(options.self_collision);
  multibody->setLinearDamping(0.0);
  multibody->setAngularDamping(0.0);
  multibody->setUseGyroTerm(true);
  body.multibody = multibody;
  impl_->world->addMultiBody(multibody);

  // Colliders: user indices carry (body, link) for contact queries.
  btAlignedObjectArray<btQuaternion> world_to_local;
  btAlignedObjectArray<btVector3> local_origin;
  multibody->forwardKinematics(world_to_local, local_origin);
  body.colliders.assign(num_links, nullptr);
  for (int l = 0; l < num_links; ++l) {
    btCollisionShape* shape = impl_->MakeLinkShape(model.links[l], body.X_LinkCom[l], model);
    // Bullet solves a joint's limit and motor in the island of the link's collider; a link
    // without collision geometry gets a placeholder that collides with nothing, so that its
    // joint constraints still join the body's island.
    const bool placeholder = (shape == nullptr);
    if (placeholder) {
      impl_->shapes.push_back(std::make_unique<btSphereShape>(0.001));
      shape = impl_->shapes.back().get();
    }
    auto* collider = new btMultiBodyLinkCollider(multibody, l - 1);
    collider->setCollisionShape(shape);
    collider->setFriction(options.lateral_friction);
    collider->setRollingFriction(options.rolling_friction);
    collider->setSpinningFriction(options.rolling_friction);
    collider->setRestitution(options.restitution);
    collider->setUserIndex(id);
    collider->setUserIndex2(l);
    const bool is_static = (l == 0 && options.fixed_base && model.links.size() == 1);
    int group =
        is_static ? int(btBroadphaseProxy::StaticFilter) : int(btBroadphaseProxy::DefaultFilter);
    int mask = is_static ? int(btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter)
                         : int(btBroadphaseProxy::AllFilter);
    if (placeholder) group = mask = 0;
    if (l == 0) {
      collider->setWorldTransform(multibody->getBaseWorldTransform());
      multibody->setBaseCollider(collider);
    } else {
      collider->setWorldTransform(multibody->getLink(l - 1).m_cachedWorldTransform);
      multibody->getLink(l - 1).m_collider = collider;
    }
    impl_->world->addCollisionObject(collider, group, mask);
    body.colliders[l] = collider;
  }

  // Limits and motors per movable joint.
  body.motors.assign(model.num_positions(), nullptr);
  body.motor_max_force.assign(model.num_positions(), 0.0);
  const double dt = impl_->options.time_step_s;
  for (int p = 0; p < model.num_positions(); ++p) {
    const JointSpec& joint = model.joints[model.movable_joints[p]];
    const int bullet_link = body.bullet_link_of_position[p];
    if (joint.has_limits()) {
      auto* limit =
          new btMultiBodyJointLimitConstraint(multibody, bullet_link, joint.lower, joint.upper);
      impl_->world->addMultiBodyConstraint(limit);
      body.limits.push_back(limit);
    }
    double max_force = 0;
    if (options.motors_enabled) {
      max_force = joint.effort_limit > 0 ? joint.effort_limit : options.default_max_force;
    } else {
      // Passive joint: a zero-velocity motor capped at the URDF friction acts as dry friction.
      max_force = joint.friction;
    }
    body.motor_max_force[p] = max_force;
    if (max_force > 0) {
      auto* motor = new btMultiBodyJointMotor(multibody, bullet_link, 0.0, max_force * dt);
      if (options.motors_enabled) {
        motor->setPositionTarget(0.0, body.position_gain);
      } else {
        motor->setPositionTarget(0.0, 0.0);
      }
      motor->setVelocityTarget(0.0, body.velocity_gain);
      impl_->world->addMultiBodyConstraint(motor);
      body.motors[p] = motor;
    }
  }
  body.last_finite_q = Eigen::VectorXd::Zero(model.num_positions());
  impl_->bodies.push_back(std::move(body));
  return id;
}

// ----------------------------------------------------------------------------- state access
int PhysicsWorld::num_bodies() const { return static_cast<int>(impl_->bodies.size()); }

const RobotModel& PhysicsWorld::body_model(BodyId body) const {
  return *impl_->GetBody(body).model;
}

const std::string& PhysicsWorld::body_name(BodyId body) const { return impl_->GetBody(body).name; }

bool PhysicsWorld::body_fixed_base(BodyId body) const { return impl_->GetBody(body).fixed_base; }

BodyId PhysicsWorld::FindBody(const std::string& name) const {
  for (size_t i = 0; i < impl_->bodies.size(); ++i) {
    if (impl_->bodies[i].name == name) return static_cast<BodyId>(i);
  }
  return -1;
}

namespace {

void CheckPositionVector(const std::string& body_name, const Eigen::VectorXd& q, int expected,
                         const char* what) {
  if (q.size() != expected) {
    throw std::invalid_argument("physics: " + std::string(what) + " for body '" + body_name +
                                "' has " + std::to_string(q.size()) + " values, expected " +
                                std::to_string(expected));
  }
  for (int i = 0; i < q.size(); ++i) {
    if (!std::isfinite(q[i])) {
      throw std::invalid_argument("physics: " + std::string(what) + " for body '" + body_name +
                                  "' has a non-finite value at index " + std::to_string(i));
    }
  }
}

}  // namespace

void PhysicsWorld::SetJointPositions(BodyId id, const Eigen::VectorXd& q) {
  Impl::Body& body = impl_->GetBody(id);
  CheckPositionVector(body.name, q, body.model->num_positions(), "joint positions");
  for (int p = 0; p < q.size(); ++p) {
    body.multibody->setJointPos(body.bullet_link_of_position[p], q[p]);
    body.multibody->setJointVel(body.bullet_link_of_position[p], 0.0);
  }
  body.last_finite_q = q;
  body.kinematics_dirty = true;
}

Eigen::VectorXd PhysicsWorld::GetJointPositions(BodyId id) const {
  const Impl::Body& body = impl_->GetBody(id);
  Eigen::VectorXd q(body.model->num_positions());
  for (int p = 0; p < q.size(); ++p)
    q[p] = body.multibody->getJointPos(body.bullet_link_of_position[p]);
  return q;
}

Eigen::VectorXd PhysicsWorld::GetJointVelocities(BodyId id) const {
  const Impl::Body& body = impl_->GetBody(id);
  Eigen::VectorXd v(body.model->num_positions());
  for (int p = 0; p < v.size(); ++p)
    v[p] = body.multibody->getJointVel(body.bullet_link_of_position[p]);
  return v;
}

void PhysicsWorld::SetJointTargets(BodyId id, const Eigen::VectorXd& q_target) {
  Impl::Body& body = impl_->GetBody(id);
  CheckPositionVector(body.name, q_target, body.model->num_positions(), "joint targets");
  for (int p = 0; p < q_target.size(); ++p) SetJointTarget(id, p, q_target[p]);
}

void PhysicsWorld::SetJointTarget(BodyId id, int position, double q_target) {
  Impl::Body& body = impl_->GetBody(id);
  if (position < 0 || position >= body.model->num_positions()) {
    throw std::invalid_argument("physics: body '" + body.name + "' has no joint position " +
                                std::to_string(position));
  }
  if (!std::isfinite(q_target)) {
    throw std::invalid_argument("physics: non-finite joint target for body '" + body.name +
                                "' joint " + std::to_string(position));
  }
  if (btMultiBodyJointMotor* motor = body.motors[position]) {
    motor->setPositionTarget(q_target, body.position_gain);
  }
}

void PhysicsWorld::SetMotorMaxForce(BodyId id, int position, double max_force) {
  Impl::Body& body = impl_->GetBody(id);
  if (position < 0 || position >= body.model->num_positions() || !(max_force >= 0)) {
    throw std::invalid_argument("physics: bad motor force for body '" + body.name + "'");
  }
  body.motor_max_force[position] = max_force;
  if (btMultiBodyJointMotor* motor = body.motors[position]) {
    motor->setMaxAppliedImpulse(max_force * impl_->options.time_step_s);
  }
}

Eigen::Isometry3d PhysicsWorld::GetRootPose(BodyId id) const { return GetLinkPose(id, 0); }

void PhysicsWorld::SetRootPose(BodyId id, const Eigen::Isometry3d& X_WorldRoot) {
  Impl::Body& body = impl_->GetBody(id);
  if (!X_WorldRoot.matrix().allFinite()) {
    throw std::invalid_argument("physics: non-finite root pose for body '" + body.name + "'");
  }
  body.multibody->setBaseWorldTransform(ToBt(X_WorldRoot * body.X_LinkCom[0]));
  body.multibody->setBaseVel(btVector3(0, 0, 0));
  body.multibody->setBaseOmega(btVector3(0, 0, 0));
  body.kinematics_dirty = true;
}

Eigen::Isometry3d PhysicsWorld::GetLinkPose(BodyId id, int link) const {
  const Impl::Body& body = impl_->GetBody(id);
  if (link < 0 || link >= static_cast<int>(body.model->links.size())) {
    throw std::invalid_argument("physics: body '" + body.name + "' has no link " +
                                std::to_string(link));
  }
  return ToEigen(impl_->ComPose(body, link)) * body.X_LinkCom[link].inverse();
}

// ------------------------------------------------------------------------------ constraints
ConstraintId PhysicsWorld::AddFixedConstraint(BodyId id_a, int link_a, BodyId id_b, int link_b,
                                              double max_force) {
  Impl::Body& a = impl_->GetBody(id_a);
  Impl::Body& b = impl_->GetBody(id_b);
  const btTransform X_WorldA = impl_->ComPose(a, link_a);
  const btTransform X_WorldB = impl_->ComPose(b, link_b);
  const btTransform X_AB = X_WorldA.inverse() * X_WorldB;
  auto constraint = std::make_unique<btMultiBodyFixedConstraint>(
      a.multibody, link_a - 1, b.multibody, link_b - 1, X_AB.getOrigin(), btVector3(0, 0, 0),
      X_AB.getBasis(), btMatrix3x3::getIdentity());
  constraint->setMaxAppliedImpulse(max_force * impl_->options.time_step_s);
  impl_->world->addMultiBodyConstraint(constraint.get());
  const ConstraintId id = impl_->next_constraint++;
  impl_->constraints[id] = std::move(constraint);
  return id;
}

ConstraintId PhysicsWorld::AddGearConstraint(BodyId id, int position_a, int position_b,
                                             double ratio, double max_force) {
  Impl::Body& body = impl_->GetBody(id);
  const int link_a = body.bullet_link_of_position.at(position_a);
  const int link_b = body.bullet_link_of_position.at(position_b);
  auto constraint = std::make_unique<btMultiBodyGearConstraint>(
      body.multibody, link_a, body.multibody, link_b, btVector3(0, 0, 0), btVector3(0, 0, 0),
      btMatrix3x3::getIdentity(), btMatrix3x3::getIdentity());
  constraint->setGearRatio(ratio);
  constraint->setErp(0.2);
  constraint->setMaxAppliedImpulse(max_force * impl_->options.time_step_s);
  impl_->world->addMultiBodyConstraint(constraint.get());
  const ConstraintId constraint_id = impl_->next_constraint++;
  impl_->constraints[constraint_id] = std::move(constraint);
  return constraint_id;
}

void PhysicsWorld::RemoveConstraint(ConstraintId id) {
  auto it = impl_->constraints.find(id);
  if (it == impl_->constraints.end()) return;
  impl_->world->removeMultiBodyConstraint(it->second.get());
  impl_->constraints.erase(it);
}

// ----------------------------------------------------------------------------- stepping
void PhysicsWorld::Step(int steps) {
  const double dt = impl_->options.time_step_s;
  for (int s = 0; s < steps; ++s) {
    impl_->world->stepSimulation(dt, 0, dt);
    impl_->time_s += dt;
    ++impl_->counters.steps;
  }
  for (Impl::Body& body : impl_->bodies) {
    body.kinematics_dirty = true;
    bool finite = true;
    const int n = body.model->num_positions();
    for (int p = 0; p < n && finite; ++p) {
      finite = std::isfinite(body.multibody->getJointPos(body.bullet_link_of_position[p]));
    }
    if (!finite) {
      // Numerical blow-up is a counted warning, not an error: the joints go back, at rest, to
      // the positions last given to SetJointPositions (zero if never), not to the state of
      // the last finite step. Checked once per Step() call, after all its steps.
      ++impl_->counters.non_finite_state_resets;
      SetJointPositions(static_cast<BodyId>(&body - impl_->bodies.data()), body.last_finite_q);
    }
  }
}

double PhysicsWorld::time_s() const { return impl_->time_s; }
double PhysicsWorld::time_step_s() const { return impl_->options.time_step_s; }
const PhysicsCounters& PhysicsWorld::counters() const { return impl_->counters; }

std::vector<ContactPoint> PhysicsWorld::Contacts() const {
  std::vector<ContactPoint> contacts;
  btCollisionDispatcher& dispatcher = impl_->dispatcher;
  for (int m = 0; m < dispatcher.getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = dispatcher.getManifoldByIndexInternal(m);
    const btCollisionObject* a = manifold->getBody0();
    const btCollisionObject* b = manifold->getBody1();
    for (int c = 0; c < manifold->getNumContacts(); ++c) {
      const btManifoldPoint& point = manifold->getContactPoint(c);
      if (point.getDistance() > 0.0005) continue;
      ContactPoint contact;
      contact.body_a = a->getUserIndex();
      contact.link_a = a->getUserIndex2();
      contact.body_b = b->getUserIndex();
      contact.link_b = b->getUserIndex2();
      contact.p_W_on_a = ToEigen(point.getPositionWorldOnA());
      contact.p_W_on_b = ToEigen(point.getPositionWorldOnB());
      contact.distance_m = point.getDistance();
      contact.normal_impulse = point.getAppliedImpulse();
      contacts.push_back(contact);
    }
  }
  return contacts;
}

bool PhysicsWorld::InContact(BodyId body_a, int link_a, BodyId body_b, int link_b) const {
  btCollisionDispatcher& dispatcher = impl_->dispatcher;
  for (int m = 0; m < dispatcher.getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = dispatcher.getManifoldByIndexInternal(m);
    const btCollisionObject* a = manifold->getBody0();
    const btCollisionObject* b = manifold->getBody1();
    const bool forward = a->getUserIndex() == body_a && a->getUserIndex2() == link_a &&
                         b->getUserIndex() == body_b && b->getUserIndex2() == link_b;
    const bool backward = b->getUserIndex() == body_a && b->getUserIndex2() == link_a &&
                          a->getUserIndex() == body_b && a->getUserIndex2() == link_b;
    if (!forward && !backward) continue;
    for (int c = 0; c < manifold->getNumContacts(); ++c) {
      if (manifold->getContactPoint(c).getDistance() <= 0.0005) return true;
    }
  }
  return false;
}

}  // namespace gos
