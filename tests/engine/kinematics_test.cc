// Tests of engine/kinematics: forward kinematics against hand computations, the geometric
// Jacobian against finite differences, and IK success rate and speed on the shipped Panda.
#include "engine/kinematics.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "base/error.h"
#include "engine/panda.h"
#include "engine/robot_model.h"

namespace gos {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Isometry3d Translation(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

Eigen::Isometry3d Rotation(double angle, const Eigen::Vector3d& axis) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  return X;
}

void ExpectPoseNear(const Eigen::Isometry3d& expected, const Eigen::Isometry3d& actual,
                    double tolerance) {
  EXPECT_TRUE(actual.matrix().isApprox(expected.matrix(), tolerance) ||
              (actual.matrix() - expected.matrix()).cwiseAbs().maxCoeff() < tolerance)
      << "expected\n"
      << expected.matrix() << "\nactual\n"
      << actual.matrix();
}

// The Panda by its modified (Craig) Denavit-Hartenberg parameters from Franka's documentation:
// an independent route to the same kinematics as the URDF's joint origins. Returns X_Link0Tcp.
Eigen::Isometry3d PandaTcpByDenavitHartenberg(const Eigen::VectorXd& q) {
  const double a[7] = {0, 0, 0, 0.0825, -0.0825, 0, 0.088};
  const double d[7] = {0.333, 0, 0.316, 0, 0.384, 0, 0};
  const double alpha[7] = {0, -kPi / 2, kPi / 2, kPi / 2, -kPi / 2, kPi / 2, kPi / 2};
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 7; ++i) {
    X = X * Rotation(alpha[i], Eigen::Vector3d::UnitX()) * Translation(a[i], 0, 0) *
        Rotation(q[i], Eigen::Vector3d::UnitZ()) * Translation(0, 0, d[i]);
  }
  // Flange 0.107 along z, hand turned -pi/4, TCP 0.1034 along the hand's z.
  return X * Translation(0, 0, 0.107) * Rotation(-kPi / 4, Eigen::Vector3d::UnitZ()) *
         Translation(0, 0, 0.1034);
}

const RobotModel& ShippedPanda() {
  static const RobotModel* panda = new RobotModel(LoadUrdfFile(DefaultPandaUrdfPath()));
  return *panda;
}

Eigen::VectorXd RandomInLimits(const SerialChain& chain, std::mt19937_64* rng) {
  Eigen::VectorXd q(chain.num_joints());
  for (int i = 0; i < chain.num_joints(); ++i) {
    std::uniform_real_distribution<double> uniform(chain.lower()[i], chain.upper()[i]);
    q[i] = uniform(*rng);
  }
  return q;
}

// Angular velocity that carries R0 to R1 in time dt, in the base frame.
Eigen::Vector3d AngularVelocity(const Eigen::Matrix3d& R0, const Eigen::Matrix3d& R1, double dt) {
  const Eigen::AngleAxisd angle_axis(R1 * R0.transpose());
  return angle_axis.angle() * angle_axis.axis() / dt;
}

// Central finite differences of the tool pose: [6, n], rows angular then linear.
Eigen::Matrix<double, 6, Eigen::Dynamic> FiniteDifferenceJacobian(const SerialChain& chain,
                                                                  const Eigen::VectorXd& q) {
  constexpr double h = 1e-6;
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, chain.num_joints());
  for (int i = 0; i < chain.num_joints(); ++i) {
    Eigen::VectorXd q_plus = q, q_minus = q;
    q_plus[i] += h;
    q_minus[i] -= h;
    const Eigen::Isometry3d X_plus = chain.CalcToolPose(q_plus);
    const Eigen::Isometry3d X_minus = chain.CalcToolPose(q_minus);
    J.col(i) << AngularVelocity(X_minus.linear(), X_plus.linear(), 2 * h),
        (X_plus.translation() - X_minus.translation()) / (2 * h);
  }
  return J;
}

// base --fixed (1,0,0; yaw pi/2)--> a --continuous z at (0,1,0)--> b --prismatic x at
// (0,0,0.5)--> c --revolute y at (0.2,0,0)--> d
constexpr const char* kSmallUrdf = R"(<?xml version="1.0"?>
<robot name="small">
  <link name="base"/>
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <link name="d"/>
  <joint name="fixed_ab" type="fixed">
    <parent link="base"/><child link="a"/>
    <origin xyz="1 0 0" rpy="0 0 1.5707963267948966"/>
  </joint>
  <joint name="spin" type="continuous">
    <parent link="a"/><child link="b"/>
    <origin xyz="0 1 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="b"/><child link="c"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="10" velocity="1"/>
  </joint>
  <joint name="tilt" type="revolute">
    <parent link="c"/><child link="d"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
</robot>
)";

RobotModel SmallModel() { return ParseUrdfString(kSmallUrdf, "small.urdf", "/tmp", "/tmp"); }

// ---------------------------------------------------------------------------------------------
// Forward kinematics

TEST(KinematicsTest, SmallTreeMatchesHandComputation) {
  const RobotModel model = SmallModel();
  ASSERT_EQ(model.num_positions(), 3);
  const KinematicTree tree(model);
  const double theta = 0.7, slide = 0.3, tilt = -0.4;
  Eigen::VectorXd q(3);
  q << theta, slide, tilt;  // joint order: spin, slide, tilt
  std::vector<Eigen::Isometry3d> X_BaseLink;
  tree.CalcLinkPoses(q, &X_BaseLink);
  ASSERT_EQ(X_BaseLink.size(), 5u);

  // a: at (1,0,0), yawed by pi/2 (its x is the base's y).
  const Eigen::Isometry3d X_a = Translation(1, 0, 0) * Rotation(kPi / 2, Eigen::Vector3d::UnitZ());
  // b: 1 along a's y = base -x, so at (0,0,0); yawed by pi/2 + theta.
  const Eigen::Isometry3d X_b =
      Translation(0, 0, 0) * Rotation(kPi / 2 + theta, Eigen::Vector3d::UnitZ());
  // c: 0.5 up and `slide` along b's x = (cos(pi/2+theta), sin(pi/2+theta), 0).
  const double heading = kPi / 2 + theta;
  const Eigen::Isometry3d X_c =
      Translation(slide * std::cos(heading), slide * std::sin(heading), 0.5) *
      Rotation(heading, Eigen::Vector3d::UnitZ());
  // d: 0.2 further along the same heading, tilted about c's y.
  const Eigen::Isometry3d X_d =
      Translation((slide + 0.2) * std::cos(heading), (slide + 0.2) * std::sin(heading), 0.5) *
      Rotation(heading, Eigen::Vector3d::UnitZ()) * Rotation(tilt, Eigen::Vector3d::UnitY());

  const auto index = [&](const char* name) { return model.FindLink(name); };
  ExpectPoseNear(Eigen::Isometry3d::Identity(), X_BaseLink[index("base")], 1e-12);
  ExpectPoseNear(X_a, X_BaseLink[index("a")], 1e-12);
  ExpectPoseNear(X_b, X_BaseLink[index("b")], 1e-12);
  ExpectPoseNear(X_c, X_BaseLink[index("c")], 1e-12);
  ExpectPoseNear(X_d, X_BaseLink[index("d")], 1e-12);
}

TEST(KinematicsTest, TreeRejectsWrongSizedPositions) {
  const KinematicTree tree(SmallModel());
  std::vector<Eigen::Isometry3d> X_BaseLink;
  EXPECT_THROW(tree.CalcLinkPoses(Eigen::VectorXd::Zero(2), &X_BaseLink), std::invalid_argument);
}

TEST(KinematicsTest, ChainFoldsFixedJointsAndToolOffset) {
  const RobotModel model = SmallModel();
  const Eigen::Isometry3d X_TipTool =
      Translation(0, 0, 0.1) * Rotation(0.3, Eigen::Vector3d::UnitX());
  const SerialChain chain(model, "base", "d", X_TipTool);
  ASSERT_EQ(chain.num_joints(), 3);
  EXPECT_EQ(chain.joint_names(), (std::vector<std::string>{"spin", "slide", "tilt"}));
  EXPECT_TRUE(std::isinf(chain.lower()[0]) && std::isinf(chain.upper()[0]));
  EXPECT_EQ(chain.lower()[1], -0.5);
  EXPECT_EQ(chain.upper()[2], 1.0);

  const KinematicTree tree(model);
  std::vector<Eigen::Isometry3d> X_BaseLink;
  Eigen::VectorXd q(3);
  q << -1.2, 0.1, 0.8;
  tree.CalcLinkPoses(q, &X_BaseLink);
  ExpectPoseNear(X_BaseLink[model.FindLink("d")] * X_TipTool, chain.CalcToolPose(q), 1e-12);

  // A chain that starts mid-tree is expressed in its base link.
  const SerialChain sub_chain(model, "b", "d");
  ASSERT_EQ(sub_chain.num_joints(), 2);
  ExpectPoseNear(X_BaseLink[model.FindLink("b")].inverse() * X_BaseLink[model.FindLink("d")],
                 sub_chain.CalcToolPose(q.tail(2)), 1e-12);
}

// Bad chains are bad input (a user's --robot-urdf): one line naming the URDF and the chain.
TEST(KinematicsTest, ChainRejectsBadLinksNamingTheFile) {
  const RobotModel model = SmallModel();
  const auto message = [&](const char* base, const char* tip) -> std::string {
    try {
      SerialChain(model, base, tip);
    } catch (const InputError& error) {
      return error.what();
    }
    return "";
  };
  EXPECT_EQ(message("base", "nope"),
            "small.urdf: kinematic chain base -> nope: no link named 'nope'");
  EXPECT_EQ(message("d", "base"),
            "small.urdf: kinematic chain d -> base: 'd' is not an ancestor of 'base'");
  EXPECT_EQ(message("base", "a"),
            "small.urdf: kinematic chain base -> a: the chain has no movable joint");
}

TEST(KinematicsTest, PandaReadyPoseTcp) {
  const RobotModel& panda = ShippedPanda();
  const SerialChain arm = MakePandaArmChain(panda);
  ASSERT_EQ(arm.num_joints(), 7);
  const Eigen::Isometry3d X_Link0Tcp = arm.CalcToolPose(PandaReadyPose());

  // By hand, in the arm's x-z plane (q1 = q3 = q5 = 0): the upper arm (0.316) leans back by
  // 45 deg from the shoulder at z = 0.333; the elbow offset (0.0825) is perpendicular to it;
  // with q4 = -135 deg the next offset (0.0825) points straight up and the forearm (0.384)
  // and wrist offset (0.088) straight forward; q6 = 90 deg points the flange (0.107) and the
  // TCP (0.1034) straight down.
  const double s45 = std::sqrt(0.5);
  const double x = -0.316 * s45 + 0.0825 * s45 + 0.384 + 0.088;                 // 0.30689
  const double z_flange = 0.333 + 0.316 * s45 + 0.0825 * s45 + 0.0825 - 0.107;  // 0.59028
  const Eigen::Vector3d p_Link0Tcp(x, 0, z_flange - 0.1034);                    // z 0.48688
  EXPECT_NEAR(x, 0.30689, 1e-5);
  EXPECT_NEAR(z_flange, 0.59028, 1e-5);
  EXPECT_LT((X_Link0Tcp.translation() - p_Link0Tcp).norm(), 1e-12)
      << X_Link0Tcp.translation().transpose();
  // Gripper pointing down; with q7 = pi/4 undoing the hand's -pi/4 the TCP's x is the base's x.
  EXPECT_LT((X_Link0Tcp.linear().col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
  EXPECT_LT((X_Link0Tcp.linear().col(0) - Eigen::Vector3d(1, 0, 0)).norm(), 1e-12);

  ExpectPoseNear(PandaTcpByDenavitHartenberg(PandaReadyPose()), X_Link0Tcp, 1e-12);

  // The tree's panda_hand_tcp frame is the same point.
  const KinematicTree tree(panda);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(panda.num_positions());
  for (int i = 0; i < 7; ++i) q[panda.PositionIndex(kPandaArmJointNames[i])] = kPandaReadyPose[i];
  std::vector<Eigen::Isometry3d> X_Link0Link;
  tree.CalcLinkPoses(q, &X_Link0Link);
  ExpectPoseNear(X_Link0Tcp, X_Link0Link[panda.FindLink(kPandaTcpLink)], 1e-12);
  const Eigen::Vector3d p_Link0Flange = X_Link0Link[panda.FindLink("panda_link8")].translation();
  EXPECT_LT((p_Link0Flange - Eigen::Vector3d(x, 0, z_flange)).norm(), 1e-12);
}

TEST(KinematicsTest, PandaMatchesDenavitHartenbergEverywhere) {
  const SerialChain arm = MakePandaArmChain(ShippedPanda());
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = RandomInLimits(arm, &rng);
    ExpectPoseNear(PandaTcpByDenavitHartenberg(q), arm.CalcToolPose(q), 1e-12);
  }
}

// ---------------------------------------------------------------------------------------------
// Jacobian

TEST(KinematicsTest, PandaJacobianMatchesFiniteDifferences) {
  const SerialChain arm = MakePandaArmChain(ShippedPanda());
  std::mt19937_64 rng(42);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = RandomInLimits(arm, &rng);
    const Eigen::Matrix<double, 6, Eigen::Dynamic> J = arm.CalcJacobian(q);
    const Eigen::Matrix<double, 6, Eigen::Dynamic> J_fd = FiniteDifferenceJacobian(arm, q);
    ASSERT_EQ(J.cols(), 7);
    EXPECT_LT((J - J_fd).cwiseAbs().maxCoeff(), 1e-6) << "trial " << trial << "\n"
                                                      << J << "\n\n"
                                                      << J_fd;
  }
}

TEST(KinematicsTest, JacobianWithPrismaticAndContinuousJoints) {
  const SerialChain chain(SmallModel(), "base", "d", Translation(0.1, 0, 0.2));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uniform(-1, 1);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d q(3 * uniform(rng), 0.5 * uniform(rng), uniform(rng));
    EXPECT_LT((chain.CalcJacobian(q) - FiniteDifferenceJacobian(chain, q)).cwiseAbs().maxCoeff(),
              1e-6);
  }
}

// ---------------------------------------------------------------------------------------------
// Inverse kinematics

TEST(KinematicsTest, PandaIkReachesRandomPoses) {
  const SerialChain arm = MakePandaArmChain(ShippedPanda());
  std::mt19937_64 rng(2024);
  constexpr int kPoses = 200;
  int successes = 0, restarts = 0;
  double seconds = 0;
  for (int trial = 0; trial < kPoses; ++trial) {
    const Eigen::Isometry3d X_desired = arm.CalcToolPose(RandomInLimits(arm, &rng));
    const auto start = std::chrono::steady_clock::now();
    const IkResult result = arm.SolveIk(X_desired, PandaReadyPose(), IkOptions{}, trial);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    restarts += result.restarts;

    // Every answer respects the limits, successful or not, and reports its true error.
    ASSERT_EQ(result.q.size(), 7);
    EXPECT_TRUE(arm.WithinLimits(result.q)) << result.q.transpose();
    const Eigen::Isometry3d X_reached = arm.CalcToolPose(result.q);
    const double position_error = (X_reached.translation() - X_desired.translation()).norm();
    const double rotation_error = RotationAngleBetween(X_desired.linear(), X_reached.linear());
    EXPECT_NEAR(position_error, result.position_error_m, 1e-9);
    EXPECT_NEAR(rotation_error, result.rotation_error_rad, 1e-9);
    if (result.success) {
      EXPECT_LE(position_error, 1e-3);
      EXPECT_LE(rotation_error, 0.5 * kPi / 180);
      ++successes;
    }
  }
  const double success_rate = static_cast<double>(successes) / kPoses;
  const double mean_ms = 1e3 * seconds / kPoses;
  std::printf("[ IK ] %d/%d poses reached (%.1f%%), mean solve %.3f ms, %.2f restarts/pose\n",
              successes, kPoses, 100 * success_rate, mean_ms,
              static_cast<double>(restarts) / kPoses);
  ::testing::Test::RecordProperty("ik_success_percent", std::to_string(100 * success_rate));
  ::testing::Test::RecordProperty("ik_mean_solve_ms", std::to_string(mean_ms));
  EXPECT_GE(success_rate, 0.99);
}

TEST(KinematicsTest, IkIsDeterministicForASeed) {
  const SerialChain arm = MakePandaArmChain(ShippedPanda());
  std::mt19937_64 rng(11);
  // A hard target: far from the seed, so restarts are likely.
  const Eigen::Isometry3d X_desired = arm.CalcToolPose(RandomInLimits(arm, &rng));
  IkOptions options;
  options.max_iterations_per_try = 5;  // force restarts
  options.max_restarts = 10;
  const IkResult a = arm.SolveIk(X_desired, PandaReadyPose(), options, 99);
  const IkResult b = arm.SolveIk(X_desired, PandaReadyPose(), options, 99);
  EXPECT_EQ(a.q, b.q);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.restarts, b.restarts);
}

TEST(KinematicsTest, IkClampsToLimitsWhenUnreachable) {
  const SerialChain arm = MakePandaArmChain(ShippedPanda());
  const Eigen::Isometry3d X_far_away = Translation(2.0, 0, 0.5);  // beyond the 0.855 m reach
  IkOptions options;
  options.max_restarts = 3;
  const IkResult result = arm.SolveIk(X_far_away, PandaReadyPose(), options, 1);
  EXPECT_FALSE(result.success);
  EXPECT_TRUE(arm.WithinLimits(result.q));
  EXPECT_EQ(result.restarts, 3);
  EXPECT_GT(result.position_error_m, 1.0);
}

TEST(KinematicsTest, IkOnChainWithPrismaticJoint) {
  const SerialChain chain(SmallModel(), "base", "d", Translation(0.1, 0, 0));
  Eigen::Vector3d q_target(0.9, 0.25, -0.6);
  const Eigen::Isometry3d X_desired = chain.CalcToolPose(q_target);
  // Three joints cannot match a full 6-D pose in general, but this one is reachable exactly.
  const IkResult result = chain.SolveIk(X_desired, Eigen::Vector3d::Zero(), IkOptions{}, 5);
  EXPECT_TRUE(result.success) << result.position_error_m << " " << result.rotation_error_rad;
  EXPECT_TRUE(chain.WithinLimits(result.q, 0));
}

}  // namespace
}  // namespace gos
