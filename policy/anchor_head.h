// The anchor head (ModelConfig::anchor_head, config small_anchor; issue 12), torch-free part.
//
// Why: the heatmap decoders must learn from a 64-wide token *where* in a 48-cell view to paint,
// and their peaks miss the label by about a cell (31-35 mm) even on training samples
// (tools/training_fit), while the segments already know where they are: each has the 3D
// centroid of its back-projected pixels (policy/segments.h), exact to a few mm. The anchor head
// makes the target relative to them. Every segment of a translation view that a final token
// still holds (the source map; pruned segments propose nothing) becomes a mixture component:
//   input  = [its holder's final token, its own pre-block token, the view's goal token after
//             the blocks, (centroid - workspace centre) / 0.5 m]            (3 D + 3 values;
//            ModelConfig::anchor_frame_input adds its frame's cos, sin and has_frame: 3 D + 6)
//   output = MLP (head_hidden) -> a logit and an offset (kAnchorOffsetScaleM x 3 outputs, m)
//   mean_k = centroid_k + R_k offset_k (world, m);  p = softmax of the logits over all components
// (R_k the identity, or with ModelConfig::anchor_frame the segment's yaw frame, SegmentYawFrame
// in policy/anchor_parts.h, so that an offset turning with a yawed object is one constant)
// of the sample's translation views. Training supervises both parts directly (a mixture
// likelihood, EM-style, was tried first and learnt too slowly: after 2 epochs from v5 no
// component came within 27 mm of the label on training samples). The assignment
// q = softmax of -|centroid_k - y| / kAnchorAssignM is softly the segments nearest the label y
// (so the offsets to learn are the shortest ones, and a part seen in several views is assigned
// in all of them):
//   loss = KL(q || p) + sum_k q_k AnchorPenalty(|y - mean_k|)
// (0 for p = q and exact means; the pseudo-Huber kernel's gradient is bounded, so far means do
// not blow up early training). The action is the mixture's mode (DecodeAnchors): the component
// mean where the p-weighted kernel density is highest, then one mean-shift step, so the views
// that agree on a point outvote a single confident one. Ideas from mixture density networks
// and object-centric action heads; the heatmaps are still decoded (and trained) for the trace
// and the rotation head.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace gos {

inline constexpr double kAnchorSigmaM = 0.03;         // the kernel's width (m)
inline constexpr double kAnchorAssignM = 0.03;        // the assignment's length scale (m)
inline constexpr double kAnchorOffsetScaleM = 0.1;    // the MLP's offset outputs are in 10 cm
inline constexpr double kAnchorCentroidScaleM = 0.5;  // centroids enter relative to the centre

// sqrt(1 + d^2 / sigma^2) - 1: about d^2 / (2 sigma^2) near 0, d / sigma far away.
double AnchorPenalty(double distance_m, double sigma_m = kAnchorSigmaM);

// One mixture component of a sample (a held segment of a translation view).
struct AnchorCandidate {
  int view = 0;        // translation view index
  int segment_id = 0;  // Segment::id
  double probability = 0;
  Eigen::Vector3d centroid_W = Eigen::Vector3d::Zero();  // the segment's centroid, world, m
  Eigen::Vector3d mean_W = Eigen::Vector3d::Zero();      // centroid + predicted offset
};

struct AnchorDecision {
  Eigen::Vector3d target_W = Eigen::Vector3d::Zero();
  double density = 0;  // the mixture's density at the chosen mode (kernel units, <= 1)
  int best = -1;       // index of the component whose mean was the mode; -1: no candidates
};

// The mixture's mode: for each component mean with probability >= min_probability, the density
// sum_k p_k exp(-AnchorPenalty(|mean_j - mean_k|)); the best one, moved by one mean-shift step
// (the kernel-weighted mean of all component means around it). No candidates: best = -1.
// `weights` (empty, or one per candidate) multiply the densities when the best is chosen: a
// product with another expert's belief (ModelConfig::anchor_heatmap_product: the heatmaps').
AnchorDecision DecodeAnchors(const std::vector<AnchorCandidate>& candidates,
                             double min_probability = 1e-3,
                             const std::vector<double>& weights = {});

// The product decoding's weight of a component: the heatmaps' score at its mean relative to
// their score at their own target, in [kAnchorMinHeatmapWeight, 1] (so that components the
// heatmaps give nothing still rank by their density).
inline constexpr double kAnchorMinHeatmapWeight = 1e-3;
double AnchorHeatmapWeight(double score_at_mean, double score_at_heatmap_target);

}  // namespace gos
