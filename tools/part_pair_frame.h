// The horizontal frame of two parts of one object, for the oracles (tools/anchor_oracle,
// tools/rotation_oracle): u the horizontal direction from one part's centroid to the other's,
// z world up, n = z x u. It turns with the object however small or round either part is (the
// cup's body to its handle, a grill's handle to one of its legs), where a single segment's
// principal axis (policy/anchor_parts.h SegmentYawFrame) needs a long part.
#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>

#include "policy/segments.h"

namespace gos_tools {

// Centroids nearer than this horizontally give no direction.
inline constexpr double kMinPartPairSpreadM = 0.01;

// "cup/body->cup/handle" for two distinct named parts of one object (the same text before the
// '/'), "" otherwise.
inline std::string PartPairName(const gos::Segment& from, const gos::Segment& to) {
  const size_t slash = from.name.find('/');
  if (from.name.empty() || to.name.empty() || from.name == to.name || slash == std::string::npos ||
      to.name.compare(0, slash + 1, from.name, 0, slash + 1) != 0)
    return "";
  return from.name + "->" + to.name;
}

// Columns (u, n, z) in world; nullopt when a centroid is not finite or the two are nearer than
// kMinPartPairSpreadM horizontally.
inline std::optional<Eigen::Matrix3d> PartPairFrame(const gos::Segment& from,
                                                    const gos::Segment& to) {
  Eigen::Vector3d u_W = to.centroid_W - from.centroid_W;
  u_W.z() = 0;
  if (!u_W.allFinite() || u_W.norm() < kMinPartPairSpreadM) return std::nullopt;
  u_W.normalize();
  Eigen::Matrix3d R_WP;
  R_WP.col(0) = u_W;
  R_WP.col(2) = Eigen::Vector3d::UnitZ();
  R_WP.col(1) = R_WP.col(2).cross(u_W);
  return R_WP;
}

}  // namespace gos_tools
