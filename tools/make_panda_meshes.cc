// Generates the Panda's visual meshes (assets/panda/meshes/*.obj) from primitives: per link a
// white body (capsules, joint housings) and the dark joint caps, each one OBJ, in the URDF link
// frame. The URDF (assets/panda/panda.urdf) is written by hand; its collision primitives and
// inertias follow the same sizes. Deterministic: the same build writes the same bytes.
//
// Usage: make_panda_meshes <output folder>   (e.g. assets/panda/meshes)
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "engine/mesh.h"

namespace {

using Eigen::Vector3d;

// Segment counts: the whole arm stays under ~25k triangles, since the renderer draws the robot
// in six cameras per step on llvmpipe.
constexpr int kSegments = 32;
constexpr int kCapsuleRings = 7;
constexpr double kLinkRadius = 0.06;     // m, the Panda's link radius
constexpr double kHousingLength = 0.12;  // m, width of a joint housing drum
constexpr double kCapThickness = 0.006;  // m, dark cap at each end of a housing
constexpr double kCapInset = 0.01;       // m, cap radius below the housing radius

// Appends `part` to `mesh`, posed by X_MeshPart. UVs are dropped: the link meshes are untextured.
void Append(const gos::TriangleMesh& part, const Eigen::Isometry3d& X_MeshPart,
            gos::TriangleMesh* mesh) {
  const uint32_t first = static_cast<uint32_t>(mesh->positions.size());
  const Eigen::Matrix3d R = X_MeshPart.linear();
  for (size_t i = 0; i < part.positions.size(); ++i) {
    mesh->positions.push_back((X_MeshPart * part.positions[i].cast<double>()).cast<float>());
    mesh->normals.push_back((R * part.normals[i].cast<double>()).normalized().cast<float>());
  }
  for (const uint32_t index : part.indices) mesh->indices.push_back(first + index);
}

// A pose whose z axis points along `axis`, at `centre`.
Eigen::Isometry3d AlongAxis(const Vector3d& centre, const Vector3d& axis) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() =
      Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitZ(), axis.normalized()).toRotationMatrix();
  X.translation() = centre;
  return X;
}

// A capsule whose hemisphere centres are p0 and p1.
void AddCapsule(const Vector3d& p0, const Vector3d& p1, double radius, gos::TriangleMesh* mesh) {
  const Vector3d d = p1 - p0;
  Append(gos::MakeCapsuleMesh(radius, d.norm(), kSegments, kCapsuleRings),
         AlongAxis(0.5 * (p0 + p1), d), mesh);
}

void AddCylinder(const Vector3d& centre, const Vector3d& axis, double radius, double length,
                 gos::TriangleMesh* mesh) {
  Append(gos::MakeCylinderMesh(radius, length, kSegments), AlongAxis(centre, axis), mesh);
}

void AddBox(const Vector3d& centre, const Vector3d& size, gos::TriangleMesh* mesh) {
  Append(gos::MakeBoxMesh(size), AlongAxis(centre, Vector3d::UnitZ()), mesh);
}

// A joint housing: a white drum along the joint axis with a dark cap on each end.
void AddHousing(const Vector3d& centre, const Vector3d& axis, double radius,
                gos::TriangleMesh* body, gos::TriangleMesh* caps) {
  const Vector3d a = axis.normalized();
  AddCylinder(centre, a, radius, kHousingLength, body);
  for (const double side : {-1.0, 1.0}) {
    AddCylinder(centre + side * (0.5 * kHousingLength + 0.5 * kCapThickness - 0.002) * a, a,
                radius - kCapInset, kCapThickness, caps);
  }
}

// A thin dark ring around a link where two links meet (the joint seam).
void AddSeam(const Vector3d& centre, const Vector3d& axis, double link_radius,
             gos::TriangleMesh* caps) {
  AddCylinder(centre, axis, link_radius + 0.002, 0.012, caps);
}

struct LinkMeshes {
  std::string name;
  gos::TriangleMesh body;  // white
  gos::TriangleMesh caps;  // dark grey
};

// Geometry per link, in the URDF link frames (see panda.urdf for the joint origins).
std::vector<LinkMeshes> MakePandaMeshes() {
  const Vector3d y = Vector3d::UnitY(), z = Vector3d::UnitZ();
  const double r = kLinkRadius;
  std::vector<LinkMeshes> links;
  const auto add = [&](const std::string& name) -> LinkMeshes& {
    links.push_back(LinkMeshes{name, {}, {}});
    return links.back();
  };

  {  // Base: a mounting disc, the column up to joint 1's seam, the cable connector at the back.
    LinkMeshes& link = add("link0");
    AddCylinder({0, 0, 0.015}, z, 0.1, 0.03, &link.caps);
    AddCapsule({0, 0, 0.07}, {0, 0, 0.14}, 0.075, &link.body);
    AddBox({-0.09, 0, 0.05}, {0.07, 0.09, 0.06}, &link.body);
    AddSeam({0, 0, 0.143}, z, r, &link.caps);
  }
  {  // Link 1: the column from joint 1 (0.19 m below) up to joint 2's housing (axis +y).
    LinkMeshes& link = add("link1");
    AddCapsule({0, 0, -0.19}, {0, 0, 0}, r, &link.body);
    AddHousing({0, 0, 0}, y, r + 0.002, &link.body, &link.caps);
  }
  {  // Link 2: the upper arm's first part, along -y from joint 2 to joint 3's seam.
    LinkMeshes& link = add("link2");
    AddCapsule({0, 0, 0}, {0, -0.2, 0}, r, &link.body);
    AddSeam({0, -0.206, 0}, y, r, &link.caps);
  }
  {  // Link 3: the upper arm's end and the elbow housing of joint 4 (axis -y, 0.0825 out).
    LinkMeshes& link = add("link3");
    AddCapsule({0, 0, -0.11}, {0, 0, 0}, r, &link.body);
    AddCapsule({0, 0, 0}, {0.0825, 0, 0}, r - 0.005, &link.body);
    AddHousing({0.0825, 0, 0}, y, r + 0.002, &link.body, &link.caps);
  }
  {  // Link 4: from the elbow back to the forearm axis (x = -0.0825, along +y).
    LinkMeshes& link = add("link4");
    AddCapsule({0, 0, 0}, {-0.0825, 0.12, 0}, r - 0.005, &link.body);
    AddSeam({-0.0825, 0.13, 0}, y, r - 0.005, &link.caps);
  }
  {  // Link 5: the forearm (0.384 m from the elbow) and the wrist housing of joint 6 (axis -y).
    LinkMeshes& link = add("link5");
    AddCapsule({0, 0, -0.25}, {0, 0, 0}, r - 0.005, &link.body);
    AddCapsule({0, 0.035, -0.16}, {0, 0.035, -0.02}, 0.04, &link.body);
    AddHousing({0, 0, 0}, y, r, &link.body, &link.caps);
  }
  {  // Link 6: the wrist knuckle out to joint 7 (0.088 m along x).
    LinkMeshes& link = add("link6");
    AddCapsule({0, 0, 0}, {0.088, 0, 0}, 0.052, &link.body);
    AddSeam({0.088, -0.05, 0}, y, 0.048, &link.caps);
  }
  {  // Link 7: the last cylinder and the dark flange (at z = 0.107).
    LinkMeshes& link = add("link7");
    AddCylinder({0, 0, 0.02}, z, 0.048, 0.13, &link.body);
    AddCylinder({0, 0, 0.096}, z, 0.042, 0.022, &link.caps);
  }
  {  // Hand: a bar 0.2 m across (y), 0.06 m deep (x) with flat faces and rounded ends, the
     // dark mount on top and the dark finger rail below.
    LinkMeshes& link = add("hand");
    AddBox({0, 0, 0.03}, {0.06, 0.14, 0.06}, &link.body);
    for (const double side : {-1.0, 1.0}) {
      AddCylinder({0, side * 0.07, 0.03}, Vector3d::UnitX(), 0.03, 0.06, &link.body);
    }
    AddCylinder({0, 0, 0.004}, z, 0.035, 0.008, &link.caps);
    AddBox({0, 0, 0.061}, {0.036, 0.13, 0.004}, &link.caps);
  }
  {  // Finger (left; the right one is the same mesh turned by pi about z): the pad box
     // 0.02 x 0.02 x 0.05 that matches the collision box, and a knuckle on the outer side.
    LinkMeshes& link = add("finger");
    AddBox({0, 0, 0.027}, {0.02, 0.02, 0.05}, &link.body);
    AddBox({0, 0.004, 0.01}, {0.022, 0.016, 0.016}, &link.body);
  }
  return links;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2 || std::string(argv[1]) == "--help") {
    std::fprintf(stderr, "usage: make_panda_meshes <output folder>\n");
    return argc == 2 ? 0 : 2;
  }
  try {
    const std::filesystem::path out_dir = argv[1];
    std::filesystem::create_directories(out_dir);
    size_t total_triangles = 0;
    for (const LinkMeshes& link : MakePandaMeshes()) {
      gos::WriteObjFile(link.body, out_dir / (link.name + ".obj"));
      total_triangles += link.body.num_triangles();
      std::size_t caps = 0;
      if (!link.caps.indices.empty()) {
        gos::WriteObjFile(link.caps, out_dir / (link.name + "_caps.obj"));
        caps = link.caps.num_triangles();
      }
      total_triangles += caps;
      std::printf("%-8s %6zu + %5zu triangles\n", link.name.c_str(), link.body.num_triangles(),
                  caps);
    }
    std::printf("total    %6zu triangles (the finger mesh is drawn twice)\n", total_triangles);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_panda_meshes: %s\n", e.what());
    return 1;
  }
  return 0;
}
