// The network's modules and forward pass (design: policy/network.h), and the padded batch.
//
// Sections: 1. batch building (crops, boxes, text)  2. attention and transformer layers
//           3. GosNet construction  4. forward: encoders, object encoder, decoder, heads
#include "policy/torch_network.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include <ATen/ATen.h>
#include <ATen/Parallel.h>

#include "base/error.h"
#include "policy/anchor_parts.h"
#include "policy/flops.h"

namespace gos {

namespace {

// ---- 1. Batch building ------------------------------------------------------------------

// A token's box in frame pixels (continuous, max exclusive) and its mask (null: all ones).
struct TokenBox {
  double x0, y0, x1, y1;
  const std::vector<uint8_t>* mask = nullptr;
  int segment_id = 0;
};

std::vector<TokenBox> ViewTokenBoxes(const PolicyView& view, bool grid, const ModelConfig& config) {
  std::vector<TokenBox> boxes;
  const int width = view.frame.width, height = view.frame.height;
  if (grid) {
    const int side = std::max(1, config.image_size_px / config.grid_patch_px);
    for (int row = 0; row < side; ++row) {
      for (int col = 0; col < side; ++col) {
        boxes.push_back({static_cast<double>(col) * width / side,
                         static_cast<double>(row) * height / side,
                         static_cast<double>(col + 1) * width / side,
                         static_cast<double>(row + 1) * height / side, nullptr, row * side + col});
      }
    }
    return boxes;
  }
  const size_t count = std::min<size_t>(view.segments.size(), config.max_segments);
  for (size_t i = 0; i < count; ++i) {
    const Segment& segment = view.segments[i];
    if (segment.mask.size() != static_cast<size_t>(width) * height) {
      throw InputError("policy input: segment " + std::to_string(segment.id) + " has a mask of " +
                       std::to_string(segment.mask.size()) + " pixels, the frame " +
                       std::to_string(width * height));
    }
    const auto& b = segment.bbox_px;
    const double x0 = std::clamp(b[0], 0, width - 1), y0 = std::clamp(b[1], 0, height - 1);
    const double x1 = std::clamp<double>(b[2], x0 + 1, width);
    const double y1 = std::clamp<double>(b[3], y0 + 1, height);
    boxes.push_back({x0, y0, x1, y1, &segment.mask, segment.id});
  }
  return boxes;
}

// Writes one token's crop [channels, crop, crop] at `out`.
void FillCrop(const PolicyView& view, const TokenBox& box, int crop, bool relevance_channel,
              float* out) {
  const RgbdFrame& frame = view.frame;
  const int width = frame.width, height = frame.height;
  const size_t plane = static_cast<size_t>(crop) * crop;
  const bool has_relevance = !view.relevance.empty();
  for (int oy = 0; oy < crop; ++oy) {
    const double sy = box.y0 + (oy + 0.5) * (box.y1 - box.y0) / crop;
    const double fy = std::clamp(sy - 0.5, 0.0, height - 1.0);
    const int y0 = static_cast<int>(fy), y1 = std::min(y0 + 1, height - 1);
    const double ay = fy - y0;
    const int my = std::clamp(static_cast<int>(sy), 0, height - 1);
    for (int ox = 0; ox < crop; ++ox) {
      const double sx = box.x0 + (ox + 0.5) * (box.x1 - box.x0) / crop;
      const double fx = std::clamp(sx - 0.5, 0.0, width - 1.0);
      const int x0 = static_cast<int>(fx), x1 = std::min(x0 + 1, width - 1);
      const double ax = fx - x0;
      const size_t i00 = static_cast<size_t>(y0) * width + x0,
                   i01 = static_cast<size_t>(y0) * width + x1;
      const size_t i10 = static_cast<size_t>(y1) * width + x0,
                   i11 = static_cast<size_t>(y1) * width + x1;
      const double w00 = (1 - ay) * (1 - ax), w01 = (1 - ay) * ax, w10 = ay * (1 - ax),
                   w11 = ay * ax;
      const size_t o = static_cast<size_t>(oy) * crop + ox;
      for (int c = 0; c < 3; ++c) {
        const double value = w00 * frame.rgb[i00 * 3 + c] + w01 * frame.rgb[i01 * 3 + c] +
                             w10 * frame.rgb[i10 * 3 + c] + w11 * frame.rgb[i11 * 3 + c];
        out[c * plane + o] = static_cast<float>((value / 255.0 - 0.5) * 2.0);
      }
      const auto depth = [&](size_t i) {
        const float d = frame.depth_m[i];
        return d > 0 ? std::min(d, 4.0f) / 2.0 : 0.0;
      };
      out[3 * plane + o] = static_cast<float>(w00 * depth(i00) + w01 * depth(i01) +
                                              w10 * depth(i10) + w11 * depth(i11));
      const int mx = std::clamp(static_cast<int>(sx), 0, width - 1);
      out[4 * plane + o] = box.mask == nullptr
                               ? 1.0f
                               : ((*box.mask)[static_cast<size_t>(my) * width + mx] ? 1.0f : 0.0f);
      if (relevance_channel) {
        const auto& r = view.relevance;
        out[5 * plane + o] =
            has_relevance
                ? static_cast<float>(w00 * r[i00] + w01 * r[i01] + w10 * r[i10] + w11 * r[i11])
                : 0.0f;
      }
    }
  }
}

// linear(x) over the last dimension as one addmm (bias fused) on the flattened leading dims.
at::Tensor Affine(const torch::nn::Linear& linear, const at::Tensor& x) {
  const int64_t in = x.size(-1);
  std::vector<int64_t> sizes = x.sizes().vec();
  sizes.back() = linear->weight.size(0);
  return at::addmm(linear->bias, x.reshape({-1, in}), linear->weight.t()).view(sizes);
}

torch::nn::ModuleList MakeLayers(int count, int dim, int heads, int mlp_ratio) {
  torch::nn::ModuleList layers;
  for (int i = 0; i < count; ++i) layers->push_back(TransformerLayer(dim, heads, mlp_ratio));
  return layers;
}

at::Tensor RunLayers(const torch::nn::ModuleList& layers, at::Tensor x,
                     const at::Tensor& key_valid) {
  const at::Tensor key_bias = KeyBias(key_valid);
  for (const auto& layer : *layers) x = layer->as<TransformerLayerImpl>()->forward(x, key_bias);
  return x;
}

}  // namespace

PolicyBatch BuildPolicyBatch(const std::vector<PolicySample>& samples, ModelVariant variant,
                             const ModelConfig& config, const TextTokenizer& tokenizer) {
  const bool grid = !UsesSegments(variant);
  const bool relevance_channel = variant == ModelVariant::kClip;
  const int channels = relevance_channel ? 6 : 5;
  const int crop = config.mask_crop_px;
  PolicyBatch batch;
  batch.num_samples = static_cast<int>(samples.size());
  batch.num_views = config.num_views;
  const int B = batch.num_samples, V = batch.num_views;
  if (B == 0) throw InputError("policy input: no samples");

  std::vector<std::vector<std::vector<TokenBox>>> boxes(B);
  int slots = 1;
  for (int b = 0; b < B; ++b) {
    const PolicySample& sample = samples[b];
    if (static_cast<int>(sample.views.size()) != V) {
      throw InputError("policy input: sample " + std::to_string(b) + " has " +
                       std::to_string(sample.views.size()) + " views, the model " +
                       std::to_string(V));
    }
    if (static_cast<int>(sample.proprio.size()) != config.proprio_dim) {
      throw InputError("policy input: sample " + std::to_string(b) + " has " +
                       std::to_string(sample.proprio.size()) + " proprio values, the model " +
                       std::to_string(config.proprio_dim));
    }
    for (int v = 0; v < V; ++v) {
      const PolicyView& view = sample.views[v];
      const size_t pixels = static_cast<size_t>(view.frame.width) * view.frame.height;
      if (view.frame.width != view.camera.width || view.frame.height != view.camera.height ||
          pixels == 0 || view.frame.rgb.size() != pixels * 3 ||
          view.frame.depth_m.size() != pixels) {
        throw InputError("policy input: view " + std::to_string(v) + " of sample " +
                         std::to_string(b) + ": frame size does not match its camera");
      }
      if (!view.relevance.empty() && view.relevance.size() != pixels) {
        throw InputError("policy input: view " + std::to_string(v) +
                         ": relevance map size does not match the frame");
      }
      if (relevance_channel && view.relevance.empty()) batch.relevance_missing = true;
      boxes[b].push_back(ViewTokenBoxes(view, grid, config));
      slots = std::max(slots, static_cast<int>(boxes[b].back().size()));
    }
  }
  batch.slots = slots;
  const int S = slots;

  int64_t num_tokens = 0;
  for (const auto& sample_boxes : boxes) {
    for (const auto& view_boxes : sample_boxes) num_tokens += view_boxes.size();
  }
  batch.crops = at::zeros({num_tokens, channels, crop, crop}, at::kFloat);
  batch.boxes = at::zeros({B, V, S, 4}, at::kFloat);
  batch.valid = at::zeros({B, V, S}, at::kBool);
  std::vector<int64_t> crop_index;
  crop_index.reserve(num_tokens);
  float* crops = batch.crops.data_ptr<float>();
  float* box_data = batch.boxes.data_ptr<float>();
  bool* valid = batch.valid.data_ptr<bool>();
  const size_t crop_size = static_cast<size_t>(channels) * crop * crop;
  batch.segment_ids.assign(B, std::vector<std::vector<int>>(V));
  struct CropJob {
    const PolicyView* view;
    const TokenBox* box;
  };
  std::vector<CropJob> jobs;
  jobs.reserve(num_tokens);
  for (int b = 0; b < B; ++b) {
    for (int v = 0; v < V; ++v) {
      const PolicyView& view = samples[b].views[v];
      for (size_t s = 0; s < boxes[b][v].size(); ++s) {
        const TokenBox& box = boxes[b][v][s];
        const int64_t flat = (static_cast<int64_t>(b) * V + v) * S + s;
        jobs.push_back({&view, &box});
        crop_index.push_back(flat);
        float* out = box_data + flat * 4;
        out[0] = static_cast<float>(box.x0 / view.frame.width);
        out[1] = static_cast<float>(box.y0 / view.frame.height);
        out[2] = static_cast<float>(box.x1 / view.frame.width);
        out[3] = static_cast<float>(box.y1 / view.frame.height);
        valid[flat] = true;
        batch.segment_ids[b][v].push_back(box.segment_id);
        const std::vector<int>& forced = view.forced_kept_segment_ids;
        if (std::find(forced.begin(), forced.end(), box.segment_id) != forced.end()) {
          if (!batch.forced_kept.defined()) batch.forced_kept = at::zeros({B, V, S}, at::kBool);
          batch.forced_kept.data_ptr<bool>()[flat] = true;
        }
      }
    }
  }
  at::parallel_for(0, num_tokens, 8, [&](int64_t begin, int64_t end) {
    for (int64_t m = begin; m < end; ++m) {
      FillCrop(*jobs[m].view, *jobs[m].box, crop, relevance_channel, crops + m * crop_size);
    }
  });
  batch.crop_index = at::tensor(crop_index, at::kLong);

  batch.proprio = at::zeros({B, config.proprio_dim}, at::kFloat);
  const int T = config.max_text_tokens;
  batch.text_ids = at::full({B, T}, TextTokenizer::kPad, at::kLong);
  batch.text_valid = at::zeros({B, T}, at::kBool);
  batch.fine_pass = at::zeros({B}, at::kFloat);
  batch.centroids = at::zeros({B, V, S, 3}, at::kFloat);
  batch.centroid_valid = at::zeros({B, V, S}, at::kBool);
  const bool yaw_frames = !grid && config.anchor_frame != 0;
  if (yaw_frames) {
    batch.segment_yaw = at::zeros({B, V, S, 2}, at::kFloat);
    batch.segment_has_frame = at::zeros({B, V, S}, at::kFloat);
  }
  if (!grid) {
    float* centroid = batch.centroids.data_ptr<float>();
    bool* centroid_valid = batch.centroid_valid.data_ptr<bool>();
    float* yaw = yaw_frames ? batch.segment_yaw.data_ptr<float>() : nullptr;
    float* has_frame = yaw_frames ? batch.segment_has_frame.data_ptr<float>() : nullptr;
    for (int b = 0; b < B; ++b) {
      for (int v = 0; v < V; ++v) {
        const PolicyView& view = samples[b].views[v];
        for (size_t s = 0; s < boxes[b][v].size(); ++s) {
          const int64_t flat = (static_cast<int64_t>(b) * V + v) * S + s;
          if (yaw) yaw[flat * 2] = 1.0f;  // world axes unless the segment has a frame
          const Eigen::Vector3d& c_W = view.segments[s].centroid_W;
          if (!c_W.allFinite()) continue;
          for (int axis = 0; axis < 3; ++axis)
            centroid[flat * 3 + axis] = static_cast<float>(c_W[axis]);
          centroid_valid[flat] = true;
          if (!yaw || v >= config.translation_views) continue;
          const std::optional<Eigen::Matrix3d> frame_W = SegmentYawFrame(
              view, view.segments[s], static_cast<AnchorOffsetFrame>(config.anchor_frame));
          if (!frame_W) continue;
          yaw[flat * 2] = static_cast<float>((*frame_W)(0, 0));
          yaw[flat * 2 + 1] = static_cast<float>((*frame_W)(1, 0));
          has_frame[flat] = 1.0f;
        }
      }
    }
  }
  for (int b = 0; b < B; ++b) {
    if (samples[b].fine_pass) batch.fine_pass[b] = 1.0f;
    for (int i = 0; i < config.proprio_dim; ++i) {
      batch.proprio[b][i] = static_cast<float>(samples[b].proprio[i]);
    }
    const std::vector<int> ids = tokenizer.Encode(samples[b].language, T);
    for (size_t i = 0; i < ids.size(); ++i) {
      batch.text_ids[b][i] = ids[i];
      batch.text_valid[b][i] = true;
    }
  }
  return batch;
}

// ---- 2. Attention and transformer layers -----------------------------------------------

at::Tensor KeyBias(const at::Tensor& key_valid) {
  if (!key_valid.defined()) return at::Tensor();
  return at::zeros(key_valid.sizes(), at::kFloat)
      .masked_fill(key_valid.logical_not(), -1e9)
      .view({key_valid.size(0), 1, 1, key_valid.size(1)});
}

AttentionImpl::AttentionImpl(int dim, int heads) : heads_(heads) {
  GOS_CHECK(heads > 0 && dim % heads == 0);
  qkv_ = register_module("qkv", torch::nn::Linear(dim, 3 * dim));
  proj_ = register_module("proj", torch::nn::Linear(dim, dim));
}

at::Tensor AttentionImpl::forward(const at::Tensor& x, const at::Tensor& key_bias,
                                  at::Tensor* probabilities) {
  const int64_t R = x.size(0), N = x.size(1), D = x.size(2), head_dim = D / heads_;
  // [R, N, 3, h, d] -> 3 x [R, h, N, d]
  const at::Tensor qkv = Affine(qkv_, x).view({R, N, 3, heads_, head_dim}).permute({2, 0, 3, 1, 4});
  at::Tensor scores = at::matmul(qkv[0], qkv[1].transpose(-2, -1));  // [R, h, N, N]
  scores.mul_(1.0 / std::sqrt(static_cast<double>(head_dim)));
  if (key_bias.defined()) scores.add_(key_bias);
  const at::Tensor attention = at::softmax(scores, -1);
  if (probabilities != nullptr) *probabilities = attention;
  const at::Tensor mixed = at::matmul(attention, qkv[2]);  // [R, h, N, d]
  return Affine(proj_, mixed.transpose(1, 2).reshape({R, N, D}));
}

TransformerLayerImpl::TransformerLayerImpl(int dim, int heads, int mlp_ratio) {
  norm1_ = register_module("norm1", torch::nn::LayerNorm(torch::nn::LayerNormOptions({dim})));
  attention_ = register_module("attention", Attention(dim, heads));
  norm2_ = register_module("norm2", torch::nn::LayerNorm(torch::nn::LayerNormOptions({dim})));
  fc1_ = register_module("fc1", torch::nn::Linear(dim, dim * mlp_ratio));
  fc2_ = register_module("fc2", torch::nn::Linear(dim * mlp_ratio, dim));
}

at::Tensor TransformerLayerImpl::AttentionStep(const at::Tensor& x, const at::Tensor& key_bias,
                                               at::Tensor* probabilities) {
  return x + attention_->forward(norm1_->forward(x), key_bias, probabilities);
}

at::Tensor TransformerLayerImpl::MlpStep(const at::Tensor& x) {
  return x + Affine(fc2_, at::gelu(Affine(fc1_, norm2_->forward(x))));
}

// ---- 3. Construction -------------------------------------------------------------------

GosNetImpl::GosNetImpl(ModelVariant variant, const ModelConfig& config, int vocabulary_size)
    : variant_(variant),
      config_(config),
      block_specs_(ParseBlockSchedule(DefaultBlockSchedule(variant))) {
  const int D = config.dim, r = config.mlp_ratio;
  GOS_CHECK(config.mask_crop_px % config.mask_patch_px == 0);
  GOS_CHECK(config.heatmap_size_px % (1 << config.decoder_stages) == 0);
  GOS_CHECK(config.translation_views <= config.num_views);
  const int patches =
      (config.mask_crop_px / config.mask_patch_px) * (config.mask_crop_px / config.mask_patch_px);
  const int width = config.mask_encoder_dim;

  auto mask_encoder = register_module("mask_encoder", std::make_shared<torch::nn::Module>());
  mask_stem_ = mask_encoder->register_module(
      "stem",
      torch::nn::Conv2d(torch::nn::Conv2dOptions(input_channels(), config.mask_stem_channels, 1)));
  mask_patchify_ = mask_encoder->register_module(
      "patchify", torch::nn::Conv2d(torch::nn::Conv2dOptions(config.mask_stem_channels, width,
                                                             config.mask_patch_px)
                                        .stride(config.mask_patch_px)));
  mask_position_ = mask_encoder->register_parameter("position", at::randn({patches, width}) * 0.02);
  mask_layers_ = mask_encoder->register_module(
      "layers", MakeLayers(config.mask_encoder_layers, width, MaskEncoderHeads(config), r));
  mask_norm_ = mask_encoder->register_module(
      "norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({width})));
  mask_out_ = mask_encoder->register_module("out", torch::nn::Linear(width, D));

  box_embedding_ = register_module("box_embedding", torch::nn::Linear(4, D));
  view_embedding_ = register_module("view_embedding", torch::nn::Embedding(config.num_views, D));
  if (config.fine_zoom > 0) {
    // Zero at the start: a network fine-tuned into the second pass begins as the first.
    zoom_embedding_ = register_parameter("zoom_embedding", at::zeros({D}));
  }
  proprio_in_ = register_module("proprio_in", torch::nn::Linear(config.proprio_dim, D));
  proprio_out_ = register_module("proprio_out", torch::nn::Linear(D, D));
  per_view_layers_ =
      register_module("per_view_layers", MakeLayers(config.per_view_layers, D, config.heads, r));
  cross_view_layers_ = register_module("cross_view_layers",
                                       MakeLayers(config.cross_view_layers, D, config.heads, r));

  const int text_dim = config.text_dim;
  text_encoder_ = register_module("text_encoder", std::make_shared<torch::nn::Module>());
  text_embedding_ =
      text_encoder_->register_module("embedding", torch::nn::Embedding(vocabulary_size, text_dim));
  text_position_ = text_encoder_->register_parameter(
      "position", at::randn({config.max_text_tokens, text_dim}) * 0.02);
  text_layers_ = text_encoder_->register_module(
      "layers", MakeLayers(1, text_dim, std::max(1, text_dim / 16), r));
  text_norm_ = text_encoder_->register_module(
      "norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({text_dim})));
  text_out_ = text_encoder_->register_module("out", torch::nn::Linear(text_dim, D));

  auto blocks = register_module("blocks", std::make_shared<torch::nn::Module>());
  for (size_t b = 0; b < block_specs_.size(); ++b) {
    auto block = blocks->register_module(std::to_string(b), std::make_shared<torch::nn::Module>());
    block_layers_.push_back(
        block->register_module("layers", MakeLayers(config.layers_per_block, D, config.heads, r)));
    merge_maps_.push_back(block_specs_[b].kind == BlockKind::kMerge
                              ? block->register_module("merge_map", torch::nn::Linear(D, D))
                              : torch::nn::Linear(nullptr));
  }

  decoder_channel_list_ = DecoderChannels(config);
  decoder_grid_ = DecoderGrid(config);
  decoder_ = register_module("decoder", std::make_shared<torch::nn::Module>());
  if (UsesGridDecoder(variant)) {
    // RVT's decoder: the view's token grid as one feature map, convex-upsampled once.
    grid_side_ = GridSide(config);
    grid_upsampling_ = GridDecoderUpsampling(config);  // InputError when H % G != 0
    const int C = config.decoder_channels, u = grid_upsampling_;
    decoder_coarse_ = decoder_->register_module("coarse", torch::nn::Linear(D, C));
    decoder_mask_ = decoder_->register_module(
        "mask", torch::nn::Conv2d(torch::nn::Conv2dOptions(C, 9 * u * u, 1)));
    decoder_out_ = decoder_->register_module(
        "out", torch::nn::Conv2d(torch::nn::Conv2dOptions(C, config.decoder_features, 1)));
  } else {
    decoder_coarse_ = decoder_->register_module(
        "coarse", torch::nn::Linear(D, decoder_channel_list_[0] * decoder_grid_ * decoder_grid_));
    auto up = decoder_->register_module("up", std::make_shared<torch::nn::Module>());
    auto refine = decoder_->register_module("refine", std::make_shared<torch::nn::Module>());
    for (int stage = 0; stage < config.decoder_stages; ++stage) {
      const int in = decoder_channel_list_[stage], out = decoder_channel_list_[stage + 1];
      decoder_up_.push_back(up->register_module(
          std::to_string(stage), torch::nn::Conv2d(torch::nn::Conv2dOptions(in, 4 * out, 1))));
      decoder_refine_.push_back(refine->register_module(
          std::to_string(stage),
          torch::nn::Conv2d(torch::nn::Conv2dOptions(out, out, 3).padding(1))));
    }
    decoder_out_ = decoder_->register_module(
        "out", torch::nn::Conv2d(torch::nn::Conv2dOptions(decoder_channel_list_.back(),
                                                          config.decoder_features + 1, 1)));
    if (config.decoder_boxes != 0) {
      decoder_skip_ = decoder_->register_module("skip", torch::nn::Linear(D, D));
    }
  }
  decoder_combine_ = decoder_->register_module(
      "combine",
      torch::nn::Conv2d(torch::nn::Conv2dOptions(config.decoder_features, 1, 3).padding(1)));

  head_ = register_module("head", std::make_shared<torch::nn::Module>());
  const int head_in = config.num_views * D + config.translation_views * config.decoder_features + D;
  head_fc1_ = head_->register_module("fc1", torch::nn::Linear(head_in, config.head_hidden));
  head_fc2_ = head_->register_module(
      "fc2", torch::nn::Linear(config.head_hidden, 3 * config.rotation_bins + 4));
  if (config.anchor_head != 0) {
    if (!UsesSegments(variant)) {
      throw InputError(std::string("config ") + config.name + ": the anchor head needs segments (" +
                       ModelVariantName(variant) + " reads a grid of image cells)");
    }
    anchor_ = register_module("anchor",
                              AnchorHead(D, config.head_hidden, config.anchor_frame_input != 0));
  }

  // Embedding tables start small (the default is N(0, 1)).
  {
    at::NoGradGuard no_grad;
    view_embedding_->weight.normal_(0, 0.02);
    text_embedding_->weight.normal_(0, 0.02);
  }
}

// ---- 4. Forward ----------------------------------------------------------------------------

at::Tensor GosNetImpl::EncodeMasks(const PolicyBatch& batch) {
  const int64_t B = batch.num_samples, V = batch.num_views, S = batch.slots, D = config_.dim;
  at::Tensor x = at::gelu(mask_stem_->forward(batch.crops));  // [M, C1, c, c]
  x = mask_patchify_->forward(x);                             // [M, W, c/p, c/p]
  x = x.flatten(2).transpose(1, 2) + mask_position_;          // [M, P, W]
  x = RunLayers(mask_layers_, x, at::Tensor());
  x = Affine(mask_out_, mask_norm_->forward(x).mean(1));  // [M, D]
  at::Tensor tokens = at::zeros({B * V * S, D}, x.options()).index_copy(0, batch.crop_index, x);
  tokens = tokens.view({B, V, S, D}) + Affine(box_embedding_, batch.boxes) +
           view_embedding_->weight.view({1, V, 1, D}) +
           Affine(proprio_out_, at::gelu(Affine(proprio_in_, batch.proprio))).view({B, 1, 1, D});
  if (zoom_embedding_.defined()) {
    tokens = tokens + batch.fine_pass.view({B, 1, 1, 1}) * zoom_embedding_;
  }
  return tokens * batch.valid.unsqueeze(-1).to(tokens.scalar_type());
}

at::Tensor GosNetImpl::EncodeText(const at::Tensor& ids, const at::Tensor& valid) {
  at::Tensor x = text_embedding_->forward(ids) + text_position_.slice(0, 0, ids.size(1));
  x = text_norm_->forward(RunLayers(text_layers_, x, valid));  // [B, T, text_dim]
  const at::Tensor weights = valid.to(x.scalar_type()).unsqueeze(-1);
  x = (x * weights).sum(1) / weights.sum(1).clamp_min(1.0);
  return Affine(text_out_, x);  // [B, D]
}

at::Tensor GosNetImpl::DecodeTokens(const at::Tensor& tokens, const at::Tensor& valid) {
  const int64_t R = tokens.size(0), N = tokens.size(1), D = tokens.size(2);
  const int64_t H = config_.heatmap_size_px, F = config_.decoder_features;
  const at::Tensor index = valid.reshape({R * N}).nonzero().squeeze(1);
  at::Tensor y = tokens.reshape({R * N, D}).index_select(0, index);  // [T, D]
  const int64_t T = y.size(0);
  y = at::gelu(Affine(decoder_coarse_, y))
          .view({T, decoder_channel_list_[0], decoder_grid_, decoder_grid_});
  for (size_t stage = 0; stage < decoder_up_.size(); ++stage) {
    y = at::gelu(at::pixel_shuffle(decoder_up_[stage]->forward(y), 2));
    y = at::gelu(decoder_refine_[stage]->forward(y));
  }
  y = decoder_out_->forward(y);  // [T, F + 1, H, H]
  const at::Tensor all = at::zeros({R * N, F + 1, H, H}, y.options())
                             .index_copy(0, index, y)
                             .view({R, N, F + 1, H, H});
  // Per-pixel softmax over the view's tokens of their alpha logits (padding excluded).
  const at::Tensor alpha = all.select(2, 0).masked_fill(
      valid.logical_not().unsqueeze(-1).unsqueeze(-1), -1e9);  // [R, N, H, H]
  const at::Tensor weights = at::softmax(alpha, 1).unsqueeze(2);
  return (weights * all.slice(2, 1)).sum(1);  // [R, F, H, H]
}

at::Tensor GosNetImpl::DecodeBoxes(const at::Tensor& tokens, const at::Tensor& source,
                                   const at::Tensor& segment_tokens, const at::Tensor& boxes,
                                   const at::Tensor& goal) {
  const int64_t R = tokens.size(0), S = source.size(2), D = tokens.size(2);
  const int64_t H = config_.heatmap_size_px, F = config_.decoder_features;
  GOS_CHECK(decoder_skip_ && segment_tokens.size(1) == S && boxes.size(1) == S);
  // Painters: every segment a final token holds (the token's features, "unmerged" to its
  // members as ToMe does, plus the segment's own pre-block token), then one goal token per view.
  const at::Tensor held = source.sum(1) > 0.5;                          // [R, S]
  const at::Tensor index = held.reshape({R * S}).nonzero().squeeze(1);  // [P_s]
  const at::Tensor unmerged = at::bmm(source.transpose(1, 2), tokens);  // [R, S, D]
  const at::Tensor segment_in =
      (unmerged + Affine(decoder_skip_, segment_tokens)).reshape({R * S, D}).index_select(0, index);
  const at::Tensor y_in = at::cat({segment_in, goal}, 0);  // [P, D], P = P_s + R
  const at::Tensor painter_view =
      at::cat({at::div(index, S, "floor"), at::arange(R, index.options())}, 0);  // [P]

  // The painters' boxes in [0, 1] view coordinates: widened segment boxes; the whole view.
  at::Tensor box = boxes.reshape({R * S, 4}).index_select(0, index);          // x0, y0, x1, y1
  const at::Tensor centre = (box.slice(1, 0, 2) + box.slice(1, 2, 4)) * 0.5;  // [P_s, 2]
  const at::Tensor size = ((box.slice(1, 2, 4) - box.slice(1, 0, 2)) * (1 + 2 * kBoxDecoderMargin))
                              .clamp_min(kBoxDecoderMinSize);
  const at::Tensor centres =
      at::cat({centre, at::full({R, 2}, 0.5, centre.options())}, 0);  // [P, 2]
  const at::Tensor sizes = at::cat({size, at::ones({R, 2}, size.options())}, 0);

  // Local maps [P, F + 1, k, k], k = kBoxDecoderGrid * 2^decoder_stages.
  const int64_t P = y_in.size(0), g = decoder_grid_;
  at::Tensor y = at::gelu(Affine(decoder_coarse_, y_in)).view({P, decoder_channel_list_[0], g, g});
  for (size_t stage = 0; stage < decoder_up_.size(); ++stage) {
    y = at::gelu(at::pixel_shuffle(decoder_up_[stage]->forward(y), 2));
    y = at::gelu(decoder_refine_[stage]->forward(y));
  }
  y = decoder_out_->forward(y);

  // Each heatmap pixel's centre in every painter's local coordinates ([-1, 1] inside its box),
  // then the bilinear resampling into the heatmap: [P, F + 1, H, H].
  const at::Tensor pixel = (at::arange(H, centres.options()) + 0.5) / static_cast<double>(H);
  const at::Tensor local_x = (pixel.view({1, 1, H}) - centres.select(1, 0).view({P, 1, 1})) /
                             sizes.select(1, 0).view({P, 1, 1}) * 2;
  const at::Tensor local_y = (pixel.view({1, H, 1}) - centres.select(1, 1).view({P, 1, 1})) /
                             sizes.select(1, 1).view({P, 1, 1}) * 2;
  const at::Tensor grid =
      at::stack({local_x.expand({P, H, H}), local_y.expand({P, H, H})}, -1);  // [P, H, H, 2]
  const at::Tensor placed = at::grid_sampler(y, grid, /*bilinear*/ 0, /*zeros*/ 0,
                                             /*align_corners=*/false);           // [P, F + 1, H, H]
  const at::Tensor inside = (grid.abs() <= 1).all(-1).to(placed.scalar_type());  // [P, H, H]

  // Per pixel, the softmax of the alpha logits over the painters covering it (the goal token
  // covers every pixel, so none is empty). Alpha is squashed to [-30, 30] so exp cannot
  // overflow without a per-view max.
  const at::Tensor alpha = at::tanh(placed.select(1, 0) / 30.0) * 30.0;
  const at::Tensor weight = at::exp(alpha) * inside;  // [P, H, H]
  const at::Tensor numerator =
      at::zeros({R, F, H, H}, placed.options())
          .index_add(0, painter_view, placed.slice(1, 1) * weight.unsqueeze(1));
  const at::Tensor denominator =
      at::zeros({R, H, H}, placed.options()).index_add(0, painter_view, weight);
  return numerator / denominator.unsqueeze(1).clamp_min(1e-20);
}

at::Tensor GosNetImpl::DecodeGrid(const at::Tensor& tokens) {
  const int64_t R = tokens.size(0), G = grid_side_, u = grid_upsampling_;
  const int64_t C = config_.decoder_channels, F = config_.decoder_features, H = G * u;
  GOS_CHECK(tokens.size(1) == G * G);
  at::Tensor y = at::gelu(Affine(decoder_coarse_, tokens))  // [R, G G, C]
                     .transpose(1, 2)
                     .reshape({R, C, G, G});
  // Convex upsampling (RVT, after RAFT): each of the u x u pixels of a cell is a softmax-weighted
  // combination of the 3 x 3 cells around it, with weights predicted per pixel.
  const at::Tensor weights =
      at::softmax((decoder_mask_->forward(y) * 0.25).view({R, 9, u * u, G * G}), 1)
          .permute({0, 3, 1, 2});  // [R, G G, 9, u u]
  const at::Tensor neighbours = at::im2col(decoder_out_->forward(y), {3, 3}, {1, 1}, {1, 1}, {1, 1})
                                    .view({R, F, 9, G * G})
                                    .permute({0, 3, 1, 2});  // [R, G G, F, 9]
  return at::matmul(neighbours, weights)                     // [R, G G, F, u u]
      .view({R, G, G, F, u, u})
      .permute({0, 3, 1, 4, 2, 5})
      .reshape({R, F, H, H});
}

namespace {

// The scores a prune block ranks by: the goal attention [R, N], raised by 2 (above any
// attention, which is <= 1) for a token holding a forced-kept segment. source [R, N, S],
// forced_kept [B, V, S] bool or undefined.
at::Tensor PruneScores(const at::Tensor& goal_attention, const at::Tensor& source,
                       const at::Tensor& forced_kept, int64_t R) {
  if (!forced_kept.defined()) return goal_attention;
  const at::Tensor forced = forced_kept.view({R, 1, -1}).to(source.scalar_type());  // [R, 1, S]
  const at::Tensor holds_forced = (source * forced).sum(-1) > 0.5;                  // [R, N]
  return goal_attention + holds_forced.to(goal_attention.scalar_type()) * 2.0;
}

}  // namespace

PolicyTensors GosNetImpl::forward(const PolicyBatch& batch, bool record_blocks) {
  const int64_t B = batch.num_samples, V = batch.num_views, S = batch.slots, D = config_.dim;
  const int64_t R = B * V;
  GOS_CHECK(V == config_.num_views);

  // Tokens => across a view's tokens => across all views' tokens.
  at::Tensor x = EncodeMasks(batch).view({R, S, D});
  at::Tensor valid = batch.valid.view({R, S});
  x = RunLayers(per_view_layers_, x, valid);
  x = RunLayers(cross_view_layers_, x.view({B, V * S, D}), batch.valid.view({B, V * S}));
  x = x.view({R, S, D});

  // Goal token per view, then the object encoder's blocks.
  const at::Tensor goal = EncodeText(batch.text_ids, batch.text_valid);  // [B, D]
  at::Tensor sequence =
      at::cat({goal.unsqueeze(1).expand({B, V, D}).reshape({R, 1, D}), x}, 1);  // [R, 1 + S, D]
  at::Tensor source = at::eye(S, x.options()).unsqueeze(0).repeat({R, 1, 1}) *
                      valid.unsqueeze(-1).to(x.scalar_type());  // [R, S, S]
  const at::Tensor goal_valid = at::ones({R, 1}, valid.options());
  PolicyTensors out;
  for (size_t b = 0; b < block_specs_.size(); ++b) {
    const BlockSpec& spec = block_specs_[b];
    const auto& layers = *block_layers_[b];
    auto* first = layers[0]->as<TransformerLayerImpl>();
    at::Tensor probabilities;
    sequence =
        first->AttentionStep(sequence, KeyBias(at::cat({goal_valid, valid}, 1)), &probabilities);
    // Head-mean attention the goal token (query 0) pays each object token: [R, N].
    const at::Tensor goal_attention = probabilities.select(2, 0).slice(2, 1).mean(1);
    BlockRecord record;
    if (record_blocks) {
      record.kind = spec.kind;
      record.valid_in = valid;
      record.goal_attention = goal_attention.detach();
      record.source_in = source;
    }
    if (spec.kind != BlockKind::kPlain) {
      const at::Tensor objects = sequence.slice(1, 1);
      std::vector<TokenPlan> plans =
          spec.kind == BlockKind::kMerge
              ? PlanMergeRows(objects, goal_attention, valid, spec.tokens_after)
              : PlanPruneRows(PruneScores(goal_attention, source, batch.forced_kept, R), valid,
                              spec.tokens_after);
      torch::nn::Linear map = merge_maps_[b];
      const ReducedTokens reduced =
          ApplyTokenPlans(objects, source, plans,
                          map ? std::function<at::Tensor(const at::Tensor&)>(
                                    [&map](const at::Tensor& t) { return Affine(map, t); })
                              : nullptr);
      sequence = at::cat({sequence.slice(1, 0, 1), reduced.tokens}, 1);
      valid = reduced.valid;
      source = reduced.source;
      if (record_blocks) record.plans = std::move(plans);
    }
    sequence = first->MlpStep(sequence);
    for (size_t l = 1; l < layers.size(); ++l) {
      sequence = layers[l]->as<TransformerLayerImpl>()->forward(
          sequence, KeyBias(at::cat({goal_valid, valid}, 1)));
    }
    if (record_blocks) {
      record.valid_out = valid;
      record.source_out = source;
      out.blocks.push_back(std::move(record));
    }
  }
  const at::Tensor final_tokens = sequence.slice(1, 1);  // [R, N, D]
  out.final_valid = valid;

  // The decoder on the translation views => heatmap logits.
  const int64_t Vt = config_.translation_views, H = config_.heatmap_size_px;
  const int64_t F = config_.decoder_features;
  const auto translation = [&](const at::Tensor& t) {  // [R, ...] -> [B Vt, ...]
    std::vector<int64_t> sizes = t.sizes().vec();
    sizes[0] = V;
    sizes.insert(sizes.begin(), B);
    std::vector<int64_t> out_sizes = t.sizes().vec();
    out_sizes[0] = B * Vt;
    return t.view(sizes).slice(1, 0, Vt).reshape(out_sizes);
  };
  const at::Tensor decoded_tokens = translation(final_tokens);  // [B Vt, N, D]
  at::Tensor features;
  if (grid_side_ > 0) {
    features = DecodeGrid(decoded_tokens);
  } else if (config_.decoder_boxes != 0) {
    features =
        DecodeBoxes(decoded_tokens, translation(source), translation(x),
                    translation(batch.boxes.view({R, S, 4})), translation(sequence.select(1, 0)));
  } else {
    features = DecodeTokens(decoded_tokens, translation(valid));
  }
  // features: [B Vt, F, H, H]
  const at::Tensor heatmap = decoder_combine_->forward(at::gelu(features));  // [B Vt, 1, H, H]
  out.heatmap_logits = heatmap.view({B, Vt, H, H});

  // Rotation / gripper / collision head.
  const at::Tensor view_has_tokens = valid.any(1).unsqueeze(-1);  // [R, 1]
  at::Tensor pooled = std::get<0>(
      final_tokens.masked_fill(valid.logical_not().unsqueeze(-1), -1e9).max(1));  // [R, D]
  pooled = at::where(view_has_tokens, pooled, at::zeros_like(pooled)).view({B, V * D});
  const at::Tensor where =
      at::softmax(heatmap.detach().view({B * Vt, H * H}), 1).view({B * Vt, 1, H, H});
  const at::Tensor located = (where * features).sum({2, 3}).view({B, Vt * F});
  const at::Tensor head =
      Affine(head_fc2_, at::gelu(Affine(head_fc1_, at::cat({pooled, located, goal}, 1))));
  const int64_t bins = config_.rotation_bins;
  out.rotation_logits = head.slice(1, 0, 3 * bins).view({B, 3, bins});
  out.gripper_logits = head.slice(1, 3 * bins, 3 * bins + 2);
  out.collision_logits = head.slice(1, 3 * bins + 2, 3 * bins + 4);

  if (anchor_) {  // every held segment of a translation view proposes the target
    const at::Tensor centroids = translation(batch.centroids.view({R, S, 3}));  // [B Vt, S, 3]
    const at::Tensor yaw = batch.segment_yaw.defined()
                               ? translation(batch.segment_yaw.view({R, S, 2}))  // [B Vt, S, 2]
                               : at::Tensor();
    const at::Tensor has_frame = batch.segment_has_frame.defined()
                                     ? translation(batch.segment_has_frame.view({R, S}))
                                     : at::Tensor();  // [B Vt, S]
    const AnchorTensors anchors = anchor_->forward(
        decoded_tokens, translation(source), translation(x), translation(sequence.select(1, 0)),
        centroids, translation(batch.centroid_valid.view({R, S})), yaw, has_frame);
    out.anchor_logits = anchors.logits.reshape({B, Vt * S});
    out.anchor_means = anchors.means.reshape({B, Vt * S, 3});
    out.anchor_valid = anchors.valid.reshape({B, Vt * S});
    out.anchor_centroids = centroids.reshape({B, Vt * S, 3});
  }
  return out;
}

}  // namespace gos
