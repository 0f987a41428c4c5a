// The tabletop oven shared by open_oven and turn_oven_on (assets/tasks/oven/oven.urdf): its
// seeded placement and the joint geometry that the checks and the experts need.
//
// Oven frame O: origin at the centre of the footprint on the table, +x to the back, the door
// on the -x face (toward the robot at yaw 0), +y to the left as seen from the front, z up.
#pragma once

#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "scenes/scene.h"
#include "scenes/task.h"

namespace gos::oven {

// printf-style text of a check's reason with up to two numbers.
std::string FormatReason(const char* format, double a, double b = 0);

inline constexpr char kObjectName[] = "oven";
inline constexpr char kUrdf[] = "tasks/oven/oven.urdf";
inline constexpr char kDoorJoint[] = "door_hinge";    // 0 = closed, > 0 opens outward and down
inline constexpr char kKnobJoint[] = "knob_0_joint";  // > 0 = anti-clockwise seen from the front
inline constexpr char kHandleMount[] = "handle_mount";

// Spawn region of the oven frame's origin (world) and its yaw about facing the robot.
inline constexpr double kSpawnMinX = 0.45, kSpawnMaxX = 0.53;
inline constexpr double kSpawnMinY = -0.15, kSpawnMaxY = 0.15;
inline constexpr double kMaxYawRad = 0.7853981633974483;  // 45 deg

// Geometry from the URDF, oven frame (checked against the model by the tests).
inline constexpr double kFrontX = -0.18;       // body front face (the door's inner face)
inline constexpr double kDoorOuterX = -0.205;  // door outer face (and the panel's lower edge)
inline constexpr double kHalfWidth = 0.22;
inline constexpr double kDoorTopZ = 0.33;
inline constexpr double kTopZ = 0.40;

// Adds the oven (fixed base, passive joints with their URDF dry friction) at a pose drawn from
// `rng` (x, y, yaw in that order), registers the handle and the knobs as graspable.
BodyId AddOven(Scene& scene, std::mt19937_64& rng);

double JointPosition(const PhysicsWorld& world, BodyId body, const std::string& joint);
// Teleports one joint, the others stay (for tests and tools).
void SetJointPosition(PhysicsWorld& world, BodyId body, const std::string& joint, double q);

// Pose in the world of a joint's frame (= its child link's frame) with that joint at q and the
// parent link where it is now.
Eigen::Isometry3d JointFrameInWorld(const PhysicsWorld& world, BodyId body,
                                    const std::string& joint, double q);

// The fixed offset of a fixed joint's child in its parent, e.g. the handle on the door.
Eigen::Isometry3d FixedJointOffset(const PhysicsWorld& world, BodyId body,
                                   const std::string& joint);

// How well the arm can follow the TCP from where it is through `path_W` (world poses, each the
// goal of a straight-line move), emulating MotionExecutor: the smallest distance to a joint
// limit on the way (rad), or -1 when the IK tracking loses a line or ends a move on another
// branch than the executor's goal solution (the arm would swing across to it).
double PathLimitMargin(const PandaRobot& panda, const std::vector<Eigen::Isometry3d>& path_W);

// Poses on the straight line from the TCP's current pose to goal_W (none, or 1-3 evenly
// spaced) that make the move trackable in the sense of PathLimitMargin; empty when the
// direct move is, or when nothing helps.
std::vector<Eigen::Isometry3d> ViaPoses(const PandaRobot& panda, const Eigen::Isometry3d& goal_W);

// "oven/handle" for a graspable part of the oven, the body name otherwise; "" when none.
std::string GraspedPartName(const Scene& scene);

}  // namespace gos::oven
