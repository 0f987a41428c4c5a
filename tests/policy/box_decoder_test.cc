// The box decoder (ModelConfig::decoder_boxes, the small_boxes config): where each segment
// paints, inference, the painted-segment count, and fine-tuning into it from a small
// checkpoint. Its gradient and FLOP checks sit with the other decoders' in network_test.cc.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include <ATen/ATen.h>

#include "policy/backproject.h"
#include "policy/checkpoint.h"
#include "policy/flops.h"
#include "policy/network.h"
#include "policy/torch_network.h"

namespace gos {
namespace {

constexpr int kImagePx = 64;

// One view (R = 1) of three segments and one final token; `held` says which segments the token
// holds. Returns the decoded features [1, F, H, H].
at::Tensor DecodeOneView(GosNetImpl& net, const std::vector<float>& held,
                         const at::Tensor& segment_tokens) {
  const int64_t D = net.config().dim;
  at::manual_seed(5);
  const at::Tensor tokens = at::randn({1, 1, D});
  const at::Tensor source = at::tensor(held).view({1, 1, 3});
  // Segment 0 top left (widened to the minimum 0.25 of the view: x, y in [0.025, 0.275]),
  // segment 1 bottom right (widened to [0.65, 0.95]), segment 2 in the middle.
  const at::Tensor boxes = at::tensor(std::vector<float>{0.1f, 0.1f, 0.2f, 0.2f, 0.75f, 0.75f,
                                                         0.85f, 0.85f, 0.45f, 0.45f, 0.55f, 0.55f})
                               .view({1, 3, 4});
  const at::Tensor goal = at::randn({1, D});
  at::NoGradGuard no_grad;
  return net.DecodeBoxes(tokens, source, segment_tokens, boxes, goal);
}

// [H, H] bool: the pixels whose centres lie inside [lo, hi]^2 of the view.
at::Tensor PixelsInside(int64_t H, double lo, double hi) {
  const at::Tensor centre = (at::arange(H, at::kFloat) + 0.5) / static_cast<double>(H);
  const at::Tensor in = (centre >= lo) & (centre <= hi);
  return in.view({H, 1}) & in.view({1, H});
}

TEST(BoxDecoderTest, ASegmentPaintsOnlyInsideItsWidenedBox) {
  const ModelConfig config = SmallBoxesConfig();
  const Policy policy(ModelVariant::kGos, config, 3);
  GosNetImpl& net = policy.net();
  net.eval();
  const int64_t H = config.heatmap_size_px, D = config.dim;
  at::manual_seed(9);
  const at::Tensor segment_tokens = at::randn({1, 3, D});

  const at::Tensor goal_only = DecodeOneView(net, {0, 0, 0}, segment_tokens);
  ASSERT_EQ(goal_only.sizes(), (std::vector<int64_t>{1, config.decoder_features, H, H}));
  ASSERT_TRUE(at::isfinite(goal_only).all().item<bool>());
  const at::Tensor first = DecodeOneView(net, {1, 0, 0}, segment_tokens);
  const at::Tensor changed = ((first - goal_only).abs().amax(1)[0] > 1e-6);  // [H, H]
  const at::Tensor box0 = PixelsInside(H, 0.025, 0.275);
  EXPECT_FALSE((changed & box0.logical_not()).any().item<bool>())
      << "segment 0 changed pixels outside its widened box";
  EXPECT_GT((changed & box0).sum().item<int64_t>(), box0.sum().item<int64_t>() / 2);

  // A token holding segments 0 and 1 (a merge) paints at both boxes and nowhere else; a
  // segment no token holds (pruned) changes nothing, whatever its own token.
  const at::Tensor merged = DecodeOneView(net, {1, 1, 0}, segment_tokens);
  const at::Tensor merged_changed = ((merged - goal_only).abs().amax(1)[0] > 1e-6);
  const at::Tensor either = box0 | PixelsInside(H, 0.65, 0.95);
  EXPECT_FALSE((merged_changed & either.logical_not()).any().item<bool>());
  EXPECT_TRUE((merged_changed & PixelsInside(H, 0.65, 0.95)).any().item<bool>());
  at::Tensor other_tokens = segment_tokens.clone();
  other_tokens.select(1, 2).normal_();
  EXPECT_TRUE(at::allclose(DecodeOneView(net, {1, 0, 0}, other_tokens), first));
}

TEST(BoxDecoderTest, InferGivesHeatmapsAndAnActionInTheWorkspace) {
  const ModelConfig config = SmallBoxesConfig();
  const Policy policy(ModelVariant::kGos, config, 1);
  std::vector<PolicySample> samples = {MakeSyntheticSample(config, 20, kImagePx, 2)};
  samples[0].views[2].segments.resize(7);
  samples[0].views[3].segments.resize(1);
  const PolicyOutput output = policy.Infer(samples);
  ASSERT_EQ(output.samples.size(), 1u);
  ASSERT_EQ(output.samples[0].heatmaps.size(), 5u);
  for (const std::vector<float>& heatmap : output.samples[0].heatmaps) {
    ASSERT_EQ(heatmap.size(), static_cast<size_t>(config.heatmap_size_px * config.heatmap_size_px));
    double total = 0;
    for (const float p : heatmap) total += p;
    EXPECT_NEAR(total, 1.0, 1e-4);
  }
  const WorkspaceBox box;
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_GE(output.samples[0].action.target_W[axis], box.min_W[axis]);
    EXPECT_LE(output.samples[0].action.target_W[axis], box.max_W[axis]);
  }
}

TEST(BoxDecoderTest, PaintedSegmentsLoseOnePerPrunedToken) {
  // gos: B10, C8 (-2), B6, C5 (-1), A5, B4, A4.
  EXPECT_EQ(BoxDecoderPaintedSegments(ModelVariant::kGos, 20), 17);
  EXPECT_EQ(BoxDecoderPaintedSegments(ModelVariant::kPrune, 20), 4);
  EXPECT_EQ(BoxDecoderPaintedSegments(ModelVariant::kMerge, 20), 20);
  EXPECT_EQ(BoxDecoderPaintedSegments(ModelVariant::kSam, 20), 20);
}

TEST(BoxDecoderTest, InitPartialCopiesEverythingButTheNewDecoder) {
  const Policy small(ModelVariant::kGos, SmallConfig(), 1);
  Policy boxes(ModelVariant::kGos, SmallBoxesConfig(), small.tokenizer(), 2);
  const std::vector<std::string> fresh = CopyMatchingParameters(small, &boxes);
  const auto is_fresh = [&](const std::string& name) {
    return std::find(fresh.begin(), fresh.end(), name) != fresh.end();
  };
  EXPECT_TRUE(is_fresh("decoder.skip.weight"));
  EXPECT_TRUE(is_fresh("decoder.coarse.weight"));  // 64 -> 64 x 6 x 6, not 96 x 6 x 6
  EXPECT_FALSE(is_fresh("decoder.combine.weight"));
  EXPECT_FALSE(is_fresh("mask_encoder.stem.weight"));
  for (const auto& item : boxes.net().named_parameters()) {
    if (is_fresh(item.key())) continue;
    EXPECT_TRUE(at::equal(item.value(), small.net().named_parameters()[item.key()])) << item.key();
  }
  EXPECT_LT(fresh.size(), 12u);
}

}  // namespace
}  // namespace gos
