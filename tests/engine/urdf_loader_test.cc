#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "base/error.h"
#include "engine/robot_model.h"
#include "tests/support/temp_dir.h"

namespace gos {
namespace {

using gos::testing::TempDir;

// A two-link arm exercising every supported joint type.
constexpr const char* kAllJointsUrdf = R"(<?xml version="1.0"?>
<robot name="all_joints">
  <material name="red"><color rgba="1 0 0 1"/></material>
  <link name="base">
    <inertial><mass value="2"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
    <visual><geometry><box size="0.2 0.2 0.1"/></geometry><material name="red"/></visual>
    <collision><geometry><box size="0.2 0.2 0.1"/></geometry></collision>
  </link>
  <link name="arm">
    <inertial><origin xyz="0 0 0.2"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.002"/></inertial>
    <visual><origin xyz="0 0 0.2"/><geometry><cylinder radius="0.03" length="0.4"/></geometry></visual>
  </link>
  <link name="slider">
    <inertial><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
    <visual><geometry><sphere radius="0.04"/></geometry></visual>
  </link>
  <link name="wheel">
    <inertial><mass value="0.2"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
  </link>
  <link name="tip"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="arm"/><origin xyz="0 0 0.05" rpy="0 0 0.5"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1.5" effort="10" velocity="2"/>
    <dynamics damping="0.1" friction="0.2"/>
  </joint>
  <joint name="extend" type="prismatic">
    <parent link="arm"/><child link="slider"/><origin xyz="0 0 0.4"/>
    <axis xyz="0 0 2"/><limit lower="0" upper="0.1" effort="5" velocity="1"/>
  </joint>
  <joint name="spin" type="continuous">
    <parent link="slider"/><child link="wheel"/><axis xyz="1 0 0"/>
  </joint>
  <joint name="weld" type="fixed">
    <parent link="wheel"/><child link="tip"/><origin xyz="0.1 0 0"/>
  </joint>
</robot>)";

std::string ReplaceOnce(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// Loads `urdf` from a file and returns the InputError message ("" if it loaded).
std::string LoadError(const TempDir& dir, const std::string& urdf,
                      const std::string& file_name = "robot.urdf") {
  const auto file = dir.Write(file_name, urdf);
  try {
    LoadUrdfFile(file);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(UrdfLoaderTest, ImportsEveryJointType) {
  TempDir dir;
  const RobotModel model = LoadUrdfFile(dir.Write("robot.urdf", kAllJointsUrdf));
  EXPECT_EQ(model.name, "all_joints");
  ASSERT_EQ(model.links.size(), 5u);
  ASSERT_EQ(model.joints.size(), 4u);
  EXPECT_EQ(model.links[0].name, "base");
  EXPECT_EQ(model.num_positions(), 3);
  // Parents come before children, joints[i] leads to links[i + 1].
  for (size_t j = 0; j < model.joints.size(); ++j) {
    EXPECT_EQ(model.joints[j].child_link, static_cast<int>(j) + 1);
    EXPECT_LT(model.joints[j].parent_link, model.joints[j].child_link);
    EXPECT_EQ(model.links[j + 1].parent_joint, static_cast<int>(j));
  }
  const JointSpec& shoulder = model.joints[model.FindJoint("shoulder")];
  EXPECT_EQ(shoulder.type, JointType::kRevolute);
  EXPECT_DOUBLE_EQ(shoulder.lower, -1);
  EXPECT_DOUBLE_EQ(shoulder.upper, 1.5);
  EXPECT_DOUBLE_EQ(shoulder.effort_limit, 10);
  EXPECT_DOUBLE_EQ(shoulder.damping, 0.1);
  EXPECT_DOUBLE_EQ(shoulder.friction, 0.2);
  EXPECT_NEAR(Eigen::AngleAxisd(shoulder.X_ParentJoint.linear()).angle(), 0.5, 1e-12);
  const JointSpec& extend = model.joints[model.FindJoint("extend")];
  EXPECT_EQ(extend.type, JointType::kPrismatic);
  EXPECT_TRUE(extend.axis.isApprox(Eigen::Vector3d::UnitZ()));  // normalised
  EXPECT_EQ(model.joints[model.FindJoint("spin")].type, JointType::kContinuous);
  EXPECT_EQ(model.joints[model.FindJoint("weld")].type, JointType::kFixed);
  EXPECT_EQ(model.PositionIndex("weld"), -1);
  EXPECT_EQ(model.PositionIndex("spin"), 2);

  const LinkSpec& base = model.links[0];
  ASSERT_EQ(base.visuals.size(), 1u);
  EXPECT_EQ(base.visuals[0].geometry.type, GeometryType::kBox);
  ASSERT_TRUE(base.visuals[0].rgba.has_value());
  EXPECT_FLOAT_EQ((*base.visuals[0].rgba)[0], 1.0f);
  EXPECT_EQ(base.collisions.size(), 1u);
  const LinkSpec& arm = model.links[model.FindLink("arm")];
  EXPECT_DOUBLE_EQ(arm.mass_kg, 1.0);
  EXPECT_NEAR(arm.X_LinkInertial.translation().z(), 0.2, 1e-12);
  EXPECT_EQ(arm.visuals[0].geometry.type, GeometryType::kCylinder);
}

TEST(UrdfLoaderTest, MissingFileNamesTheFile) {
  try {
    LoadUrdfFile("/nonexistent/robot.urdf");
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_STREQ(error.what(), "/nonexistent/robot.urdf: URDF file not found");
  }
}

TEST(UrdfLoaderTest, TextThatIsNotXmlIsRejected) {
  TempDir dir;
  const std::string message = LoadError(dir, "this is { not xml");
  EXPECT_NE(message.find("robot.urdf: "), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  // Not "Error document empty." (TinyXML's word for anything that does not start with '<').
  EXPECT_NE(message.find("not an XML file (it starts with 't', not '<')"), std::string::npos)
      << message;
  EXPECT_NE(LoadError(dir, "").find("robot.urdf: file is empty"), std::string::npos);
  EXPECT_NE(LoadError(dir, std::string("\x89PNG\r\n\x1a\n\0\0", 10)).find("robot.urdf: not "),
            std::string::npos);
}

// Entities are never expanded: an external one cannot read a file into the model (XXE) and
// nested ones cannot blow up (billion laughs). TinyXML keeps only its five built-in entities;
// the loader then refuses or reads the name literally, in bounded time and memory.
TEST(UrdfLoaderTest, EntitiesAreNeitherFetchedNorExpanded) {
  TempDir dir;
  const std::string xxe =
      "<?xml version=\"1.0\"?>\n<!DOCTYPE robot [<!ENTITY xxe SYSTEM \"file:///etc/passwd\">]>\n"
      "<robot name=\"&xxe;\"><link name=\"base\"/></robot>\n";
  std::string laughs = "<?xml version=\"1.0\"?>\n<!DOCTYPE robot [<!ENTITY lol0 \"lol\">";
  for (int i = 1; i < 10; ++i) {
    laughs += "<!ENTITY lol" + std::to_string(i) + " \"";
    for (int k = 0; k < 10; ++k) laughs += "&lol" + std::to_string(i - 1) + ";";
    laughs += "\">";
  }
  laughs += "]>\n<robot name=\"&lol9;\"><link name=\"base\"/></robot>\n";
  for (const std::string& text : {xxe, laughs}) {
    try {
      const RobotModel model = LoadUrdfFile(dir.Write("robot.urdf", text));
      EXPECT_LT(model.name.size(), 64u) << "an entity was expanded";
      EXPECT_EQ(model.name.find("root:"), std::string::npos) << "/etc/passwd was read";
    } catch (const InputError& error) {
      const std::string message = error.what();
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
      EXPECT_EQ(message.find("root:"), std::string::npos) << message;
      EXPECT_LT(message.size(), 400u) << message;
    }
  }
}

// Every number a URDF holds is finite and plausible (robot_model.h lists the bounds); the
// message names the file, the element and the field.
TEST(UrdfLoaderTest, NonFiniteAndAbsurdNumbersAreRejectedNamingTheField) {
  TempDir dir;
  const std::string cube_obj =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  dir.Write("cube.obj", cube_obj);
  struct Case {
    const char* from;
    const char* to;
    const char* expected;
  };
  const Case cases[] = {
      // Text urdfdom cannot read as a finite number. urdfdom logs these and returned a model
      // anyway (mass 0, the visual dropped): any error it logs is a failure now.
      {R"(<mass value="2"/>)", R"(<mass value="nan"/>)",
       "cannot parse URDF: Inertial: mass [nan] is not a float; Could not parse inertial "
       "element for Link [base]"},
      {R"(<mass value="2"/>)", R"(<mass value="inf"/>)", "Inertial: mass [inf] is not a float"},
      {R"(ixx="0.1")", R"(ixx="nan")", "Inertial: inertia element ixx is not a valid double"},
      {R"(<origin xyz="0 0 0.05" rpy="0 0 0.5"/>)", R"(<origin xyz="0 0 0.05" rpy="nan 0 0"/>)",
       "Unable to parse component [nan] to a double (while parsing a vector value); Malformed "
       "parent origin element for joint [shoulder]"},
      {R"(<visual><origin xyz="0 0 0.2"/>)", R"(<visual><origin xyz="nan 0 0.2"/>)",
       "Could not parse visual element for Link [arm]"},
      {R"(<box size="0.2 0.2 0.1"/></geometry><material)",
       R"(<box size="0.2 nan 0.1"/></geometry><material)",
       "Unable to parse component [nan] to a double (while parsing a vector value); Could not "
       "parse visual element for Link [base]"},
      {R"(<box size="0.2 0.2 0.1"/></geometry><material)",
       R"(<box size="0.2 0.2 1e309"/></geometry><material)",
       "Unable to parse component [1e309] to a double"},
      {R"(<cylinder radius="0.03")", R"(<cylinder radius="nan")",
       "radius [nan] is not a valid float"},
      {R"(<sphere radius="0.04"/>)", R"(<mesh filename="cube.obj" scale="1 nan 1"/>)",
       "Mesh scale was specified, but could not be parsed"},
      {R"(lower="-1" upper="1.5")", R"(lower="nan" upper="1.5")",
       "lower value (nan) is not a valid float; Could not parse limit element for joint "
       "[shoulder]"},
      {R"(effort="10")", R"(effort="inf")", "effort value (inf) is not a valid float"},
      {R"(velocity="2")", R"(velocity="nan")", "velocity value (nan) is not a valid float"},
      {R"(damping="0.1")", R"(damping="inf")", "damping value (inf) is not a valid float"},
      {R"(<axis xyz="0 1 0"/>)", R"(<axis xyz="0 nan 0"/>)",
       "Malformed axis element for joint [shoulder]"},
      {R"(rgba="1 0 0 1")", R"(rgba="1 nan 0 1")", "Material [red] has malformed color rgba"},
      // Finite but absurd: the bounds of robot_model.h.
      {R"(<mass value="2"/>)", R"(<mass value="1e308"/>)",
       "link 'base': inertial mass is 1e+308 (expected 0 to 100000 kg)"},
      {R"(izz="0.1")", R"(izz="1e300")",
       "link 'base': inertia izz is 1e+300 (expected -100000 to 100000 kg m^2)"},
      {R"(<origin xyz="0 0 0.2"/><mass)", R"(<origin xyz="0 0 1e300"/><mass)",
       "link 'arm': inertial origin z is 1e+300 (expected -1000 to 1000 m)"},
      {R"(<origin xyz="0 0 0.05" rpy="0 0 0.5"/>)", R"(<origin xyz="0 1e300 0.05"/>)",
       "joint 'shoulder': origin y is 1e+300 (expected -1000 to 1000 m)"},
      {R"(<visual><origin xyz="0 0 0.2"/>)", R"(<visual><origin xyz="2000 0 0.2"/>)",
       "link 'arm' visual 0: origin x is 2000"},
      {R"(<box size="0.2 0.2 0.1"/></geometry><material)",
       R"(<box size="-1 0.2 0.1"/></geometry><material)",
       "link 'base' visual 0: box size x is -1 (expected more than 0, at most 1000 m)"},
      {R"(<box size="0.2 0.2 0.1"/></geometry><material)",
       R"(<box size="0.2 1e300 0.1"/></geometry><material)",
       "link 'base' visual 0: box size y is 1e+300"},
      {R"(<cylinder radius="0.03")", R"(<cylinder radius="0")",
       "link 'arm' visual 0: cylinder radius is 0"},
      {R"(<sphere radius="0.04"/>)", R"(<sphere radius="1e4"/>)",
       "link 'slider' visual 0: sphere radius is 10000"},
      {R"(<sphere radius="0.04"/>)", R"(<mesh filename="cube.obj" scale="1 1 1e9"/>)",
       "link 'slider' visual 0: mesh scale z is 1e+09 (expected 1e-06 to 1000 in magnitude)"},
      {R"(<sphere radius="0.04"/>)", R"(<mesh filename="cube.obj" scale="1 0 1"/>)",
       "link 'slider' visual 0: mesh scale y is 0"},
      {R"(lower="-1" upper="1.5")", R"(lower="-1" upper="1e300")",
       "joint 'shoulder': limit upper is 1e+300 (expected -1000 to 1000 rad or m)"},
      {R"(effort="10")", R"(effort="1e300")", "joint 'shoulder': limit effort is 1e+300"},
      {R"(velocity="2")", R"(velocity="-2")", "joint 'shoulder': limit velocity is -2"},
      {R"(damping="0.1")", R"(damping="1e300")", "joint 'shoulder': dynamics damping is 1e+300"},
      {R"(rgba="1 0 0 1")", R"(rgba="1 7 0 1")", "Material [red] has malformed color rgba"},
  };
  for (const Case& c : cases) {
    const std::string message = LoadError(dir, ReplaceOnce(kAllJointsUrdf, c.from, c.to));
    EXPECT_EQ(message.rfind((dir.path() / "robot.urdf").string() + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.to << " -> " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
  // A huge but finite axis is a direction like any other.
  const RobotModel model =
      LoadUrdfFile(dir.Write("axis.urdf", ReplaceOnce(kAllJointsUrdf, R"(<axis xyz="0 1 0"/>)",
                                                      R"(<axis xyz="0 1e300 1e300"/>)")));
  EXPECT_TRUE(model.joints[model.FindJoint("shoulder")].axis.allFinite());
  EXPECT_NEAR(model.joints[model.FindJoint("shoulder")].axis.norm(), 1, 1e-12);
}

// TinyXML (under urdfdom) recurses once per element: 200000 levels overflowed the stack.
TEST(UrdfLoaderTest, DeeplyNestedXmlIsRejectedWithoutACrash) {
  TempDir dir;
  std::string deep = "<?xml version=\"1.0\"?>\n<robot name=\"deep\"><link name=\"base\">";
  for (int i = 0; i < 200000; ++i) deep += "<visual>";
  const std::string message = LoadError(dir, deep);
  EXPECT_EQ(message, (dir.path() / "robot.urdf").string() + ": XML nested deeper than 100 levels");
}

// urdfdom gives a link with two parent joints both parents; an extra joint into an ancestor
// made the tree walk loop forever.
TEST(UrdfLoaderTest, TwoParentsAndKinematicCyclesAreRejected) {
  TempDir dir;
  const std::string loop = ReplaceOnce(kAllJointsUrdf, "</robot>", R"(
  <joint name="loop" type="fixed"><parent link="tip"/><child link="arm"/></joint>
</robot>)");
  EXPECT_EQ(LoadError(dir, loop),
            (dir.path() / "robot.urdf").string() +
                ": link 'arm' has two parent joints, 'shoulder' and 'loop' (a URDF is a tree)");
  // A cycle away from the root: every link has one parent, none reaches the root.
  const std::string cycle = ReplaceOnce(kAllJointsUrdf, "</robot>", R"(
  <link name="p"/><link name="q"/>
  <joint name="pq" type="fixed"><parent link="p"/><child link="q"/></joint>
  <joint name="qp" type="fixed"><parent link="q"/><child link="p"/></joint>
</robot>)");
  const std::string message = LoadError(dir, cycle);
  EXPECT_NE(message.find("robot.urdf: joints form a kinematic cycle: 'p' -> 'q' -> 'p'"),
            std::string::npos)
      << message;
  // A cycle with no root at all.
  const std::string ring = R"(<robot name="ring"><link name="a"/><link name="b"/>
  <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="ba" type="fixed"><parent link="b"/><child link="a"/></joint></robot>)";
  EXPECT_NE(LoadError(dir, ring).find("robot.urdf: joints form a kinematic cycle"),
            std::string::npos);
  // A joint onto itself.
  const std::string self = R"(<robot name="self"><link name="a"/>
  <joint name="aa" type="fixed"><parent link="a"/><child link="a"/></joint></robot>)";
  EXPECT_NE(LoadError(dir, self).find("robot.urdf: joints form a kinematic cycle: 'a' -> 'a'"),
            std::string::npos);
}

TEST(UrdfLoaderTest, UnknownJointTypeIsRejected) {
  TempDir dir;
  const std::string message =
      LoadError(dir, ReplaceOnce(kAllJointsUrdf, R"(type="prismatic")", R"(type="telescopic")"));
  EXPECT_NE(message.find("robot.urdf: "), std::string::npos) << message;
  EXPECT_NE(message.find("telescopic"), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos);
}

TEST(UrdfLoaderTest, NegativeMassAndInertiaAreRejected) {
  TempDir dir;
  std::string message = LoadError(
      dir, ReplaceOnce(kAllJointsUrdf, R"(<mass value="0.5"/>)", R"(<mass value="-0.5"/>)"));
  EXPECT_NE(message.find("link 'slider': inertial mass is -0.5 (expected 0 to 100000 kg)"),
            std::string::npos)
      << message;
  message = LoadError(dir, ReplaceOnce(kAllJointsUrdf, R"(ixx="0.01")", R"(ixx="-0.01")"));
  EXPECT_NE(message.find("link 'arm' has a negative inertia"), std::string::npos) << message;
  // Positive diagonal but not positive semi-definite.
  message = LoadError(
      dir, ReplaceOnce(kAllJointsUrdf, R"(ixx="0.01" ixy="0")", R"(ixx="0.01" ixy="0.5")"));
  EXPECT_NE(message.find("not positive semi-definite"), std::string::npos) << message;
}

TEST(UrdfLoaderTest, MeshPathsResolveInsideTheRootOnly) {
  TempDir dir;
  const std::string cube_obj =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  dir.Write("pkg/meshes/cube.obj", cube_obj);
  dir.Write("outside.obj", cube_obj);
  const auto with_mesh = [](const std::string& filename) {
    return ReplaceOnce(kAllJointsUrdf, R"(<sphere radius="0.04"/>)",
                       "<mesh filename=\"" + filename + "\"/>");
  };
  // Relative and package:// paths load.
  const auto relative = dir.Write("pkg/urdf/robot.urdf", with_mesh("../meshes/cube.obj"));
  const RobotModel model = LoadUrdfFile(relative, dir.path() / "pkg");
  const auto& geometry = model.links[model.FindLink("slider")].visuals[0].geometry;
  EXPECT_EQ(geometry.type, GeometryType::kMesh);
  EXPECT_EQ(geometry.mesh_file.filename(), "cube.obj");
  const auto package =
      dir.Write("pkg/urdf/robot2.urdf", with_mesh("package://pkg/meshes/cube.obj"));
  EXPECT_NO_THROW(LoadUrdfFile(package, dir.path() / "pkg"));

  // A path that leaves the root is an error even though the file exists.
  const auto escaping = dir.Write("pkg/urdf/robot3.urdf", with_mesh("../../outside.obj"));
  try {
    LoadUrdfFile(escaping, dir.path() / "pkg");
    FAIL() << "no error";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("robot3.urdf: "), std::string::npos) << message;
    EXPECT_NE(message.find("escapes the asset root"), std::string::npos) << message;
  }
  // A missing mesh names the mesh.
  const auto missing = dir.Write("pkg/urdf/robot4.urdf", with_mesh("../meshes/gone.obj"));
  try {
    LoadUrdfFile(missing, dir.path() / "pkg");
    FAIL() << "no error";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("robot4.urdf: "), std::string::npos) << message;
    EXPECT_NE(message.find("mesh '../meshes/gone.obj' not found"), std::string::npos) << message;
  }
}

TEST(UrdfLoaderTest, LimitsMustBeOrdered) {
  TempDir dir;
  const std::string message = LoadError(
      dir, ReplaceOnce(kAllJointsUrdf, R"(lower="-1" upper="1.5")", R"(lower="2" upper="1.5")"));
  EXPECT_NE(message.find("joint 'shoulder' has lower limit > upper limit"), std::string::npos)
      << message;
}

}  // namespace
}  // namespace gos
