// The shipped Panda (assets/panda/panda.urdf + meshes): the design's kinematics, limits and
// masses exactly, physically valid inertias, loadable visual meshes within the triangle budget,
// and collision primitives only.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "engine/mesh.h"
#include "engine/panda.h"
#include "engine/robot_model.h"

namespace gos {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The renderer draws the robot in six cameras per step on llvmpipe; keep the arm cheap.
constexpr size_t kMaxPandaTriangles = 25000;

const RobotModel& ShippedPanda() {
  static const RobotModel* panda = new RobotModel(LoadUrdfFile(DefaultPandaUrdfPath()));
  return *panda;
}

const JointSpec& Joint(const std::string& name) {
  const RobotModel& panda = ShippedPanda();
  const int index = panda.FindJoint(name);
  EXPECT_GE(index, 0) << name;
  return panda.joints.at(index < 0 ? 0 : index);
}

const LinkSpec& Link(const std::string& name) {
  const RobotModel& panda = ShippedPanda();
  const int index = panda.FindLink(name);
  EXPECT_GE(index, 0) << name;
  return panda.links.at(index < 0 ? 0 : index);
}

Eigen::Isometry3d XyzRpy(double x, double y, double z, double roll, double pitch, double yaw) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

TEST(PandaAssetTest, DefaultPathHonoursEnvironment) {
  const char* previous = std::getenv("GOS_ASSET_DIR");
  const std::string saved = previous != nullptr ? previous : "";
  ::setenv("GOS_ASSET_DIR", "/some/assets", 1);
  EXPECT_EQ(DefaultPandaUrdfPath(), std::filesystem::path("/some/assets/panda/panda.urdf"));
  ::setenv("GOS_ASSET_DIR", "", 1);  // empty means unset
  EXPECT_EQ(DefaultPandaUrdfPath().filename(), "panda.urdf");
  EXPECT_NE(DefaultPandaUrdfPath().string().rfind("/some/assets", 0), 0u);
  if (previous != nullptr) {
    ::setenv("GOS_ASSET_DIR", saved.c_str(), 1);
  } else {
    ::unsetenv("GOS_ASSET_DIR");
  }
}

TEST(PandaAssetTest, LoadsWithTheExpectedLinksAndJoints) {
  const RobotModel& panda = ShippedPanda();
  EXPECT_EQ(panda.name, "panda");
  for (const char* link : kPandaArmLinkNames) EXPECT_GE(panda.FindLink(link), 0) << link;
  for (const char* link :
       {kPandaHandLink, kPandaLeftFingerLink, kPandaRightFingerLink, kPandaTcpLink}) {
    EXPECT_GE(panda.FindLink(link), 0) << link;
  }
  EXPECT_EQ(panda.links.size(), 13u);
  // Seven arm joints, then the two fingers.
  ASSERT_EQ(panda.num_positions(), 9);
  for (int i = 0; i < kPandaArmJoints; ++i) {
    EXPECT_EQ(panda.PositionIndex(kPandaArmJointNames[i]), i);
  }
  EXPECT_GE(panda.PositionIndex(kPandaLeftFingerJoint), 7);
  EXPECT_GE(panda.PositionIndex(kPandaRightFingerJoint), 7);
}

TEST(PandaAssetTest, JointOriginsAxesAndLimitsAreTheDesigns) {
  struct Expected {
    const char* name;
    Eigen::Isometry3d X_ParentJoint;
  };
  const double h = kPi / 2;
  const Expected expected[] = {
      {"panda_joint1", XyzRpy(0, 0, 0.333, 0, 0, 0)},
      {"panda_joint2", XyzRpy(0, 0, 0, -h, 0, 0)},
      {"panda_joint3", XyzRpy(0, -0.316, 0, h, 0, 0)},
      {"panda_joint4", XyzRpy(0.0825, 0, 0, h, 0, 0)},
      {"panda_joint5", XyzRpy(-0.0825, 0.384, 0, -h, 0, 0)},
      {"panda_joint6", XyzRpy(0, 0, 0, h, 0, 0)},
      {"panda_joint7", XyzRpy(0.088, 0, 0, h, 0, 0)},
  };
  for (int i = 0; i < kPandaArmJoints; ++i) {
    const JointSpec& joint = Joint(expected[i].name);
    SCOPED_TRACE(expected[i].name);
    EXPECT_EQ(joint.type, JointType::kRevolute);
    EXPECT_LT(
        (joint.X_ParentJoint.matrix() - expected[i].X_ParentJoint.matrix()).cwiseAbs().maxCoeff(),
        1e-12);
    EXPECT_EQ(joint.axis, Eigen::Vector3d::UnitZ());
    EXPECT_EQ(joint.lower, kPandaLowerLimits[i]);
    EXPECT_EQ(joint.upper, kPandaUpperLimits[i]);
    EXPECT_EQ(joint.effort_limit, kPandaEffortLimits[i]);
    EXPECT_EQ(joint.velocity_limit, kPandaVelocityLimits[i]);
  }
  // Spot-check the design's numbers themselves, not only our constants.
  EXPECT_EQ(kPandaLowerLimits[1], -1.7628);
  EXPECT_EQ(kPandaUpperLimits[3], -0.0698);
  EXPECT_EQ(kPandaLowerLimits[5], -0.0175);
  EXPECT_EQ(kPandaUpperLimits[5], 3.7525);

  const JointSpec& flange = Joint("panda_joint8");
  EXPECT_EQ(flange.type, JointType::kFixed);
  EXPECT_LT(
      (flange.X_ParentJoint.matrix() - XyzRpy(0, 0, 0.107, 0, 0, 0).matrix()).cwiseAbs().maxCoeff(),
      1e-12);
  const JointSpec& hand = Joint("panda_hand_joint");
  EXPECT_EQ(hand.type, JointType::kFixed);
  EXPECT_LT((hand.X_ParentJoint.matrix() - XyzRpy(0, 0, 0, 0, 0, -kPi / 4).matrix())
                .cwiseAbs()
                .maxCoeff(),
            1e-12);
  const JointSpec& tcp = Joint("panda_hand_tcp_joint");
  EXPECT_EQ(tcp.type, JointType::kFixed);
  EXPECT_LT((tcp.X_ParentJoint.matrix() - PandaX_HandTcp().matrix()).cwiseAbs().maxCoeff(), 1e-12);

  for (const char* name : {kPandaLeftFingerJoint, kPandaRightFingerJoint}) {
    const JointSpec& finger = Joint(name);
    SCOPED_TRACE(name);
    EXPECT_EQ(finger.type, JointType::kPrismatic);
    EXPECT_EQ(finger.X_ParentJoint.translation(), Eigen::Vector3d(0, 0, 0.0584));
    EXPECT_TRUE(finger.X_ParentJoint.linear().isIdentity(0));
    EXPECT_EQ(finger.lower, 0.0);
    EXPECT_EQ(finger.upper, kPandaFingerTravelM);
    EXPECT_GT(finger.effort_limit, 0);
    EXPECT_LE(finger.effort_limit, 100);
  }
  EXPECT_EQ(Joint(kPandaLeftFingerJoint).axis, Eigen::Vector3d::UnitY());
  EXPECT_EQ(Joint(kPandaRightFingerJoint).axis, -Eigen::Vector3d::UnitY());
}

TEST(PandaAssetTest, MassesAreTheIdentifiedOnesAndInertiasAreValid) {
  const std::map<std::string, double> expected_mass = {
      {"panda_link0", 0.63},       {"panda_link1", 4.97},       {"panda_link2", 0.65},
      {"panda_link3", 3.23},       {"panda_link4", 3.59},       {"panda_link5", 1.23},
      {"panda_link6", 1.67},       {"panda_link7", 0.74},       {"panda_hand", 0.73},
      {"panda_leftfinger", 0.015}, {"panda_rightfinger", 0.015}};
  for (const auto& [name, mass] : expected_mass) {
    const LinkSpec& link = Link(name);
    SCOPED_TRACE(name);
    EXPECT_EQ(link.mass_kg, mass);
    const Eigen::Matrix3d& I = link.inertia_kgm2;
    EXPECT_LT((I - I.transpose()).cwiseAbs().maxCoeff(), 1e-15);
    const Eigen::Vector3d principal =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
    EXPECT_GT(principal.minCoeff(), 0);
    // A real body's principal moments satisfy the triangle inequality.
    EXPECT_LE(principal[2], principal[0] + principal[1] + 1e-12);
    // The centre of mass lies within a link's reach of its frame.
    EXPECT_LT(link.X_LinkInertial.translation().norm(), 0.2);
  }
  // The flange and the TCP are frames only.
  EXPECT_EQ(Link("panda_link8").mass_kg, 0);
  EXPECT_EQ(Link(kPandaTcpLink).mass_kg, 0);
}

TEST(PandaAssetTest, VisualMeshesLoadWithinTheTriangleBudget) {
  const RobotModel& panda = ShippedPanda();
  size_t total_triangles = 0;
  std::set<std::string> white_links;
  for (const LinkSpec& link : panda.links) {
    for (const VisualSpec& visual : link.visuals) {
      SCOPED_TRACE(link.name);
      ASSERT_EQ(visual.geometry.type, GeometryType::kMesh);
      ASSERT_TRUE(std::filesystem::is_regular_file(visual.geometry.mesh_file))
          << visual.geometry.mesh_file;
      EXPECT_LT(std::filesystem::file_size(visual.geometry.mesh_file), 200u * 1024);
      const std::vector<MeshPiece> pieces =
          LoadMeshFile(visual.geometry.mesh_file, panda.root_dir, visual.geometry.mesh_scale);
      ASSERT_FALSE(pieces.empty());
      for (const MeshPiece& piece : pieces) total_triangles += piece.mesh->num_triangles();
      ASSERT_TRUE(visual.rgba.has_value());
      if (visual.rgba->head<3>().minCoeff() > 0.9f) white_links.insert(link.name);
    }
  }
  std::printf("[ Panda ] %zu visual triangles\n", total_triangles);
  ::testing::Test::RecordProperty("panda_visual_triangles", std::to_string(total_triangles));
  EXPECT_GT(total_triangles, 2000u);  // more than boxes: it should read as a Panda
  EXPECT_LE(total_triangles, kMaxPandaTriangles);
  for (const char* link : {"panda_link1", "panda_link4", "panda_link7", "panda_hand"}) {
    EXPECT_TRUE(white_links.count(link)) << link << " should have a white body";
  }
}

TEST(PandaAssetTest, CollisionGeometryIsPrimitivesWithBoxFingerPads) {
  const RobotModel& panda = ShippedPanda();
  for (const LinkSpec& link : panda.links) {
    if (link.mass_kg == 0) {
      EXPECT_TRUE(link.collisions.empty()) << link.name;
      continue;
    }
    EXPECT_FALSE(link.collisions.empty()) << link.name;
    for (const CollisionSpec& collision : link.collisions) {
      EXPECT_NE(collision.geometry.type, GeometryType::kMesh) << link.name;
    }
  }
  for (const char* name : {kPandaLeftFingerLink, kPandaRightFingerLink}) {
    const LinkSpec& finger = Link(name);
    ASSERT_EQ(finger.collisions.size(), 1u) << name;
    const CollisionSpec& pad = finger.collisions[0];
    EXPECT_EQ(pad.geometry.type, GeometryType::kBox);
    // The closed pads meet at the hand's centre plane and cover the TCP's height.
    const double inner_face_y =
        std::abs(pad.X_LinkGeometry.translation().y()) - 0.5 * pad.geometry.box_size_m.y();
    EXPECT_NEAR(inner_face_y, 0.0, 0.002) << name;
    const double tcp_z_in_finger = kPandaHandTcpOffsetM - kPandaHandFingerOffsetM;
    EXPECT_NEAR(pad.X_LinkGeometry.translation().z(), tcp_z_in_finger,
                0.5 * pad.geometry.box_size_m.z())
        << name;
  }
}

}  // namespace
}  // namespace gos
