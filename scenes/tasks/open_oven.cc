// open_oven: grasp the oven door's handle, pull the door open along its arc, let go.
//
// Success (after RLBench's open_oven): the door is open >= kOpenThresholdRad (1.0 rad, 57 deg)
// from closed, and the gripper holds nothing.
//
// The expert grasps the handle bar from above (the approach along the door, down when it is
// closed; fingers across the bar, the inner finger between the bar and the door): a grasp from
// the front would put the hand and wrist under the door once it opens past ~0.5 rad, into the
// table. The grasp pose is fixed in the door frame and follows the door around the hinge.
// The approach leans sideways along the bar: with the oven square to the robot a grasp
// straight down keeps the arm in its vertical plane, where joint 6 reaches its limit before the
// door is open; leaning the hand moves part of the turn to joints 5 and 7. Of the four grasps
// (lean left or right, two hand orientations) the expert takes the one the arm's IK follows
// through the whole plan with the most margin to the joint limits, adding via keyframes where
// a direct move from the ready pose would make the executor swing the arm to another branch.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "scenes/expert_util.h"
#include "scenes/task_scene.h"
#include "scenes/tasks/oven_common.h"
#include "scenes/tasks/tasks.h"

namespace gos {

namespace {

constexpr double kOpenThresholdRad = 1.0;
// Where the expert pulls the door to: past the threshold, short of the angle where the hand
// (which opens 0.2 m wide across the bar, i.e. downward once the door is open) meets the table.
constexpr double kPullToRad = 1.15;
// Samples of the pull (the executor follows the hinge in between) for the joint-limit check.
constexpr int kPullWaypoints = 8;
// TCP offset from the bar's centre away from the door, so the inner finger (open) has room
// between the bar and the door and the hand clears the control panel's recess.
constexpr double kGraspOutsetM = 0.028;
constexpr double kSideTiltRad = 0.5;  // lean of the approach along the bar
// Grasp point along the bar, opposite the lean, keeping the leaning hand over the panel's
// recess (between the knob pods).
constexpr double kGraspShiftM = 0.02;
constexpr double kPreGraspM = 0.09;  // above the bar (along the door) before descending
constexpr double kRetreatM = 0.10;   // back along the door's up direction after release
constexpr double kLiftM = 0.08;      // then straight up

class OpenOvenTask : public TaskSpec {
 public:
  std::string name() const override { return "open_oven"; }

  std::vector<std::string> language_goals() const override {
    return {"open the oven",
            "open the oven door",
            "grab hold of the handle and pull the oven door open",
            "pull the oven door open",
            "pull open the oven",
            "grasp the oven's handle and open its door"};
  }

  void AddTaskObjects(Scene& scene, std::mt19937_64& rng, TaskEpisode* episode) const override {
    episode->task_body = oven::AddOven(scene, rng);
    scene.SetPartRole("oven/door", "goal");
    scene.SetPartRole("oven/handle", "goal");
  }

  void OnSettled(const Scene& scene, TaskEpisode* episode) const override {
    episode->start_values.push_back(
        {"door_angle", oven::JointPosition(scene.world(), episode->task_body, oven::kDoorJoint)});
  }

  ApproachGeometry Approach(const Scene& scene, const TaskEpisode& episode) const override {
    const PhysicsWorld& world = scene.world();
    const Eigen::Isometry3d X_WorldOven = world.GetRootPose(episode.task_body);
    ApproachGeometry approach;
    approach.start_W = ReadyTcpPoseInWorld().translation();
    approach.goal_W = PreGraspPose(scene, episode).translation();
    using oven::kFrontX;
    // The door's sweep with the handle, the hand and the wrist on it, out to the pull angle.
    approach.keep_free.push_back(OrientedBox::InFrame(
        X_WorldOven, Eigen::Vector3d(kFrontX - 0.36, -oven::kHalfWidth - 0.03, 0.0),
        Eigen::Vector3d(kFrontX, oven::kHalfWidth + 0.03, oven::kDoorTopZ + 0.03)));
    // The hand's way down onto the handle.
    approach.keep_free.push_back(
        OrientedBox::InFrame(X_WorldOven, Eigen::Vector3d(kFrontX - 0.20, -0.15, 0.2),
                             Eigen::Vector3d(kFrontX, 0.15, oven::kTopZ + 0.15)));
    return approach;
  }

  SuccessCheck Check(const Scene& scene, const TaskEpisode& episode) const override {
    const double angle = oven::JointPosition(scene.world(), episode.task_body, oven::kDoorJoint);
    SuccessCheck check;
    if (angle < kOpenThresholdRad) {
      check.reason =
          oven::FormatReason("door at %.2f rad, needs >= %.2f", angle, kOpenThresholdRad);
      return check;
    }
    const std::string grasped = oven::GraspedPartName(scene);
    if (!grasped.empty()) {
      check.reason = oven::FormatReason("door open (%.2f rad) but ", angle) +
                     "the gripper still holds " + grasped;
      return check;
    }
    check.success = true;
    check.reason = oven::FormatReason("door opened to %.2f rad (needs >= %.2f), gripper free",
                                      angle, kOpenThresholdRad);
    return check;
  }

  std::vector<KeyframeAction> PlanExpert(const Scene& scene, const TaskEpisode& episode,
                                         const std::vector<WorldBox>&) const override {
    const std::vector<Eigen::Isometry3d> path = Path(scene, episode, GraspInDoor(scene, episode));
    std::vector<KeyframeAction> plan;
    for (const Eigen::Isometry3d& X_WorldTcp : oven::ViaPoses(scene.panda(), path[0])) {
      plan.push_back(
          MakeKeyframeAction(X_WorldTcp, true, false));  // where a direct move would flip the arm
    }
    plan.push_back(MakeKeyframeAction(path[0], true, false));   // pre-grasp, above the bar
    plan.push_back(MakeKeyframeAction(path[1], false, false));  // down onto the bar, close
    // Pull the door open, then let go: holding the handle, the executor moves the hand along
    // the door's hinge (engine/held_joint_path.h), so one keyframe is the whole pull.
    plan.push_back(MakeKeyframeAction(path[1 + kPullWaypoints], true, true));
    plan.push_back(
        MakeKeyframeAction(path[2 + kPullWaypoints], true, false));  // off the bar, along the door
    plan.push_back(MakeKeyframeAction(path[3 + kPullWaypoints], true, false));  // up
    return plan;
  }

  std::vector<Eigen::Isometry3d> ExpertSweptPoses(const Scene& scene,
                                                  const TaskEpisode& episode) const override {
    const std::vector<Eigen::Isometry3d> path = Path(scene, episode, GraspInDoor(scene, episode));
    std::vector<Eigen::Isometry3d> poses = oven::ViaPoses(scene.panda(), path[0]);
    poses.insert(poses.end(), path.begin(), path.end());  // with the pull's waypoints
    return poses;
  }

  std::vector<std::string> GoalPartNames() const override { return {"oven/door", "oven/handle"}; }

 private:
  // The TCP poses of the pre-grasp, the grasp, the pull and the retreat for a grasp X_DoorTcp.
  static std::vector<Eigen::Isometry3d> Path(const Scene& scene, const TaskEpisode& episode,
                                             const Eigen::Isometry3d& X_DoorTcp) {
    const PhysicsWorld& world = scene.world();
    const BodyId body = episode.task_body;
    const double start = oven::JointPosition(world, body, oven::kDoorJoint);
    const auto door = [&](double q) {
      return oven::JointFrameInWorld(world, body, oven::kDoorJoint, q);
    };
    std::vector<Eigen::Isometry3d> path;
    path.push_back(door(start) * Eigen::Translation3d(0, 0, kPreGraspM) * X_DoorTcp);
    const double pull_to = std::max(kPullToRad, start + 0.2);
    for (int k = 0; k <= kPullWaypoints; ++k) {
      path.push_back(door(start + (pull_to - start) * k / kPullWaypoints) * X_DoorTcp);
    }
    const Eigen::Isometry3d X_WorldTcpRetreat =
        door(pull_to) * Eigen::Translation3d(0, 0, kRetreatM) * X_DoorTcp;
    path.push_back(X_WorldTcpRetreat);
    path.push_back(Eigen::Translation3d(0, 0, kLiftM) * X_WorldTcpRetreat);
    return path;
  }

  // The grasp in the door frame (x inward normal, z up along the door when closed): just off
  // the bar's axis away from the door, approach down along the door leaning sideways, fingers
  // across the bar. Of the four (lean either way, two hand orientations), the one whose whole
  // plan the arm follows with the most margin to its joint limits.
  static Eigen::Isometry3d GraspInDoor(const Scene& scene, const TaskEpisode& episode) {
    const PhysicsWorld& world = scene.world();
    const Eigen::Isometry3d X_DoorHandle =
        oven::FixedJointOffset(world, episode.task_body, oven::kHandleMount);
    Eigen::Isometry3d best;
    double best_margin = -1e9;
    for (const double side : {1.0, -1.0}) {
      for (const double sign : {1.0, -1.0}) {
        const Eigen::Vector3d p_DoorTcp =
            X_DoorHandle.translation() + Eigen::Vector3d(-kGraspOutsetM, -side * kGraspShiftM, 0);
        const Eigen::Vector3d approach_Door(0, -side * std::sin(kSideTiltRad),
                                            -std::cos(kSideTiltRad));
        const Eigen::Isometry3d X_DoorTcp =
            TcpPose(p_DoorTcp, approach_Door, Eigen::Vector3d(sign, 0, 0));
        std::vector<Eigen::Isometry3d> path = Path(scene, episode, X_DoorTcp);
        const std::vector<Eigen::Isometry3d> via = oven::ViaPoses(scene.panda(), path[0]);
        path.insert(path.begin(), via.begin(), via.end());
        const double margin = oven::PathLimitMargin(scene.panda(), path);
        if (margin > best_margin) {
          best_margin = margin;
          best = X_DoorTcp;
        }
      }
    }
    return best;
  }

  static Eigen::Isometry3d PreGraspPose(const Scene& scene, const TaskEpisode& episode) {
    return Path(scene, episode, GraspInDoor(scene, episode)).front();
  }
};

}  // namespace

std::shared_ptr<const TaskSpec> MakeOpenOvenTask() { return std::make_shared<OpenOvenTask>(); }

}  // namespace gos
