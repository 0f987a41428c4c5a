// The GoS network as LibTorch modules (see policy/network.h for the design and the torch-free
// API). Internal header: included only by policy/*.cc and tests.
//
// Parameter names are stable (checkpoints, issue 5): mask_encoder.{stem,patchify,position,
// layers.N,norm,out}, box_embedding, view_embedding, zoom_embedding (fine_zoom > 0), proprio_in,
// proprio_out, per_view_layers.N, cross_view_layers.N,
// text_encoder.{embedding,position,layers.N,norm,out}, blocks.N.{layers.M,merge_map},
// decoder.{coarse,up.N,refine.N,out,combine} (default and clip, the grid decoder:
// decoder.{coarse,mask,out,combine}), head.{fc1,fc2}, anchor.{fc1,fc2} (anchor_head only). Inside a
// transformer layer: norm1, attention.{qkv,proj}, norm2, fc1, fc2.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <ATen/ATen.h>
#include <torch/nn/module.h>
#include <torch/nn/modules/container/modulelist.h>
#include <torch/nn/modules/conv.h>
#include <torch/nn/modules/embedding.h>
#include <torch/nn/modules/linear.h>
#include <torch/nn/modules/normalization.h>

#include "policy/model_config.h"
#include "policy/network.h"
#include "policy/text_tokenizer.h"
#include "policy/token_ops.h"
#include "policy/torch_anchor_head.h"

namespace gos {

// The padded tensors of a batch (samples may differ in segments per view).
//   B samples, V views, S slots per view (the most tokens any view of the batch has), M the
//   number of valid (sample, view, slot) tokens, C input channels (5; 6 for clip), c crop px.
struct PolicyBatch {
  at::Tensor crops;       // [M, C, c, c] float: RGB, depth, mask (, relevance) of each token
  at::Tensor crop_index;  // [M] long: b * V * S + v * S + s of each crop
  at::Tensor boxes;       // [B, V, S, 4] float: x_min, y_min, x_max, y_max in [0, 1] of the image
  at::Tensor valid;       // [B, V, S] bool: slots 0..n-1 of a view hold its n tokens
  // [B, V, S] bool: the slots PolicyView::forced_kept_segment_ids names; undefined when none.
  at::Tensor forced_kept;
  at::Tensor proprio;     // [B, proprio_dim] float
  at::Tensor text_ids;    // [B, max_text_tokens] long, <pad> after the words
  at::Tensor text_valid;  // [B, max_text_tokens] bool
  at::Tensor fine_pass;   // [B] float: 1 for a fine-pass sample (PolicySample::fine_pass)
  // Segment variants: each slot's Segment::centroid_W (world, m; 0 where none) and whether it
  // has one (a valid slot whose segment had depth). Grid variants: all invalid.
  at::Tensor centroids;       // [B, V, S, 3] float
  at::Tensor centroid_valid;  // [B, V, S] bool
  // ModelConfig::anchor_frame: (cos, sin) of each translation-view slot's SegmentYawFrame axis
  // u, (1, 0) (world axes) where it has none; undefined otherwise.
  at::Tensor segment_yaw;  // [B, V, S, 2] float
  // With segment_yaw: 1 where the slot's segment has a SegmentYawFrame (segment_yaw is not the
  // world fallback).
  at::Tensor segment_has_frame;  // [B, V, S] float
  int num_samples = 0, num_views = 0, slots = 0;
  std::vector<std::vector<std::vector<int>>> segment_ids;  // [b][v][s]: Segment::id (grid: cell)
  bool relevance_missing = false;  // clip: some view had no relevance map (zeros were used)
};

// Builds the padded tensors. Throws InputError("policy input: ...") for a sample with the
// wrong number of views or proprio values, or a frame whose size does not match its camera.
PolicyBatch BuildPolicyBatch(const std::vector<PolicySample>& samples, ModelVariant variant,
                             const ModelConfig& config, const TextTokenizer& tokenizer);

// The additive attention bias of a key padding mask: key_valid [R, N] bool -> [R, 1, 1, N]
// float, 0 for valid keys and -1e9 for padding (undefined in, undefined out).
at::Tensor KeyBias(const at::Tensor& key_valid);

// Multi-head self-attention over [R, N, D] with a key padding bias; optionally returns the
// attention probabilities [R, heads, N, N].
class AttentionImpl : public torch::nn::Module {
 public:
  AttentionImpl(int dim, int heads);
  // x [R, N, D]; key_bias from KeyBias() (undefined: all keys valid).
  at::Tensor forward(const at::Tensor& x, const at::Tensor& key_bias,
                     at::Tensor* probabilities = nullptr);

 private:
  int heads_;
  torch::nn::Linear qkv_{nullptr}, proj_{nullptr};
};
TORCH_MODULE(Attention);

class TransformerLayerImpl : public torch::nn::Module {
 public:
  TransformerLayerImpl(int dim, int heads, int mlp_ratio);
  // x + attention(norm1(x)); key_bias from KeyBias().
  at::Tensor AttentionStep(const at::Tensor& x, const at::Tensor& key_bias,
                           at::Tensor* probabilities = nullptr);
  // x + fc2(gelu(fc1(norm2(x)))).
  at::Tensor MlpStep(const at::Tensor& x);
  at::Tensor forward(const at::Tensor& x, const at::Tensor& key_bias) {
    return MlpStep(AttentionStep(x, key_bias));
  }

 private:
  torch::nn::LayerNorm norm1_{nullptr}, norm2_{nullptr};
  Attention attention_{nullptr};
  torch::nn::Linear fc1_{nullptr}, fc2_{nullptr};
};
TORCH_MODULE(TransformerLayer);

// What one object-encoder block did (for the trace), rows = B * V views.
struct BlockRecord {
  BlockKind kind = BlockKind::kPlain;
  at::Tensor valid_in;           // [R, N_in] bool
  at::Tensor goal_attention;     // [R, N_in]: head-mean attention of the goal token, first layer
  at::Tensor source_in;          // [R, N_in, S]
  std::vector<TokenPlan> plans;  // merge / prune blocks: one per row
  at::Tensor valid_out;          // [R, N_out] bool
  at::Tensor source_out;         // [R, N_out, S]
};

struct PolicyTensors {
  at::Tensor heatmap_logits;    // [B, Vt, H, H], Vt = translation_views
  at::Tensor rotation_logits;   // [B, 3, rotation_bins] (Euler x, y, z)
  at::Tensor gripper_logits;    // [B, 2]: closed, open
  at::Tensor collision_logits;  // [B, 2]: avoid collisions, ignore collisions
  at::Tensor final_valid;       // [B * V, N_final] bool
  // config.anchor_head: the mixture over the translation views' slots, K = Vt * S (view-major;
  // policy/anchor_head.h). Undefined otherwise.
  at::Tensor anchor_logits;         // [B, K], -1e9 where a slot proposes nothing
  at::Tensor anchor_means;          // [B, K, 3] world m
  at::Tensor anchor_valid;          // [B, K] bool
  at::Tensor anchor_centroids;      // [B, K, 3] world m: the proposing segments' centroids
  std::vector<BlockRecord> blocks;  // filled when asked
};

class GosNetImpl : public torch::nn::Module {
 public:
  GosNetImpl(ModelVariant variant, const ModelConfig& config, int vocabulary_size);

  PolicyTensors forward(const PolicyBatch& batch, bool record_blocks = false);

  ModelVariant variant() const { return variant_; }
  const ModelConfig& config() const { return config_; }
  const std::vector<BlockSpec>& blocks() const { return block_specs_; }
  int input_channels() const { return variant_ == ModelVariant::kClip ? 6 : 5; }

  // The decoders (public for tests). Segment variants: final tokens [R, N, D] (no goal),
  // valid [R, N] -> per-pixel features [R, F, H, H], each valid token decoded on its own and
  // composited. default/clip: tokens [R, G * G, D], the view's grid cells row-major ->
  // [R, F, H, H].
  at::Tensor DecodeTokens(const at::Tensor& tokens, const at::Tensor& valid);
  at::Tensor DecodeGrid(const at::Tensor& tokens);
  // The box decoder (config.decoder_boxes): final tokens [R, N, D], their source map [R, N, S],
  // the segments' pre-block tokens [R, S, D] and boxes [R, S, 4] (x0, y0, x1, y1 in [0, 1]),
  // the goal token after the blocks [R, D] -> [R, F, H, H]. Each held segment paints only
  // inside its widened box (policy/flops.h), the goal token everywhere.
  at::Tensor DecodeBoxes(const at::Tensor& tokens, const at::Tensor& source,
                         const at::Tensor& segment_tokens, const at::Tensor& boxes,
                         const at::Tensor& goal);

 private:
  at::Tensor EncodeMasks(const PolicyBatch& batch);                       // -> [B, V, S, D]
  at::Tensor EncodeText(const at::Tensor& ids, const at::Tensor& valid);  // -> [B, D]

  ModelVariant variant_;
  ModelConfig config_;
  std::vector<BlockSpec> block_specs_;

  // Mask encoder.
  torch::nn::Conv2d mask_stem_{nullptr}, mask_patchify_{nullptr};
  at::Tensor mask_position_;  // [P, mask_encoder_dim]
  torch::nn::ModuleList mask_layers_{nullptr};
  torch::nn::LayerNorm mask_norm_{nullptr};
  torch::nn::Linear mask_out_{nullptr};
  torch::nn::Linear box_embedding_{nullptr};
  torch::nn::Embedding view_embedding_{nullptr};
  at::Tensor zoom_embedding_;  // [D], config.fine_zoom > 0 only: marks a fine-pass sample
  torch::nn::Linear proprio_in_{nullptr}, proprio_out_{nullptr};
  // Across masks of a view, then across all views.
  torch::nn::ModuleList per_view_layers_{nullptr}, cross_view_layers_{nullptr};
  // Text encoder (a submodule holder named text_encoder).
  std::shared_ptr<torch::nn::Module> text_encoder_;
  torch::nn::Embedding text_embedding_{nullptr};
  at::Tensor text_position_;  // [max_text_tokens, text_dim]
  torch::nn::ModuleList text_layers_{nullptr};
  torch::nn::LayerNorm text_norm_{nullptr};
  torch::nn::Linear text_out_{nullptr};
  // Object encoder blocks: layers per block, a merge map for merge blocks.
  std::vector<torch::nn::ModuleList> block_layers_;
  std::vector<torch::nn::Linear> merge_maps_;  // one per block; null for plain / prune
  // Per-token decoder and the per-view compositing; or (default, clip) the grid decoder,
  // whose decoder_mask_ predicts the convex-upsampling weights.
  std::shared_ptr<torch::nn::Module> decoder_;
  torch::nn::Linear decoder_coarse_{nullptr};
  std::vector<torch::nn::Conv2d> decoder_up_, decoder_refine_;
  torch::nn::Conv2d decoder_out_{nullptr}, decoder_combine_{nullptr}, decoder_mask_{nullptr};
  torch::nn::Linear decoder_skip_{nullptr};  // box decoder: a segment's pre-block token, mapped
  int decoder_grid_ = 0;
  int grid_side_ = 0, grid_upsampling_ = 0;  // grid decoder: G and H / G; 0 otherwise
  std::vector<int> decoder_channel_list_;    // channels at each stage, from the coarse map
  // Rotation / gripper / collision head.
  std::shared_ptr<torch::nn::Module> head_;
  torch::nn::Linear head_fc1_{nullptr}, head_fc2_{nullptr};
  AnchorHead anchor_{nullptr};  // config.anchor_head only
};
TORCH_MODULE(GosNet);

}  // namespace gos
