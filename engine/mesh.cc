// Primitive meshes, assimp mesh loading, stb texture loading and OBJ writing.
//
// Sections: primitives (box, lathe-based cylinder/sphere/capsule) | mesh files | textures | OBJ.
#include "engine/mesh.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <system_error>
#include <vector>

#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <stb/stb_image.h>
#include <tinyxml.h>
#include <Eigen/Geometry>
#include <assimp/Importer.hpp>

#include "base/error.h"
#include "engine/asset_path.h"
#include "engine/xml_limits.h"

namespace gos {
namespace {

constexpr double kPi = std::numbers::pi;

void AddTriangle(TriangleMesh* mesh, uint32_t a, uint32_t b, uint32_t c) {
  mesh->indices.push_back(a);
  mesh->indices.push_back(b);
  mesh->indices.push_back(c);
}

uint32_t AddVertex(TriangleMesh* mesh, const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  mesh->positions.push_back(p.cast<float>());
  mesh->normals.push_back(n.normalized().cast<float>());
  return static_cast<uint32_t>(mesh->positions.size() - 1);
}

// One latitude ring of a surface of revolution about z: radius, height and the smooth normal's
// radial and axial components.
struct LatheRing {
  double radius;
  double z;
  double normal_radial;
  double normal_z;
};

// A closed surface of revolution between a top pole at `z_top` and a bottom pole at `z_bottom`
// through `rings` (ordered top to bottom), with smooth normals. Poles are single vertices, so
// no triangle is degenerate.
TriangleMesh MakeLathe(const std::vector<LatheRing>& rings, double z_top, double z_bottom,
                       int segments) {
  TriangleMesh mesh;
  const uint32_t top = AddVertex(&mesh, {0, 0, z_top}, {0, 0, 1});
  std::vector<uint32_t> ring_start;
  for (const LatheRing& ring : rings) {
    ring_start.push_back(static_cast<uint32_t>(mesh.positions.size()));
    for (int s = 0; s < segments; ++s) {
      const double phi = 2 * kPi * s / segments;
      const double c = std::cos(phi), sn = std::sin(phi);
      AddVertex(&mesh, {ring.radius * c, ring.radius * sn, ring.z},
                {ring.normal_radial * c, ring.normal_radial * sn, ring.normal_z});
    }
  }
  const uint32_t bottom = AddVertex(&mesh, {0, 0, z_bottom}, {0, 0, -1});
  const auto at = [&](size_t ring, int s) { return ring_start[ring] + (s % segments); };
  for (int s = 0; s < segments; ++s) AddTriangle(&mesh, top, at(0, s), at(0, s + 1));
  for (size_t r = 0; r + 1 < rings.size(); ++r) {
    for (int s = 0; s < segments; ++s) {
      // Ring r is above ring r+1; the angle increases counter-clockwise seen from +z.
      AddTriangle(&mesh, at(r, s), at(r + 1, s), at(r + 1, s + 1));
      AddTriangle(&mesh, at(r, s), at(r + 1, s + 1), at(r, s + 1));
    }
  }
  const size_t last = rings.size() - 1;
  for (int s = 0; s < segments; ++s) AddTriangle(&mesh, bottom, at(last, s + 1), at(last, s));
  return mesh;
}

// A COLLADA count, stride or offset attribute: a decimal integer of at most 9 digits, or
// `fallback` when the attribute is absent; -1 when it is present but not such a number.
long long ColladaCount(const TiXmlElement& element, const char* name, long long fallback) {
  const char* value = element.Attribute(name);
  if (value == nullptr) return fallback;
  const std::string text = value;
  if (text.empty() || text.size() > 9) return -1;
  for (const char c : text) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return -1;
  }
  return std::stoll(text);
}

// assimp 5.2.5 reads a data array's values up to its count attribute (none without one), then
// trusts each <accessor> over it: an accessor reaching past the values is read past the end
// (a <float_array> without a count made it dereference null; found by the mesh fuzzer). Every
// data array needs a count and every accessor must fit the array it names.
void CheckColladaArrays(const std::string& text, const std::filesystem::path& file) {
  TiXmlDocument document;
  document.Parse(text.c_str());
  if (document.Error()) {
    throw InputError(file.string() + ": not valid XML (" + document.ErrorDesc() + ", line " +
                     std::to_string(document.ErrorRow()) + ")");
  }
  std::map<std::string, long long> array_counts;  // by id; the smallest of duplicates
  std::vector<const TiXmlElement*> accessors;
  std::vector<const TiXmlElement*> pending;
  if (document.RootElement() != nullptr) pending.push_back(document.RootElement());
  while (!pending.empty()) {  // depth-first, without recursion
    const TiXmlElement* element = pending.back();
    pending.pop_back();
    const std::string name = element->Value();
    if (name.size() > 6 && name.ends_with("_array")) {
      const long long count = ColladaCount(*element, "count", -2);
      const char* id = element->Attribute("id");
      if (count < 0) {
        throw InputError(file.string() + ": COLLADA <" + name + "> '" +
                         std::string(id ? id : "").substr(0, 80) + "' (line " +
                         std::to_string(element->Row()) + ") " +
                         (count == -2 ? "has no count" : "has a count that is not a number"));
      }
      if (id != nullptr) {
        const auto [it, added] = array_counts.emplace(id, count);
        if (!added) it->second = std::min(it->second, count);
      }
    } else if (name == "accessor") {
      accessors.push_back(element);
    }
    for (const TiXmlElement* child = element->FirstChildElement(); child != nullptr;
         child = child->NextSiblingElement()) {
      pending.push_back(child);
    }
  }
  for (const TiXmlElement* accessor : accessors) {
    const std::string where =
        file.string() + ": COLLADA <accessor> (line " + std::to_string(accessor->Row()) + ")";
    const long long count = ColladaCount(*accessor, "count", 0);
    const long long stride = ColladaCount(*accessor, "stride", 1);
    const long long offset = ColladaCount(*accessor, "offset", 0);
    if (count < 0 || stride < 0 || offset < 0) {
      throw InputError(where + " has a count, stride or offset that is not a number");
    }
    const char* source = accessor->Attribute("source");
    if (source == nullptr || source[0] != '#') continue;  // assimp refuses it itself
    const auto array = array_counts.find(source + 1);
    if (array == array_counts.end()) continue;  // likewise
    // The last element starts at offset + (count - 1) * stride and reads `stride` values.
    if (count > 0 && offset + count * std::max(stride, 1LL) > array->second) {
      throw InputError(where + " reads " + std::to_string(count) + " x " + std::to_string(stride) +
                       " values from offset " + std::to_string(offset) + " of '" +
                       std::string(source + 1).substr(0, 80) + "', which holds " +
                       std::to_string(array->second));
    }
  }
}

// What assimp 5.2.5's COLLADA reader cannot survive, refused first: XML that is not text or is
// nested too deep (engine/xml_limits.h), an index list (<p>, <v>, <vcount>, <h>) holding
// anything but digits and XML's white space (space, tab, CR, LF) -- the reader then repeats
// one index without advancing until the allocation fails (found by the mesh fuzzer: "<p>0 a 1
// 2</p>" asked for 6 GB, and so did vertical tabs, which std::isspace let through) -- and data
// arrays that accessors overrun (CheckColladaArrays).
void CheckColladaText(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CheckXmlText(text, file.string());
  for (const char* tag : {"<p>", "<v>", "<vcount>", "<h>", "<p ", "<v ", "<vcount ", "<h "}) {
    for (size_t at = text.find(tag); at != std::string::npos; at = text.find(tag, at + 1)) {
      const size_t close = text.find('>', at);
      if (close == std::string::npos) break;
      const size_t start = close + 1;
      const size_t end = std::min(text.find('<', start), text.size());
      for (size_t k = start; k < end; ++k) {
        const unsigned char c = static_cast<unsigned char>(text[k]);
        const bool xml_space = c == ' ' || c == '\t' || c == '\r' || c == '\n';
        if (!std::isdigit(c) && !xml_space) {
          throw InputError(file.string() + ": COLLADA index list " +
                           std::string(tag).substr(0, std::strlen(tag) - 1) +
                           "> holds a character that is not a digit (offset " + std::to_string(k) +
                           ")");
        }
      }
    }
  }
  CheckColladaArrays(text, file);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Primitives

TriangleMesh MakeBoxMesh(const Eigen::Vector3d& size_m) {
  TriangleMesh mesh;
  const Eigen::Vector3d half = 0.5 * size_m;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {1, -1}) {
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n[axis] = sign;
      // Tangents u, v with u x v = n, so the corner order below is counter-clockwise.
      Eigen::Vector3d u = Eigen::Vector3d::Zero();
      u[(axis + 1) % 3] = 1;
      Eigen::Vector3d v = n.cross(u);
      const Eigen::Vector3d centre = n.cwiseProduct(half);
      const Eigen::Vector3d du = u.cwiseProduct(half), dv = v.cwiseProduct(half);
      const uint32_t first = static_cast<uint32_t>(mesh.positions.size());
      const double corner_u[4] = {-1, 1, 1, -1}, corner_v[4] = {-1, -1, 1, 1};
      for (int c = 0; c < 4; ++c) {
        AddVertex(&mesh, centre + corner_u[c] * du + corner_v[c] * dv, n);
        mesh.uvs.emplace_back(0.5f * (corner_u[c] + 1), 0.5f * (corner_v[c] + 1));
      }
      AddTriangle(&mesh, first, first + 1, first + 2);
      AddTriangle(&mesh, first, first + 2, first + 3);
    }
  }
  return mesh;
}

TriangleMesh MakeCylinderMesh(double radius_m, double length_m, int segments) {
  GOS_CHECK(segments >= 3);
  TriangleMesh mesh;
  const double h = 0.5 * length_m;
  // Sides: smooth radial normals.
  const uint32_t side = 0;
  for (int s = 0; s < segments; ++s) {
    const double phi = 2 * kPi * s / segments;
    const Eigen::Vector3d radial(std::cos(phi), std::sin(phi), 0);
    AddVertex(&mesh, radius_m * radial + Eigen::Vector3d(0, 0, h), radial);
    AddVertex(&mesh, radius_m * radial - Eigen::Vector3d(0, 0, h), radial);
  }
  for (int s = 0; s < segments; ++s) {
    const uint32_t t0 = side + 2 * s, b0 = t0 + 1;
    const uint32_t t1 = side + 2 * ((s + 1) % segments), b1 = t1 + 1;
    AddTriangle(&mesh, t0, b0, b1);
    AddTriangle(&mesh, t0, b1, t1);
  }
  // Caps: flat normals, a centre vertex each.
  for (int sign : {1, -1}) {
    const Eigen::Vector3d n(0, 0, sign);
    const uint32_t centre = AddVertex(&mesh, {0, 0, sign * h}, n);
    for (int s = 0; s < segments; ++s) {
      const double phi = 2 * kPi * s / segments;
      AddVertex(&mesh, {radius_m * std::cos(phi), radius_m * std::sin(phi), sign * h}, n);
    }
    for (int s = 0; s < segments; ++s) {
      const uint32_t a = centre + 1 + s, b = centre + 1 + (s + 1) % segments;
      if (sign > 0) {
        AddTriangle(&mesh, centre, a, b);
      } else {
        AddTriangle(&mesh, centre, b, a);
      }
    }
  }
  return mesh;
}

TriangleMesh MakeSphereMesh(double radius_m, int segments, int rings) {
  GOS_CHECK(segments >= 3 && rings >= 2);
  std::vector<LatheRing> lathe;
  for (int r = 1; r < rings; ++r) {
    const double theta = kPi * r / rings;  // from the +z pole
    lathe.push_back(
        {radius_m * std::sin(theta), radius_m * std::cos(theta), std::sin(theta), std::cos(theta)});
  }
  return MakeLathe(lathe, radius_m, -radius_m, segments);
}

TriangleMesh MakeCapsuleMesh(double radius_m, double cylinder_length_m, int segments, int rings) {
  GOS_CHECK(segments >= 3 && rings >= 1);
  const double h = 0.5 * cylinder_length_m;
  std::vector<LatheRing> lathe;
  // Top hemisphere down to its equator at z = +h, then the bottom one from its equator at -h.
  for (int r = 1; r <= rings; ++r) {
    const double theta = 0.5 * kPi * r / rings;
    lathe.push_back({radius_m * std::sin(theta), h + radius_m * std::cos(theta), std::sin(theta),
                     std::cos(theta)});
  }
  for (int r = 0; r < rings; ++r) {
    const double theta = 0.5 * kPi + 0.5 * kPi * r / rings;
    lathe.push_back({radius_m * std::sin(theta), -h + radius_m * std::cos(theta), std::sin(theta),
                     std::cos(theta)});
  }
  return MakeLathe(lathe, h + radius_m, -h - radius_m, segments);
}

// ---------------------------------------------------------------------------------------------
// Mesh files

std::vector<MeshPiece> LoadMeshFile(const std::filesystem::path& file,
                                    const std::filesystem::path& root,
                                    const Eigen::Vector3d& scale) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw InputError(file.string() + ": mesh file not found");
  }
  if (std::filesystem::file_size(file, ec) == 0) {
    throw InputError(file.string() + ": mesh file is empty");
  }
  std::string extension = file.extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  // assimp picks its importer by extension, and by sniffing the bytes with every importer it
  // has when the extension is unknown: only the three formats we support reach it.
  if (extension != ".obj" && extension != ".stl" && extension != ".dae") {
    throw InputError(file.string() + ": unsupported mesh format '" + extension +
                     "' (expected .obj, .stl or .dae)");
  }
  if (!scale.allFinite() || scale.cwiseAbs().minCoeff() == 0) {
    throw InputError(file.string() + ": mesh scale must be finite and non-zero");
  }
  if (extension == ".dae") CheckColladaText(file);
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      file.string(), aiProcess_Triangulate | aiProcess_GenSmoothNormals |
                         aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices);
  if (scene == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) {
    std::string problem = importer.GetErrorString();
    if (const size_t eol = problem.find('\n'); eol != std::string::npos) problem.resize(eol);
    throw InputError(file.string() + ": cannot parse mesh (" + problem + ")");
  }
  // Normals transform with the inverse scale; a mirroring scale flips the winding.
  const Eigen::Vector3f scale_f = scale.cast<float>();
  const Eigen::Vector3f normal_scale = scale.cwiseInverse().cast<float>();
  const bool mirrored = scale.prod() < 0;
  // assimp turns every COLLADA file Y-up (a Z_UP file's +z becomes +y). ROS tools read DAE
  // meshes in the file's declared up axis mapped to +z, so rotate +90 deg about x:
  // (x, y, z) -> (x, -z, y). Net effect: Z_UP files unchanged, Y_UP files get +y -> +z.
  const bool collada = extension == ".dae";
  const auto to_z_up = [collada](const aiVector3D& v) {
    return collada ? Eigen::Vector3f(v.x, -v.z, v.y) : Eigen::Vector3f(v.x, v.y, v.z);
  };

  std::vector<MeshPiece> pieces;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* in = scene->mMeshes[m];
    if ((in->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) == 0 || in->mNumFaces == 0) continue;
    auto mesh = std::make_shared<TriangleMesh>();
    mesh->positions.reserve(in->mNumVertices);
    mesh->normals.reserve(in->mNumVertices);
    const bool has_uv = in->HasTextureCoords(0);
    for (unsigned v = 0; v < in->mNumVertices; ++v) {
      const Eigen::Vector3f position = to_z_up(in->mVertices[v]).cwiseProduct(scale_f);
      // (maxCoeff alone may skip a NaN.)
      if (!position.allFinite() || position.cwiseAbs().maxCoeff() > kMaxMeshCoordinate_m) {
        char where[160];
        std::snprintf(where, sizeof(where),
                      ": mesh %u vertex %u is (%g, %g, %g) m after scaling (expected finite "
                      "coordinates within %g m)",
                      m, v, position.x(), position.y(), position.z(), kMaxMeshCoordinate_m);
        throw InputError(file.string() + where);
      }
      mesh->positions.push_back(position);
      Eigen::Vector3f n(0, 0, 1);
      if (in->HasNormals()) {
        n = to_z_up(in->mNormals[v]).cwiseProduct(normal_scale);
        n = n.squaredNorm() > 0 && std::isfinite(n.squaredNorm()) ? n.normalized()
                                                                  : Eigen::Vector3f(0, 0, 1);
      }
      mesh->normals.push_back(n);
      if (has_uv) {
        const Eigen::Vector2f uv(in->mTextureCoords[0][v].x, in->mTextureCoords[0][v].y);
        if (!uv.allFinite()) {
          throw InputError(file.string() + ": mesh " + std::to_string(m) + " vertex " +
                           std::to_string(v) + " has a texture coordinate that is not finite");
        }
        mesh->uvs.push_back(uv);
      }
    }
    for (unsigned f = 0; f < in->mNumFaces; ++f) {
      const aiFace& face = in->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by Triangulate
      for (int k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= in->mNumVertices) {
          throw InputError(file.string() + ": mesh " + std::to_string(m) + " face " +
                           std::to_string(f) + " names vertex " + std::to_string(face.mIndices[k]) +
                           " of " + std::to_string(in->mNumVertices));
        }
      }
      if (mirrored) {
        AddTriangle(mesh.get(), face.mIndices[0], face.mIndices[2], face.mIndices[1]);
      } else {
        AddTriangle(mesh.get(), face.mIndices[0], face.mIndices[1], face.mIndices[2]);
      }
    }
    if (mesh->indices.empty()) continue;

    MeshPiece piece;
    if (in->mMaterialIndex < scene->mNumMaterials) {
      const aiMaterial* material = scene->mMaterials[in->mMaterialIndex];
      aiString name;
      material->Get(AI_MATKEY_NAME, name);
      // assimp invents "DefaultMaterial" for files without materials (STL, bare OBJ): the
      // caller's colour (e.g. the URDF's) should win then.
      aiColor4D diffuse;
      if (std::string(name.C_Str()) != AI_DEFAULT_MATERIAL_NAME &&
          aiGetMaterialColor(material, AI_MATKEY_COLOR_DIFFUSE, &diffuse) == AI_SUCCESS) {
        piece.has_color = true;
        float opacity = 1;
        if (aiGetMaterialFloat(material, AI_MATKEY_OPACITY, &opacity) != AI_SUCCESS) opacity = 1;
        piece.rgba = Eigen::Vector4f(diffuse.r, diffuse.g, diffuse.b, diffuse.a * opacity);
      }
      aiString texture;
      if (has_uv && material->GetTexture(aiTextureType_DIFFUSE, 0, &texture) == AI_SUCCESS &&
          texture.length > 0 && texture.C_Str()[0] != '*') {  // '*n': embedded, unsupported
        std::string reference = texture.C_Str();
        for (char& c : reference) {
          if (c == '\\') c = '/';
        }
        std::filesystem::path resolved = std::filesystem::path(reference).is_absolute()
                                             ? std::filesystem::path(reference)
                                             : file.parent_path() / reference;
        resolved = std::filesystem::absolute(resolved).lexically_normal();
        if (!IsInsideRoot(resolved, root)) {
          throw InputError(file.string() + ": texture '" + reference + "' escapes the asset root " +
                           root.string());
        }
        piece.texture_file = resolved;
      }
    }
    piece.mesh = std::move(mesh);
    pieces.push_back(std::move(piece));
  }
  if (pieces.empty()) throw InputError(file.string() + ": mesh file contains no triangles");
  return pieces;
}

// ---------------------------------------------------------------------------------------------
// Textures

std::shared_ptr<const Texture> LoadTextureFile(const std::filesystem::path& file) {
  int width = 0, height = 0, channels = 0;
  stbi_uc* pixels = stbi_load(file.string().c_str(), &width, &height, &channels, 4);
  if (pixels == nullptr) {
    const char* reason = stbi_failure_reason();
    throw InputError(file.string() + ": cannot load texture (" +
                     (reason ? reason : "unknown error") + ")");
  }
  auto texture = std::make_shared<Texture>();
  texture->width = width;
  texture->height = height;
  texture->rgba.assign(pixels, pixels + static_cast<size_t>(width) * height * 4);
  stbi_image_free(pixels);
  return texture;
}

// ---------------------------------------------------------------------------------------------
// OBJ

void WriteObjFile(const TriangleMesh& mesh, const std::filesystem::path& file) {
  std::string text = "# GoS Studio mesh\n";
  char line[160];
  for (const Eigen::Vector3f& p : mesh.positions) {
    std::snprintf(line, sizeof(line), "v %.6f %.6f %.6f\n", p.x(), p.y(), p.z());
    text += line;
  }
  for (const Eigen::Vector3f& n : mesh.normals) {
    std::snprintf(line, sizeof(line), "vn %.6f %.6f %.6f\n", n.x(), n.y(), n.z());
    text += line;
  }
  const bool has_uv = !mesh.uvs.empty() && mesh.uvs.size() == mesh.positions.size();
  if (has_uv) {
    for (const Eigen::Vector2f& uv : mesh.uvs) {
      std::snprintf(line, sizeof(line), "vt %.6f %.6f\n", uv.x(), uv.y());
      text += line;
    }
  }
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const uint32_t a = mesh.indices[t] + 1, b = mesh.indices[t + 1] + 1,
                   c = mesh.indices[t + 2] + 1;
    if (has_uv) {
      std::snprintf(line, sizeof(line), "f %u/%u/%u %u/%u/%u %u/%u/%u\n", a, a, a, b, b, b, c, c,
                    c);
    } else {
      std::snprintf(line, sizeof(line), "f %u//%u %u//%u %u//%u\n", a, a, b, b, c, c);
    }
    text += line;
  }
  // Atomic: a reader never sees half a file.
  const std::filesystem::path tmp = file.string() + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(file.string() + ": cannot open for writing");
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    if (!out) throw InputError(file.string() + ": write failed");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw InputError(file.string() + ": cannot rename temporary file into place");
  }
}

}  // namespace gos
