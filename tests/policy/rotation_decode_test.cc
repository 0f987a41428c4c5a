#include "policy/rotation_decode.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "engine/panda.h"
#include "engine/panda_robot.h"
#include "policy/evaluation.h"
#include "policy/training_data.h"
#include "scenes/task_scene.h"

namespace gos {
namespace {

Eigen::Quaterniond Twin(const Eigen::Quaterniond& q) {
  return q * Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()));
}

double Angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

TEST(RotationDecodeTest, CanonicalisationPicksOneOfTheTwoEqualGraspsAndRoundTrips) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  for (int i = 0; i < 200; ++i) {
    Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
    q.normalize();
    const Eigen::Quaterniond c = CanonicalGripperRotation(q);
    EXPECT_GE(c.w(), 0.0);
    // The same grasp: q itself or its half-turned twin.
    EXPECT_LT(std::min(Angle(c, q), Angle(c, Twin(q))), 1e-9);
    // Both twins map to the same label, and a label is its own canonical form.
    EXPECT_LT(Angle(CanonicalGripperRotation(Twin(q)), c), 1e-9);
    EXPECT_LT(Angle(CanonicalGripperRotation(c), c), 1e-9);
  }
  // The ready pose's orientation is canonical.
  const Eigen::Quaterniond ready(ReadyTcpPoseInWorld().linear());
  EXPECT_LT(Angle(CanonicalGripperRotation(ready), ready), 1e-9);
  EXPECT_LT(Angle(CanonicalGripperRotation(Twin(ready)), ready), 1e-9);
}

// Logits [3 * bins] with `peaks[axis]` = {(bin, logit), ...} and -10 elsewhere.
std::vector<float> Logits(int bins, const std::vector<std::vector<std::pair<int, float>>>& peaks) {
  std::vector<float> logits(3 * bins, -10.0f);
  for (int axis = 0; axis < 3; ++axis) {
    for (const auto& [bin, value] : peaks[axis]) logits[axis * bins + bin] = value;
  }
  return logits;
}

TEST(RotationDecodeTest, CandidatesAreTheMostProbableCombinationsBestFirst) {
  const int bins = 72;
  const std::vector<float> logits =
      Logits(bins, {{{10, 3.0f}, {50, 2.5f}}, {{20, 4.0f}, {21, 1.0f}}, {{30, 2.0f}, {66, 1.9f}}});
  const std::vector<RotationCandidate> candidates = TopRotationCandidates(logits, bins, 2);
  ASSERT_EQ(candidates.size(), 8u);
  EXPECT_EQ(candidates[0].bins, (std::array<int, 3>{10, 20, 30}));  // the argmaxes
  EXPECT_EQ(candidates[1].bins, (std::array<int, 3>{10, 20, 66}));  // z's runner-up is close
  for (size_t i = 1; i < candidates.size(); ++i) {
    EXPECT_GE(candidates[i - 1].log_probability, candidates[i].log_probability);
  }
  // The rotation is the bins' extrinsic xyz Euler rotation, as the labels are binned.
  EXPECT_LT(Angle(candidates[0].rotation_W, QuaternionFromRotationBins({10, 20, 30}, bins)), 1e-9);
}

TEST(RotationDecodeTest, TheFirstReachableCombinationOrTwinIsTaken) {
  const int bins = 72;
  const std::vector<float> logits =
      Logits(bins, {{{10, 3.0f}, {50, 2.5f}}, {{20, 4.0f}, {21, 1.0f}}, {{30, 2.0f}, {66, 1.9f}}});
  const std::vector<RotationCandidate> candidates = TopRotationCandidates(logits, bins, 2);
  // Only the twin of the third combination can be reached.
  const Eigen::Quaterniond wanted = Twin(candidates[2].rotation_W);
  int calls = 0;
  const DecodedRotation decoded = DecodeReachableRotation(candidates, [&](const auto& rotation) {
    ++calls;
    return Angle(rotation, wanted) < 1e-9;
  });
  EXPECT_EQ(decoded.candidate, 2);
  EXPECT_TRUE(decoded.twin);
  EXPECT_EQ(decoded.tried, 6);
  EXPECT_EQ(calls, 6);
  EXPECT_LT(Angle(decoded.rotation_W, wanted), 1e-9);
  // Nothing reachable: the best combination, flagged.
  const DecodedRotation none =
      DecodeReachableRotation(candidates, [](const auto&) { return false; });
  EXPECT_EQ(none.candidate, -1);
  EXPECT_LT(Angle(none.rotation_W, candidates[0].rotation_W), 1e-9);
}

TEST(RotationDecodeTest, JointDecodingFindsAReachablePoseWhereTheArgmaxesAreNot) {
  // A Panda at the table; a target in front of it. The argmax combination points the gripper
  // up into the robot (unreachable there); the runner-up on one axis is a top-down grasp.
  PhysicsWorld world;
  PandaOptions options;
  options.X_WorldBase.translation() = Eigen::Vector3d(-0.3, 0, 0.75);
  PandaRobot panda(&world, std::make_shared<const RobotModel>(LoadUrdfFile(DefaultPandaUrdfPath())),
                   options);
  const int bins = 72;
  const Eigen::Quaterniond down(ReadyTcpPoseInWorld().linear());
  const std::array<int, 3> down_bins = RotationBinsFromQuaternion(down, bins);
  PolicySampleOutput output;
  output.action.target_W = Eigen::Vector3d(0.45, 0.0, 0.80);  // far out, low
  const auto reachable = [&](const std::array<int, 3>& b) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = QuaternionFromRotationBins(b, bins).toRotationMatrix();
    X.translation() = output.action.target_W;
    return panda.arm().SolveIk(panda.X_WorldBase().inverse() * X, panda.arm_positions()).success;
  };
  // The argmax turns x away from the top-down grasp by the first amount that leaves the
  // pose out of reach (the gripper tilted up towards the robot).
  std::array<int, 3> up_bins = down_bins;
  for (const int offset : {36, 30, 42, 24, 48, 18, 54}) {
    up_bins[0] = (down_bins[0] + offset) % bins;
    if (!reachable(up_bins)) break;
  }
  output.rotation_logits = Logits(
      bins,
      {{{up_bins[0], 3.0f}, {down_bins[0], 2.9f}}, {{down_bins[1], 3.0f}}, {{down_bins[2], 3.0f}}});
  ASSERT_FALSE(reachable(up_bins));
  ASSERT_TRUE(reachable(down_bins));
  DecodeReachableRotationInPlace(panda, bins, &output);
  EXPECT_EQ(output.action.rotation_bins, down_bins);
  EXPECT_GT(output.action.rotation_candidate, 0);
  const Eigen::Quaterniond q(output.action.quaternion_xyzw[3], output.action.quaternion_xyzw[0],
                             output.action.quaternion_xyzw[1], output.action.quaternion_xyzw[2]);
  EXPECT_LT(std::min(Angle(q, QuaternionFromRotationBins(down_bins, bins)),
                     Angle(q, Twin(QuaternionFromRotationBins(down_bins, bins)))),
            1e-6);
}

}  // namespace
}  // namespace gos
