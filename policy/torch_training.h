// The training loss on tensors (policy/training.h documents it). Internal header: included
// only by policy/*.cc and tests.
#pragma once

#include <vector>

#include <ATen/ATen.h>

#include "policy/anchor_parts.h"
#include "policy/model_config.h"
#include "policy/torch_network.h"
#include "policy/training.h"
#include "policy/training_data.h"

namespace gos {

// The labels of a batch; B samples, Vt translation views, H heatmap cells per side.
struct TrainingTargets {
  at::Tensor heatmap;          // [B, Vt, H * H] float: GaussianHeatmap, zeros where not valid
  at::Tensor heatmap_valid;    // [B, Vt] bool: the target projects into the view
  at::Tensor heatmap_entropy;  // [B, Vt] float: the label's entropy (nats), 0 where not valid
  at::Tensor rotation;         // [B, 3] long: bins of the Euler angles x, y, z
  at::Tensor gripper;          // [B] long: 0 closed, 1 open
  at::Tensor collision;        // [B] long: 0 avoid, 1 ignore
  at::Tensor target_W;         // [B, 3] float: the TCP target, world m (the anchor head's label)
  // anchor_head with an AnchorPartTable: [B, Vt, max_segments] float, the slots the label is
  // assigned to (AnchorAssignment; a sample of zeros: the nearest centroids, kAnchorAssignM).
  // Else undefined.
  at::Tensor anchor_assign;
};

// Labels from each sample's PolicyTarget, projected through the sample's own (possibly
// augmented) cameras. Rotation bins are recomputed when the sample was binned for another
// rotation_bins than the config's. The heatmap labels are Gaussians of label_sigma_cells.
// With `anchor_parts` (non-empty, anchor_head configs) the anchor assignment comes from it.
TrainingTargets BuildTrainingTargets(const std::vector<TrainingSample>& samples,
                                     const ModelConfig& config,
                                     double label_sigma_cells = kHeatmapSigmaCells,
                                     const AnchorPartTable* anchor_parts = nullptr);

// Per-head losses summed over the batch's samples (scalars; `total` carries the gradient).
struct LossSums {
  at::Tensor total, heatmap, rotation, gripper, collision;
  at::Tensor anchor;  // 0 without the anchor head
};

// tensors: the forward of the batch the targets were built from.
LossSums SumPolicyLoss(const PolicyTensors& tensors, const TrainingTargets& targets);

}  // namespace gos
