// Generates the visual mesh of the get_ice_from_fridge cup (assets/tasks/fridge/meshes/
// cup_body.obj): an open-top cup, outer wall, inner wall, rim and both bottoms, so that the
// cameras see into it. The fridge itself is primitives only. The URDFs are written by hand;
// the cup's collision is a solid cylinder of the same outer size. Deterministic.
//
// Usage: make_fridge_meshes <output folder>   (e.g. assets/tasks/fridge/meshes)
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>

#include <Eigen/Core>

#include "engine/mesh.h"

namespace {

using Eigen::Vector3f;

constexpr int kSegments = 32;
constexpr float kOuterRadius = 0.035f;  // m
constexpr float kWallThickness = 0.004f;
constexpr float kBottomThickness = 0.006f;
constexpr float kHalfHeight = 0.045f;  // the cup is 0.09 tall, centred at its frame

// A quad (a, b, c, d counter-clockwise seen from the side `normal` points to), flat normal.
void AddQuad(const Vector3f& a, const Vector3f& b, const Vector3f& c, const Vector3f& d,
             const Vector3f& normal_a, const Vector3f& normal_b, gos::TriangleMesh* mesh) {
  const uint32_t first = static_cast<uint32_t>(mesh->positions.size());
  mesh->positions.insert(mesh->positions.end(), {a, b, c, d});
  mesh->normals.insert(mesh->normals.end(), {normal_a, normal_b, normal_b, normal_a});
  mesh->indices.insert(mesh->indices.end(),
                       {first, first + 1, first + 2, first, first + 2, first + 3});
}

// A vertical cylindrical wall between z0 and z1; normals outwards or inwards.
void AddWall(float radius, float z0, float z1, bool outward, gos::TriangleMesh* mesh) {
  for (int i = 0; i < kSegments; ++i) {
    const float t0 = 2.0f * static_cast<float>(M_PI) * i / kSegments;
    const float t1 = 2.0f * static_cast<float>(M_PI) * (i + 1) / kSegments;
    const Vector3f n0(std::cos(t0), std::sin(t0), 0), n1(std::cos(t1), std::sin(t1), 0);
    const Vector3f a0 = radius * n0 + Vector3f(0, 0, z0), a1 = radius * n1 + Vector3f(0, 0, z0);
    const Vector3f b0 = radius * n0 + Vector3f(0, 0, z1), b1 = radius * n1 + Vector3f(0, 0, z1);
    if (outward) {
      AddQuad(a0, a1, b1, b0, n0, n1, mesh);
    } else {
      AddQuad(a1, a0, b0, b1, -n1, -n0, mesh);
    }
  }
}

// A flat ring (r_in = 0: a disc) at height z, facing up or down.
void AddRing(float r_in, float r_out, float z, bool up, gos::TriangleMesh* mesh) {
  const Vector3f normal(0, 0, up ? 1.0f : -1.0f);
  for (int i = 0; i < kSegments; ++i) {
    const float t0 = 2.0f * static_cast<float>(M_PI) * i / kSegments;
    const float t1 = 2.0f * static_cast<float>(M_PI) * (i + 1) / kSegments;
    const Vector3f d0(std::cos(t0), std::sin(t0), 0), d1(std::cos(t1), std::sin(t1), 0);
    const Vector3f lift(0, 0, z);
    const Vector3f i0 = r_in * d0 + lift, i1 = r_in * d1 + lift;
    const Vector3f o0 = r_out * d0 + lift, o1 = r_out * d1 + lift;
    if (up) {
      AddQuad(i0, o0, o1, i1, normal, normal, mesh);
    } else {
      AddQuad(i0, i1, o1, o0, normal, normal, mesh);
    }
  }
}

gos::TriangleMesh MakeCupMesh() {
  gos::TriangleMesh mesh;
  const float inner = kOuterRadius - kWallThickness;
  const float floor = -kHalfHeight + kBottomThickness;
  AddWall(kOuterRadius, -kHalfHeight, kHalfHeight, /*outward=*/true, &mesh);
  AddWall(inner, floor, kHalfHeight, /*outward=*/false, &mesh);
  AddRing(inner, kOuterRadius, kHalfHeight, /*up=*/true, &mesh);
  AddRing(0, kOuterRadius, -kHalfHeight, /*up=*/false, &mesh);
  AddRing(0, inner, floor, /*up=*/true, &mesh);
  return mesh;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_fridge_meshes <output folder>\n");
    return 2;
  }
  try {
    const std::filesystem::path out_dir = argv[1];
    std::filesystem::create_directories(out_dir);
    gos::WriteObjFile(MakeCupMesh(), out_dir / "cup_body.obj");
  } catch (const std::exception& error) {
    std::fprintf(stderr, "make_fridge_meshes: %s\n", error.what());
    return 1;
  }
  return 0;
}
