#include "policy/flops.h"

#include <algorithm>

#include "base/error.h"

namespace gos {

namespace {

// Multiply-adds -> FLOPs.
constexpr double kFlopsPerMac = 2.0;
constexpr double kMacsPerBackProjectionSample = 16;  // 3x4 projection + 4 bilinear taps

double AttentionFlops(double tokens, double dim) {
  // qkv and output projections, q k^T and p v.
  return kFlopsPerMac * (4 * tokens * dim * dim + 2 * tokens * tokens * dim);
}

double MlpFlops(double tokens, double dim, double mlp_ratio) {
  return kFlopsPerMac * 2 * tokens * dim * dim * mlp_ratio;
}

}  // namespace

double TransformerLayerFlops(double tokens, double dim, double mlp_ratio) {
  return AttentionFlops(tokens, dim) + MlpFlops(tokens, dim, mlp_ratio);
}

int GridSide(const ModelConfig& config) {
  return std::max(1, config.image_size_px / config.grid_patch_px);
}

int GridTokensPerView(const ModelConfig& config) { return GridSide(config) * GridSide(config); }

bool UsesGridDecoder(ModelVariant variant) { return !UsesSegments(variant); }

int GridDecoderUpsampling(const ModelConfig& config) {
  const int side = GridSide(config);
  if (config.heatmap_size_px % side != 0) {
    throw InputError("config: heatmap_size_px " + std::to_string(config.heatmap_size_px) +
                     " is not a multiple of the token grid's side " + std::to_string(side) +
                     " (default, clip)");
  }
  return config.heatmap_size_px / side;
}

int MaskEncoderHeads(const ModelConfig& config) {
  return std::max(1, config.mask_encoder_dim / 32);
}

std::vector<int> DecoderChannels(const ModelConfig& config) {
  std::vector<int> channels = {config.decoder_channels};
  for (int stage = 0; stage < config.decoder_stages; ++stage) {
    channels.push_back(std::max(config.decoder_features, channels.back() / 2));
  }
  return channels;
}

int DecoderGrid(const ModelConfig& config) {
  if (config.decoder_boxes != 0) return kBoxDecoderGrid;
  return std::max(1, config.heatmap_size_px >> config.decoder_stages);
}

int BoxDecoderPaintedSegments(ModelVariant variant, int tokens_per_view) {
  const std::vector<BlockSpec> blocks = ParseBlockSchedule(DefaultBlockSchedule(variant));
  const std::vector<int> counts = TokenCountsAfterBlocks(blocks, tokens_per_view);
  int painted = tokens_per_view, count_in = tokens_per_view;
  for (size_t b = 0; b < blocks.size(); ++b) {
    if (blocks[b].kind == BlockKind::kPrune) painted -= count_in - counts[b];
    count_in = counts[b];
  }
  return std::max(0, painted);
}

FlopReport CountFlops(ModelVariant variant, const ModelConfig& config, int num_views,
                      int tokens_per_view) {
  GOS_CHECK(num_views > 0 && tokens_per_view >= 0);
  FlopReport report;
  report.model = ModelVariantName(variant);
  report.config = config.name;
  report.num_views = num_views;
  const int tokens = UsesSegments(variant) ? tokens_per_view : GridTokensPerView(config);
  report.tokens_per_view = tokens;
  const auto add = [&](const std::string& module, double flops) {
    report.modules.push_back({module, flops / 1e9});
  };
  const double V = num_views, S = tokens, D = config.dim, r = config.mlp_ratio;
  const double masks = V * S;

  // 1. Mask encoder, per token.
  const double crop = config.mask_crop_px, patch = config.mask_patch_px;
  const double patches = (crop / patch) * (crop / patch);
  const double channels_in = variant == ModelVariant::kClip ? 6 : 5;
  const double stem = config.mask_stem_channels, width = config.mask_encoder_dim;
  add("mask_encoder.stem", kFlopsPerMac * masks * crop * crop * channels_in * stem);
  add("mask_encoder.patchify", kFlopsPerMac * masks * patches * patch * patch * stem * width);
  add("mask_encoder.layers",
      masks * config.mask_encoder_layers * TransformerLayerFlops(patches, width, r));
  add("mask_encoder.out", kFlopsPerMac * masks * width * D);
  add("embeddings", kFlopsPerMac * (masks * 4 * D + config.proprio_dim * D + D * D));

  // 2. Across the tokens of a view, then across all views.
  add("per_view_layers", V * config.per_view_layers * TransformerLayerFlops(S, D, r));
  add("cross_view_layers", config.cross_view_layers * TransformerLayerFlops(V * S, D, r));

  // 3. Text encoder (padded to max_text_tokens), then the object encoder per view.
  const double text_tokens = config.max_text_tokens, text_dim = config.text_dim;
  add("text_encoder",
      TransformerLayerFlops(text_tokens, text_dim, r) + kFlopsPerMac * text_dim * D);
  const std::vector<BlockSpec> blocks = ParseBlockSchedule(DefaultBlockSchedule(variant));
  const std::vector<int> counts = TokenCountsAfterBlocks(blocks, tokens);
  int count_in = tokens;
  for (size_t b = 0; b < blocks.size(); ++b) {
    const double in = count_in, out = counts[b];
    double flops = AttentionFlops(in + 1, D) + MlpFlops(out + 1, D, r);
    if (blocks[b].kind == BlockKind::kMerge && out < in) {
      const double groups = std::min(out, in - out);
      flops += kFlopsPerMac * (in * in * D + in * D + groups * D * D);
    }
    flops += (config.layers_per_block - 1) * TransformerLayerFlops(out + 1, D, r);
    add("blocks." + std::to_string(b) + "." + BlockKindName(blocks[b].kind), V * flops);
    count_in = counts[b];
  }

  // 4. The decoder on the translation views.
  const double views_t = std::min(config.translation_views, num_views);
  const double H = config.heatmap_size_px, F = config.decoder_features;
  if (UsesGridDecoder(variant)) {
    // Per view: the grid's cells to channels, then from them the convex-upsampling weights (9
    // per pixel) and the features at grid resolution; each pixel the weighted sum of 9 cells'
    // features; the 3x3 conv of the features gives the heatmap.
    const double cells = GridTokensPerView(config), C = config.decoder_channels;
    const double u = GridDecoderUpsampling(config);
    add("decoder.grid", kFlopsPerMac * views_t * cells * (D * C + C * 9 * u * u + C * F));
    add("decoder.upsample", kFlopsPerMac * views_t * (H * H * 9 * F + H * H * 9 * F));
  } else {
    // Per-token (or, box decoder, per painted segment and the goal token) local decoder, then
    // compositing; the box decoder also maps each segment's pre-block token (D x D) and
    // resamples each local map bilinearly (4 taps a channel) into the heatmap.
    const bool boxes = config.decoder_boxes != 0;
    const double painters =
        boxes ? views_t * (BoxDecoderPaintedSegments(variant, tokens) + 1) : views_t * count_in;
    const std::vector<int> channels = DecoderChannels(config);
    double side = DecoderGrid(config);
    double per_token = D * channels[0] * side * side;
    for (size_t stage = 1; stage < channels.size(); ++stage) {
      per_token += side * side * channels[stage - 1] * 4 * channels[stage];  // 1x1 -> shuffle
      side *= 2;
      per_token += side * side * 9 * channels[stage] * channels[stage];  // 3x3 refine
    }
    per_token += side * side * channels.back() * (F + 1);
    if (boxes) per_token += D * D + H * H * (F + 1) * 4;
    add("decoder.tokens", kFlopsPerMac * painters * per_token);
    add("decoder.composite", kFlopsPerMac * (painters * F * H * H + views_t * H * H * 9 * F));
  }

  // 5. Heads and the back-projection.
  const double head_in = V * D + views_t * F + D;
  const double head_out = 3.0 * config.rotation_bins + 4;
  add("head", kFlopsPerMac * (views_t * F * H * H + head_in * config.head_hidden +
                              config.head_hidden * head_out));
  if (config.anchor_head != 0) {  // computed densely over every slot of a translation view
    add("anchor",
        kFlopsPerMac * views_t * S * ((3 * D + 3) * config.head_hidden + config.head_hidden * 4));
  }
  const double grid = config.workspace_grid;
  add("translation.backprojection",
      kFlopsPerMac * grid * grid * grid * views_t * kMacsPerBackProjectionSample);

  for (const ModuleFlops& module : report.modules) report.total_gflops += module.gflops;
  if (config.fine_zoom > 0) {
    // The coarse-to-fine second pass (policy/fine_pass.h) runs the whole network again.
    report.modules.push_back({"fine_pass", report.total_gflops});
    report.total_gflops *= 2;
  }
  return report;
}

}  // namespace gos
