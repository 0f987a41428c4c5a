#include "policy/rotation_decode.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "base/error.h"
#include "scenes/task_scene.h"

namespace gos {

namespace {

Eigen::Quaterniond SignCanonical(Eigen::Quaterniond q) {
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1;
  return q;
}

Eigen::Quaterniond HalfTurnTwin(const Eigen::Quaterniond& q) {
  return q * Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()));
}

Eigen::Quaterniond FromBins(const std::array<int, 3>& bins, int num_bins) {
  Eigen::Vector3d rad;
  for (int axis = 0; axis < 3; ++axis) {
    rad[axis] = (bins[axis] * 360.0 / num_bins - 180.0) * std::numbers::pi / 180.0;
  }
  // Extrinsic x, then y, then z: R = Rz Ry Rx (as Policy::Infer and the labels).
  return SignCanonical(Eigen::AngleAxisd(rad.z(), Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(rad.y(), Eigen::Vector3d::UnitY()) *
                       Eigen::AngleAxisd(rad.x(), Eigen::Vector3d::UnitX()));
}

}  // namespace

Eigen::Quaterniond CanonicalGripperRotation(const Eigen::Quaterniond& q) {
  static const Eigen::Quaterniond kReady(ReadyTcpPoseInWorld().linear());
  const Eigen::Quaterniond a = SignCanonical(q);
  const Eigen::Quaterniond b = SignCanonical(HalfTurnTwin(a));
  return a.angularDistance(kReady) <= b.angularDistance(kReady) ? a : b;
}

std::vector<RotationCandidate> TopRotationCandidates(const std::vector<float>& logits, int bins,
                                                     int per_axis) {
  GOS_CHECK(bins > 0 && per_axis >= 1 && static_cast<int>(logits.size()) == 3 * bins);
  per_axis = std::min(per_axis, bins);
  // Per axis: log-softmax and the per_axis best bins.
  std::array<std::vector<std::pair<double, int>>, 3> best;
  for (int axis = 0; axis < 3; ++axis) {
    const float* first = logits.data() + axis * bins;
    const double max_logit = *std::max_element(first, first + bins);
    double sum = 0;
    for (int i = 0; i < bins; ++i) sum += std::exp(first[i] - max_logit);
    const double log_sum = max_logit + std::log(sum);
    std::vector<std::pair<double, int>> all;
    for (int i = 0; i < bins; ++i) all.push_back({first[i] - log_sum, i});
    std::stable_sort(all.begin(), all.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
    best[axis].assign(all.begin(), all.begin() + per_axis);
  }
  std::vector<RotationCandidate> candidates;
  for (const auto& [lx, bx] : best[0]) {
    for (const auto& [ly, by] : best[1]) {
      for (const auto& [lz, bz] : best[2]) {
        RotationCandidate candidate;
        candidate.bins = {bx, by, bz};
        candidate.log_probability = lx + ly + lz;
        candidate.rotation_W = FromBins(candidate.bins, bins);
        candidates.push_back(candidate);
      }
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const RotationCandidate& a, const RotationCandidate& b) {
                     return a.log_probability > b.log_probability;
                   });
  return candidates;
}

DecodedRotation DecodeReachableRotation(
    const std::vector<RotationCandidate>& candidates,
    const std::function<bool(const Eigen::Quaterniond& rotation_W)>& reachable) {
  DecodedRotation decoded;
  GOS_CHECK(!candidates.empty());
  for (size_t c = 0; c < candidates.size(); ++c) {
    for (const bool twin : {false, true}) {
      const Eigen::Quaterniond rotation =
          twin ? SignCanonical(HalfTurnTwin(candidates[c].rotation_W)) : candidates[c].rotation_W;
      ++decoded.tried;
      if (reachable(rotation)) {
        decoded.rotation_W = rotation;
        decoded.candidate = static_cast<int>(c);
        decoded.twin = twin;
        return decoded;
      }
    }
  }
  decoded.rotation_W = candidates.front().rotation_W;
  decoded.candidate = -1;
  return decoded;
}

}  // namespace gos
