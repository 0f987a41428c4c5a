#include "policy/torch_anchor_head.h"

#include <vector>

#include "base/error.h"

#include "policy/anchor_head.h"
#include "policy/backproject.h"

namespace gos {

AnchorHeadImpl::AnchorHeadImpl(int dim, int hidden, bool frame_input) : frame_input_(frame_input) {
  fc1_ = register_module("fc1", torch::nn::Linear(3 * dim + 3 + (frame_input ? 3 : 0), hidden));
  fc2_ = register_module("fc2", torch::nn::Linear(hidden, 4));
}

AnchorTensors AnchorHeadImpl::forward(const at::Tensor& final_tokens, const at::Tensor& source,
                                      const at::Tensor& segment_tokens, const at::Tensor& goal,
                                      const at::Tensor& centroids_W,
                                      const at::Tensor& centroid_valid,
                                      const at::Tensor& segment_yaw,
                                      const at::Tensor& segment_has_frame) {
  const int64_t R = segment_tokens.size(0), S = segment_tokens.size(1);
  const int64_t D = segment_tokens.size(2);
  // Which final token holds each segment: [R, S]; held where its source column is not empty.
  const at::Tensor column = source.detach();
  const at::Tensor held = std::get<0>(column.max(1)) > 0;
  const at::Tensor holder = column.argmax(1);
  const at::Tensor holder_tokens =
      final_tokens.gather(1, holder.unsqueeze(-1).expand({R, S, D}));  // [R, S, D]
  const WorkspaceBox workspace;
  const Eigen::Vector3d centre = 0.5 * (workspace.min_W + workspace.max_W);
  const at::Tensor centre_W =
      at::tensor({static_cast<float>(centre.x()), static_cast<float>(centre.y()),
                  static_cast<float>(centre.z())});
  AnchorTensors out;
  out.valid = held.logical_and(centroid_valid);
  const at::Tensor where = out.valid.unsqueeze(-1);
  const at::Tensor centroids = at::where(where, centroids_W, centre_W.expand({R, S, 3}));
  std::vector<at::Tensor> parts = {holder_tokens, segment_tokens,
                                   goal.unsqueeze(1).expand({R, S, D}),
                                   (centroids - centre_W) / kAnchorCentroidScaleM};
  if (frame_input_) {
    GOS_CHECK(segment_yaw.defined() && segment_has_frame.defined());
    parts.push_back(segment_yaw);
    parts.push_back(segment_has_frame.unsqueeze(-1));
  }
  const at::Tensor features = at::cat(parts, -1);                           // [R, S, 3 D + 3 (+ 3)]
  const at::Tensor raw = fc2_->forward(at::gelu(fc1_->forward(features)));  // [R, S, 4]
  out.logits = raw.select(-1, 0).masked_fill(out.valid.logical_not(), -1e9);
  at::Tensor offsets = kAnchorOffsetScaleM * raw.slice(-1, 1, 4);  // [R, S, 3] m
  if (segment_yaw.defined()) {  // (u, n, z) frame -> world: x = c u - s n, y = s u + c n
    const at::Tensor c = segment_yaw.select(-1, 0), s = segment_yaw.select(-1, 1);
    const at::Tensor along = offsets.select(-1, 0), across = offsets.select(-1, 1);
    offsets =
        at::stack({c * along - s * across, s * along + c * across, offsets.select(-1, 2)}, -1);
  }
  out.means = centroids + offsets;
  return out;
}

}  // namespace gos
