// Triangle meshes: primitives generated in code and files loaded with assimp (OBJ, STL, DAE).
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace gos {

// An RGBA8 image, row 0 at the top.
struct Texture {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgba;  // [height * width * 4]
};

// Vertices are in the mesh's own frame, metres. Triangles wind counter-clockwise seen from
// outside; normals are unit length.
struct TriangleMesh {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;  // same size as positions
  std::vector<Eigen::Vector2f> uvs;      // empty, or same size as positions
  std::vector<uint32_t> indices;         // 3 per triangle

  size_t num_triangles() const { return indices.size() / 3; }
};

// One piece of a mesh file that has its own material.
struct MeshPiece {
  std::shared_ptr<const TriangleMesh> mesh;
  bool has_color = false;  // the file gave a diffuse colour
  Eigen::Vector4f rgba{1, 1, 1, 1};
  std::filesystem::path texture_file;  // absolute; empty when untextured
};

// Primitives, centred at the origin. Cylinders and capsules run along z.
TriangleMesh MakeBoxMesh(const Eigen::Vector3d& size_m);
TriangleMesh MakeCylinderMesh(double radius_m, double length_m, int segments = 24);
TriangleMesh MakeSphereMesh(double radius_m, int segments = 16, int rings = 10);
TriangleMesh MakeCapsuleMesh(double radius_m, double cylinder_length_m, int segments = 20,
                             int rings = 6);

// Largest |coordinate| of a mesh vertex after scaling (the URDF's kMaxUrdfCoordinate_m).
inline constexpr double kMaxMeshCoordinate_m = 1e3;

// Loads every mesh of an OBJ, STL or DAE file with assimp, transforms applied, scaled by
// `scale`. Texture paths are resolved relative to the mesh file and must stay inside `root`.
// Throws InputError("<file>: <problem>", one line) for a missing, unreadable or empty file,
// another extension, a vertex that is not finite or lies beyond kMaxMeshCoordinate_m, a
// texture coordinate that is not finite, and a face naming a vertex that does not exist.
std::vector<MeshPiece> LoadMeshFile(const std::filesystem::path& file,
                                    const std::filesystem::path& root,
                                    const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());

// Loads a PNG/JPEG texture with stb into RGBA8. Throws InputError on failure.
std::shared_ptr<const Texture> LoadTextureFile(const std::filesystem::path& file);

// Writes a mesh as Wavefront OBJ (positions, normals, faces), deterministically.
void WriteObjFile(const TriangleMesh& mesh, const std::filesystem::path& file);

}  // namespace gos
