// Orbit projection and depth back-projection for the studio's 3D panel.
#include "studio/studio_scene.h"

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "base/error.h"
#include "engine/image_io.h"
#include "scenes/camera_rig.h"

namespace gos {

bool ProjectOrbit(const OrbitCamera& orbit, const Eigen::Vector3d& p_W, double width_px,
                  double height_px, Eigen::Vector2d* pixel, double* depth_m) {
  constexpr double kDegToRad = std::numbers::pi / 180.0;
  const double yaw = orbit.yaw_deg * kDegToRad, pitch = orbit.pitch_deg * kDegToRad;
  const Eigen::Vector3d eye_W =
      orbit.target_W + orbit.distance_m * Eigen::Vector3d(std::cos(pitch) * std::cos(yaw),
                                                          std::cos(pitch) * std::sin(yaw),
                                                          std::sin(pitch));
  const Eigen::Vector3d forward = (orbit.target_W - eye_W).normalized();
  // |pitch| < 90 deg keeps forward off the z axis, so right is well defined.
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d up = right.cross(forward);
  const Eigen::Vector3d d = p_W - eye_W;
  const double z = d.dot(forward);
  if (z < 0.05) return false;
  const double focal_px = 0.5 * height_px / std::tan(0.5 * orbit.fov_y_deg * kDegToRad);
  *pixel = Eigen::Vector2d(0.5 * width_px + focal_px * d.dot(right) / z,
                           0.5 * height_px - focal_px * d.dot(up) / z);
  *depth_m = z;
  return true;
}

std::optional<Camera> RigCameraForView(const TraceView& view) {
  if (view.camera == "wrist" || view.width != view.height || view.width <= 0) return std::nullopt;
  for (const Camera& camera : MakeCameraRig(view.width, Eigen::Isometry3d::Identity())) {
    if (camera.name == view.camera) return camera;
  }
  return std::nullopt;
}

std::vector<ScenePoint> BackProjectViewDepth(const TraceView& view, const Camera& camera,
                                             int stride) {
  GOS_CHECK(stride >= 1);
  std::vector<ScenePoint> points;
  if (view.depth_png.empty()) return points;
  const PngImage depth = DecodePngBytes(view.depth_png, "view '" + view.camera + "' depth");
  if (depth.channels != 1 || depth.width != view.width || depth.height != view.height) {
    throw InputError("view '" + view.camera + "' depth: not a " + std::to_string(view.width) + "x" +
                     std::to_string(view.height) + " gray image");
  }
  for (int v = stride / 2; v < depth.height; v += stride) {
    for (int u = stride / 2; u < depth.width; u += stride) {
      const uint16_t depth_mm = depth.at(u, v, 0);
      if (depth_mm == 0) continue;
      points.push_back({BackProjectPixel(camera, u + 0.5, v + 0.5, depth_mm * 1e-3), u, v});
    }
  }
  return points;
}

}  // namespace gos
