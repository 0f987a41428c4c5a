// What a policy network is, without LibTorch: the seven model variants of the paper's Table 1,
// the block schedule of the object encoder, and the two configs (`small`, `paper`). The
// network (policy/network.h), the FLOP counter (policy/flops.h) and the trace all read this.
#pragma once

#include <string>
#include <vector>

namespace gos {

// The paper's Table 1 rows (DESIGN.md, "Model variants").
enum class ModelVariant { kDefault, kClip, kVlm, kSam, kMerge, kPrune, kGos };

inline constexpr ModelVariant kAllModelVariants[] = {
    ModelVariant::kDefault, ModelVariant::kClip,  ModelVariant::kVlm, ModelVariant::kSam,
    ModelVariant::kMerge,   ModelVariant::kPrune, ModelVariant::kGos};

const char* ModelVariantName(ModelVariant variant);  // "default", "clip", ...
// Throws InputError("unknown model '...' (known: default, clip, vlm, sam, merge, prune, gos)").
ModelVariant ParseModelVariant(const std::string& name);

// True for the variants whose tokens are segments (vlm, sam, merge, prune, gos); default and
// clip use a regular grid of image patches.
bool UsesSegments(ModelVariant variant);

// One block of the object encoder: A plain, B merge, C prune.
enum class BlockKind { kPlain, kMerge, kPrune };
const char* BlockKindName(BlockKind kind);  // "plain", "merge", "prune"

struct BlockSpec {
  BlockKind kind = BlockKind::kPlain;
  // Object tokens per view after the block (the goal token not counted); -1 = unchanged
  // (a plain block written without a count, "A").
  int tokens_after = -1;
  bool operator==(const BlockSpec&) const = default;
};

// Parses "B10,C8,B6,C5,A5,B4,A4". A plain block's count may be left out ("A") and must equal
// the count before it when given. Throws InputError("block schedule '...': <problem>") for an
// unknown letter, a missing or non-positive count, or a merge/prune that does not reduce.
std::vector<BlockSpec> ParseBlockSchedule(const std::string& text);
std::string BlockScheduleString(const std::vector<BlockSpec>& blocks);

// Tokens per view after each block, starting from `tokens_in` (e.g. 20 -> 10 -> 8 ...). When a
// view has fewer tokens than a block asks for, the block keeps what there is (a merge or prune
// never increases the count; a view with no segments keeps its 0 tokens, as the network does).
std::vector<int> TokenCountsAfterBlocks(const std::vector<BlockSpec>& blocks, int tokens_in);

// The schedule a variant runs with: gos "B10,C8,B6,C5,A5,B4,A4"; merge the same with every C
// a B; prune with every B a C; default, clip, vlm and sam seven plain blocks.
std::string DefaultBlockSchedule(ModelVariant variant);

// Sizes of one network. `small` trains on two CPU cores; `paper` is 192 px, D = 256, with the
// public GoS code's depths.
struct ModelConfig {
  std::string name;        // "small" | "small_boxes" | "small_fine" | "small_anchor" |
                           // "small_anchor_gated" | "small_anchor_product" |
                           // "small_anchor_yaw" | "small_anchor_yaw_fixed" |
                           // "small_anchor_framed" | "paper"
  int image_size_px = 96;  // each view is resized to this (square) before encoding
  int dim = 64;            // token width D
  int heads = 4;
  int mlp_ratio = 2;            // MLP hidden = mlp_ratio * dim
  int num_views = 6;            // front, back, left, right, overhead, wrist (kCameraNames)
  int max_segments = 20;        // per view
  int mask_crop_px = 16;        // each segment's bounding-box crop is resized to this
  int mask_patch_px = 4;        // patch size inside the mask encoder
  int mask_stem_channels = 8;   // the 1x1 conv over a mask's 5-channel crop
  int mask_encoder_dim = 32;    // width of the transformer within one mask's patches
  int mask_encoder_layers = 1;  // transformer layers within one mask's patches
  int per_view_layers = 1;      // across the masks of a view
  int cross_view_layers = 1;    // across all views' tokens
  int layers_per_block = 1;     // transformer layers in each object-encoder block
  int grid_patch_px = 16;       // default/clip: image patches of this size are the tokens
  int heatmap_size_px = 48;     // per-view heatmap resolution (square)
  // The per-token decoder: each final token becomes a coarse map of decoder_channels at
  // heatmap_size_px / 2^decoder_stages, upsampled decoder_stages times (channels halve each
  // stage, at least decoder_features) to decoder_features + 1 channels at heatmap size.
  int decoder_stages = 3;
  int decoder_channels = 96;
  int decoder_features = 16;
  // 0: as above, every final token paints the whole view. 1 (segment variants only): the box
  // decoder -- every segment a final token still holds paints only around its own bounding box
  // (kBoxDecoderMargin), from the token's features plus the segment's own pre-block token, at a
  // local kBoxDecoderGrid * 2^decoder_stages map resampled into the heatmap; the view's goal
  // token paints the whole view. Position then comes from the box, not from a learned map, and
  // the heatmap's resolution costs almost nothing (policy/flops.cc).
  int decoder_boxes = 0;
  // 0: one pass. k > 0: a coarse-to-fine second pass (policy/fine_pass.h, after RVT-2): the
  // network reads again, per translation view, the window 1/k as wide of the full-resolution
  // render around the first pass's target (at image_size_px, so the render must be k times
  // larger, or a multiple of that), with zoom_embedding added to every token; the action is the
  // second pass's. Training shows it such windows around the label for half the samples.
  int fine_zoom = 0;
  // 0: translation from the heatmaps alone. 1 (segment variants only): the anchor head
  // (policy/anchor_head.h) -- every segment a final token still holds proposes the target as
  // its 3D centroid plus a predicted offset, with a probability; the action's translation is
  // the mode of that mixture. The heatmaps are still decoded and trained (trace, rotation head).
  int anchor_head = 0;
  // With the anchor head, decoding only: 0 acts on the mixture's mode always; > 0 acts on the
  // heatmaps' target instead when the mode lies farther than this (mm) from it (the anchors
  // then picked another part than the heatmaps, as on the fridge's carry-to-dispenser step).
  int anchor_gate_mm = 0;
  // With the anchor head, decoding only: 1 picks the component whose density times the
  // heatmaps' relative score at its mean (AnchorHeatmapWeight) is highest -- a product of the
  // two experts, so a confident anchor on a part the heatmaps give nothing loses.
  int anchor_heatmap_product = 0;
  // With the anchor head: 0 predicts each offset in world axes; 1 and 2 in its segment's own
  // horizontal frame (policy/anchor_parts.h SegmentYawFrame, AnchorOffsetFrame: the axis's
  // sign told by the view's camera (1) or by a fixed point (2); world axes where the segment
  // has no frame), so an offset that turns with a yawed object is one constant to learn.
  // Geometry only: no parameter changes.
  int anchor_frame = 0;
  // With anchor_frame: 1 also feeds the head each segment's frame, (cos, sin, has_frame), so
  // it can tell an offset in the segment's yaw frame from one in the world axes of a segment
  // that has none (an occluded handle); 3 more inputs to the head's first layer.
  int anchor_frame_input = 0;
  // Decoding only: the gripper is decoded open when its open logit exceeds the closed one by
  // more than this / 10 (0: the argmax). > 0 favours closing: `gos diagnose` found the policy
  // keeping the hand open one step past the expert's grasp (docs/POLICY.md).
  int gripper_open_margin_tenths = 0;
  int translation_views = 5;  // the first views get a heatmap; the rest (the wrist) do not
  int head_hidden = 128;      // MLP of the rotation / gripper / collision head
  int workspace_grid = 32;    // cells per axis of the 3D grid over the workspace
  int rotation_bins = 72;     // per Euler angle (5 deg each)
  int proprio_dim = 9;        // 7 arm joints + 2 finger positions
  int text_dim = 64;          // width of the learned text encoder
  int max_text_tokens = 16;   // words of a language goal (longer ones are cut)
};

// Every int field of ModelConfig by name, for checkpoints (policy/checkpoint.h), with the
// range a config read from a file may hold (about 8x the paper config's value at most: e.g.
// image_size_px 8..1024, dim 1..2048, heads 1..64, the layer counts 0..16, workspace_grid
// 1..128; see model_config.cc for all). A field added to ModelConfig must be added here too
// (tests/policy/model_config_test.cc checks the count).
struct ModelConfigField {
  const char* name;
  int ModelConfig::*member;
  int min_value;
  int max_value;
};
const std::vector<ModelConfigField>& ModelConfigIntFields();

// Most GFLOPs of one forward pass (policy/flops.h) a config may cost, for any variant: about
// 16x the paper config's costliest (default, 36 GFLOPs; gos 5.5). Larger networks would not
// train or run here, and LibTorch would first try to allocate them.
inline constexpr double kMaxConfigGflops = 600;

// Checks a config read from a file before any tensor is allocated: every field within its
// range, the shapes the network needs (mask_crop_px a multiple of mask_patch_px, heatmap_size_px
// of 2^decoder_stages, dim of heads, translation_views <= num_views) and at most
// kMaxConfigGflops for every variant. Throws InputError("<source_name>: config: <problem>").
void ValidateModelConfig(const ModelConfig& config, const std::string& source_name);

// The configs known by name: "small", "small_boxes", "small_fine", "small_anchor",
// "small_anchor_gated", "small_anchor_product", "small_anchor_yaw", "small_anchor_yaw_fixed",
// "small_anchor_framed", "paper".
bool IsNamedModelConfig(const std::string& name);
// Those names, comma-separated in their order ("small, small_boxes, ..."), for help and errors.
std::string NamedModelConfigList();
ModelConfig SmallConfig();
// The small config with the box decoder (decoder_boxes = 1, one upsampling stage).
ModelConfig SmallBoxesConfig();
// The small config with the coarse-to-fine second pass (fine_zoom = 2: 96 px windows of the
// 192 px renders).
ModelConfig SmallFineConfig();
// The small config with the anchor head (anchor_head = 1).
ModelConfig SmallAnchorConfig();
// small_anchor decoded with the heatmap gate (anchor_gate_mm = 60, about two heatmap cells at
// the workspace); the same parameters, so export_checkpoint --config converts between them.
ModelConfig SmallAnchorGatedConfig();
// small_anchor decoded as the product with the heatmaps (anchor_heatmap_product = 1).
ModelConfig SmallAnchorProductConfig();
// small_anchor with the offsets in each segment's yaw frame, signed from the view's camera
// (anchor_frame = 1) or from a fixed point beyond the table (2; policy/anchor_parts.h).
ModelConfig SmallAnchorYawConfig();
ModelConfig SmallAnchorYawFixedConfig();
// small_anchor_yaw_fixed whose head also reads each segment's frame (anchor_frame_input = 1).
ModelConfig SmallAnchorFramedConfig();
ModelConfig PaperConfig();
// Throws InputError("unknown config '...' (known: <NamedModelConfigList()>)") for a name that
// is none of them.
ModelConfig ParseModelConfig(const std::string& name);

}  // namespace gos
