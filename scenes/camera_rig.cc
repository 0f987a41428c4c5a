#include "scenes/camera_rig.h"

namespace gos {

namespace {

// Fixed cameras look at the middle of the workspace (x [-0.3, 0.7], y [-0.5, 0.5]).
const Eigen::Vector3d kWorkspaceCentre(0.2, 0.0, 0.85);
constexpr double kFixedFovDeg = 55.0;
constexpr double kWristFovDeg = 80.0;

}  // namespace

Eigen::Isometry3d WristCameraInHand() {
  Eigen::Isometry3d X_HandCamera = Eigen::Isometry3d::Identity();
  // Camera x along the hand's x, y along -y... OpenCV's y points down: with the hand's z
  // forward and x "up" in the image, the fingers (along y) appear left and right.
  X_HandCamera.linear() << 0, -1, 0,  //
      1, 0, 0,                        //
      0, 0, 1;
  X_HandCamera.translation() = Eigen::Vector3d(0.055, 0.0, 0.01);
  return X_HandCamera;
}

std::vector<Camera> MakeCameraRig(int size_px, const Eigen::Isometry3d& X_WorldHand) {
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  std::vector<Camera> cameras;
  cameras.reserve(kCameraNames.size());
  cameras.push_back(MakeLookAtCamera("front", {1.45, 0.0, 1.55}, kWorkspaceCentre, up, kFixedFovDeg,
                                     size_px, size_px));
  cameras.push_back(MakeLookAtCamera("back", {-1.15, 0.0, 1.75}, kWorkspaceCentre, up, kFixedFovDeg,
                                     size_px, size_px));
  cameras.push_back(MakeLookAtCamera("left", {0.25, 1.3, 1.5}, kWorkspaceCentre, up, kFixedFovDeg,
                                     size_px, size_px));
  cameras.push_back(MakeLookAtCamera("right", {0.25, -1.3, 1.5}, kWorkspaceCentre, up, kFixedFovDeg,
                                     size_px, size_px));
  // Straight down; image up is +x (away from the robot).
  cameras.push_back(MakeLookAtCamera("overhead", {0.2, 0.0, 2.35}, {0.2, 0.0, 0.75},
                                     Eigen::Vector3d::UnitX(), kFixedFovDeg, size_px, size_px));
  Camera wrist = MakeLookAtCamera("wrist", {0, 0, 0}, {0, 0, 1}, Eigen::Vector3d::UnitY(),
                                  kWristFovDeg, size_px, size_px);
  wrist.near_m = 0.005;
  wrist.X_WorldCamera = X_WorldHand * WristCameraInHand();
  cameras.push_back(wrist);
  return cameras;
}

}  // namespace gos
