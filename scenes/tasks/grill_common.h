// Shared pieces of open_grill and close_grill: the grill's spawn, its lid kinematics (read
// from assets/tasks/grill/grill.urdf), the expert's grip on the handle, and the keyframe plan
// that carries the handle along the lid's arc.
//
// Frames: World; Grill = the URDF root link `body` (x to the front/handle, z up, origin on the
// table); Handle = the handle link (on the lid's front face, x out of it, y along the bar).
#pragma once

#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "engine/motion_executor.h"
#include "engine/panda_robot.h"
#include "scenes/scene.h"
#include "scenes/task.h"

namespace gos::grill {

inline constexpr const char* kObjectName = "grill";
inline constexpr const char* kUrdf = "tasks/grill/grill.urdf";
inline constexpr const char* kLidJoint = "lid_hinge";
inline constexpr const char* kLidPart = "grill/lid";
inline constexpr const char* kHandlePart = "grill/handle";
inline constexpr const char* kStartLidAngle = "lid_angle";

// The bar's centre in the handle frame, m (the URDF's bar is 0.015 thick, 0.055 out).
inline const Eigen::Vector3d kBarCentre_Handle(0.055, 0.0, 0.0);

// Lid kinematics of one grill in the world, from the model and the root pose.
struct GrillKinematics {
  Eigen::Isometry3d X_WorldGrill = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_GrillHinge = Eigen::Isometry3d::Identity();  // lid frame at angle 0
  Eigen::Vector3d axis_Hinge = -Eigen::Vector3d::UnitY();
  Eigen::Isometry3d X_LidHandle = Eigen::Isometry3d::Identity();
  double upper_limit = 0;

  Eigen::Isometry3d X_WorldHandle(double lid_angle) const;
};

GrillKinematics ReadGrillKinematics(const PhysicsWorld& world, BodyId grill);
double LidAngle(const PhysicsWorld& world, BodyId grill);

// Adds the grill at a seeded pose in the spawn region (yaw within +-90 deg of facing the
// robot; x in [0.31, 0.40] - 0.12 |sin(yaw offset)|, y in [-0.08, 0.08], on the table: a
// sideways handle needs the hand closer in) with the lid at
// `lid_angle`, marks the lid and handle as goal parts, registers the handle as graspable and
// records the body in `episode`.
BodyId AddGrill(Scene& scene, std::mt19937_64& rng, double lid_angle, TaskEpisode* episode);

// One grasp of the handle in the expert's plan: carry the lid from `from_angle` to
// `to_angle`. The grip turns with the lid, so a long sweep is split into strokes, each with
// its own grip. A grip is named by where it points at the stroke's middle: away from the
// robot (along the grill's -x), tilted down by `mid_down_rad` (negative: up); candidates in
// order of preference.
struct LidStroke {
  double from_angle = 0;
  double to_angle = 0;
  std::vector<double> mid_down_rad;
};

// Splits from_angle -> to_angle into `count` equal strokes with the same grip candidates.
std::vector<LidStroke> EqualStrokes(double from_angle, double to_angle, int count,
                                    const std::vector<double>& mid_down_rad);

// Every stroke as the expert's keyframe actions: its pre-grasp, the grasp (move onto the bar,
// close) and the lid's carry (holding the handle, the executor follows the lid's hinge:
// engine/held_joint_path.h) ending with the release; a retreat after the last stroke. Three
// actions a stroke instead of one per 0.15 rad of arc plus a release and a retreat.
// Each stroke takes the first candidate grip (either wrist branch) that the Panda can track
// from where the previous stroke left it, mimicking MotionExecutor's IK along the arc.
struct LidPlan {
  std::vector<KeyframeAction> keyframes;
  // The TCP poses the hand passes: the keyframes with waypoints along every arc (every
  // 0.15 rad). Distractors and constraint objects keep off them.
  std::vector<Eigen::Isometry3d> swept;
  Eigen::Vector3d pregrasp_W = Eigen::Vector3d::Zero();  // of the first stroke
  bool trackable = false;                                // every stroke fully trackable
};
LidPlan PlanLidMotion(const Scene& scene, BodyId grill, const std::vector<LidStroke>& strokes);

// Regions that must stay free of constraint objects: the grill with its lid's sweep, and the
// space the hand needs around every swept pose (LidPlan::swept).
std::vector<OrientedBox> KeepFreeBoxes(const GrillKinematics& kinematics,
                                       const std::vector<Eigen::Isometry3d>& swept);

}  // namespace gos::grill
