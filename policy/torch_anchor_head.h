// The anchor head's LibTorch module (policy/anchor_head.h documents the head). Internal header:
// included only by policy/*.cc and tests.
#pragma once

#include <ATen/ATen.h>
#include <torch/nn/module.h>
#include <torch/nn/modules/linear.h>

namespace gos {

// R rows (sample x view), N final tokens, S segment slots, D token width.
struct AnchorTensors {
  at::Tensor logits;  // [R, S]: -1e9 where the slot proposes nothing
  at::Tensor means;   // [R, S, 3] world m: centroid + offset
  at::Tensor valid;   // [R, S] bool: a held segment with a centroid
};

class AnchorHeadImpl : public torch::nn::Module {
 public:
  // frame_input: fc1 also reads each segment's (cos, sin, has_frame) (ModelConfig::
  // anchor_frame_input); forward then needs segment_yaw and segment_has_frame.
  AnchorHeadImpl(int dim, int hidden, bool frame_input = false);

  // final_tokens [R, N, D] and their source map [R, N, S] (a pruned segment's column is 0),
  // segment_tokens [R, S, D] (before the blocks), goal [R, D] (after them), centroids_W
  // [R, S, 3] and centroid_valid [R, S] (slot holds a segment whose centroid is known);
  // segment_yaw [R, S, 2] (cos, sin) turns each offset from its segment's yaw frame into world
  // axes (ModelConfig::anchor_frame), undefined: offsets in world axes; segment_has_frame
  // [R, S] float, 1 where segment_yaw is the segment's own frame (read with frame_input only).
  AnchorTensors forward(const at::Tensor& final_tokens, const at::Tensor& source,
                        const at::Tensor& segment_tokens, const at::Tensor& goal,
                        const at::Tensor& centroids_W, const at::Tensor& centroid_valid,
                        const at::Tensor& segment_yaw = at::Tensor(),
                        const at::Tensor& segment_has_frame = at::Tensor());

 private:
  bool frame_input_ = false;
  torch::nn::Linear fc1_{nullptr}, fc2_{nullptr};
};
TORCH_MODULE(AnchorHead);

}  // namespace gos
