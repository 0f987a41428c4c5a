#include "scenes/dataset_validation.h"

#include <cmath>
#include <set>
#include <sstream>

#include "base/error.h"
#include "scenes/task.h"

namespace gos {
namespace {

std::string Shown(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// "keyframe 3 tcp_quaternion_xyzw", "observation 'obs_0002' label tcp_position", ...
void CheckQuaternion(const Eigen::Quaterniond& q, const std::string& source,
                     const std::string& field) {
  const double norm = q.coeffs().norm();
  if (!(std::abs(norm - 1.0) <= 0.01)) {
    throw InputError(source + ": " + field + " is not a rotation (norm " + Shown(norm) +
                     ", expected 1)");
  }
}

void CheckPosition(const Eigen::Vector3d& p, const std::string& source, const std::string& field) {
  if (!p.allFinite() || p.cwiseAbs().maxCoeff() > kDemoMaxPositionM) {
    throw InputError(source + ": " + field + " (" + Shown(p.x()) + ", " + Shown(p.y()) + ", " +
                     Shown(p.z()) + ") is beyond " + Shown(kDemoMaxPositionM) + " m");
  }
}

}  // namespace

void ValidateDemoEpisode(const DemoEpisode& episode, const std::string& source) {
  try {
    FindTask(episode.task);
  } catch (const InputError& error) {
    throw InputError(source + ": task: " + error.what());
  }
  if (episode.camera_size_px < kDemoMinCameraSizePx ||
      episode.camera_size_px > kDemoMaxCameraSizePx) {
    throw InputError(source + ": camera_size_px " + std::to_string(episode.camera_size_px) +
                     " is outside " + std::to_string(kDemoMinCameraSizePx) + ".." +
                     std::to_string(kDemoMaxCameraSizePx));
  }
  for (const auto& [name, value] : {std::pair<const char*, int>{"every", episode.every},
                                    {"steps", episode.steps},
                                    {"expert_actions", episode.expert_actions}}) {
    if (value < 0) {
      throw InputError(source + ": " + name + " is negative (" + std::to_string(value) + ")");
    }
  }

  if (episode.success && episode.keyframes.empty()) {
    throw InputError(source + ": a successful episode without keyframes");
  }

  // Observations: distinct folders, the start first, steps never going back.
  std::set<std::string> dirs;
  for (size_t i = 0; i < episode.observations.size(); ++i) {
    const DemoObservationRef& o = episode.observations[i];
    const std::string where = "observation '" + o.dir + "'";
    if (!dirs.insert(o.dir).second) throw InputError(source + ": " + where + " is listed twice");
    if (i == 0 && o.step != 0) {
      throw InputError(source + ": " + where + " is the first but at step " +
                       std::to_string(o.step) + ", not 0");
    }
    if (i > 0 && o.step < episode.observations[i - 1].step) {
      throw InputError(source + ": " + where + " at step " + std::to_string(o.step) +
                       " comes after step " + std::to_string(episode.observations[i - 1].step));
    }
    if (o.keyframe < -1 || o.keyframe >= static_cast<int>(episode.keyframes.size()) ||
        (o.keyframe >= 0 && episode.keyframes[o.keyframe].observation != static_cast<int>(i))) {
      throw InputError(source + ": " + where + " names keyframe " + std::to_string(o.keyframe) +
                       ", which is not rendered there");
    }
    if (o.label) {
      CheckPosition(o.label->tcp_position, source, where + " label tcp_position");
      CheckQuaternion(o.label->tcp_quaternion, source, where + " label tcp_quaternion_xyzw");
    }
  }

  // Keyframes: in order (a list repeated twice goes back), plausible poses and joints.
  for (size_t k = 0; k < episode.keyframes.size(); ++k) {
    const DemoKeyframe& keyframe = episode.keyframes[k];
    const std::string where = "keyframe " + std::to_string(k);
    if (k > 0) {
      const DemoKeyframe& previous = episode.keyframes[k - 1];
      if (keyframe.step < previous.step || keyframe.observation <= previous.observation) {
        throw InputError(source + ": " + where + " (step " + std::to_string(keyframe.step) +
                         ", observation " + std::to_string(keyframe.observation) +
                         ") does not come after keyframe " + std::to_string(k - 1) + " (step " +
                         std::to_string(previous.step) + ", observation " +
                         std::to_string(previous.observation) + ")");
      }
    }
    CheckPosition(keyframe.tcp_position, source, where + " tcp_position");
    CheckPosition(keyframe.reached_tcp_position, source, where + " reached_tcp_position");
    CheckQuaternion(keyframe.tcp_quaternion, source, where + " tcp_quaternion_xyzw");
    CheckQuaternion(keyframe.reached_tcp_quaternion, source,
                    where + " reached_tcp_quaternion_xyzw");
    if (!keyframe.joint_positions.allFinite() ||
        keyframe.joint_positions.cwiseAbs().maxCoeff() > kDemoMaxJointValue) {
      throw InputError(source + ": " + where + " joint_positions hold a value beyond " +
                       Shown(kDemoMaxJointValue));
    }
  }
}

void ValidateDemoCamera(const Camera& camera, const std::string& source) {
  const std::string where = source + ": camera '" + camera.name + "': ";
  for (const int size : {camera.width, camera.height}) {
    if (size < 1 || size > kDemoMaxCameraSizePx) {
      throw InputError(where + "size " + std::to_string(camera.width) + "x" +
                       std::to_string(camera.height) + " is outside 1.." +
                       std::to_string(kDemoMaxCameraSizePx) + " px");
    }
  }
  if (!(camera.fx > 0 && camera.fy > 0 && std::isfinite(camera.fx) && std::isfinite(camera.fy))) {
    throw InputError(where + "focal lengths fx " + Shown(camera.fx) + ", fy " + Shown(camera.fy) +
                     " must be positive");
  }
  if (!(camera.cx >= 0 && camera.cx <= camera.width && camera.cy >= 0 &&
        camera.cy <= camera.height)) {
    throw InputError(where + "principal point (" + Shown(camera.cx) + ", " + Shown(camera.cy) +
                     ") is outside the image");
  }
  const Eigen::Matrix4d& m = camera.X_WorldCamera.matrix();
  const Eigen::Matrix3d rotation = m.topLeftCorner<3, 3>();
  const bool rigid =
      m.allFinite() && m.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1)) &&
      (rotation.transpose() * rotation).isApprox(Eigen::Matrix3d::Identity(), 1e-3) &&
      rotation.determinant() > 0 &&
      m.topRightCorner<3, 1>().cwiseAbs().maxCoeff() <= kDemoMaxPositionM;
  if (!rigid) {
    throw InputError(where + "world_from_camera is not a rigid transform within " +
                     Shown(kDemoMaxPositionM) + " m");
  }
}

}  // namespace gos
