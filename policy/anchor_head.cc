#include "policy/anchor_head.h"

#include <algorithm>
#include <cmath>

#include "base/error.h"

namespace gos {

double AnchorPenalty(double distance_m, double sigma_m) {
  const double ratio = distance_m / sigma_m;
  return std::sqrt(1 + ratio * ratio) - 1;
}

namespace {

double Kernel(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::exp(-AnchorPenalty((a - b).norm()));
}

}  // namespace

double AnchorHeatmapWeight(double score_at_mean, double score_at_heatmap_target) {
  if (!(score_at_heatmap_target > 0)) return 1;
  return std::clamp(score_at_mean / score_at_heatmap_target, kAnchorMinHeatmapWeight, 1.0);
}

AnchorDecision DecodeAnchors(const std::vector<AnchorCandidate>& candidates, double min_probability,
                             const std::vector<double>& weights) {
  GOS_CHECK(weights.empty() || weights.size() == candidates.size());
  AnchorDecision decision;
  double best_score = 0;
  double max_probability = 0;
  for (const AnchorCandidate& c : candidates)
    max_probability = std::max(max_probability, c.probability);
  // Always consider the most probable component, however small the probabilities are.
  const double threshold = std::min(min_probability, max_probability);
  for (size_t j = 0; j < candidates.size(); ++j) {
    if (candidates[j].probability < threshold) continue;
    double density = 0;
    for (const AnchorCandidate& k : candidates) {
      density += k.probability * Kernel(candidates[j].mean_W, k.mean_W);
    }
    const double score = weights.empty() ? density : density * weights[j];
    if (decision.best < 0 || score > best_score) {
      decision.best = static_cast<int>(j);
      decision.density = density;
      best_score = score;
    }
  }
  if (decision.best < 0) return decision;
  const Eigen::Vector3d mode = candidates[decision.best].mean_W;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double weight = 0;
  for (const AnchorCandidate& k : candidates) {
    const double w = k.probability * Kernel(mode, k.mean_W);
    sum += w * k.mean_W;
    weight += w;
  }
  decision.target_W = weight > 0 ? Eigen::Vector3d(sum / weight) : mode;
  return decision;
}

}  // namespace gos
