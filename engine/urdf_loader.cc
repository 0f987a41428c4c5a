// URDF text -> gos::RobotModel, through urdfdom. Everything urdfdom accepts is validated again
// here (masses, inertias, limits, paths) so that a bad file fails at load with its name.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>
#include <Eigen/Eigenvalues>

#include "base/error.h"
#include "engine/asset_path.h"
#include "engine/robot_model.h"
#include "engine/xml_limits.h"

namespace gos {
namespace fs = std::filesystem;

namespace {

// Collects urdfdom's console errors so that a parse failure can say why, on one line.
class CapturingOutputHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_ERROR) return;
    if (errors_.size() < 400) errors_ += (errors_.empty() ? "" : "; ") + text.substr(0, 200);
  }
  // Every error, "; "-separated (the first names the field, the last the link or joint).
  const std::string& errors() const { return errors_; }

 private:
  std::string errors_;
};

// One line of at most 600 characters (names in a hostile file can be megabytes long).
std::string OneLine(std::string text) {
  if (text.size() > 600) text = text.substr(0, 600) + "...";
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

// Without throwing: a hostile name (a component longer than NAME_MAX) makes stat fail.
bool IsFile(const fs::path& path) {
  std::error_code error;
  return fs::is_regular_file(path, error);
}

std::string FormatNumber(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", value);
  return text;
}

class Loader {
 public:
  Loader(std::string source, fs::path base_dir, fs::path root)
      : source_(std::move(source)), base_dir_(std::move(base_dir)), root_(std::move(root)) {}

  [[noreturn]] void Fail(const std::string& problem) const {
    throw InputError(source_ + ": " + OneLine(problem));
  }

  // "<what> is <value> (expected <lo> to <hi> <unit>)" unless lo <= value <= hi (NaN fails).
  void CheckRange(double value, double lo, double hi, const std::string& what,
                  const char* unit) const {
    if (!(value >= lo && value <= hi)) {
      Fail(what + " is " + FormatNumber(value) + " (expected " + FormatNumber(lo) + " to " +
           FormatNumber(hi) + (*unit ? " " : "") + unit + ")");
    }
  }

  // A size: more than 0, at most kMaxUrdfSize_m.
  void CheckSize(double value, const std::string& what) const {
    if (!(value > 0 && value <= kMaxUrdfSize_m)) {
      Fail(what + " is " + FormatNumber(value) + " (expected more than 0, at most " +
           FormatNumber(kMaxUrdfSize_m) + " m)");
    }
  }

  // An <origin>: xyz within kMaxUrdfCoordinate_m, rpy finite.
  void CheckPose(const urdf::Pose& pose, const std::string& what) const {
    const double xyz[3] = {pose.position.x, pose.position.y, pose.position.z};
    for (int axis = 0; axis < 3; ++axis) {
      CheckRange(xyz[axis], -kMaxUrdfCoordinate_m, kMaxUrdfCoordinate_m,
                 what + " origin " + "xyz"[axis], "m");
    }
    const urdf::Rotation& q = pose.rotation;
    const double norm = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
    if (!std::isfinite(norm) || norm < 1e-9) Fail(what + " origin rpy is not finite");
  }

  Geometry ConvertGeometry(const urdf::GeometrySharedPtr& geometry, const std::string& where) {
    if (!geometry) Fail(where + " has no geometry");
    Geometry result;
    switch (geometry->type) {
      case urdf::Geometry::BOX: {
        const auto& box = static_cast<const urdf::Box&>(*geometry);
        result.type = GeometryType::kBox;
        result.box_size_m = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
        for (int axis = 0; axis < 3; ++axis) {
          CheckSize(result.box_size_m[axis], where + ": box size " + "xyz"[axis]);
        }
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& cylinder = static_cast<const urdf::Cylinder&>(*geometry);
        result.type = GeometryType::kCylinder;
        result.radius_m = cylinder.radius;
        result.length_m = cylinder.length;
        CheckSize(cylinder.radius, where + ": cylinder radius");
        CheckSize(cylinder.length, where + ": cylinder length");
        break;
      }
      case urdf::Geometry::SPHERE: {
        const auto& sphere = static_cast<const urdf::Sphere&>(*geometry);
        result.type = GeometryType::kSphere;
        result.radius_m = sphere.radius;
        CheckSize(sphere.radius, where + ": sphere radius");
        break;
      }
      case urdf::Geometry::MESH: {
        const auto& mesh = static_cast<const urdf::Mesh&>(*geometry);
        result.type = GeometryType::kMesh;
        result.mesh_file = ResolveAssetPath(mesh.filename, fs::path(source_), root_, base_dir_);
        result.mesh_scale = Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z);
        for (int axis = 0; axis < 3; ++axis) {
          const double scale = result.mesh_scale[axis];
          if (!(std::abs(scale) >= kMinUrdfMeshScale && std::abs(scale) <= kMaxUrdfMeshScale)) {
            Fail(where + ": mesh scale " + "xyz"[axis] + " is " + FormatNumber(scale) +
                 " (expected " + FormatNumber(kMinUrdfMeshScale) + " to " +
                 FormatNumber(kMaxUrdfMeshScale) + " in magnitude)");
          }
        }
        if (!IsFile(result.mesh_file)) {
          Fail(where + " mesh '" + mesh.filename + "' not found (looked at " +
               result.mesh_file.string() + ")");
        }
        break;
      }
      default:
        Fail(where + " has an unknown geometry type");
    }
    return result;
  }

  // Resolves like gos::ResolveAssetPath, but relative references start at base_dir (the URDF's
  // folder), and the error names the URDF.
  static fs::path ResolveAssetPath(const std::string& reference, const fs::path& source,
                                   const fs::path& root, const fs::path& base_dir) {
    return gos::ResolveAssetPath(reference, base_dir / source.filename(), root);
  }

  LinkSpec ConvertLink(const urdf::Link& link) {
    LinkSpec spec;
    spec.name = link.name;
    const std::string where = "link '" + link.name + "'";
    if (link.inertial) {
      const urdf::Inertial& inertial = *link.inertial;
      spec.mass_kg = inertial.mass;
      spec.X_LinkInertial = ToIsometry(inertial.origin);
      spec.inertia_kgm2 << inertial.ixx, inertial.ixy, inertial.ixz,  //
          inertial.ixy, inertial.iyy, inertial.iyz,                   //
          inertial.ixz, inertial.iyz, inertial.izz;
      CheckRange(spec.mass_kg, 0, kMaxUrdfMass_kg, where + ": inertial mass", "kg");
      const std::pair<const char*, double> entries[] = {
          {"ixx", inertial.ixx}, {"ixy", inertial.ixy}, {"ixz", inertial.ixz},
          {"iyy", inertial.iyy}, {"iyz", inertial.iyz}, {"izz", inertial.izz}};
      for (const auto& [name, value] : entries) {
        CheckRange(value, -kMaxUrdfInertia_kgm2, kMaxUrdfInertia_kgm2, where + ": inertia " + name,
                   "kg m^2");
      }
      if (spec.inertia_kgm2(0, 0) < 0 || spec.inertia_kgm2(1, 1) < 0 ||
          spec.inertia_kgm2(2, 2) < 0) {
        Fail(where + " has a negative inertia");
      }
      // A physical inertia is positive semi-definite (the triangle inequality on its diagonal
      // follows). Allow rounding in the last digits of hand-written files.
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(spec.inertia_kgm2);
      const double scale = std::max(1e-12, spec.inertia_kgm2.diagonal().maxCoeff());
      if (solver.eigenvalues().minCoeff() < -1e-6 * scale) {
        Fail(where + " has an inertia that is not positive semi-definite");
      }
      CheckPose(inertial.origin, where + ": inertial");
    }
    for (size_t i = 0; i < link.visual_array.size(); ++i) {
      const urdf::Visual& visual = *link.visual_array[i];
      VisualSpec spec_visual;
      spec_visual.name =
          visual.name.empty() ? link.name + "_visual_" + std::to_string(i) : visual.name;
      const std::string where_visual = where + " visual " + std::to_string(i);
      CheckPose(visual.origin, where_visual + ":");
      spec_visual.X_LinkGeometry = ToIsometry(visual.origin);
      spec_visual.geometry = ConvertGeometry(visual.geometry, where_visual);
      if (visual.material) {
        const urdf::Color& color = visual.material->color;
        const std::pair<const char*, float> channels[] = {
            {"r", color.r}, {"g", color.g}, {"b", color.b}, {"a", color.a}};
        for (const auto& [name, value] : channels) {
          CheckRange(value, 0, 1, where_visual + ": colour " + name, "");
        }
        // urdfdom leaves colour at (0,0,0,0) when the material has only a texture.
        if (color.r != 0 || color.g != 0 || color.b != 0 || color.a != 0) {
          spec_visual.rgba = Eigen::Vector4f(color.r, color.g, color.b, color.a);
        }
        if (!visual.material->texture_filename.empty()) {
          spec_visual.texture_file = ResolveAssetPath(visual.material->texture_filename,
                                                      fs::path(source_), root_, base_dir_);
          if (!IsFile(spec_visual.texture_file)) {
            Fail(where + " texture '" + visual.material->texture_filename + "' not found");
          }
        }
      }
      spec.visuals.push_back(std::move(spec_visual));
    }
    for (size_t i = 0; i < link.collision_array.size(); ++i) {
      const urdf::Collision& collision = *link.collision_array[i];
      CollisionSpec spec_collision;
      const std::string where_collision = where + " collision " + std::to_string(i);
      CheckPose(collision.origin, where_collision + ":");
      spec_collision.X_LinkGeometry = ToIsometry(collision.origin);
      spec_collision.geometry = ConvertGeometry(collision.geometry, where_collision);
      spec.collisions.push_back(std::move(spec_collision));
    }
    return spec;
  }

  JointSpec ConvertJoint(const urdf::Joint& joint, int parent_link, int child_link) {
    JointSpec spec;
    spec.name = joint.name;
    spec.parent_link = parent_link;
    spec.child_link = child_link;
    const std::string where = "joint '" + joint.name + "'";
    CheckPose(joint.parent_to_joint_origin_transform, where + ":");
    spec.X_ParentJoint = ToIsometry(joint.parent_to_joint_origin_transform);
    switch (joint.type) {
      case urdf::Joint::REVOLUTE:
        spec.type = JointType::kRevolute;
        break;
      case urdf::Joint::CONTINUOUS:
        spec.type = JointType::kContinuous;
        break;
      case urdf::Joint::PRISMATIC:
        spec.type = JointType::kPrismatic;
        break;
      case urdf::Joint::FIXED:
        spec.type = JointType::kFixed;
        break;
      case urdf::Joint::FLOATING:
        Fail(where + ": joint type 'floating' is not supported");
      case urdf::Joint::PLANAR:
        Fail(where + ": joint type 'planar' is not supported");
      default:
        Fail(where + " has an unknown joint type");
    }
    if (spec.is_movable()) {
      spec.axis = Eigen::Vector3d(joint.axis.x, joint.axis.y, joint.axis.z);
      if (!spec.axis.allFinite()) Fail(where + ": axis is not finite");
      // Scaled first, so that a huge axis such as 1e300 0 0 does not overflow the norm.
      const double largest = spec.axis.cwiseAbs().maxCoeff();
      if (!(largest > 0) || spec.axis.norm() < 1e-9) Fail(where + " has a zero axis");
      spec.axis = (spec.axis / largest).normalized();
    }
    if (joint.limits) {
      spec.lower = joint.limits->lower;
      spec.upper = joint.limits->upper;
      spec.effort_limit = joint.limits->effort;
      spec.velocity_limit = joint.limits->velocity;
      CheckRange(spec.lower, -kMaxUrdfJointLimit, kMaxUrdfJointLimit, where + ": limit lower",
                 "rad or m");
      CheckRange(spec.upper, -kMaxUrdfJointLimit, kMaxUrdfJointLimit, where + ": limit upper",
                 "rad or m");
      CheckRange(spec.effort_limit, 0, kMaxUrdfEffort, where + ": limit effort", "N or Nm");
      CheckRange(spec.velocity_limit, 0, kMaxUrdfVelocity, where + ": limit velocity",
                 "rad/s or m/s");
    }
    if (spec.has_limits()) {
      if (!joint.limits) Fail(where + " (" + JointTypeName(spec.type) + ") needs <limit>");
      if (spec.lower > spec.upper) Fail(where + " has lower limit > upper limit");
    }
    if (joint.dynamics) {
      spec.damping = joint.dynamics->damping;
      spec.friction = joint.dynamics->friction;
      CheckRange(spec.damping, 0, kMaxUrdfDamping, where + ": dynamics damping", "");
      CheckRange(spec.friction, 0, kMaxUrdfDamping, where + ": dynamics friction", "");
    }
    return spec;
  }

  RobotModel Convert(const urdf::ModelInterface& urdf_model) {
    RobotModel model;
    model.name = urdf_model.getName();
    model.urdf_file = source_;
    model.root_dir = root_;
    const urdf::LinkConstSharedPtr root = urdf_model.getRoot();
    if (!root) Fail("has no root link");
    // Depth-first from the root keeps parents before children; each link's child joints are
    // taken in name order (urdfdom's), which is deterministic.
    struct Pending {
      urdf::LinkConstSharedPtr link;
      int parent_joint;
    };
    std::vector<Pending> stack{{root, -1}};
    std::set<std::string> visited;
    while (!stack.empty()) {
      Pending next = stack.back();
      stack.pop_back();
      // CheckJointGraph refuses cycles first; this keeps the walk finite whatever urdfdom built.
      if (!visited.insert(next.link->name).second) {
        Fail("link '" + next.link->name + "' is reached twice from the root (a kinematic cycle)");
      }
      const int link_index = static_cast<int>(model.links.size());
      LinkSpec link = ConvertLink(*next.link);
      link.parent_joint = next.parent_joint;
      model.links.push_back(std::move(link));
      // Push in reverse so the first child is visited first.
      for (auto it = next.link->child_joints.rbegin(); it != next.link->child_joints.rend(); ++it) {
        const urdf::Joint& joint = **it;
        const urdf::LinkConstSharedPtr child = urdf_model.getLink(joint.child_link_name);
        if (!child) Fail("joint '" + joint.name + "' names a missing child link");
        // The child's index is assigned when it is popped; record the joint then.
        stack.push_back({child, -2 - static_cast<int>(pending_joints_.size())});
        pending_joints_.push_back({*it, link_index});
      }
    }
    for (const auto& [name, link] : urdf_model.links_) {
      if (!visited.count(name)) {
        Fail("link '" + name + "' is not connected to the root link '" + root->name + "'");
      }
    }
    // Resolve joints: each non-root link was pushed with a placeholder joint id.
    model.joints.resize(model.links.size() - 1);
    for (size_t link_index = 1; link_index < model.links.size(); ++link_index) {
      LinkSpec& link = model.links[link_index];
      const auto& [joint, parent_link] = pending_joints_[-2 - link.parent_joint];
      const int joint_index = static_cast<int>(link_index) - 1;
      model.joints[joint_index] = ConvertJoint(*joint, parent_link, static_cast<int>(link_index));
      link.parent_joint = joint_index;
    }
    for (int j = 0; j < static_cast<int>(model.joints.size()); ++j) {
      if (model.joints[j].is_movable()) model.movable_joints.push_back(j);
    }
    return model;
  }

 private:
  std::string source_;
  fs::path base_dir_;
  fs::path root_;
  std::vector<std::pair<urdf::JointSharedPtr, int>> pending_joints_;
};

// The tree structure, read from the XML before urdfdom builds it: urdfdom gives a link with
// two parent joints both parents (a walk from the root into a cycle never ends) and leaks the
// shared pointers of a cycle. Refuses a link that is the child of two joints and any cycle of
// joints, naming them; leaves every other problem to urdfdom.
void CheckJointGraph(const std::string& urdf_xml, const Loader& loader) {
  TiXmlDocument document;
  document.Parse(urdf_xml.c_str());
  const TiXmlElement* robot = document.FirstChildElement("robot");
  if (document.Error() || robot == nullptr) return;
  std::map<std::string, std::pair<std::string, std::string>> parent_of;  // child -> joint, parent
  for (const TiXmlElement* joint = robot->FirstChildElement("joint"); joint != nullptr;
       joint = joint->NextSiblingElement("joint")) {
    const TiXmlElement* parent = joint->FirstChildElement("parent");
    const TiXmlElement* child = joint->FirstChildElement("child");
    const char* name = joint->Attribute("name");
    const char* parent_link = parent ? parent->Attribute("link") : nullptr;
    const char* child_link = child ? child->Attribute("link") : nullptr;
    if (name == nullptr || parent_link == nullptr || child_link == nullptr) continue;
    const auto [it, inserted] = parent_of.emplace(child_link, std::pair{name, parent_link});
    if (!inserted) {
      loader.Fail("link '" + std::string(child_link) + "' has two parent joints, '" +
                  it->second.first + "' and '" + name + "' (a URDF is a tree)");
    }
  }
  // Each link has at most one parent now: follow parents up from every link; a walk that
  // meets its own path is a cycle. Links already known to reach a root end a walk early.
  std::set<std::string> reaches_root;
  for (const auto& [start, unused] : parent_of) {
    std::vector<std::string> path;
    std::set<std::string> on_path;
    std::string link = start;
    while (!reaches_root.count(link)) {
      if (!on_path.insert(link).second) {
        std::string cycle;
        for (auto at = std::find(path.begin(), path.end(), link); at != path.end(); ++at) {
          cycle += "'" + *at + "' -> ";
        }
        loader.Fail("joints form a kinematic cycle: " + cycle + "'" + link + "'");
      }
      path.push_back(link);
      const auto parent = parent_of.find(link);
      if (parent == parent_of.end()) break;
      link = parent->second.second;
    }
    reaches_root.insert(path.begin(), path.end());
  }
}

std::mutex& ConsoleBridgeMutex() {
  static std::mutex mutex;
  return mutex;
}

}  // namespace

const char* JointTypeName(JointType type) {
  switch (type) {
    case JointType::kRevolute:
      return "revolute";
    case JointType::kContinuous:
      return "continuous";
    case JointType::kPrismatic:
      return "prismatic";
    case JointType::kFixed:
      return "fixed";
  }
  return "unknown";
}

int RobotModel::FindLink(const std::string& link_name) const {
  for (size_t i = 0; i < links.size(); ++i) {
    if (links[i].name == link_name) return static_cast<int>(i);
  }
  return -1;
}

int RobotModel::FindJoint(const std::string& joint_name) const {
  for (size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == joint_name) return static_cast<int>(i);
  }
  return -1;
}

int RobotModel::PositionIndex(const std::string& joint_name) const {
  const int joint = FindJoint(joint_name);
  for (size_t i = 0; i < movable_joints.size(); ++i) {
    if (movable_joints[i] == joint) return static_cast<int>(i);
  }
  return -1;
}

RobotModel ParseUrdfString(const std::string& urdf_xml, const std::string& source_name,
                           const fs::path& base_dir, const fs::path& root_dir) {
  Loader loader(source_name, base_dir, root_dir.empty() ? base_dir : root_dir);
  CheckXmlText(urdf_xml, source_name);
  CheckJointGraph(urdf_xml, loader);
  urdf::ModelInterfaceSharedPtr parsed;
  std::string urdfdom_error;
  {
    std::lock_guard<std::mutex> lock(ConsoleBridgeMutex());
    CapturingOutputHandler handler;
    console_bridge::useOutputHandler(&handler);
    try {
      parsed = urdf::parseURDF(urdf_xml);
    } catch (const std::exception& error) {
      parsed.reset();
      urdfdom_error = error.what();
    }
    console_bridge::restorePreviousOutputHandler();
    if (urdfdom_error.empty()) urdfdom_error = handler.errors();
  }
  // urdfdom returns a model even when a link's element failed to parse (it ignores
  // parseLink's result): the link then silently lacks its inertial (mass 0), visuals or
  // collisions. Any error it logged is a failure here.
  if (!parsed || !urdfdom_error.empty()) {
    loader.Fail("cannot parse URDF: " +
                (urdfdom_error.empty() ? std::string("not a valid URDF") : urdfdom_error));
  }
  return loader.Convert(*parsed);
}

RobotModel LoadUrdfFile(const fs::path& urdf_file, const fs::path& root_dir) {
  std::error_code error;
  if (!fs::is_regular_file(urdf_file, error)) {
    throw InputError(urdf_file.string() + ": URDF file not found");
  }
  std::ifstream stream(urdf_file, std::ios::binary);
  if (!stream) throw InputError(urdf_file.string() + ": cannot open URDF file");
  std::ostringstream text;
  text << stream.rdbuf();
  const fs::path base_dir = fs::absolute(urdf_file).parent_path();
  return ParseUrdfString(text.str(), urdf_file.string(), base_dir,
                         root_dir.empty() ? base_dir : fs::absolute(root_dir));
}

}  // namespace gos
