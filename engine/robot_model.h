// The immutable description of an articulated body, parsed from URDF with urdfdom.
// Frames follow URDF: each link has a link frame; its inertial frame sits at the centre of
// mass. Bullet's link frames are the inertial frames (see physics_world.h).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace gos {

enum class JointType { kRevolute, kContinuous, kPrismatic, kFixed };
enum class GeometryType { kBox, kCylinder, kSphere, kMesh };

const char* JointTypeName(JointType type);

struct Geometry {
  GeometryType type = GeometryType::kBox;
  Eigen::Vector3d box_size_m = Eigen::Vector3d::Zero();  // full extents
  double radius_m = 0;                                   // cylinder, sphere
  double length_m = 0;                                   // cylinder, along z
  std::filesystem::path mesh_file;                       // absolute, inside the root
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();
};

struct VisualSpec {
  std::string name;
  Eigen::Isometry3d X_LinkGeometry = Eigen::Isometry3d::Identity();
  Geometry geometry;
  std::optional<Eigen::Vector4f> rgba;  // from the URDF material, when given
  std::filesystem::path texture_file;   // absolute, inside the root; empty when none
};

struct CollisionSpec {
  Eigen::Isometry3d X_LinkGeometry = Eigen::Isometry3d::Identity();
  Geometry geometry;
};

struct LinkSpec {
  std::string name;
  double mass_kg = 0;
  Eigen::Matrix3d inertia_kgm2 = Eigen::Matrix3d::Zero();  // about the COM, inertial axes
  Eigen::Isometry3d X_LinkInertial = Eigen::Isometry3d::Identity();
  std::vector<VisualSpec> visuals;
  std::vector<CollisionSpec> collisions;
  int parent_joint = -1;  // index into RobotModel::joints; -1 for the root link
};

struct JointSpec {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;
  int child_link = -1;
  // Pose of the joint (= child link) frame in the parent link frame at zero joint position.
  Eigen::Isometry3d X_ParentJoint = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // unit, in the joint frame
  double lower = 0, upper = 0;                      // rad or m (revolute, prismatic)
  double effort_limit = 0;                          // N or Nm; 0 = unspecified
  double velocity_limit = 0;                        // rad/s or m/s; 0 = unspecified
  double damping = 0, friction = 0;

  bool is_movable() const { return type != JointType::kFixed; }
  bool has_limits() const { return type == JointType::kRevolute || type == JointType::kPrismatic; }
};

struct RobotModel {
  std::string name;
  std::filesystem::path urdf_file;  // where it was read from (for messages)
  std::filesystem::path root_dir;   // asset root: no referenced path may leave it
  std::vector<LinkSpec> links;      // root first, parents before children
  std::vector<JointSpec> joints;    // joints[i] has child link i + 1, parents before children
  // Indices (into joints) of the movable joints, in joint order: the order of q.
  std::vector<int> movable_joints;

  int num_positions() const { return static_cast<int>(movable_joints.size()); }
  // -1 when absent.
  int FindLink(const std::string& link_name) const;
  int FindJoint(const std::string& joint_name) const;
  // Index into q of the named joint; -1 when absent or fixed.
  int PositionIndex(const std::string& joint_name) const;
};

// What the loader accepts as plausible: every number read from a URDF must be finite and
// within these bounds (NaN, infinities and absurd magnitudes such as 1e300 are refused).
inline constexpr double kMaxUrdfCoordinate_m = 1e3;  // |x|, |y|, |z| of every <origin>
inline constexpr double kMaxUrdfSize_m = 1e3;        // box sides, radii, lengths: (0, 1e3]
inline constexpr double kMaxUrdfMass_kg = 1e5;       // [0, 1e5]
inline constexpr double kMaxUrdfInertia_kgm2 = 1e5;  // |each inertia entry|
inline constexpr double kMinUrdfMeshScale = 1e-6;    // 1e-6 <= |each mesh scale| <= 1e3
inline constexpr double kMaxUrdfMeshScale = 1e3;
inline constexpr double kMaxUrdfJointLimit = 1e3;  // |lower|, |upper| in rad or m
inline constexpr double kMaxUrdfEffort = 1e6;      // N or Nm: [0, 1e6]
inline constexpr double kMaxUrdfVelocity = 1e4;    // rad/s or m/s: [0, 1e4]
inline constexpr double kMaxUrdfDamping = 1e6;     // damping and friction: [0, 1e6]

// Parses a URDF file. Mesh and texture paths (package://, relative) resolve inside `root_dir`
// (default: the URDF's folder). Throws InputError("<file>: <problem>", one line) for: a missing
// file, an empty file, text that is not XML (binary, not UTF-8, not starting with '<'), XML
// nested deeper than kMaxXmlDepth (engine/xml_limits.h), an unknown joint type, a missing mesh
// or texture, a path that escapes the root, a number outside the bounds above (e.g.
// "robot.urdf: link 'base': inertial mass is nan (expected 0 to 1e+05 kg)"), an inertia that is
// not positive semi-definite, limits with lower > upper, a colour outside [0, 1], a tree with
// more than one root, a link with two parent joints, and a kinematic cycle.
RobotModel LoadUrdfFile(const std::filesystem::path& urdf_file,
                        const std::filesystem::path& root_dir = {});

// Same, from text; `source_name` is used in messages and relative paths start at `base_dir`.
RobotModel ParseUrdfString(const std::string& urdf_xml, const std::string& source_name,
                           const std::filesystem::path& base_dir,
                           const std::filesystem::path& root_dir);

}  // namespace gos
