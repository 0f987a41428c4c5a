// Camera maths and back-projection for the plain scene description.
#include "engine/render_model.h"

#include <cmath>
#include <numbers>

#include "base/error.h"

namespace gos {

size_t RenderModel::num_triangles() const {
  size_t total = 0;
  for (const RenderPart& part : parts) {
    for (const RenderGeometry& geometry : part.geometries) {
      if (geometry.mesh) total += geometry.mesh->num_triangles();
    }
  }
  return total;
}

Eigen::Matrix3d Camera::K() const {
  Eigen::Matrix3d k;
  k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return k;
}

Camera MakeLookAtCamera(const std::string& name, const Eigen::Vector3d& eye_W,
                        const Eigen::Vector3d& target_W, const Eigen::Vector3d& up_W,
                        double fov_x_deg, int width, int height) {
  GOS_CHECK(width > 0 && height > 0 && fov_x_deg > 0 && fov_x_deg < 180);
  const Eigen::Vector3d z_W = (target_W - eye_W).normalized();  // forward
  // Image y points down, so x = forward x up (right-handed x right, y down, z forward).
  Eigen::Vector3d x_W = z_W.cross(up_W);
  if (x_W.norm() < 1e-9) {
    // Looking along up: pick any perpendicular so the camera is still well defined.
    x_W = z_W.cross(std::abs(z_W.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY());
  }
  x_W.normalize();
  const Eigen::Vector3d y_W = z_W.cross(x_W);

  Camera camera;
  camera.name = name;
  camera.width = width;
  camera.height = height;
  const double half_fov = 0.5 * fov_x_deg * std::numbers::pi / 180.0;
  camera.fx = 0.5 * width / std::tan(half_fov);
  camera.fy = camera.fx;
  camera.cx = 0.5 * width;
  camera.cy = 0.5 * height;
  Eigen::Matrix3d R_WorldCamera;
  R_WorldCamera.col(0) = x_W;
  R_WorldCamera.col(1) = y_W;
  R_WorldCamera.col(2) = z_W;
  camera.X_WorldCamera.linear() = R_WorldCamera;
  camera.X_WorldCamera.translation() = eye_W;
  return camera;
}

Eigen::Vector3d BackProjectPixel(const Camera& camera, double u, double v, double depth_m) {
  const Eigen::Vector3d p_CameraPoint((u - camera.cx) / camera.fx * depth_m,
                                      (v - camera.cy) / camera.fy * depth_m, depth_m);
  return camera.X_WorldCamera * p_CameraPoint;
}

std::vector<Eigen::Vector3d> BackProjectFrame(const Camera& camera, const RgbdFrame& frame) {
  std::vector<Eigen::Vector3d> points;
  for (int v = 0; v < frame.height; ++v) {
    for (int u = 0; u < frame.width; ++u) {
      const float depth = frame.depth_m[static_cast<size_t>(v) * frame.width + u];
      if (depth > 0) points.push_back(BackProjectPixel(camera, u + 0.5, v + 0.5, depth));
    }
  }
  return points;
}

}  // namespace gos
