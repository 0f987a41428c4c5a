// The Franka Panda as shipped in assets/panda/panda.urdf: names, limits, the ready pose, the
// tool (TCP) offset, and the arm's kinematic chain. Numbers follow franka_description (see
// DESIGN.md, "Simulation facts to honour").
#pragma once

#include <array>
#include <filesystem>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/kinematics.h"
#include "engine/robot_model.h"

namespace gos {

inline constexpr int kPandaArmJoints = 7;

// Arm joints, base to tip; the finger joints; the links of the arm chain and the hand.
inline constexpr std::array<const char*, kPandaArmJoints> kPandaArmJointNames = {
    "panda_joint1", "panda_joint2", "panda_joint3", "panda_joint4",
    "panda_joint5", "panda_joint6", "panda_joint7"};
inline constexpr const char* kPandaLeftFingerJoint = "panda_finger_joint1";
inline constexpr const char* kPandaRightFingerJoint = "panda_finger_joint2";
inline constexpr std::array<const char*, 9> kPandaArmLinkNames = {
    "panda_link0", "panda_link1", "panda_link2", "panda_link3", "panda_link4",
    "panda_link5", "panda_link6", "panda_link7", "panda_link8"};
inline constexpr const char* kPandaBaseLink = "panda_link0";
inline constexpr const char* kPandaHandLink = "panda_hand";
inline constexpr const char* kPandaLeftFingerLink = "panda_leftfinger";
inline constexpr const char* kPandaRightFingerLink = "panda_rightfinger";
inline constexpr const char* kPandaTcpLink = "panda_hand_tcp";

// Joint position limits, rad, joint1..joint7.
inline constexpr std::array<double, kPandaArmJoints> kPandaLowerLimits = {
    -2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973};
inline constexpr std::array<double, kPandaArmJoints> kPandaUpperLimits = {
    2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973};
inline constexpr std::array<double, kPandaArmJoints> kPandaEffortLimits = {87, 87, 87, 87,
                                                                           12, 12, 12};  // Nm
inline constexpr std::array<double, kPandaArmJoints> kPandaVelocityLimits = {
    2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61};  // rad/s

// The ready pose (0, -pi/4, 0, -3pi/4, 0, pi/2, pi/4), rad.
inline constexpr std::array<double, kPandaArmJoints> kPandaReadyPose = {0.0,
                                                                        -0.78539816339744831,
                                                                        0.0,
                                                                        -2.3561944901923448,
                                                                        0.0,
                                                                        1.5707963267948966,
                                                                        0.78539816339744831};

// Travel of each finger from closed (0) to open, m; the gripper opens to twice this.
inline constexpr double kPandaFingerTravelM = 0.04;
// Offset of the finger joints and of the TCP (between the fingertips) along the hand's z, m.
inline constexpr double kPandaHandFingerOffsetM = 0.0584;
inline constexpr double kPandaHandTcpOffsetM = 0.1034;
// Offset of the flange (panda_link8) from panda_link7 along z, m.
inline constexpr double kPandaFlangeOffsetM = 0.107;

// kPandaReadyPose as an Eigen vector: [7].
Eigen::VectorXd PandaReadyPose();
// Pose of the TCP in the hand frame: a 0.1034 m translation along z.
Eigen::Isometry3d PandaX_HandTcp();

// The shipped Panda URDF: $GOS_ASSET_DIR/panda/panda.urdf when the environment variable is set
// and non-empty, else <GOS_DEFAULT_ASSET_DIR>/panda/panda.urdf (set at build time).
std::filesystem::path DefaultPandaUrdfPath();

// The arm from panda_link0 to panda_hand with the TCP as tool frame (7 joints). Throws
// std::invalid_argument when the model lacks those links.
SerialChain MakePandaArmChain(const RobotModel& panda);

}  // namespace gos
