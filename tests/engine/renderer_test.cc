#include "engine/renderer.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <numbers>
#include <set>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "base/error.h"
#include "engine/mesh.h"
#include "tests/support/golden.h"

namespace gos {
namespace {

constexpr uint32_t kFloorId = 1, kBoxId = 7, kSphereId = 300;
const Eigen::Vector3d kBoxSize(0.30, 0.20, 0.12);
constexpr double kSphereRadius = 0.08;

RenderGeometry Geometry(TriangleMesh mesh, const Eigen::Vector4f& rgba) {
  RenderGeometry geometry;
  geometry.mesh = std::make_shared<TriangleMesh>(std::move(mesh));
  geometry.rgba = rgba;
  return geometry;
}

RenderPart Part(uint32_t id, const std::string& name, RenderGeometry geometry) {
  RenderPart part;
  part.id = id;
  part.name = name;
  part.object = name;
  part.role = "scene";
  part.geometries.push_back(std::move(geometry));
  return part;
}

// A floor (top face at z = 0), a box and a sphere standing on it.
struct Scene {
  std::shared_ptr<RenderModel> model = std::make_shared<RenderModel>();
  RenderPose pose;
  std::vector<Camera> cameras;
};

Scene MakeScene(int size = 160) {
  Scene scene;
  scene.model->parts.push_back(
      Part(kFloorId, "floor", Geometry(MakeBoxMesh({2, 2, 0.02}), {0.6f, 0.6f, 0.55f, 1})));
  scene.model->parts.push_back(
      Part(kBoxId, "box", Geometry(MakeBoxMesh(kBoxSize), {0.8f, 0.2f, 0.2f, 1})));
  scene.model->parts.push_back(Part(
      kSphereId, "sphere", Geometry(MakeSphereMesh(kSphereRadius, 32, 20), {0.2f, 0.4f, 0.8f, 1})));
  Eigen::Isometry3d X_WorldFloor = Eigen::Isometry3d::Identity();
  X_WorldFloor.translation() = Eigen::Vector3d(0, 0, -0.01);
  Eigen::Isometry3d X_WorldBox = Eigen::Isometry3d::Identity();
  X_WorldBox.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_WorldBox.translation() = Eigen::Vector3d(0.05, -0.1, kBoxSize.z() / 2);
  Eigen::Isometry3d X_WorldSphere = Eigen::Isometry3d::Identity();
  X_WorldSphere.translation() = Eigen::Vector3d(-0.2, 0.25, kSphereRadius);
  scene.pose.X_WorldPart = {X_WorldFloor, X_WorldBox, X_WorldSphere};
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  scene.cameras = {
      MakeLookAtCamera("front", {1.0, 0.1, 0.7}, {0, 0, 0.05}, up, 60, size, size),
      MakeLookAtCamera("left", {0.1, 1.0, 0.8}, {0, 0, 0.05}, up, 55, size, size),
      MakeLookAtCamera("overhead", {0.0, 0.0, 1.3}, {0, 0, 0}, Eigen::Vector3d::UnitX(), 50, size,
                       size * 3 / 4),
  };
  return scene;
}

std::unique_ptr<Renderer> MakeRenderer(std::shared_ptr<const RenderModel> model) {
  return Renderer::Create(std::move(model));
}

// Signed distance from a point in the box frame to the surface of a box of `size`.
double BoxSurfaceDistance(const Eigen::Vector3d& p_Box, const Eigen::Vector3d& size) {
  const Eigen::Vector3d d = p_Box.cwiseAbs() - 0.5 * size;
  return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
}

Eigen::Vector2d Project(const Camera& camera, const Eigen::Vector3d& p_World) {
  const Eigen::Vector3d p_Camera = camera.X_WorldCamera.inverse() * p_World;
  return {camera.fx * p_Camera.x() / p_Camera.z() + camera.cx,
          camera.fy * p_Camera.y() / p_Camera.z() + camera.cy};
}

TEST(RendererTest, ReportsGlAndSizes) {
  Scene scene = MakeScene();
  auto renderer = MakeRenderer(scene.model);
  EXPECT_FALSE(renderer->gl_renderer().empty());
  EXPECT_FALSE(renderer->gl_version().empty());
  EXPECT_EQ(renderer->num_triangles(), scene.model->num_triangles());
  std::vector<RgbdFrame> frames;
  renderer->Render(scene.pose, scene.cameras, &frames);
  ASSERT_EQ(frames.size(), scene.cameras.size());
  for (size_t c = 0; c < frames.size(); ++c) {
    EXPECT_EQ(frames[c].width, scene.cameras[c].width);
    EXPECT_EQ(frames[c].height, scene.cameras[c].height);
    const size_t pixels = size_t(frames[c].width) * frames[c].height;
    EXPECT_EQ(frames[c].rgb.size(), pixels * 3);
    EXPECT_EQ(frames[c].depth_m.size(), pixels);
    EXPECT_EQ(frames[c].part_id.size(), pixels);
  }
}

// (1) Every box pixel back-projects onto the box surface to 1 mm; likewise floor and sphere
// (the sphere to its facet error); background is depth 0, id 0, dark gray.
TEST(RendererTest, DepthBackProjectsOntoSurfaces) {
  Scene scene = MakeScene();
  auto renderer = MakeRenderer(scene.model);
  std::vector<RgbdFrame> frames;
  renderer->Render(scene.pose, scene.cameras, &frames);
  const Eigen::Isometry3d X_BoxWorld = scene.pose.X_WorldPart[1].inverse();
  const Eigen::Isometry3d X_FloorWorld = scene.pose.X_WorldPart[0].inverse();
  const Eigen::Vector3d p_WorldSphere = scene.pose.X_WorldPart[2].translation();
  // Chord error of a 32x20 UV sphere, plus 1 mm.
  const double sphere_tolerance = kSphereRadius * (1 - std::cos(std::numbers::pi / 20)) + 1e-3;
  for (size_t c = 0; c < frames.size(); ++c) {
    const RgbdFrame& frame = frames[c];
    int box_pixels = 0, sphere_pixels = 0;
    double worst_box = 0;
    for (int v = 0; v < frame.height; ++v) {
      for (int u = 0; u < frame.width; ++u) {
        const size_t i = size_t(v) * frame.width + u;
        const uint32_t id = frame.part_id[i];
        const float depth = frame.depth_m[i];
        if (id == 0) {
          EXPECT_EQ(depth, 0.0f);
          EXPECT_EQ(frame.rgb[3 * i], Renderer::kBackgroundGray);
          continue;
        }
        ASSERT_GT(depth, 0.0f) << "hit without depth at " << u << "," << v;
        const Eigen::Vector3d p_World = BackProjectPixel(scene.cameras[c], u + 0.5, v + 0.5, depth);
        if (id == kBoxId) {
          ++box_pixels;
          const double distance = std::abs(BoxSurfaceDistance(X_BoxWorld * p_World, kBoxSize));
          worst_box = std::max(worst_box, distance);
        } else if (id == kFloorId) {
          EXPECT_LT(std::abs(BoxSurfaceDistance(X_FloorWorld * p_World, {2, 2, 0.02})), 1e-3);
        } else if (id == kSphereId) {
          ++sphere_pixels;
          EXPECT_LT(std::abs((p_World - p_WorldSphere).norm() - kSphereRadius), sphere_tolerance);
        } else {
          ADD_FAILURE() << "unknown id " << id;
        }
      }
    }
    EXPECT_GT(box_pixels, 200) << scene.cameras[c].name;
    EXPECT_GT(sphere_pixels, 100) << scene.cameras[c].name;
    EXPECT_LT(worst_box, 1e-3) << scene.cameras[c].name;
  }
}

// (2) A point seen by two cameras back-projects to the same world point.
TEST(RendererTest, TwoCamerasAgreeOnAWorldPoint) {
  Scene scene = MakeScene();
  auto renderer = MakeRenderer(scene.model);
  std::vector<RgbdFrame> frames;
  renderer->Render(scene.pose, scene.cameras, &frames);
  const Camera& a = scene.cameras[0];
  const Camera& b = scene.cameras[1];
  int checked = 0;
  // Points on the box's top face (z = 0.12), away from its edges.
  for (double x : {-0.08, 0.0, 0.08}) {
    for (double y : {-0.05, 0.0, 0.05}) {
      const Eigen::Vector3d p_World =
          scene.pose.X_WorldPart[1] * Eigen::Vector3d(x, y, kBoxSize.z() / 2);
      const Eigen::Vector2d uv_a = Project(a, p_World);
      const int ua = int(std::floor(uv_a.x())), va = int(std::floor(uv_a.y()));
      const size_t ia = size_t(va) * a.width + ua;
      ASSERT_EQ(frames[0].part_id[ia], kBoxId);
      const Eigen::Vector3d p_a = BackProjectPixel(a, ua + 0.5, va + 0.5, frames[0].depth_m[ia]);
      // Into camera b: interpolate 1/z bilinearly between pixel centres (exact on a plane).
      const Eigen::Vector2d uv_b = Project(b, p_a) - Eigen::Vector2d(0.5, 0.5);
      const int u0 = int(std::floor(uv_b.x())), v0 = int(std::floor(uv_b.y()));
      const double fu = uv_b.x() - u0, fv = uv_b.y() - v0;
      double inverse_depth = 0;
      bool all_box = true;
      for (int dv = 0; dv < 2; ++dv) {
        for (int du = 0; du < 2; ++du) {
          const size_t ib = size_t(v0 + dv) * b.width + (u0 + du);
          all_box = all_box && frames[1].part_id[ib] == kBoxId;
          inverse_depth += (du ? fu : 1 - fu) * (dv ? fv : 1 - fv) / frames[1].depth_m[ib];
        }
      }
      ASSERT_TRUE(all_box);
      const Eigen::Vector3d p_b =
          BackProjectPixel(b, uv_b.x() + 0.5, uv_b.y() + 0.5, 1.0 / inverse_depth);
      EXPECT_LT((p_a - p_b).norm(), 2e-3) << p_a.transpose() << " vs " << p_b.transpose();
      EXPECT_LT((p_a - p_World).norm(), 2e-2);  // within a pixel's footprint on the face
      ++checked;
    }
  }
  EXPECT_EQ(checked, 9);
}

// (3) Each part's id appears where the part's centre projects, and ids appear nowhere else
// than on their part (checked by back-projection in DepthBackProjectsOntoSurfaces).
TEST(RendererTest, PartIdsWherePartsAre) {
  Scene scene = MakeScene();
  auto renderer = MakeRenderer(scene.model);
  std::vector<RgbdFrame> frames;
  renderer->Render(scene.pose, scene.cameras, &frames);
  for (size_t c = 0; c < frames.size(); ++c) {
    std::set<uint32_t> seen(frames[c].part_id.begin(), frames[c].part_id.end());
    EXPECT_TRUE(seen.count(kBoxId) && seen.count(kSphereId) && seen.count(kFloorId));
    for (uint32_t id : seen) {
      EXPECT_TRUE(id == 0 || id == kFloorId || id == kBoxId || id == kSphereId) << id;
    }
    for (size_t p = 1; p < 3; ++p) {
      const Eigen::Vector2d uv = Project(scene.cameras[c], scene.pose.X_WorldPart[p].translation());
      const int u = int(std::floor(uv.x())), v = int(std::floor(uv.y()));
      ASSERT_TRUE(u >= 0 && v >= 0 && u < frames[c].width && v < frames[c].height);
      EXPECT_EQ(frames[c].part_id[size_t(v) * frames[c].width + u], scene.model->parts[p].id)
          << scene.cameras[c].name << " part " << scene.model->parts[p].name;
    }
  }
}

// Row 0 is the top row, and pixel (u, v) covers [u, u+1) x [v, v+1): a wall facing the camera
// whose edges project to u = 40.25 and v = 30.25 covers exactly columns < 40 and rows < 30.
TEST(RendererTest, PixelCentresAndImageOrientation) {
  auto model = std::make_shared<RenderModel>();
  model->parts.push_back(Part(5, "wall", Geometry(MakeBoxMesh({4, 4, 0.01}), {1, 1, 1, 1})));
  Camera camera;
  camera.width = 64;
  camera.height = 48;
  camera.fx = camera.fy = 50;
  camera.cx = 32;
  camera.cy = 24;
  const double distance = 2.0;  // to the wall's front face
  // The wall's lower-right corner (camera x right, y down) sits at u = 40.25, v = 30.25.
  const double x_edge = (40.25 - camera.cx) / camera.fx * distance;
  const double y_edge = (30.25 - camera.cy) / camera.fy * distance;
  RenderPose pose;
  Eigen::Isometry3d X_WorldWall = Eigen::Isometry3d::Identity();
  X_WorldWall.translation() = Eigen::Vector3d(x_edge - 2, y_edge - 2, distance + 0.005);
  pose.X_WorldPart = {X_WorldWall};  // camera at the world origin looking along +z
  auto renderer = MakeRenderer(model);
  std::vector<RgbdFrame> frames;
  renderer->Render(pose, {camera}, &frames);
  const RgbdFrame& frame = frames[0];
  for (int v = 0; v < frame.height; ++v) {
    for (int u = 0; u < frame.width; ++u) {
      const size_t i = size_t(v) * frame.width + u;
      const bool inside = u < 40 && v < 30;
      ASSERT_EQ(frame.part_id[i], inside ? 5u : 0u) << "pixel " << u << "," << v;
      if (inside) {
        ASSERT_NEAR(frame.depth_m[i], distance, 1e-5);
      }
    }
  }
}

// (4) Same inputs, same bytes: twice in a row, after another pose, and in a fresh renderer.
TEST(RendererTest, Deterministic) {
  Scene scene = MakeScene();
  auto renderer = MakeRenderer(scene.model);
  std::vector<RgbdFrame> first, second, third, fresh;
  renderer->Render(scene.pose, scene.cameras, &first);
  renderer->Render(scene.pose, scene.cameras, &second);
  RenderPose moved = scene.pose;
  moved.X_WorldPart[1].translation().x() += 0.1;
  renderer->Render(moved, scene.cameras, &third);
  renderer->Render(scene.pose, scene.cameras, &third);
  MakeRenderer(scene.model)->Render(scene.pose, scene.cameras, &fresh);
  for (const std::vector<RgbdFrame>* other : {&second, &third, &fresh}) {
    for (size_t c = 0; c < first.size(); ++c) {
      EXPECT_TRUE(first[c].rgb == (*other)[c].rgb);
      EXPECT_TRUE(first[c].part_id == (*other)[c].part_id);
      EXPECT_EQ(std::memcmp(first[c].depth_m.data(), (*other)[c].depth_m.data(),
                            first[c].depth_m.size() * sizeof(float)),
                0);
    }
  }
}

// Cameras that do not fit one atlas page go to the next: `gos render --size 3000` stacked six
// 3000 px tiles into an 18000 px atlas, beyond llvmpipe's 16384 px renderbuffers ("atlas
// framebuffer incomplete"). Here three 2100 px cameras take two pages; each frame matches the
// camera rendered alone.
TEST(RendererTest, CamerasBeyondOnePageRenderAsAlone) {
  Scene scene = MakeScene(2100);
  auto renderer = MakeRenderer(scene.model);
  std::vector<RgbdFrame> together;
  renderer->Render(scene.pose, scene.cameras, &together);
  ASSERT_EQ(together.size(), 3u);
  for (size_t c = 0; c < scene.cameras.size(); ++c) {
    std::vector<RgbdFrame> alone;
    renderer->Render(scene.pose, {scene.cameras[c]}, &alone);
    ASSERT_EQ(alone.size(), 1u);
    EXPECT_EQ(together[c].width, scene.cameras[c].width);
    EXPECT_EQ(together[c].height, scene.cameras[c].height);
    // Equal up to the rounding of window coordinates far from the page's origin (a tile's
    // offset moves llvmpipe's fixed-point vertex positions by a fraction of a subpixel): the
    // same parts everywhere, colour within one level at a few samples, depth within 0.1 mm.
    EXPECT_TRUE(together[c].part_id == alone[0].part_id) << scene.cameras[c].name;
    int rgb_differ = 0, rgb_max = 0;
    for (size_t i = 0; i < alone[0].rgb.size(); ++i) {
      const int d = std::abs(int(together[c].rgb[i]) - int(alone[0].rgb[i]));
      rgb_differ += d > 0;
      rgb_max = std::max(rgb_max, d);
    }
    EXPECT_LE(rgb_max, 1) << scene.cameras[c].name;
    EXPECT_LE(rgb_differ, static_cast<int>(alone[0].rgb.size() / 10000)) << scene.cameras[c].name;
    float depth_max = 0;
    for (size_t i = 0; i < alone[0].depth_m.size(); ++i) {
      depth_max = std::max(depth_max, std::abs(together[c].depth_m[i] - alone[0].depth_m[i]));
    }
    EXPECT_LE(depth_max, 1e-4f) << scene.cameras[c].name;
    // Something was drawn (not only the clear colour).
    EXPECT_GT(std::count(alone[0].part_id.begin(), alone[0].part_id.end(), kBoxId), 1000);
  }
}

// A camera larger than a page is refused up front with the limit, not a GL status code.
TEST(RendererTest, CameraBeyondTheLimitIsRefusedWithTheLimit) {
  Scene scene = MakeScene();
  auto renderer = MakeRenderer(scene.model);
  std::vector<Camera> cameras = {scene.cameras[0]};
  cameras[0].width = 5000;
  std::vector<RgbdFrame> frames;
  try {
    renderer->Render(scene.pose, cameras, &frames);
    FAIL() << "no error";
  } catch (const RenderSystemError& error) {
    const std::string message = error.what();
    EXPECT_EQ(message.rfind("Renderer: camera 'front' is 5000x160 px; cameras of 1x1 to "
                            "4096x4096 px are supported (GL limit ",
                            0),
              0u)
        << message;
  }
  // The renderer still works afterwards.
  renderer->Render(scene.pose, scene.cameras, &frames);
  EXPECT_EQ(frames.size(), scene.cameras.size());
}

// Steady state does not reallocate the caller's frames.
TEST(RendererTest, ReusesFrameStorage) {
  Scene scene = MakeScene();
  auto renderer = MakeRenderer(scene.model);
  std::vector<RgbdFrame> frames;
  renderer->Render(scene.pose, scene.cameras, &frames);
  const uint8_t* rgb = frames[0].rgb.data();
  const float* depth = frames[1].depth_m.data();
  renderer->Render(scene.pose, scene.cameras, &frames);
  EXPECT_EQ(frames[0].rgb.data(), rgb);
  EXPECT_EQ(frames[1].depth_m.data(), depth);
  // Changing camera sizes recreates the atlas and still renders correctly.
  std::vector<Camera> bigger = scene.cameras;
  for (Camera& camera : bigger)
    camera = MakeLookAtCamera(camera.name, camera.X_WorldCamera.translation(), {0, 0, 0.05},
                              Eigen::Vector3d::UnitZ(), 60, 200, 100);
  renderer->Render(scene.pose, bigger, &frames);
  EXPECT_EQ(frames[2].width, 200);
  EXPECT_EQ(frames[2].height, 100);
  EXPECT_GT(std::count(frames[2].part_id.begin(), frames[2].part_id.end(), kBoxId), 50);
}

// Neighbouring parts of one material differ in colour (the per-part tint), so they stay
// distinguishable; and lit faces of one part differ from each other.
TEST(RendererTest, SameMaterialPartsAreDistinguishable) {
  auto model = std::make_shared<RenderModel>();
  for (uint32_t id : {11u, 12u}) {
    model->parts.push_back(Part(id, "cube" + std::to_string(id),
                                Geometry(MakeBoxMesh({0.2, 0.2, 0.2}), {0.5f, 0.5f, 0.5f, 1})));
  }
  RenderPose pose;
  pose.X_WorldPart.assign(2, Eigen::Isometry3d::Identity());
  pose.X_WorldPart[0].translation() = Eigen::Vector3d(0, -0.1, 0.1);
  pose.X_WorldPart[1].translation() = Eigen::Vector3d(0, 0.1, 0.1);
  const Camera camera =
      MakeLookAtCamera("c", {1.0, 0.0, 0.4}, {0, 0, 0.1}, Eigen::Vector3d::UnitZ(), 50, 96, 96);
  auto renderer = MakeRenderer(model);
  std::vector<RgbdFrame> frames;
  renderer->Render(pose, {camera}, &frames);
  const RgbdFrame& frame = frames[0];
  // Mean colour of the front (+x) faces of both cubes.
  Eigen::Vector3d mean[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  int count[2] = {0, 0};
  for (size_t i = 0; i < frame.part_id.size(); ++i) {
    const int k = frame.part_id[i] == 11 ? 0 : frame.part_id[i] == 12 ? 1 : -1;
    if (k < 0) continue;
    const int v = int(i) / frame.width;
    if (v < frame.height / 2) continue;  // below the centre row: front faces only
    mean[k] += Eigen::Vector3d(frame.rgb[3 * i], frame.rgb[3 * i + 1], frame.rgb[3 * i + 2]);
    ++count[k];
  }
  ASSERT_GT(count[0], 50);
  ASSERT_GT(count[1], 50);
  mean[0] /= count[0];
  mean[1] /= count[1];
  EXPECT_GT((mean[0] - mean[1]).cwiseAbs().maxCoeff(), 3.0)
      << mean[0].transpose() << " vs " << mean[1].transpose();
  EXPECT_LT((mean[0] - mean[1]).cwiseAbs().maxCoeff(), 40.0) << "tint must stay small";
}

// Textured geometry samples its texture; open meshes (not closed, so never culled) are seen
// from both sides.
TEST(RendererTest, TexturesAndOpenMeshes) {
  auto model = std::make_shared<RenderModel>();
  RenderGeometry textured = Geometry(MakeBoxMesh({0.3, 0.3, 0.3}), {1, 1, 1, 1});
  auto texture = std::make_shared<Texture>();
  texture->width = texture->height = 2;
  texture->rgba.assign(2 * 2 * 4, 0);
  for (int p = 0; p < 4; ++p) texture->rgba[4 * p + 1] = texture->rgba[4 * p + 3] = 255;  // green
  textured.texture = texture;
  model->parts.push_back(Part(3, "textured", textured));
  TriangleMesh quad;  // one-sided quad in the z = 0 plane, facing +z
  quad.positions = {{-0.2f, -0.2f, 0}, {0.2f, -0.2f, 0}, {0.2f, 0.2f, 0}, {-0.2f, 0.2f, 0}};
  quad.normals.assign(4, Eigen::Vector3f(0, 0, 1));
  quad.indices = {0, 1, 2, 0, 2, 3};
  model->parts.push_back(Part(4, "quad", Geometry(quad, {0.9f, 0.9f, 0.9f, 1})));
  RenderPose pose;
  pose.X_WorldPart.assign(2, Eigen::Isometry3d::Identity());
  pose.X_WorldPart[0].translation() = Eigen::Vector3d(0, 0.4, 0);
  pose.X_WorldPart[1].translation() = Eigen::Vector3d(0, -0.4, 0);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitX();
  const std::vector<Camera> cameras = {
      MakeLookAtCamera("above", {0, 0, 1.5}, {0, 0, 0}, up, 60, 64, 64),
      MakeLookAtCamera("below", {0, 0, -1.5}, {0, 0, 0}, up, 60, 64, 64)};
  auto renderer = MakeRenderer(model);
  std::vector<RgbdFrame> frames;
  renderer->Render(pose, cameras, &frames);
  for (const RgbdFrame& frame : frames) {
    int green = 0, quad_pixels = 0;
    for (size_t i = 0; i < frame.part_id.size(); ++i) {
      if (frame.part_id[i] == 3) {
        EXPECT_GT(frame.rgb[3 * i + 1], 40);
        EXPECT_EQ(frame.rgb[3 * i], 0);
        ++green;
      }
      if (frame.part_id[i] == 4) {
        ++quad_pixels;
        EXPECT_NEAR(frame.depth_m[i], 1.5, 1e-4);
      }
    }
    EXPECT_GT(green, 100);
    EXPECT_GT(quad_pixels, 100);
  }
}

// A golden of the test scene guards the look (lighting, tint, orientation) end to end.
TEST(RendererTest, SceneGolden) {
  Scene scene = MakeScene(96);
  auto renderer = MakeRenderer(scene.model);
  std::vector<RgbdFrame> frames;
  renderer->Render(scene.pose, scene.cameras, &frames);
  // llvmpipe is exact run to run; a little slack for other Mesa versions.
  testing::ExpectImageMatchesGolden("renderer_scene_front_rgb", MakeRgbPngImage(frames[0]),
                                    {8, 0.01});
  testing::ExpectImageMatchesGolden("renderer_scene_front_depth", MakeDepthPngImage(frames[0]),
                                    {2, 0.01});
  testing::ExpectImageMatchesGolden("renderer_scene_front_seg", MakePartIdPngImage(frames[0]),
                                    {0, 0.005});
}

// (8) Without any EGL vendor the renderer reports one line and does not crash. glvnd reads
// __EGL_VENDOR_LIBRARY_FILENAMES at the first EGL call, so the check runs in a child process:
// tests/engine/egl_probe_main.cc, started with the variable set.
TEST(RendererNoEglTest, OneLineRenderSystemError) {
  const std::string command =
      std::string("__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent.json '") + GOS_EGL_PROBE + "' 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  char buffer[512];
  while (std::fgets(buffer, sizeof(buffer), pipe)) output += buffer;
  const int status = ::pclose(pipe);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "child crashed:\n" << output;
  const std::string prefix = "RenderSystemError: ";
  const size_t at = output.find(prefix);
  ASSERT_NE(at, std::string::npos) << output;
  const std::string line =
      output.substr(at + prefix.size(), output.find('\n', at) - at - prefix.size());
  EXPECT_EQ(line.rfind("EGL: no display could be initialised", 0), 0u) << line;
  EXPECT_NE(line.find("libegl-mesa0"), std::string::npos) << line;
}

}  // namespace
}  // namespace gos
