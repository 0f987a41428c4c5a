// Generates the round visual meshes of the distractors (assets/objects/meshes/*.obj): surfaces
// of revolution (mug, bottle, bowl, apple, pear) and the mug's handle (a tube along a half
// circle), each in its URDF link frame (z up, bottom at z = 0). Each mesh stays well under
// 1.5k triangles, since six cameras draw every object each step on llvmpipe. The collision
// shapes in the URDFs (tools/make_object_urdfs.py) are cylinders of matching size.
// Deterministic: the same build writes the same bytes.
//
// Usage: make_object_meshes <output folder>   (e.g. assets/objects/meshes)
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "engine/mesh.h"

namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;
constexpr int kSegments = 28;

// A surface of revolution about z through the profile points (radius, z), listed from the
// bottom centre outwards and up. Normals come from the profile's tangent, so a closed profile
// (radius 0 at both ends) is smooth; creases are made by repeating a point.
gos::TriangleMesh Lathe(const std::vector<Vector2d>& profile, int segments = kSegments) {
  gos::TriangleMesh mesh;
  const int n = static_cast<int>(profile.size());
  for (int i = 0; i < n; ++i) {
    // Profile normal: the tangent turned outward (tangent (dr, dz) -> normal (dz, -dr)).
    const Vector2d prev = profile[std::max(0, i - 1)];
    const Vector2d next = profile[std::min(n - 1, i + 1)];
    Vector2d tangent = next - prev;
    if (tangent.norm() < 1e-12) tangent = Vector2d(1, 0);
    const Vector2d normal = Vector2d(tangent.y(), -tangent.x()).normalized();
    for (int s = 0; s <= segments; ++s) {
      const double a = 2 * kPi * s / segments;
      const double c = std::cos(a), d = std::sin(a);
      mesh.positions.emplace_back(profile[i].x() * c, profile[i].x() * d, profile[i].y());
      mesh.normals.emplace_back(normal.x() * c, normal.x() * d, normal.y());
    }
  }
  const int row = segments + 1;
  for (int i = 0; i + 1 < n; ++i) {
    for (int s = 0; s < segments; ++s) {
      const uint32_t a = i * row + s, b = i * row + s + 1;
      const uint32_t c = (i + 1) * row + s, d = (i + 1) * row + s + 1;
      // Profile goes outward/up; counter-clockwise seen from outside.
      mesh.indices.insert(mesh.indices.end(), {a, b, d, a, d, c});
    }
  }
  return mesh;
}

// Points of a smooth closed profile: r(u), z(u) sampled at `count` points for u in [0, 1].
template <typename Fn>
std::vector<Vector2d> Sample(Fn fn, int count) {
  std::vector<Vector2d> points;
  for (int i = 0; i < count; ++i) points.push_back(fn(static_cast<double>(i) / (count - 1)));
  return points;
}

// A mug: flat bottom, outer wall, rim, inner wall down to an inner floor (open top).
gos::TriangleMesh MugBody() {
  const double r = 0.04, h = 0.095, wall = 0.005;
  return Lathe({{0, 0},
                {r - 0.004, 0},
                {r, 0.004},
                {r, h - 0.002},
                {r - wall / 2, h},
                {r - wall, h - 0.002},
                {r - wall, 0.012},
                {r - wall - 0.004, 0.008},
                {0, 0.008}});
}

// The mug's handle: a tube of radius 6 mm along a half circle (radius 2.5 cm) in the x-z plane,
// from (0, 0, -0.025) out to x = 0.025 and back to (0, 0, 0.025): the handle link frame.
gos::TriangleMesh MugHandle() {
  const double arc = 0.025, tube = 0.006;
  const int along = 14, around = 10;
  gos::TriangleMesh mesh;
  for (int i = 0; i <= along; ++i) {
    const double a = -kPi / 2 + kPi * i / along;
    const Vector3d centre(arc * std::cos(a) - 0.006, 0, arc * std::sin(a));
    const Vector3d radial(std::cos(a), 0, std::sin(a));
    const Vector3d side = Vector3d::UnitY();
    for (int j = 0; j <= around; ++j) {
      const double b = 2 * kPi * j / around;
      const Vector3d normal = std::cos(b) * radial + std::sin(b) * side;
      mesh.positions.push_back((centre + tube * normal).cast<float>());
      mesh.normals.push_back(normal.cast<float>());
    }
  }
  const int row = around + 1;
  for (int i = 0; i < along; ++i) {
    for (int j = 0; j < around; ++j) {
      const uint32_t a = i * row + j, b = i * row + j + 1;
      const uint32_t c = (i + 1) * row + j, d = (i + 1) * row + j + 1;
      mesh.indices.insert(mesh.indices.end(), {a, d, b, a, c, d});
    }
  }
  return mesh;
}

// A bottle: body r 3.5 cm to 14 cm, shoulder up to a neck r 1.5 cm, top at 21 cm (the cap is
// its own link above).
gos::TriangleMesh Bottle() {
  std::vector<Vector2d> profile = {{0, 0}, {0.031, 0}, {0.035, 0.004}, {0.035, 0.14}};
  for (int i = 1; i <= 6; ++i) {
    const double u = i / 6.0;
    profile.emplace_back(0.015 + 0.02 * std::cos(u * kPi / 2), 0.14 + 0.04 * std::sin(u * kPi / 2));
  }
  profile.insert(profile.end(), {{0.015, 0.208}, {0, 0.208}});
  return Lathe(profile);
}

// A bowl: a foot ring, a curved outer wall to r 7.5 cm at 6 cm, a rim and the inside.
gos::TriangleMesh Bowl() {
  std::vector<Vector2d> profile = {{0, 0.004}, {0.045, 0.004}, {0.048, 0}, {0.052, 0}};
  for (int i = 1; i <= 7; ++i) {
    const double u = i / 7.0;
    profile.emplace_back(0.052 + 0.023 * std::sin(u * kPi / 2), 0.06 * (1 - std::cos(u * kPi / 2)));
  }
  profile.emplace_back(0.071, 0.061);
  for (int i = 1; i <= 7; ++i) {
    const double u = 1 - i / 7.0;
    profile.emplace_back(0.048 + 0.021 * std::sin(u * kPi / 2),
                         0.008 + 0.05 * (1 - std::cos(u * kPi / 2)));
  }
  profile.emplace_back(0, 0.008);
  return Lathe(profile);
}

// An apple: a squashed sphere (r 4 cm) with dimples at the top and the bottom.
gos::TriangleMesh Apple() {
  return Lathe(Sample(
                   [](double u) {
                     const double a = kPi * u;  // 0 bottom .. pi top
                     const double r = 0.04 * std::sin(a) * (1 + 0.08 * std::sin(a));
                     const double dimple = 0.008 * std::exp(-std::pow(std::sin(a) / 0.25, 2));
                     const double z = 0.038 * (1 - std::cos(a)) + (a < kPi / 2 ? dimple : -dimple);
                     return Vector2d(r, z);
                   },
                   16),
               24);
}

// A pear: a wide bottom (r 3.4 cm) narrowing to a neck, 10.5 cm tall.
gos::TriangleMesh Pear() {
  return Lathe(Sample(
                   [](double u) {
                     const double bulge = 0.028 * std::exp(-std::pow((u - 0.32) / 0.3, 2));
                     const double r = std::sqrt(std::sin(kPi * u)) * (bulge + 0.008);
                     return Vector2d(r, 0.105 * u);
                   },
                   18),
               24);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_object_meshes <output folder>\n");
    return 2;
  }
  try {
    const std::filesystem::path out = argv[1];
    std::filesystem::create_directories(out);
    const std::vector<std::pair<std::string, gos::TriangleMesh>> meshes = {
        {"mug_body", MugBody()}, {"mug_handle", MugHandle()}, {"bottle", Bottle()},
        {"bowl", Bowl()},        {"apple", Apple()},          {"pear", Pear()}};
    for (const auto& [name, mesh] : meshes) {
      gos::WriteObjFile(mesh, out / (name + ".obj"));
      std::printf("%s: %zu triangles\n", name.c_str(), mesh.num_triangles());
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "make_object_meshes: %s\n", error.what());
    return 1;
  }
  return 0;
}
