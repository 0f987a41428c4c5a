#include "policy/model_config.h"

#include <algorithm>
#include <cctype>
#include <cstdio>

#include "base/error.h"
#include "policy/flops.h"

namespace gos {

namespace {

struct VariantName {
  ModelVariant variant;
  const char* name;
};
constexpr VariantName kVariantNames[] = {
    {ModelVariant::kDefault, "default"}, {ModelVariant::kClip, "clip"},
    {ModelVariant::kVlm, "vlm"},         {ModelVariant::kSam, "sam"},
    {ModelVariant::kMerge, "merge"},     {ModelVariant::kPrune, "prune"},
    {ModelVariant::kGos, "gos"}};

constexpr char kGosSchedule[] = "B10,C8,B6,C5,A5,B4,A4";

}  // namespace

const char* ModelVariantName(ModelVariant variant) {
  for (const VariantName& entry : kVariantNames) {
    if (entry.variant == variant) return entry.name;
  }
  return "?";
}

ModelVariant ParseModelVariant(const std::string& name) {
  for (const VariantName& entry : kVariantNames) {
    if (name == entry.name) return entry.variant;
  }
  throw InputError("unknown model '" + name +
                   "' (known: default, clip, vlm, sam, merge, prune, gos)");
}

bool UsesSegments(ModelVariant variant) {
  return variant != ModelVariant::kDefault && variant != ModelVariant::kClip;
}

const char* BlockKindName(BlockKind kind) {
  switch (kind) {
    case BlockKind::kPlain:
      return "plain";
    case BlockKind::kMerge:
      return "merge";
    case BlockKind::kPrune:
      return "prune";
  }
  return "?";
}

std::vector<BlockSpec> ParseBlockSchedule(const std::string& text) {
  const auto fail = [&](const std::string& problem) {
    return InputError("block schedule '" + text + "': " + problem);
  };
  std::vector<BlockSpec> blocks;
  int count_before = -1;  // unknown until the first counted block
  size_t start = 0;
  while (start <= text.size()) {
    const size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    start = comma + 1;
    if (item.empty()) throw fail("empty block");
    BlockSpec block;
    switch (item[0]) {
      case 'A':
        block.kind = BlockKind::kPlain;
        break;
      case 'B':
        block.kind = BlockKind::kMerge;
        break;
      case 'C':
        block.kind = BlockKind::kPrune;
        break;
      default:
        throw fail("unknown block '" + item + "' (A plain, B merge, C prune)");
    }
    const std::string digits = item.substr(1);
    if (!std::all_of(digits.begin(), digits.end(),
                     [](unsigned char c) { return std::isdigit(c); }) ||
        digits.size() > 4) {
      throw fail("bad token count in '" + item + "'");
    }
    if (digits.empty()) {
      if (block.kind != BlockKind::kPlain) throw fail("'" + item + "' needs a token count");
    } else {
      block.tokens_after = std::stoi(digits);
      if (block.tokens_after <= 0) throw fail("token count in '" + item + "' must be positive");
      if (count_before >= 0) {
        if (block.kind == BlockKind::kPlain && block.tokens_after != count_before) {
          throw fail("plain block '" + item + "' cannot change the count " +
                     std::to_string(count_before));
        }
        if (block.kind != BlockKind::kPlain && block.tokens_after >= count_before) {
          throw fail("'" + item + "' does not reduce the count " + std::to_string(count_before));
        }
      }
      count_before = block.tokens_after;
    }
    blocks.push_back(block);
    if (comma == text.size()) break;
  }
  return blocks;
}

std::string BlockScheduleString(const std::vector<BlockSpec>& blocks) {
  std::string text;
  for (const BlockSpec& block : blocks) {
    if (!text.empty()) text += ',';
    text += block.kind == BlockKind::kPlain ? 'A' : block.kind == BlockKind::kMerge ? 'B' : 'C';
    if (block.tokens_after > 0) text += std::to_string(block.tokens_after);
  }
  return text;
}

std::vector<int> TokenCountsAfterBlocks(const std::vector<BlockSpec>& blocks, int tokens_in) {
  std::vector<int> counts;
  int count = tokens_in;
  for (const BlockSpec& block : blocks) {
    if (block.kind != BlockKind::kPlain && block.tokens_after > 0) {
      count = std::min(count, block.tokens_after);  // tokens_after >= 1 (ParseBlockSchedule)
    }
    counts.push_back(count);
  }
  return counts;
}

std::string DefaultBlockSchedule(ModelVariant variant) {
  std::string schedule = kGosSchedule;
  switch (variant) {
    case ModelVariant::kGos:
      return schedule;
    case ModelVariant::kMerge:
      std::replace(schedule.begin(), schedule.end(), 'C', 'B');
      return schedule;
    case ModelVariant::kPrune:
      std::replace(schedule.begin(), schedule.end(), 'B', 'C');
      return schedule;
    default:
      return "A,A,A,A,A,A,A";
  }
}

const std::vector<ModelConfigField>& ModelConfigIntFields() {
  // Ranges: the least the network can be built with, and about 8x the paper config at most.
  static const std::vector<ModelConfigField> fields = {
      {"image_size_px", &ModelConfig::image_size_px, 8, 1024},
      {"dim", &ModelConfig::dim, 1, 2048},
      {"heads", &ModelConfig::heads, 1, 64},
      {"mlp_ratio", &ModelConfig::mlp_ratio, 1, 16},
      {"num_views", &ModelConfig::num_views, 1, 16},
      {"max_segments", &ModelConfig::max_segments, 1, 64},
      {"mask_crop_px", &ModelConfig::mask_crop_px, 1, 256},
      {"mask_patch_px", &ModelConfig::mask_patch_px, 1, 256},
      {"mask_stem_channels", &ModelConfig::mask_stem_channels, 1, 256},
      {"mask_encoder_dim", &ModelConfig::mask_encoder_dim, 1, 1024},
      {"mask_encoder_layers", &ModelConfig::mask_encoder_layers, 0, 16},
      {"per_view_layers", &ModelConfig::per_view_layers, 0, 16},
      {"cross_view_layers", &ModelConfig::cross_view_layers, 0, 16},
      {"layers_per_block", &ModelConfig::layers_per_block, 1, 16},
      {"grid_patch_px", &ModelConfig::grid_patch_px, 1, 1024},
      {"heatmap_size_px", &ModelConfig::heatmap_size_px, 1, 1024},
      {"decoder_stages", &ModelConfig::decoder_stages, 0, 10},
      {"decoder_channels", &ModelConfig::decoder_channels, 1, 1024},
      {"decoder_features", &ModelConfig::decoder_features, 1, 256},
      {"decoder_boxes", &ModelConfig::decoder_boxes, 0, 1},
      {"fine_zoom", &ModelConfig::fine_zoom, 0, 8},
      {"anchor_head", &ModelConfig::anchor_head, 0, 1},
      {"anchor_gate_mm", &ModelConfig::anchor_gate_mm, 0, 1000},
      {"anchor_heatmap_product", &ModelConfig::anchor_heatmap_product, 0, 1},
      {"anchor_frame", &ModelConfig::anchor_frame, 0, 2},
      {"anchor_frame_input", &ModelConfig::anchor_frame_input, 0, 1},
      {"gripper_open_margin_tenths", &ModelConfig::gripper_open_margin_tenths, 0, 100},
      {"translation_views", &ModelConfig::translation_views, 1, 16},
      {"head_hidden", &ModelConfig::head_hidden, 1, 4096},
      {"workspace_grid", &ModelConfig::workspace_grid, 1, 128},
      {"rotation_bins", &ModelConfig::rotation_bins, 1, 720},
      {"proprio_dim", &ModelConfig::proprio_dim, 1, 64},
      {"text_dim", &ModelConfig::text_dim, 1, 2048},
      {"max_text_tokens", &ModelConfig::max_text_tokens, 1, 256},
  };
  return fields;
}

void ValidateModelConfig(const ModelConfig& config, const std::string& source_name) {
  const auto refuse = [&](const std::string& problem) {
    throw InputError(source_name + ": config: " + problem);
  };
  for (const ModelConfigField& field : ModelConfigIntFields()) {
    const int value = config.*field.member;
    if (value < field.min_value || value > field.max_value) {
      refuse(std::string(field.name) + " is " + std::to_string(value) + " (expected " +
             std::to_string(field.min_value) + " to " + std::to_string(field.max_value) + ")");
    }
  }
  // The sizes GosNetImpl checks with GOS_CHECK (an abort), refused here as bad input instead.
  if (config.mask_crop_px % config.mask_patch_px != 0) {
    refuse("mask_crop_px is not a multiple of mask_patch_px");
  }
  if (config.heatmap_size_px % (1 << config.decoder_stages) != 0) {
    refuse("heatmap_size_px is not a multiple of 2^decoder_stages");
  }
  if (config.translation_views > config.num_views) refuse("translation_views > num_views");
  if (config.dim % config.heads != 0) refuse("dim is not a multiple of heads");
  // The attention inside a mask and in the text encoder take their head counts from the width
  // (policy/torch_network.cc): mask_encoder_dim / 32 and text_dim / 16, at least 1.
  if (config.mask_encoder_layers > 0 && config.mask_encoder_dim % MaskEncoderHeads(config) != 0) {
    refuse("mask_encoder_dim is not a multiple of its head count (mask_encoder_dim / 32)");
  }
  if (config.text_dim % std::max(1, config.text_dim / 16) != 0) {
    refuse("text_dim is not a multiple of its head count (text_dim / 16)");
  }
  if (config.grid_patch_px > config.image_size_px) refuse("grid_patch_px > image_size_px");
  if (config.anchor_gate_mm > 0 && config.anchor_head == 0)
    refuse("anchor_gate_mm needs anchor_head");
  if (config.anchor_heatmap_product > 0 && config.anchor_head == 0)
    refuse("anchor_heatmap_product needs anchor_head");
  if (config.anchor_frame > 0 && config.anchor_head == 0) refuse("anchor_frame needs anchor_head");
  if (config.anchor_frame_input > 0 && config.anchor_frame == 0)
    refuse("anchor_frame_input needs anchor_frame");
  // Every field in range can still multiply up to a network no machine holds.
  for (const ModelVariant variant : kAllModelVariants) {
    const double gflops =
        CountFlops(variant, config, config.num_views, config.max_segments).total_gflops;
    if (!(gflops <= kMaxConfigGflops)) {
      char text[160];
      std::snprintf(text, sizeof(text),
                    "the %s network would cost %.3g GFLOPs per sample (at most %g)",
                    ModelVariantName(variant), gflops, kMaxConfigGflops);
      refuse(text);
    }
  }
}

ModelConfig SmallConfig() {
  ModelConfig config;  // the defaults in model_config.h are the small config
  config.name = "small";
  return config;
}

ModelConfig SmallBoxesConfig() {
  ModelConfig config;
  config.name = "small_boxes";
  // 48 cells as in small: the position comes from the boxes; 96 would cost 2.4x the training
  // time (6.9 against 16.8 samples/s on 2 cores, the resampled maps' memory traffic).
  config.decoder_boxes = 1;
  config.decoder_stages = 1;  // local maps of 12 x 12 around each box
  config.decoder_channels = 64;
  return config;
}

namespace {

// `base` under another name with one int field set: most named configs differ from their base
// by a single field.
ModelConfig WithField(ModelConfig base, const char* name, int ModelConfig::*field, int value) {
  base.name = name;
  base.*field = value;
  return base;
}

}  // namespace

ModelConfig SmallFineConfig() {
  // The 192 px renders' 96 px windows: heatmap cells of 16-18 mm.
  return WithField(SmallConfig(), "small_fine", &ModelConfig::fine_zoom, 2);
}

ModelConfig SmallAnchorConfig() {
  return WithField(SmallConfig(), "small_anchor", &ModelConfig::anchor_head, 1);
}

ModelConfig SmallAnchorGatedConfig() {
  return WithField(SmallAnchorConfig(), "small_anchor_gated", &ModelConfig::anchor_gate_mm, 60);
}

ModelConfig SmallAnchorProductConfig() {
  return WithField(SmallAnchorConfig(), "small_anchor_product",
                   &ModelConfig::anchor_heatmap_product, 1);
}

ModelConfig SmallAnchorYawConfig() {
  return WithField(SmallAnchorConfig(), "small_anchor_yaw", &ModelConfig::anchor_frame, 1);
}

ModelConfig SmallAnchorYawFixedConfig() {
  return WithField(SmallAnchorConfig(), "small_anchor_yaw_fixed", &ModelConfig::anchor_frame, 2);
}

ModelConfig SmallAnchorFramedConfig() {
  return WithField(SmallAnchorYawFixedConfig(), "small_anchor_framed",
                   &ModelConfig::anchor_frame_input, 1);
}

ModelConfig PaperConfig() {
  ModelConfig config;
  config.name = "paper";
  config.image_size_px = 192;
  config.dim = 256;
  config.heads = 8;
  config.mlp_ratio = 4;
  config.mask_crop_px = 32;
  config.mask_patch_px = 8;
  config.mask_stem_channels = 16;
  config.mask_encoder_dim = 64;
  config.mask_encoder_layers = 2;
  config.per_view_layers = 2;
  config.cross_view_layers = 2;
  config.layers_per_block = 1;
  config.grid_patch_px = 32;  // 6 x 6 cells, as in the small config
  config.heatmap_size_px = 96;
  config.decoder_channels = 128;
  config.decoder_features = 16;
  config.head_hidden = 256;
  config.workspace_grid = 64;
  config.text_dim = 256;
  return config;
}

namespace {

struct NamedConfig {
  const char* name;
  ModelConfig (*make)();
};
constexpr NamedConfig kNamedConfigs[] = {{"small", SmallConfig},
                                         {"small_boxes", SmallBoxesConfig},
                                         {"small_fine", SmallFineConfig},
                                         {"small_anchor", SmallAnchorConfig},
                                         {"small_anchor_gated", SmallAnchorGatedConfig},
                                         {"small_anchor_product", SmallAnchorProductConfig},
                                         {"small_anchor_yaw", SmallAnchorYawConfig},
                                         {"small_anchor_yaw_fixed", SmallAnchorYawFixedConfig},
                                         {"small_anchor_framed", SmallAnchorFramedConfig},
                                         {"paper", PaperConfig}};

}  // namespace

bool IsNamedModelConfig(const std::string& name) {
  for (const NamedConfig& entry : kNamedConfigs) {
    if (name == entry.name) return true;
  }
  return false;
}

std::string NamedModelConfigList() {
  std::string known;
  for (const NamedConfig& entry : kNamedConfigs) {
    if (!known.empty()) known += ", ";
    known += entry.name;
  }
  return known;
}

ModelConfig ParseModelConfig(const std::string& name) {
  for (const NamedConfig& entry : kNamedConfigs) {
    if (name == entry.name) return entry.make();
  }
  throw InputError("unknown config '" + name + "' (known: " + NamedModelConfigList() + ")");
}

}  // namespace gos
