#include "scenes/tasks/oven_common.h"

#include <cstdio>

#include <algorithm>

#include "base/error.h"

namespace gos::oven {

std::string FormatReason(const char* format, double a, double b) {
  char buffer[160];
  std::snprintf(buffer, sizeof(buffer), format, a, b);
  return buffer;
}

namespace {

const JointSpec& FindJointSpec(const RobotModel& model, const std::string& joint) {
  const int index = model.FindJoint(joint);
  GOS_CHECK(index >= 0);
  return model.joints[index];
}

}  // namespace

BodyId AddOven(Scene& scene, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> x(kSpawnMinX, kSpawnMaxX);
  std::uniform_real_distribution<double> y(kSpawnMinY, kSpawnMaxY);
  std::uniform_real_distribution<double> yaw(-kMaxYawRad, kMaxYawRad);
  // Separate statements: the draw order must not depend on the compiler.
  const double x_W = x(rng);
  const double y_W = y(rng);
  const double yaw_rad = yaw(rng);

  BodyOptions options;
  options.fixed_base = true;
  options.motors_enabled = false;  // passive joints: the URDF friction acts as dry friction
  options.X_WorldRoot.linear() =
      Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  options.X_WorldRoot.translation() = Eigen::Vector3d(x_W, y_W, kTableTopHeightM);
  const BodyId body = scene.AddObject(kObjectName, kUrdf, "scene", options);

  const RobotModel& model = scene.world().body_model(body);
  for (const char* link : {"handle", "knob_0", "knob_1", "knob_2", "knob_3"}) {
    const int index = model.FindLink(link);
    GOS_CHECK(index >= 0);
    scene.panda().AddGraspable({body, index});
  }
  return body;
}

double JointPosition(const PhysicsWorld& world, BodyId body, const std::string& joint) {
  const int index = world.body_model(body).PositionIndex(joint);
  GOS_CHECK(index >= 0);
  return world.GetJointPositions(body)[index];
}

void SetJointPosition(PhysicsWorld& world, BodyId body, const std::string& joint, double q) {
  const int index = world.body_model(body).PositionIndex(joint);
  GOS_CHECK(index >= 0);
  Eigen::VectorXd positions = world.GetJointPositions(body);
  positions[index] = q;
  world.SetJointPositions(body, positions);
}

Eigen::Isometry3d JointFrameInWorld(const PhysicsWorld& world, BodyId body,
                                    const std::string& joint, double q) {
  const JointSpec& spec = FindJointSpec(world.body_model(body), joint);
  Eigen::Isometry3d X_JointChild = Eigen::Isometry3d::Identity();
  if (spec.type == JointType::kPrismatic) {
    X_JointChild.translation() = q * spec.axis;
  } else if (spec.type != JointType::kFixed) {
    X_JointChild.linear() = Eigen::AngleAxisd(q, spec.axis).toRotationMatrix();
  }
  return world.GetLinkPose(body, spec.parent_link) * spec.X_ParentJoint * X_JointChild;
}

Eigen::Isometry3d FixedJointOffset(const PhysicsWorld& world, BodyId body,
                                   const std::string& joint) {
  const JointSpec& spec = FindJointSpec(world.body_model(body), joint);
  GOS_CHECK(spec.type == JointType::kFixed);
  return spec.X_ParentJoint;
}

namespace {

// One straight segment as MotionExecutor runs it: the goal IK from the configuration at the
// start (restarts allowed), then per-step tracking from the start configuration; at the end
// the executor commands the goal solution. Returns false when the tracking loses the line or
// ends on another branch than the goal solution (the arm would then swing across to it).
bool TrackSegment(const SerialChain& arm, const Eigen::Isometry3d& X_BaseWorld,
                  const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, Eigen::VectorXd* q,
                  double* margin) {
  const IkResult goal = arm.SolveIk(X_BaseWorld * b, *q);
  if (!goal.success) return false;
  IkOptions tracking;
  tracking.max_restarts = 0;
  const Eigen::Quaterniond q_a(a.linear()), q_b(b.linear());
  const double distance = (b.translation() - a.translation()).norm();
  const double angle = q_a.angularDistance(q_b);
  const int samples = 1 + static_cast<int>(std::max(distance / 0.02, angle / 0.05));
  for (int s = 1; s <= samples; ++s) {
    const double t = static_cast<double>(s) / samples;
    Eigen::Isometry3d X_WorldTcp = Eigen::Isometry3d::Identity();
    X_WorldTcp.translation() = a.translation() + t * (b.translation() - a.translation());
    X_WorldTcp.linear() = q_a.slerp(t, q_b).toRotationMatrix();
    const IkResult ik = arm.SolveIk(X_BaseWorld * X_WorldTcp, *q, tracking);
    if (!ik.success) return false;
    *q = ik.q;
    *margin = std::min(*margin,
                       std::min((ik.q - arm.lower()).minCoeff(), (arm.upper() - ik.q).minCoeff()));
  }
  return (goal.q - *q).cwiseAbs().maxCoeff() < 0.3;
}

}  // namespace

double PathLimitMargin(const PandaRobot& panda, const std::vector<Eigen::Isometry3d>& path_W) {
  const Eigen::Isometry3d X_BaseWorld = panda.X_WorldBase().inverse();
  Eigen::VectorXd q = panda.arm_positions();
  double margin = 1e9;
  Eigen::Isometry3d a = panda.X_WorldTcp();
  for (const Eigen::Isometry3d& b : path_W) {
    if (!TrackSegment(panda.arm(), X_BaseWorld, a, b, &q, &margin)) return -1;
    a = b;
  }
  return margin;
}

std::vector<Eigen::Isometry3d> ViaPoses(const PandaRobot& panda, const Eigen::Isometry3d& goal_W) {
  const Eigen::Isometry3d X_BaseWorld = panda.X_WorldBase().inverse();
  const Eigen::Isometry3d start_W = panda.X_WorldTcp();
  const Eigen::Quaterniond q_start(start_W.linear()), q_goal(goal_W.linear());
  for (int pieces = 1; pieces <= 4; ++pieces) {
    std::vector<Eigen::Isometry3d> via;
    for (int k = 1; k < pieces; ++k) {
      const double t = static_cast<double>(k) / pieces;
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.translation() = start_W.translation() + t * (goal_W.translation() - start_W.translation());
      X.linear() = q_start.slerp(t, q_goal).toRotationMatrix();
      via.push_back(X);
    }
    Eigen::VectorXd q = panda.arm_positions();
    double margin = 1e9;
    Eigen::Isometry3d a = start_W;
    bool ok = true;
    for (size_t k = 0; ok && k <= via.size(); ++k) {
      const Eigen::Isometry3d& b = k < via.size() ? via[k] : goal_W;
      ok = TrackSegment(panda.arm(), X_BaseWorld, a, b, &q, &margin);
      a = b;
    }
    if (ok) return via;
  }
  return {};
}

std::string GraspedPartName(const Scene& scene) {
  const auto grasped = scene.panda().grasped();
  if (!grasped) return "";
  const PhysicsWorld& world = scene.world();
  return world.body_name(grasped->body) + "/" +
         world.body_model(grasped->body).links[grasped->link].name;
}

}  // namespace gos::oven
