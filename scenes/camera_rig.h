// The six-camera rig around the table, after RLBench's front / left / right / overhead /
// wrist cameras plus a back camera. World frame: table top at z = 0.75 m, robot at x = -0.3.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Geometry>

#include "engine/render_model.h"

namespace gos {

inline constexpr std::array<const char*, 6> kCameraNames = {"front", "back",     "left",
                                                            "right", "overhead", "wrist"};

// The wrist camera in the Panda hand frame: behind the fingers, looking along the hand's z.
Eigen::Isometry3d WristCameraInHand();

// All six cameras, size x size pixels. X_WorldHand poses the wrist camera.
std::vector<Camera> MakeCameraRig(int size_px, const Eigen::Isometry3d& X_WorldHand);

}  // namespace gos
