// The studio's 3D panel, without GL: an orbit camera over the workspace and the points a
// trace's depth images back-project to. A trace holds no physics scene, so this is what the
// panel can honestly show: the fixed cameras (their poses are the rig's, scenes/camera_rig.h),
// what they saw, and the predicted target.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "engine/render_model.h"
#include "policy/trace.h"

namespace gos {

// Looks at target_W from yaw (about world z, from +x) and pitch (above the xy plane).
struct OrbitCamera {
  Eigen::Vector3d target_W{0.2, 0.0, 0.95};
  double yaw_deg = -150;
  double pitch_deg = 30;
  double distance_m = 3.0;
  double fov_y_deg = 40;
};

// World point -> panel pixel (x right, y down, origin at the panel's top-left) for a panel of
// width x height px; depth_m is along the orbit camera's view axis. False when the point is
// behind the near plane (0.05 m).
bool ProjectOrbit(const OrbitCamera& orbit, const Eigen::Vector3d& p_W, double width_px,
                  double height_px, Eigen::Vector2d* pixel, double* depth_m);

// The rig camera that took `view` (by name, at the view's size), or nullopt for the wrist (the
// hand pose is not in a trace), a camera the rig does not have, or a non-square view.
std::optional<Camera> RigCameraForView(const TraceView& view);

struct ScenePoint {
  Eigen::Vector3d p_W;
  int u = 0, v = 0;  // the view pixel it came from
};
// The view's depth image back-projected through `camera`, every `stride`-th pixel in u and v,
// pixels without a hit (0 mm) skipped. Empty when the view has no depth image. Throws
// InputError naming the view when the depth PNG does not decode.
std::vector<ScenePoint> BackProjectViewDepth(const TraceView& view, const Camera& camera,
                                             int stride);

}  // namespace gos
