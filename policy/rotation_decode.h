// Rotation labels and their decoding (DESIGN.md "The network", item 4), torch-free.
//
// The Panda's parallel gripper grasps the same way turned half a turn about its approach axis
// (TCP z), so a TCP orientation R and R * Rz(pi) are one grasp. Experts pick either (for the
// arm's reach), so raw labels disagree across similar scenes (close_grill's first keyframe:
// x-angle +117 deg in most demos, -117 deg in others). Labels use one of the two
// (CanonicalGripperRotation), and decoding looks at the most probable bin combinations jointly
// and tries each with its twin, so a reachable alternative is found before "unreachable pose"
// ends an episode (independent argmaxes per Euler angle can mix angles of both twins).
#pragma once

#include <array>
#include <functional>
#include <vector>

#include <Eigen/Geometry>

namespace gos {

// Of q and q * Rz(pi), the one nearer the ready pose's TCP orientation (the hand's natural
// orientation, joint 7 mid-range); sign-canonical (w >= 0).
Eigen::Quaterniond CanonicalGripperRotation(const Eigen::Quaterniond& q);

struct RotationCandidate {
  std::array<int, 3> bins{0, 0, 0};
  Eigen::Quaterniond rotation_W = Eigen::Quaterniond::Identity();  // extrinsic xyz of the bins
  double log_probability = 0;  // sum over the axes of log-softmax
};

// The per_axis^3 combinations of each Euler angle's per_axis most probable bins, best first
// (equal probabilities keep the order of the per-axis ranks). logits: [3 * bins], axis-major
// (x, y, z).
std::vector<RotationCandidate> TopRotationCandidates(const std::vector<float>& logits, int bins,
                                                     int per_axis = 3);

struct DecodedRotation {
  Eigen::Quaterniond rotation_W = Eigen::Quaterniond::Identity();
  int candidate = 0;  // index into the candidates; -1 when none was reachable
  bool twin = false;  // the half-turned twin of that candidate
  int tried = 0;      // reachability checks made
};

// The first candidate (in order, each followed by its half-turned twin) for which
// `reachable(rotation)` holds; with none reachable, the best candidate (candidate = -1).
DecodedRotation DecodeReachableRotation(
    const std::vector<RotationCandidate>& candidates,
    const std::function<bool(const Eigen::Quaterniond& rotation_W)>& reachable);

}  // namespace gos
