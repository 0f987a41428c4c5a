// The GoS policy network and its six baselines (DESIGN.md, "The network", "Model variants"),
// torch-free API. The LibTorch modules are in policy/torch_network.h (internal).
//
// Architecture, per sample (B samples, V = 6 views, S <= 20 tokens per view, D = dim):
//   1. Mask encoder, per (view, token): the token's bounding-box crop of the frame, resized to
//      mask_crop_px, 5 channels (RGB, depth, mask; clip adds a relevance channel) -> 1x1 conv
//      (mask_stem_channels) -> patchify conv (mask_patch_px) -> mask_encoder_layers
//      transformer layers over the patches at mask_encoder_dim -> mean -> linear to D; plus a
//      box embedding (where the token is in the image), the view embedding (which camera) and
//      the proprio embedding. default/clip: the tokens are the cells of a regular grid over
//      the image (grid_patch_px of image_size_px) with an all-ones mask.
//   2. per_view_layers transformer layers across the tokens of a view, then cross_view_layers
//      across all views' tokens (padding masked out of every attention).
//   3. A goal token per view from the text encoder (word embeddings + 1 transformer layer,
//      masked mean, linear to D), prepended; the object encoder runs the block schedule
//      (plain / merge / prune, policy/token_ops.h). A block's first layer attends, then
//      reduces (prune: the goal token's head-mean attention; merge: cosine similarity, groups
//      through the block's linear map), then runs its MLP on the reduced tokens; further
//      layers of the block run on the reduced tokens.
//   4. Per-token decoder (object-centric, after Slot Attention's spatial broadcast decoder):
//      every final token of a translation view (not the wrist) is decoded on its own: linear
//      to a coarse map (decoder_channels at heatmap/2^stages) -> decoder_stages x (1x1 conv +
//      pixel shuffle up 2, 3x3 conv) -> decoder_features + 1 channels at heatmap size: per-pixel
//      features and an alpha logit. A view's tokens are composited by a per-pixel softmax of
//      their alphas (padding excluded); a 3x3 conv of the composite gives the heatmap logits.
//      default/clip instead decode with RVT's decoder (issue 13): the view's grid of tokens is
//      one G x G feature map (linear to decoder_channels), convex-upsampled once to heatmap
//      size (every pixel a softmax-weighted sum of the features of the 3 x 3 cells around its
//      cell, weights predicted per pixel), then the same 3x3 conv: a cost per view, not per
//      token.
//   5. Translation: RVT's back-projection of the views' heatmap probabilities over a 3D grid
//      of the workspace (policy/backproject.h). Rotation (3 x 72 bins), gripper (closed/open)
//      and collision (avoid/ignore) from an MLP over each view's max-pooled final tokens, each
//      translation view's heatmap-weighted features, and the goal token.
//
// Where the cost lives, and why merge/prune save it. Token reduction can only save the work
// that runs after it and scales with the number of tokens; what runs per mask before it is
// paid in full by every variant. The public GoS code (models/mvt_single_gos.py) has the same
// split: its per-mask patch transformer runs on every mask; after the object encoder, the
// final tokens are concatenated and mapped to the coarse map (fc_aft_attn, whose input grows
// with the number of final tokens) before the upsampling decoder. Here:
//   - the mask encoder is deliberately light: a crop of the segment's box (not the full frame
//     per mask, as the GoS code does), a narrow stem and patch transformer: 2% (small) and 3%
//     (paper) of `sam`'s FLOPs;
//   - the object encoder's MLPs run after each reduction, so they scale with the tokens alive
//     after a block (sam 20 per block, gos 10, 8, 6, 5, 5, 4, 4);
//   - the decoder decodes each final token into its own map, so it scales with the final
//     count (sam 20, gos 4 per view) and is the largest module -- as the decoder of an
//     object-centric model is (Slot Attention decodes every slot to full resolution).
// So GoS needs 4.4x (small: 0.68 vs 3.02 GFLOPs) and 3.6x (paper: 5.5 vs 20.0) fewer FLOPs
// than sam (policy/flops.h); default, with the grid decoder, needs 0.29 (small) and 5.39
// (paper), no more than GoS, as in the paper. Wall time gains less than the FLOPs (measured
// with two threads on the shared two-core build machine: small about 15 vs 38 ms, paper about
// 1.0 vs 3.1 s)
// because each of the few hundred small LibTorch ops costs the same for both variants. The
// absolute numbers are this network's, not the paper's (124 vs 41.4 GFLOPs, which include a
// heavier per-mask encoder at full frame size).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/render_model.h"
#include "policy/anchor_head.h"
#include "policy/model_config.h"
#include "policy/segments.h"
#include "policy/text_tokenizer.h"
#include "policy/trace.h"

namespace gos {

class GosNetImpl;  // policy/torch_network.h

// One camera view of a sample.
struct PolicyView {
  Camera camera;                  // intrinsics and X_WorldCamera; width, height of the frame
  RgbdFrame frame;                // rgb [h * w * 3] uint8, depth_m [h * w] (0 = no hit)
  std::vector<Segment> segments;  // ranked largest first; the first max_segments are used
  std::vector<float> relevance;   // clip only: [h * w] in [0, 1]; empty: zeros (reported)
  // Counterfactual "keep" (gos influence, the studio): Segment::id values whose tokens every
  // prune block keeps, whatever their goal attention. Empty in training and evaluation.
  std::vector<int> forced_kept_segment_ids;
};

// One observation: config.num_views views in kCameraNames order (the wrist last), proprio
// (7 arm joints + 2 finger positions) and the language goal.
struct PolicySample {
  std::vector<PolicyView> views;
  std::vector<double> proprio;
  std::string language;
  // The translation views are the coarse-to-fine second pass's windows (policy/fine_pass.h;
  // ModelConfig::fine_zoom): the network adds its zoom embedding to every token.
  bool fine_pass = false;
};

struct PolicyAction {
  Eigen::Vector3d target_W = Eigen::Vector3d::Zero();  // TCP translation, world, m
  // Infer: the argmax per Euler angle; after the reachable decoding: the combination taken.
  std::array<int, 3> rotation_bins{0, 0, 0};
  Eigen::Vector3d euler_xyz_deg = Eigen::Vector3d::Zero();  // bin * 360 / bins - 180
  // Extrinsic xyz Euler of the bins, or its half-turned twin (rotation_twin).
  Eigen::Vector4d quaternion_xyzw = Eigen::Vector4d(0, 0, 0, 1);
  bool gripper_open = true;
  bool ignore_collisions = false;
  // Set by the reachable decoding (policy/evaluation.h): the combination taken (0 = the best,
  // -1 = none reachable) and whether its half-turned twin was.
  int rotation_candidate = 0;
  bool rotation_twin = false;
};

struct PolicySampleOutput {
  int heatmap_size = 0;
  std::vector<std::vector<float>> heatmaps;      // per translation view: [H * H], sums to 1
  std::vector<std::array<double, 2>> argmax_px;  // per translation view: image pixels (u, v)
  std::vector<float> rotation_logits;            // [3 * rotation_bins]
  std::array<float, 2> gripper_logits{0, 0};     // closed, open
  std::array<float, 2> collision_logits{0, 0};   // avoid, ignore
  double translation_score = 0;                  // summed heatmap probability at the target
  // config.anchor_head: the mixture's components (policy/anchor_head.h), most probable first,
  // and the one whose mean was the mode (-1: none, the heatmaps' target was used). The action's
  // target is then the mode and translation_score its density, unless anchor_gated: the mode
  // lay farther than config.anchor_gate_mm from the heatmaps' target, which the action took.
  std::vector<AnchorCandidate> anchors;
  int anchor_best = -1;
  bool anchor_gated = false;
  Eigen::Vector3d heatmap_target_W = Eigen::Vector3d::Zero();  // the heatmaps' target, always
  PolicyAction action;
  std::vector<int> final_tokens_per_view;  // alive tokens after the last block
  // When PolicyForwardOptions::record_blocks: [view][block] as the trace wants them (tokens'
  // members are Segment ids; for default/clip, grid cell indices row-major).
  std::vector<std::vector<TraceBlock>> blocks;
};

// The gripper's decoding from its logits (PolicySampleOutput::gripper_logits: closed, open):
// open when the open logit exceeds the closed one by more than margin_tenths / 10
// (ModelConfig::gripper_open_margin_tenths).
bool DecodeGripperOpen(const std::array<float, 2>& gripper_logits, int margin_tenths);

struct PolicyOutput {
  std::vector<PolicySampleOutput> samples;
  // E.g. "clip: no relevance map given; zeros were used" (once per call).
  std::vector<std::string> warnings;
};

struct PolicyForwardOptions {
  bool record_blocks = false;
  // LibTorch threads for this forward pass (restored after it); 0: as set in the process. One
  // by default, so that outputs do not depend on the machine's thread count: on an AVX-512 EPYC
  // the kernels sum in another order at two threads than at one (docs/RELIABILITY.md).
  int threads = 1;
};

// A network of one variant and config with its vocabulary; immutable during inference (many
// episodes can share one).
class Policy {
 public:
  // Vocabulary from every task's language goals; parameters initialised from `seed`.
  Policy(ModelVariant variant, const ModelConfig& config, uint64_t seed = 0);
  Policy(ModelVariant variant, const ModelConfig& config, const TextTokenizer& tokenizer,
         uint64_t seed);
  ~Policy();
  Policy(Policy&&) noexcept;
  Policy& operator=(Policy&&) noexcept;

  // Inference: eval mode, no gradient. Throws InputError("policy input: ...") on bad input.
  PolicyOutput Infer(const std::vector<PolicySample>& samples,
                     const PolicyForwardOptions& options = {}) const;

  ModelVariant variant() const { return variant_; }
  const ModelConfig& config() const { return config_; }
  std::string schedule() const;  // "B10,C8,B6,C5,A5,B4,A4"
  const TextTokenizer& tokenizer() const { return tokenizer_; }
  int64_t num_parameters() const;
  GosNetImpl& net() const;  // the LibTorch module tree (training, checkpoints)

 private:
  ModelVariant variant_;
  ModelConfig config_;
  TextTokenizer tokenizer_;
  std::shared_ptr<GosNetImpl> net_;
};

struct TraceFillOptions {
  bool images = true;  // embed each view's RGB and depth PNGs (TraceView::rgb_png, depth_png)
};

// Fills trace->model, config, schedule, language, views (camera names, image size, segments,
// label maps, blocks, heatmaps, argmax, images) and action from one sample's forward pass
// (record_blocks must have been set). task, variant, seed, step and segment_source are the
// caller's.
void FillTrace(const Policy& policy, const PolicySample& sample, const PolicySampleOutput& output,
               Trace* trace, const TraceFillOptions& options = {});

// The views of `sample` as a trace's views without a network: segments (the first
// `max_segments`), label maps and images, no blocks or heatmap (model "expert" traces).
std::vector<TraceView> TraceViewsOfSample(const PolicySample& sample, int max_segments,
                                          const TraceFillOptions& options = {});

// Once per process (the Policy constructor calls it): keeps glibc from returning and
// re-mapping the activation blocks of every forward pass (page faults cost more than the
// arithmetic on two cores). Changes process-wide malloc settings.
void PreparePolicyRuntime();

// A synthetic observation for benchmarks and tests: the camera rig at `image_px`, random
// images, `segments_per_view` box segments per view (each centroid the box centre
// back-projected at 1.3 m), a task phrasing. Deterministic in seed.
PolicySample MakeSyntheticSample(const ModelConfig& config, int segments_per_view, int image_px,
                                 uint64_t seed);

struct PolicyBenchResult {
  std::string model, config;
  int threads = 0, repeats = 0, segments_per_view = 0;
  double mean_ms = 0, median_ms = 0, min_ms = 0;  // Infer() of one sample, after a warm-up pass
};

// Times Infer() of one synthetic sample with at::set_num_threads(threads) (restored after).
PolicyBenchResult BenchPolicyForward(ModelVariant variant, const ModelConfig& config,
                                     int repeats = 10, int threads = 2, int segments_per_view = 20);

}  // namespace gos
