// turn_oven_on: grip the oven's leftmost knob (knob_0, leftmost seen from the front, i.e. from
// the robot) and turn it anti-clockwise.
//
// Success (after RLBench's turn_oven_on): knob_0 turned >= kTurnThresholdRad (1.5 rad)
// anti-clockwise seen from the front (the knob's joint axis points out of the panel, so that is
// q > 0; its lower limit, the "off" position, stops clockwise turns).
//
// The expert approaches along the knob's axis, closes on the knob, turns the TCP about the
// knob's axis (the panel leans back, so the gripper points down into it at 20 deg), opens and
// backs off along the axis. The turn starts with the fingers about horizontal and ends just
// past vertical, so the hand (0.2 m long across the fingers) never sweeps through the door
// handle below; of those start angles and the two hand orientations it takes the one whose
// whole plan the arm's IK follows with the most margin to the joint limits (joint 7 does most
// of the turning), with via keyframes where a direct move from the ready pose would make the
// executor swing the arm to another branch.
#include <cmath>
#include <cstdio>

#include "engine/panda.h"
#include "scenes/expert_util.h"
#include "scenes/task_scene.h"
#include "scenes/tasks/oven_common.h"
#include "scenes/tasks/tasks.h"

namespace gos {

namespace {

constexpr double kTurnThresholdRad = 1.5;
// The expert turns further than the threshold: the grasp weld lets the light knob lag the
// hand by up to ~0.3 rad.
constexpr double kTurnByRad = 1.9;
constexpr int kTurnWaypoints = 4;
constexpr double kKnobLengthM = 0.028;  // knob_0 sticks out of the panel this far (URDF)
constexpr double kGraspDepthM = 0.009;  // TCP this far inside the knob's front face
constexpr double kPreGraspM = 0.07;     // in front of the grasp, along the knob axis
constexpr double kLiftM = 0.05;         // up after backing off

// The grasp in the knob frame at the knob's current angle (x into the panel, z up at q = 0):
// approach into the panel, finger line `alpha` anti-clockwise from vertical (seen from the
// front), `flip` picks which finger is on which side (the hand's two orientations).
Eigen::Isometry3d KnobGrasp(double alpha, bool flip) {
  const Eigen::Vector3d p_KnobTcp(-(kKnobLengthM - kGraspDepthM), 0, 0);
  const double sign = flip ? -1.0 : 1.0;
  const Eigen::Vector3d fingers_Knob(0, sign * std::sin(alpha), sign * std::cos(alpha));
  return TcpPose(p_KnobTcp, Eigen::Vector3d::UnitX(), fingers_Knob);
}

class TurnOvenOnTask : public TaskSpec {
 public:
  std::string name() const override { return "turn_oven_on"; }

  std::vector<std::string> language_goals() const override {
    return {"turn on the oven",
            "grip the left most knob on the oven and rotate it anti-clockwise to turn the oven on",
            "turn the oven on",
            "rotate the leftmost knob on the oven anti-clockwise",
            "switch the oven on",
            "turn the left knob of the oven to switch it on"};
  }

  void AddTaskObjects(Scene& scene, std::mt19937_64& rng, TaskEpisode* episode) const override {
    episode->task_body = oven::AddOven(scene, rng);
    scene.SetPartRole("oven/knob_0", "goal");
  }

  void OnSettled(const Scene& scene, TaskEpisode* episode) const override {
    episode->start_values.push_back(
        {"knob_angle", oven::JointPosition(scene.world(), episode->task_body, oven::kKnobJoint)});
  }

  ApproachGeometry Approach(const Scene& scene, const TaskEpisode& episode) const override {
    const PhysicsWorld& world = scene.world();
    ApproachGeometry approach;
    approach.start_W = ReadyTcpPoseInWorld().translation();
    approach.goal_W = KnobFrame(scene, episode) *
                      Eigen::Vector3d(-(kKnobLengthM - kGraspDepthM) - kPreGraspM, 0, 0);
    // The space in front of knob_0 that the hand and wrist need to reach, turn and back off.
    const Eigen::Isometry3d X_WorldOven = world.GetRootPose(episode.task_body);
    const Eigen::Vector3d p_OvenKnob =
        X_WorldOven.inverse() * KnobFrame(scene, episode).translation();
    approach.keep_free.push_back(OrientedBox::InFrame(
        X_WorldOven,
        Eigen::Vector3d(oven::kDoorOuterX - 0.30, p_OvenKnob.y() - 0.12, p_OvenKnob.z() - 0.12),
        Eigen::Vector3d(oven::kDoorOuterX, p_OvenKnob.y() + 0.12, p_OvenKnob.z() + 0.20)));
    return approach;
  }

  SuccessCheck Check(const Scene& scene, const TaskEpisode& episode) const override {
    const double turned = oven::JointPosition(scene.world(), episode.task_body, oven::kKnobJoint) -
                          episode.StartValue("knob_angle");
    SuccessCheck check;
    check.success = turned >= kTurnThresholdRad;
    check.reason = check.success
                       ? oven::FormatReason("knob_0 turned %.2f rad anti-clockwise (needs >= %.2f)",
                                            turned, kTurnThresholdRad)
                       : oven::FormatReason("knob_0 turned %.2f rad anti-clockwise, needs >= %.2f",
                                            turned, kTurnThresholdRad);
    return check;
  }

  std::vector<KeyframeAction> PlanExpert(const Scene& scene, const TaskEpisode& episode,
                                         const std::vector<WorldBox>&) const override {
    const PhysicsWorld& world = scene.world();
    const BodyId body = episode.task_body;
    const double start = oven::JointPosition(world, body, oven::kKnobJoint);
    const auto knob = [&](double q) {
      return oven::JointFrameInWorld(world, body, oven::kKnobJoint, q);
    };
    const Eigen::Isometry3d X_KnobTcp = ChooseGrasp(scene, episode);
    const Eigen::Isometry3d X_KnobTcpPre = Eigen::Translation3d(-kPreGraspM, 0, 0) * X_KnobTcp;

    std::vector<KeyframeAction> plan;
    for (const Eigen::Isometry3d& X_WorldTcp :
         oven::ViaPoses(scene.panda(), knob(start) * X_KnobTcpPre)) {
      plan.push_back(
          MakeKeyframeAction(X_WorldTcp, true, false));  // where a direct move would flip the arm
    }
    plan.push_back(
        MakeKeyframeAction(knob(start) * X_KnobTcpPre, true, false));  // in front, on the axis
    // Onto the knob and close; then turn it and let go: holding the knob, the executor turns
    // the hand about the knob's axis (engine/held_joint_path.h), so one keyframe is the turn.
    plan.push_back(MakeKeyframeAction(knob(start) * X_KnobTcp, false, false));
    const double end = start + kTurnByRad;
    plan.push_back(MakeKeyframeAction(knob(end) * X_KnobTcp, true, true));
    const Eigen::Isometry3d X_WorldTcpBack = knob(end) * X_KnobTcpPre;
    plan.push_back(MakeKeyframeAction(X_WorldTcpBack, true, false));  // back off along the axis
    plan.push_back(
        MakeKeyframeAction(Eigen::Translation3d(0, 0, kLiftM) * X_WorldTcpBack, true, false));
    return plan;
  }

  std::vector<Eigen::Isometry3d> ExpertSweptPoses(const Scene& scene,
                                                  const TaskEpisode& episode) const override {
    // The plan's poses with the turn's waypoints before the turned grasp.
    const std::vector<KeyframeAction> plan = PlanExpert(scene, episode, {});
    const PhysicsWorld& world = scene.world();
    const double start = oven::JointPosition(world, episode.task_body, oven::kKnobJoint);
    const Eigen::Isometry3d X_KnobTcp = ChooseGrasp(scene, episode);
    std::vector<Eigen::Isometry3d> poses;
    for (size_t a = 0; a < plan.size(); ++a) {
      if (a + 3 == plan.size()) {  // the turn
        for (int k = 1; k < kTurnWaypoints; ++k) {
          poses.push_back(oven::JointFrameInWorld(world, episode.task_body, oven::kKnobJoint,
                                                  start + kTurnByRad * k / kTurnWaypoints) *
                          X_KnobTcp);
        }
      }
      poses.push_back(plan[a].X_WorldTcp);
    }
    return poses;
  }

  std::vector<std::string> GoalPartNames() const override { return {"oven/knob_0"}; }

 private:
  static Eigen::Isometry3d KnobFrame(const Scene& scene, const TaskEpisode& episode) {
    const PhysicsWorld& world = scene.world();
    return oven::JointFrameInWorld(world, episode.task_body, oven::kKnobJoint,
                                   oven::JointPosition(world, episode.task_body, oven::kKnobJoint));
  }

  // Picks the start finger angle and hand orientation whose whole path (from the arm's
  // current pose through the pre-grasp, the grasp, the turn and the backing off) the arm can
  // follow with the largest margin to its joint limits.
  static Eigen::Isometry3d ChooseGrasp(const Scene& scene, const TaskEpisode& episode) {
    const PhysicsWorld& world = scene.world();
    const double start = oven::JointPosition(world, episode.task_body, oven::kKnobJoint);
    Eigen::Isometry3d best = KnobGrasp(-1.6, false);
    double best_margin = -1e9;
    // Finger-line start angles (anti-clockwise from vertical seen from the front): about
    // horizontal, so that the turn ends just past vertical and the hand stays clear of the door
    // handle below and to the right of knob_0; the open fingers clear knob_1 even horizontal.
    for (const double alpha : {-1.6, -1.5, -1.7, -1.4}) {
      for (const bool flip : {false, true}) {
        const Eigen::Isometry3d X_KnobTcp = KnobGrasp(alpha, flip);
        const auto tcp = [&](double turn, double back) {
          return oven::JointFrameInWorld(world, episode.task_body, oven::kKnobJoint, start + turn) *
                 Eigen::Translation3d(-back, 0, 0) * X_KnobTcp;
        };
        std::vector<Eigen::Isometry3d> path = {tcp(0, kPreGraspM), tcp(0, 0)};
        for (int k = 1; k <= kTurnWaypoints; ++k) {
          path.push_back(tcp(kTurnByRad * k / kTurnWaypoints, 0));
        }
        path.push_back(tcp(kTurnByRad, kPreGraspM));
        const std::vector<Eigen::Isometry3d> via = oven::ViaPoses(scene.panda(), path[0]);
        path.insert(path.begin(), via.begin(), via.end());
        const double margin = oven::PathLimitMargin(scene.panda(), path);
        if (margin > best_margin) {
          best_margin = margin;
          best = X_KnobTcp;
        }
      }
    }
    return best;
  }
};

}  // namespace

std::shared_ptr<const TaskSpec> MakeTurnOvenOnTask() { return std::make_shared<TurnOvenOnTask>(); }

}  // namespace gos
