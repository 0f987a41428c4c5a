// The plain scene description between the simulator and anything that draws it (the GL
// renderer, and later the studio). RenderModel is fixed for an episode; RenderPose changes
// every frame. No GL or Bullet types here.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/mesh.h"

namespace gos {

struct RenderGeometry {
  std::shared_ptr<const TriangleMesh> mesh;
  // Pose of the mesh frame in the part frame; the mesh is scaled by `scale` first.
  Eigen::Isometry3d X_PartMesh = Eigen::Isometry3d::Identity();
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  Eigen::Vector4f rgba{0.7f, 0.7f, 0.7f, 1.0f};  // linear-ish sRGB in [0, 1]
  std::shared_ptr<const Texture> texture;        // multiplies rgba when present
};

// One segmentable piece of the scene: a robot link, a finger, the table, an object part.
struct RenderPart {
  uint32_t id = 0;     // >= 1; 0 means "nothing" in segmentation images; < 65536
  std::string name;    // e.g. "panda/link3", "table/top", "lidbox/lid"
  std::string object;  // e.g. "panda", "table", "lidbox"
  std::string role;    // goal | constraint | distractor | robot | scene
  std::vector<RenderGeometry> geometries;
};

struct RenderModel {
  std::vector<RenderPart> parts;

  size_t num_triangles() const;
};

// Per-frame poses: X_WorldPart[i] is the pose of parts[i]'s frame in the world.
struct RenderPose {
  std::vector<Eigen::Isometry3d> X_WorldPart;
};

// A pinhole camera. Camera axes follow OpenCV: x right, y down, z forward; metres.
struct Camera {
  std::string name;
  int width = 192;
  int height = 192;
  double fx = 0, fy = 0, cx = 0, cy = 0;  // pixels
  double near_m = 0.01, far_m = 10.0;
  Eigen::Isometry3d X_WorldCamera = Eigen::Isometry3d::Identity();

  Eigen::Matrix3d K() const;
};

// Builds a camera at `eye_W` looking at `target_W`, with image-up close to `up_W`, and a
// symmetric horizontal field of view `fov_x_deg` (square pixels).
Camera MakeLookAtCamera(const std::string& name, const Eigen::Vector3d& eye_W,
                        const Eigen::Vector3d& target_W, const Eigen::Vector3d& up_W,
                        double fov_x_deg, int width, int height);

// One camera's images; row 0 is the top row of the image.
struct RgbdFrame {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;       // [height * width * 3]
  std::vector<float> depth_m;     // [height * width], z along the optical axis; 0 = no hit
  std::vector<uint32_t> part_id;  // [height * width], RenderPart::id; 0 = none
};

// World point seen at pixel (u, v) (pixel centres at integer + 0.5) with z-depth `depth_m`.
Eigen::Vector3d BackProjectPixel(const Camera& camera, double u, double v, double depth_m);

// All valid pixels of a frame as world points [n], skipping depth 0.
std::vector<Eigen::Vector3d> BackProjectFrame(const Camera& camera, const RgbdFrame& frame);

}  // namespace gos
