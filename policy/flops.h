// Analytic FLOP count of one forward pass of the network (policy/network.h), per module, for
// one sample. One multiply-add = 2 FLOPs; counted: linear layers, convolutions, attention's
// two matrix products, the merge's cosine similarity and weighted sums, the decoder's
// compositing, the back-projection's projections and bilinear taps. Not counted: biases,
// normalisation, activations, softmax, embedding look-ups (all O(elements), not O(weights)).
// Torch-free; the shape helpers below are the ones the network is built from.
#pragma once

#include <string>
#include <vector>

#include "policy/model_config.h"

namespace gos {

struct ModuleFlops {
  std::string module;  // e.g. "mask_encoder.patchify", "blocks.0.merge"
  double gflops = 0;
};

struct FlopReport {
  std::string model, config;
  int num_views = 0, tokens_per_view = 0;  // tokens entering the network per view
  std::vector<ModuleFlops> modules;
  double total_gflops = 0;
};

// Counts for `num_views` views of `tokens_per_view` tokens each (segments; default and clip
// always use GridTokensPerView(config) and ignore it); with fine_zoom > 0 one more module,
// "fine_pass", the same again (the second pass). A merge block is counted with the most
// groups it can form (min(out, in - out)) going through its map.
FlopReport CountFlops(ModelVariant variant, const ModelConfig& config, int num_views = 6,
                      int tokens_per_view = 20);

// FLOPs (not GFLOPs) of one pre-norm transformer layer over `tokens` tokens of width `dim`.
double TransformerLayerFlops(double tokens, double dim, double mlp_ratio);

// Shapes shared with the network:
// tokens of a default/clip view: GridSide(config)^2 grid cells, G = image_size_px / grid_patch_px
// (at least 1) per side;
int GridTokensPerView(const ModelConfig& config);
int GridSide(const ModelConfig& config);
// default and clip decode with the grid decoder (RVT's: the view's token grid as one feature
// map, convex-upsampled once per view), the segment variants with the per-token decoder;
bool UsesGridDecoder(ModelVariant variant);
// the grid decoder's upsampling factor heatmap_size_px / G; throws InputError("config:
// heatmap_size_px H is not a multiple of the token grid's side G (default, clip)") otherwise;
int GridDecoderUpsampling(const ModelConfig& config);
// heads of the transformer inside a mask: mask_encoder_dim / 32, at least 1 (fewer heads:
// fewer of the small per-mask GEMMs that LibTorch's CPU bmm runs one by one);
int MaskEncoderHeads(const ModelConfig& config);
// channels of the per-token decoder from the coarse map to heatmap size (decoder_stages + 1
// entries): decoder_channels, halving each stage, never below decoder_features;
std::vector<int> DecoderChannels(const ModelConfig& config);
// side of the decoder's coarse map: heatmap_size_px / 2^decoder_stages, or with the box decoder
// (decoder_boxes = 1) kBoxDecoderGrid, whatever the heatmap's size.
int DecoderGrid(const ModelConfig& config);

// The box decoder (ModelConfig::decoder_boxes): each painted segment's local map covers its
// bounding box widened by kBoxDecoderMargin of its size on every side, and at least
// kBoxDecoderMinSize of the view per axis (a pre-grasp pose lies beside its part, not on it).
inline constexpr int kBoxDecoderGrid = 6;
inline constexpr double kBoxDecoderMargin = 0.5;
inline constexpr double kBoxDecoderMinSize = 0.25;
// Segments the box decoder paints per view at most: the segments entering the blocks less one
// per token a prune block drops (each dropped token takes at least one segment with it).
int BoxDecoderPaintedSegments(ModelVariant variant, int tokens_per_view);

}  // namespace gos
