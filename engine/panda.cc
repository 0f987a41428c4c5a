#include "engine/panda.h"

#include <cstdlib>

#ifndef GOS_DEFAULT_ASSET_DIR
#error "GOS_DEFAULT_ASSET_DIR must name the assets folder (set by engine/CMakeLists.txt)"
#endif

namespace gos {

Eigen::VectorXd PandaReadyPose() {
  return Eigen::Map<const Eigen::VectorXd>(kPandaReadyPose.data(), kPandaArmJoints);
}

Eigen::Isometry3d PandaX_HandTcp() {
  Eigen::Isometry3d X_HandTcp = Eigen::Isometry3d::Identity();
  X_HandTcp.translation() = Eigen::Vector3d(0, 0, kPandaHandTcpOffsetM);
  return X_HandTcp;
}

std::filesystem::path DefaultPandaUrdfPath() {
  const char* override_dir = std::getenv("GOS_ASSET_DIR");
  const std::filesystem::path asset_dir = (override_dir != nullptr && override_dir[0] != '\0')
                                              ? std::filesystem::path(override_dir)
                                              : std::filesystem::path(GOS_DEFAULT_ASSET_DIR);
  return asset_dir / "panda" / "panda.urdf";
}

SerialChain MakePandaArmChain(const RobotModel& panda) {
  return SerialChain(panda, kPandaBaseLink, kPandaHandLink, PandaX_HandTcp());
}

}  // namespace gos
