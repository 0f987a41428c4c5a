#include "engine/mesh.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <tuple>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "base/error.h"

namespace gos {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("gos_mesh_test_" + std::to_string(::getpid())) / name;
  fs::create_directories(dir);
  return dir;
}

void WriteText(const fs::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary) << text;
}

// Signed volume by the divergence theorem; positive when triangles wind CCW from outside.
double SignedVolume(const TriangleMesh& mesh) {
  double volume = 0;
  for (size_t t = 0; t < mesh.indices.size(); t += 3) {
    const Eigen::Vector3d a = mesh.positions[mesh.indices[t]].cast<double>();
    const Eigen::Vector3d b = mesh.positions[mesh.indices[t + 1]].cast<double>();
    const Eigen::Vector3d c = mesh.positions[mesh.indices[t + 2]].cast<double>();
    volume += a.dot(b.cross(c)) / 6.0;
  }
  return volume;
}

// Closed and consistently wound: after welding equal positions, every directed edge occurs
// once and its reverse once.
void ExpectClosedSurface(const TriangleMesh& mesh) {
  std::map<std::tuple<long, long, long>, int> weld;
  std::vector<int> welded(mesh.positions.size());
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    const Eigen::Vector3f& p = mesh.positions[v];
    const auto key = std::make_tuple(std::lround(p.x() * 1e5), std::lround(p.y() * 1e5),
                                     std::lround(p.z() * 1e5));
    welded[v] = weld.emplace(key, static_cast<int>(weld.size())).first->second;
  }
  std::map<std::pair<int, int>, int> edges;
  for (size_t t = 0; t < mesh.indices.size(); t += 3) {
    for (int k = 0; k < 3; ++k) {
      const int a = welded[mesh.indices[t + k]], b = welded[mesh.indices[t + (k + 1) % 3]];
      ASSERT_NE(a, b) << "degenerate triangle " << t / 3;
      ++edges[{a, b}];
    }
  }
  for (const auto& [edge, count] : edges) {
    EXPECT_EQ(count, 1) << "edge used twice in one direction";
    const auto reverse = edges.find({edge.second, edge.first});
    EXPECT_TRUE(reverse != edges.end() && reverse->second == 1) << "open edge";
  }
}

// Convex and centred at the origin: faces and vertex normals point away from the centre.
void ExpectOutwardNormals(const TriangleMesh& mesh) {
  ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    EXPECT_NEAR(mesh.normals[v].norm(), 1.0f, 1e-5f);
    EXPECT_GT(mesh.normals[v].dot(mesh.positions[v]), 0.0f) << "vertex " << v;
  }
  for (size_t t = 0; t < mesh.indices.size(); t += 3) {
    const Eigen::Vector3f a = mesh.positions[mesh.indices[t]];
    const Eigen::Vector3f b = mesh.positions[mesh.indices[t + 1]];
    const Eigen::Vector3f c = mesh.positions[mesh.indices[t + 2]];
    const Eigen::Vector3f face_normal = (b - a).cross(c - a);
    EXPECT_GT(face_normal.dot((a + b + c) / 3), 0.0f) << "triangle " << t / 3;
  }
}

Eigen::AlignedBox3f Bounds(const TriangleMesh& mesh) {
  Eigen::AlignedBox3f box;
  for (const Eigen::Vector3f& p : mesh.positions) box.extend(p);
  return box;
}

TEST(MeshTest, PrimitiveTriangleCounts) {
  EXPECT_EQ(MakeBoxMesh({1, 2, 3}).num_triangles(), 12u);
  EXPECT_EQ(MakeCylinderMesh(0.1, 0.5, 24).num_triangles(), 4u * 24);
  EXPECT_EQ(MakeSphereMesh(0.2, 16, 10).num_triangles(), 2u * 16 + 2u * 16 * 8);
  EXPECT_EQ(MakeCapsuleMesh(0.05, 0.2, 20, 6).num_triangles(), 2u * 20 + 2u * 20 * 11);
}

TEST(MeshTest, PrimitivesAreClosedOutwardAndSized) {
  const double pi = std::numbers::pi;
  const TriangleMesh box = MakeBoxMesh({0.2, 0.4, 0.6});
  const TriangleMesh cylinder = MakeCylinderMesh(0.1, 0.5, 48);
  const TriangleMesh sphere = MakeSphereMesh(0.2, 48, 32);
  const TriangleMesh capsule = MakeCapsuleMesh(0.05, 0.2, 48, 16);
  for (const TriangleMesh* mesh : {&box, &cylinder, &sphere, &capsule}) {
    ExpectClosedSurface(*mesh);
    ExpectOutwardNormals(*mesh);
  }
  EXPECT_NEAR(SignedVolume(box), 0.2 * 0.4 * 0.6, 1e-6);
  EXPECT_NEAR(SignedVolume(cylinder), pi * 0.01 * 0.5, 0.01 * pi * 0.01 * 0.5);
  EXPECT_NEAR(SignedVolume(sphere), 4.0 / 3 * pi * 0.008, 0.02 * 4.0 / 3 * pi * 0.008);
  const double capsule_volume = pi * 0.0025 * 0.2 + 4.0 / 3 * pi * 0.05 * 0.05 * 0.05;
  EXPECT_NEAR(SignedVolume(capsule), capsule_volume, 0.02 * capsule_volume);

  EXPECT_TRUE(Bounds(box).max().isApprox(Eigen::Vector3f(0.1f, 0.2f, 0.3f), 1e-6f));
  EXPECT_NEAR(Bounds(cylinder).max().z(), 0.25f, 1e-6f);
  EXPECT_NEAR(Bounds(capsule).max().z(), 0.15f, 1e-6f);
  EXPECT_NEAR(Bounds(capsule).min().z(), -0.15f, 1e-6f);
  EXPECT_NEAR(Bounds(sphere).max().z(), 0.2f, 1e-6f);
}

TEST(MeshTest, FlatNormalsOnBoxFacesAndCylinderCaps) {
  const TriangleMesh box = MakeBoxMesh({1, 1, 1});
  for (const Eigen::Vector3f& n : box.normals) EXPECT_NEAR(n.cwiseAbs().maxCoeff(), 1.0f, 1e-6f);
  const TriangleMesh cylinder = MakeCylinderMesh(0.1, 0.5, 24);
  for (size_t v = 0; v < cylinder.positions.size(); ++v) {
    const Eigen::Vector3f& n = cylinder.normals[v];
    // Either a cap normal (+-z) or a side normal (horizontal, radial).
    EXPECT_TRUE(std::abs(std::abs(n.z()) - 1) < 1e-6f || std::abs(n.z()) < 1e-6f);
  }
}

TEST(MeshTest, ObjWriteThenLoadRoundTrip) {
  const fs::path dir = TempDir("obj");
  const TriangleMesh cylinder = MakeCylinderMesh(0.1, 0.5, 16);
  const fs::path file = dir / "cylinder.obj";
  WriteObjFile(cylinder, file);
  // Deterministic: writing again gives the same bytes.
  const fs::path again = dir / "again.obj";
  WriteObjFile(cylinder, again);
  std::ifstream a(file, std::ios::binary), b(again, std::ios::binary);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(a), {}),
            std::string(std::istreambuf_iterator<char>(b), {}));

  const std::vector<MeshPiece> pieces = LoadMeshFile(file, dir, Eigen::Vector3d(2, 2, 2));
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_FALSE(pieces[0].has_color);
  EXPECT_EQ(pieces[0].mesh->num_triangles(), cylinder.num_triangles());
  EXPECT_TRUE(Bounds(*pieces[0].mesh).max().isApprox(2 * Bounds(cylinder).max(), 1e-5f));
  EXPECT_NEAR(SignedVolume(*pieces[0].mesh), 8 * SignedVolume(cylinder), 1e-6);
}

TEST(MeshTest, LoadsAsciiStl) {
  const fs::path dir = TempDir("stl");
  const fs::path file = dir / "tetra.stl";
  // A unit right tetrahedron, wound outward.
  WriteText(file, R"(solid tetra
facet normal 0 0 -1
 outer loop
  vertex 0 0 0
  vertex 0 1 0
  vertex 1 0 0
 endloop
endfacet
facet normal 0 -1 0
 outer loop
  vertex 0 0 0
  vertex 1 0 0
  vertex 0 0 1
 endloop
endfacet
facet normal -1 0 0
 outer loop
  vertex 0 0 0
  vertex 0 0 1
  vertex 0 1 0
 endloop
endfacet
facet normal 1 1 1
 outer loop
  vertex 1 0 0
  vertex 0 1 0
  vertex 0 0 1
 endloop
endfacet
endsolid tetra
)");
  const std::vector<MeshPiece> pieces = LoadMeshFile(file, dir);
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_FALSE(pieces[0].has_color) << "STL has no material; the URDF colour should win";
  EXPECT_EQ(pieces[0].mesh->num_triangles(), 4u);
  EXPECT_NEAR(SignedVolume(*pieces[0].mesh), 1.0 / 6, 1e-6);
}

std::string TriangleDae(const std::string& up_axis) {
  return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="meter" meter="1"/><up_axis>)" +
         up_axis + R"(</up_axis></asset>
  <library_effects><effect id="red-fx"><profile_COMMON><technique sid="common"><lambert>
    <diffuse><color>0.8 0.1 0.2 1</color></diffuse></lambert></technique></profile_COMMON>
  </effect></library_effects>
  <library_materials><material id="red" name="red"><instance_effect url="#red-fx"/></material>
  </library_materials>
  <library_geometries><geometry id="tri" name="tri"><mesh>
    <source id="tri-pos"><float_array id="tri-pos-array" count="9">0 0 0 1 0 0 0 1 0</float_array>
      <technique_common><accessor source="#tri-pos-array" count="3" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <vertices id="tri-vtx"><input semantic="POSITION" source="#tri-pos"/></vertices>
    <triangles material="red" count="1"><input semantic="VERTEX" source="#tri-vtx" offset="0"/>
      <p>0 1 2</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="scene"><node id="n"><instance_geometry url="#tri">
    <bind_material><technique_common><instance_material symbol="red" target="#red"/>
    </technique_common></bind_material>
  </instance_geometry></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)";
}

TEST(MeshTest, LoadsDaeWithMaterialAndUpAxis) {
  const fs::path dir = TempDir("dae");
  WriteText(dir / "z_up.dae", TriangleDae("Z_UP"));
  WriteText(dir / "y_up.dae", TriangleDae("Y_UP"));
  const std::vector<MeshPiece> z_up = LoadMeshFile(dir / "z_up.dae", dir);
  ASSERT_EQ(z_up.size(), 1u);
  EXPECT_TRUE(z_up[0].has_color);
  EXPECT_TRUE(z_up[0].rgba.isApprox(Eigen::Vector4f(0.8f, 0.1f, 0.2f, 1.0f), 1e-5f));
  ASSERT_EQ(z_up[0].mesh->num_triangles(), 1u);
  // A Z_UP file keeps its coordinates; a Y_UP file's +y becomes +z (as ROS tools read them).
  const Eigen::AlignedBox3f z_box = Bounds(*z_up[0].mesh);
  EXPECT_TRUE(z_box.max().isApprox(Eigen::Vector3f(1, 1, 0), 1e-5f)) << z_box.max().transpose();
  const Eigen::AlignedBox3f y_box = Bounds(*LoadMeshFile(dir / "y_up.dae", dir)[0].mesh);
  EXPECT_TRUE(y_box.max().isApprox(Eigen::Vector3f(1, 0, 1), 1e-5f)) << y_box.max().transpose();
}

TEST(MeshTest, BadFilesThrowInputErrorNamingTheFile) {
  const fs::path dir = TempDir("bad");
  const auto expect_error = [&](const fs::path& file) {
    try {
      LoadMeshFile(file, dir);
      ADD_FAILURE() << "no error for " << file;
    } catch (const InputError& error) {
      const std::string message = error.what();
      EXPECT_NE(message.find(file.string()), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
  };
  expect_error(dir / "missing.obj");
  WriteText(dir / "empty.stl", "");
  expect_error(dir / "empty.stl");
  WriteText(dir / "garbage.dae", "<COLLADA this is not xml");
  expect_error(dir / "garbage.dae");
  WriteText(dir / "nothing.obj", "# no faces\n");
  expect_error(dir / "nothing.obj");
}

// NaN, infinite or absurd vertices in any of the three formats are refused, naming the file.
TEST(MeshTest, NonFiniteAndAbsurdVerticesAreRejectedNamingTheFile) {
  const fs::path dir = TempDir("non_finite");
  const auto message_of = [&](const std::string& name, const std::string& text,
                              const Eigen::Vector3d& scale = Eigen::Vector3d::Ones()) {
    WriteText(dir / name, text);
    try {
      LoadMeshFile(dir / name, dir, scale);
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  const std::string tetra = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\n";
  for (const char* bad : {"nan", "inf", "-inf", "1e300"}) {
    std::string obj = tetra;
    obj.replace(obj.find("v 1 0 0"), 7, std::string("v 1 ") + bad + " 0");
    const std::string message = message_of("bad.obj", obj);
    EXPECT_EQ(message.rfind((dir / "bad.obj").string() + ": mesh 0 vertex ", 0), 0u) << message;
    EXPECT_NE(message.find("(expected finite coordinates within 1000 m)"), std::string::npos)
        << message;
  }
  // Within range before scaling, beyond it after.
  EXPECT_NE(message_of("scaled.obj", tetra, Eigen::Vector3d(1, 1, 1e4)).find("after scaling"),
            std::string::npos);
  EXPECT_EQ(message_of("fine.obj", tetra), "accepted");
  const std::string stl =
      "solid t\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n"
      "  vertex 1 0 0\n  vertex 0 nan 0\n endloop\nendfacet\nendsolid t\n";
  EXPECT_EQ(message_of("bad.stl", stl).rfind((dir / "bad.stl").string() + ": mesh 0 vertex ", 0),
            0u)
      << message_of("bad.stl", stl);
  // assimp's COLLADA reader drops non-finite floats itself; a node transform can still blow
  // the vertices up.
  std::string dae = TriangleDae("Z_UP");
  dae.replace(dae.find("<node id=\"n\">"), 13,
              "<node id=\"n\"><matrix>1e30 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1</matrix>");
  EXPECT_EQ(message_of("bad.dae", dae).rfind((dir / "bad.dae").string() + ": mesh 0 vertex ", 0),
            0u)
      << message_of("bad.dae", dae);
  // Only the three supported formats reach assimp (it would sniff the bytes with every
  // importer it has otherwise).
  EXPECT_EQ(message_of("tetra.ply", tetra),
            (dir / "tetra.ply").string() +
                ": unsupported mesh format '.ply' (expected .obj, .stl or .dae)");
}

// assimp 5.2.5 trusts an <accessor> over the data array it names: a <float_array> without a
// count (the mesh fuzzer's crash: a null dereference) or an accessor reaching past the values
// is refused before assimp reads the file, naming the line.
TEST(MeshTest, ColladaAccessorsOverrunningTheirArraysAreRejected) {
  const fs::path dir = TempDir("collada_arrays");
  const auto message_of = [&](const std::string& text) {
    WriteText(dir / "bad.dae", text);
    try {
      LoadMeshFile(dir / "bad.dae", dir);
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  const std::string prefix = (dir / "bad.dae").string() + ": COLLADA ";
  const std::string good = TriangleDae("Z_UP");
  EXPECT_EQ(message_of(good), "accepted");
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string dae = good;
    dae.replace(dae.find(from), from.size(), to);
    return dae;
  };
  EXPECT_EQ(message_of(with("count=\"9\"", "cstepount=\"9\"")),
            prefix + "<float_array> 'tri-pos-array' (line 10) has no count");
  EXPECT_EQ(message_of(with("count=\"9\"", "count=\"9x\"")),
            prefix + "<float_array> 'tri-pos-array' (line 10) has a count that is not a number");
  EXPECT_EQ(message_of(with("count=\"9\"", "count=\"6\"")),
            prefix +
                "<accessor> (line 11) reads 3 x 3 values from offset 0 of 'tri-pos-array', "
                "which holds 6");
  EXPECT_EQ(message_of(with("stride=\"3\"", "stride=\"3\" offset=\"1\"")),
            prefix +
                "<accessor> (line 11) reads 3 x 3 values from offset 1 of 'tri-pos-array', "
                "which holds 9");
  EXPECT_EQ(message_of(with("count=\"3\" stride", "count=\"-3\" stride")),
            prefix + "<accessor> (line 11) has a count, stride or offset that is not a number");
  // An array holding more values than its accessor reads is fine.
  EXPECT_EQ(
      message_of(with("count=\"9\">0 0 0 1 0 0 0 1 0", "count=\"12\">0 0 0 1 0 0 0 1 0 5 5 5")),
      "accepted");
}

// assimp 5.2.5's COLLADA reader repeats an index it cannot parse until the allocation fails
// (6 GB for "<p>0 a 1 2</p>", found by the mesh fuzzer); such lists and non-text DAE files are
// refused before it reads them.
TEST(MeshTest, ColladaThatAssimpCannotSurviveIsRejected) {
  const fs::path dir = TempDir("collada");
  const auto message_of = [&](const std::string& text) {
    WriteText(dir / "bad.dae", text);
    try {
      LoadMeshFile(dir / "bad.dae", dir);
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  std::string dae = TriangleDae("Z_UP");
  EXPECT_EQ(message_of(dae), "accepted");
  dae.replace(dae.find("<p>0 1 2</p>"), 12, "<p>0 a 1 2</p>");
  const std::string message = message_of(dae);
  EXPECT_EQ(message.rfind((dir / "bad.dae").string() + ": COLLADA index list <p> holds a character "
                                                       "that is not a digit (offset ",
                          0),
            0u)
      << message;
  // Vertical tabs (and form feeds) are std::isspace but not XML white space: assimp asked for
  // 6 GB on "<p>0 1 \v\v2</p>" (the mesh fuzzer, 2026-12-18).
  for (const char* separator : {"\v", "\f"}) {
    std::string spaced = TriangleDae("Z_UP");
    spaced.replace(spaced.find("<p>0 1 2</p>"), 12, std::string("<p>0 1 ") + separator + "2</p>");
    EXPECT_NE(
        message_of(spaced).find("COLLADA index list <p> holds a character that is not a digit"),
        std::string::npos)
        << message_of(spaced);
  }
  std::string tabs = TriangleDae("Z_UP");
  tabs.replace(tabs.find("<p>0 1 2</p>"), 12, "<p>0\t1\r\n2</p>");
  EXPECT_EQ(message_of(tabs), "accepted") << "tab, CR and LF are XML white space";
  EXPECT_NE(message_of("<COLLADA>\xff</COLLADA>").find("not UTF-8 text"), std::string::npos);
  EXPECT_NE(message_of(std::string(200, '<') + "COLLADA").find("bad.dae: "), std::string::npos);
}

TEST(MeshTest, TextureOutsideRootIsRejected) {
  const fs::path root = TempDir("root");
  const fs::path inside = root / "meshes";
  fs::create_directories(inside);
  WriteText(inside / "quad.mtl", "newmtl tex\nKd 1 1 1\nmap_Kd ../../outside.png\n");
  WriteText(inside / "quad.obj",
            "mtllib quad.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nusemtl tex\n"
            "f 1/1 2/2 3/3\n");
  try {
    LoadMeshFile(inside / "quad.obj", root);
    ADD_FAILURE() << "texture escaping the root was accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("escapes"), std::string::npos) << error.what();
  }
  WriteText(inside / "quad.mtl", "newmtl tex\nKd 1 1 1\nmap_Kd tex.png\n");
  const std::vector<MeshPiece> pieces = LoadMeshFile(inside / "quad.obj", root);
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_EQ(pieces[0].texture_file, inside / "tex.png");
}

TEST(MeshTest, LoadTextureFileMissingThrows) {
  EXPECT_THROW(LoadTextureFile("/nonexistent/texture.png"), InputError);
}

}  // namespace
}  // namespace gos
