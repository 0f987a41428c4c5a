#include "policy/network.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>
#include <string>

#include <ATen/ATen.h>
#include <ATen/Parallel.h>

#include "base/error.h"
#include "policy/backproject.h"
#include "policy/flops.h"
#include "policy/torch_network.h"

namespace gos {
namespace {

constexpr int kImagePx = 64;  // small frames keep the suite fast

// One sample whose views have the given segment counts (taken from a 20-segment sample).
PolicySample SampleWithCounts(const std::vector<int>& counts, uint64_t seed) {
  PolicySample sample = MakeSyntheticSample(SmallConfig(), 20, kImagePx, seed);
  for (size_t v = 0; v < counts.size(); ++v) sample.views[v].segments.resize(counts[v]);
  return sample;
}

// Sum of every output with fixed random weights (a plain sum would cancel through softmaxes).
at::Tensor LossOverAllOutputs(const PolicyTensors& out) {
  at::Tensor loss = at::zeros({});
  for (const at::Tensor& t :
       {out.heatmap_logits, out.rotation_logits, out.gripper_logits, out.collision_logits}) {
    loss = loss + (t * at::randn(t.sizes())).sum() + t.pow(2).mean();
  }
  return loss;
}

void ExpectGradientReachesEveryParameter(ModelVariant variant,
                                         const ModelConfig& config = SmallConfig()) {
  SCOPED_TRACE(std::string(ModelVariantName(variant)) + " " + config.name);
  at::manual_seed(11);
  const Policy policy(variant, config, 1);
  GosNetImpl& net = policy.net();
  net.train();
  std::vector<PolicySample> samples = {SampleWithCounts({20, 20, 12, 7, 20, 3}, 2)};
  if (config.fine_zoom > 0) {  // a second-pass sample too, or zoom_embedding has no gradient
    samples.push_back(SampleWithCounts({9, 20, 4, 20, 11, 5}, 3));
    samples.back().fine_pass = true;
  }
  const PolicyBatch batch = BuildPolicyBatch(samples, variant, config, policy.tokenizer());
  const PolicyTensors out = net.forward(batch);
  LossOverAllOutputs(out).backward();
  int checked = 0;
  for (const auto& item : net.named_parameters()) {
    const at::Tensor& grad = item.value().grad();
    ASSERT_TRUE(grad.defined()) << item.key();
    EXPECT_TRUE(at::isfinite(grad).all().item<bool>()) << item.key();
    EXPECT_GT(grad.abs().sum().item<double>(), 0.0) << item.key() << " has no gradient";
    ++checked;
  }
  EXPECT_GT(checked, 40);
  net.eval();
}

TEST(NetworkTest, GradientReachesEveryParameterGos) {
  ExpectGradientReachesEveryParameter(ModelVariant::kGos);
}
TEST(NetworkTest, GradientReachesEveryParameterGosBoxDecoder) {
  ExpectGradientReachesEveryParameter(ModelVariant::kGos, SmallBoxesConfig());
}
TEST(NetworkTest, GradientReachesEveryParameterGosFinePass) {
  ExpectGradientReachesEveryParameter(ModelVariant::kGos, SmallFineConfig());
}

// The second pass differs from the first only by the zoom embedding added to every token: zero
// at the start (a network fine-tuned into the second pass begins as the first), and a config
// without a second pass has none, so the flag changes nothing there.
TEST(NetworkTest, TheFinePassFlagActsThroughTheZoomEmbeddingOnly) {
  const PolicySample first = SampleWithCounts({20, 14, 12, 7, 20, 3}, 4);
  PolicySample second = first;
  second.fine_pass = true;
  const auto heatmaps = [](const Policy& policy, const PolicySample& sample) {
    return policy.Infer({sample}).samples.at(0).heatmaps;
  };
  at::manual_seed(5);
  const Policy one_pass(ModelVariant::kGos, SmallConfig(), 1);
  EXPECT_EQ(one_pass.net().named_parameters().find("zoom_embedding"), nullptr);
  EXPECT_EQ(heatmaps(one_pass, first), heatmaps(one_pass, second));

  at::manual_seed(5);
  const Policy two_pass(ModelVariant::kGos, SmallFineConfig(), 1);
  auto parameters = two_pass.net().named_parameters();  // find() points into this dict
  at::Tensor* zoom = parameters.find("zoom_embedding");
  ASSERT_NE(zoom, nullptr);
  EXPECT_EQ(zoom->abs().sum().item<double>(), 0.0);
  EXPECT_EQ(heatmaps(two_pass, first), heatmaps(two_pass, second));
  {
    at::NoGradGuard no_grad;
    zoom->normal_(0, 0.5);
  }
  EXPECT_NE(heatmaps(two_pass, first), heatmaps(two_pass, second));
  // The first pass does not read it.
  at::manual_seed(5);
  const Policy fresh(ModelVariant::kGos, SmallFineConfig(), 1);
  EXPECT_EQ(heatmaps(two_pass, first), heatmaps(fresh, first));
}

TEST(NetworkTest, GradientReachesEveryParameterSam) {
  ExpectGradientReachesEveryParameter(ModelVariant::kSam);
}
TEST(NetworkTest, GradientReachesEveryParameterDefault) {
  ExpectGradientReachesEveryParameter(ModelVariant::kDefault);
}

TEST(NetworkTest, GradientReachesEveryParameterClip) {
  ExpectGradientReachesEveryParameter(ModelVariant::kClip);
}

// The decoders' FLOPs (policy/flops.h) counted again from the network's own parameter shapes:
// each weight's multiply-adds times the positions it is applied at.
double WeightNumel(const GosNetImpl& net, const std::string& name) {
  return static_cast<double>(net.named_parameters()[name].numel());
}

// The GFLOPs of a report's decoder.* modules.
double DecoderGflops(const FlopReport& report) {
  double sum = 0;
  for (const ModuleFlops& module : report.modules) {
    if (module.module.rfind("decoder.", 0) == 0) sum += module.gflops;
  }
  return sum;
}

TEST(NetworkTest, DecoderFlopsMatchTheParameterShapes) {
  for (const ModelConfig& config : {SmallConfig(), PaperConfig()}) {
    SCOPED_TRACE(config.name);
    const double Vt = config.translation_views, H = config.heatmap_size_px;
    const double F = config.decoder_features;
    // The grid decoder: coarse, mask and out at the grid's cells, then the convex combination
    // (9 taps per pixel and feature) and the 3x3 combine at heatmap size.
    const Policy grid(ModelVariant::kDefault, config, 0);
    const GosNetImpl& net = grid.net();
    const double cells = GridTokensPerView(config);
    const double per_view =
        cells * (WeightNumel(net, "decoder.coarse.weight") +
                 WeightNumel(net, "decoder.mask.weight") + WeightNumel(net, "decoder.out.weight")) +
        H * H * 9 * F + H * H * WeightNumel(net, "decoder.combine.weight");
    EXPECT_NEAR(DecoderGflops(CountFlops(ModelVariant::kDefault, config)), 2 * Vt * per_view / 1e9,
                1e-12);

    // The per-token decoder: per final token, coarse, then per stage the 1x1 conv (before the
    // shuffle) and the 3x3 refine, then decoder.out at heatmap size and the weighting of the
    // token's features; per view the combine.
    const Policy tokens(ModelVariant::kSam, config, 0);
    const GosNetImpl& sam = tokens.net();
    double side = DecoderGrid(config);
    double per_token = WeightNumel(sam, "decoder.coarse.weight");
    for (int stage = 0; stage < config.decoder_stages; ++stage) {
      const std::string n = std::to_string(stage);
      per_token += side * side * WeightNumel(sam, "decoder.up." + n + ".weight");
      side *= 2;
      per_token += side * side * WeightNumel(sam, "decoder.refine." + n + ".weight");
    }
    per_token += H * H * WeightNumel(sam, "decoder.out.weight") + H * H * F;
    const double per_view_tokens = H * H * WeightNumel(sam, "decoder.combine.weight");
    EXPECT_NEAR(DecoderGflops(CountFlops(ModelVariant::kSam, config, 6, 20)),
                2 * Vt * (20 * per_token + per_view_tokens) / 1e9, 1e-9);
  }
}

TEST(NetworkTest, BoxDecoderFlopsMatchTheParameterShapes) {
  const ModelConfig config = SmallBoxesConfig();
  const Policy policy(ModelVariant::kGos, config, 0);
  const GosNetImpl& net = policy.net();
  const double Vt = config.translation_views, H = config.heatmap_size_px;
  const double F = config.decoder_features, g = kBoxDecoderGrid;
  ASSERT_EQ(config.decoder_stages, 1);
  // Per painter: coarse, the stage's 1x1 (before the shuffle) at g x g and 3x3 at 2g x 2g,
  // out at 2g x 2g, the skip map, the 4-tap resampling of F + 1 channels, the weighting.
  const double per_painter =
      WeightNumel(net, "decoder.coarse.weight") + g * g * WeightNumel(net, "decoder.up.0.weight") +
      4 * g * g * WeightNumel(net, "decoder.refine.0.weight") +
      4 * g * g * WeightNumel(net, "decoder.out.weight") + WeightNumel(net, "decoder.skip.weight") +
      H * H * (F + 1) * 4 + H * H * F;
  const double painters = Vt * (17 + 1);
  const double combine = Vt * H * H * WeightNumel(net, "decoder.combine.weight");
  EXPECT_NEAR(DecoderGflops(CountFlops(ModelVariant::kGos, config)),
              2 * (painters * per_painter + combine) / 1e9, 1e-9);
  // Cheaper than the per-token decoder of small, which paints the whole 48 x 48 view per token.
  EXPECT_LT(CountFlops(ModelVariant::kGos, config).total_gflops,
            CountFlops(ModelVariant::kGos, SmallConfig()).total_gflops);
}

TEST(NetworkTest, TheGridDecoderNeedsAHeatmapThatTheGridDivides) {
  ModelConfig config = SmallConfig();
  config.heatmap_size_px = 40;  // not a multiple of the 6 x 6 grid
  config.decoder_stages = 3;
  EXPECT_THROW(Policy(ModelVariant::kDefault, config, 0), InputError);
  EXPECT_NO_THROW(Policy(ModelVariant::kSam, config, 0));
}

TEST(NetworkTest, TokenCountsFollowTheScheduleInAPaddedBatch) {
  const Policy policy(ModelVariant::kGos, SmallConfig(), 3);
  const std::vector<std::vector<int>> counts = {{20, 20, 20, 20, 20, 20}, {20, 7, 3, 1, 0, 12}};
  const std::vector<PolicySample> samples = {SampleWithCounts(counts[0], 4),
                                             SampleWithCounts(counts[1], 5)};
  const PolicyOutput output = policy.Infer(samples, {.record_blocks = true});
  ASSERT_EQ(output.samples.size(), 2u);
  const std::vector<BlockSpec> blocks = ParseBlockSchedule(policy.schedule());
  EXPECT_EQ(TokenCountsAfterBlocks(blocks, 20), (std::vector<int>{10, 8, 6, 5, 5, 4, 4}));
  for (int b = 0; b < 2; ++b) {
    for (int v = 0; v < 6; ++v) {
      const int n = counts[b][v];
      const std::vector<TraceBlock>& view_blocks = output.samples[b].blocks[v];
      ASSERT_EQ(view_blocks.size(), blocks.size());
      const std::vector<int> expected = TokenCountsAfterBlocks(blocks, n);
      std::set<int> alive;
      for (int s = 0; s < n; ++s) alive.insert(s);
      int before = n;
      for (size_t k = 0; k < blocks.size(); ++k) {
        const TraceBlock& block = view_blocks[k];
        EXPECT_EQ(static_cast<int>(block.tokens.size()), expected[k])
            << "sample " << b << " view " << v << " (" << n << " segments) block " << k;
        EXPECT_EQ(block.kind, blocks[k].kind);
        // Pruned tokens leave; the alive tokens' members partition what is left.
        for (const TracePrunedToken& pruned : block.pruned) {
          EXPECT_LT(pruned.input, before);
          for (const int s : pruned.members) EXPECT_EQ(alive.erase(s), 1u);
        }
        std::set<int> seen;
        for (const TraceToken& token : block.tokens) {
          EXPECT_FALSE(token.members.empty());
          for (const int s : token.members) EXPECT_TRUE(seen.insert(s).second);
        }
        EXPECT_EQ(seen, alive) << "block " << k;
        for (const TraceMergeGroup& group : block.groups) {
          double total = 0;
          for (const double w : group.weights) total += w;
          EXPECT_NEAR(total, 1.0, 1e-9);
          EXPECT_GE(group.inputs.size(), 2u);
          for (const int input : group.inputs) EXPECT_LT(input, before);
        }
        before = static_cast<int>(block.tokens.size());
      }
      EXPECT_EQ(output.samples[b].final_tokens_per_view[v], expected.back());
    }
    for (const float value : output.samples[b].rotation_logits) EXPECT_TRUE(std::isfinite(value));
  }
}

TEST(NetworkTest, SamKeepsEveryTokenAndMergeAndPruneEndAtFour) {
  const std::vector<PolicySample> samples = {SampleWithCounts({20, 20, 20, 20, 20, 20}, 6)};
  const std::vector<std::pair<ModelVariant, int>> expected = {
      {ModelVariant::kSam, 20}, {ModelVariant::kMerge, 4}, {ModelVariant::kPrune, 4}};
  for (const auto& [variant, count] : expected) {
    const PolicyOutput output = Policy(variant, SmallConfig(), 0).Infer(samples);
    EXPECT_EQ(output.samples[0].final_tokens_per_view, std::vector<int>(6, count))
        << ModelVariantName(variant);
  }
  const PolicyOutput grid = Policy(ModelVariant::kDefault, SmallConfig(), 0).Infer(samples);
  EXPECT_EQ(grid.samples[0].final_tokens_per_view,
            std::vector<int>(6, GridTokensPerView(SmallConfig())));
}

TEST(NetworkTest, InferGivesHeatmapsAndAnActionInTheWorkspace) {
  const Policy policy(ModelVariant::kGos, SmallConfig(), 7);
  const std::vector<PolicySample> samples = {SampleWithCounts({20, 15, 20, 9, 20, 20}, 8)};
  const PolicyOutput output = policy.Infer(samples);
  ASSERT_EQ(output.samples.size(), 1u);
  const PolicySampleOutput& sample = output.samples[0];
  ASSERT_EQ(sample.heatmaps.size(), 5u);  // the wrist has none
  for (const std::vector<float>& heatmap : sample.heatmaps) {
    ASSERT_EQ(heatmap.size(), 48u * 48u);
    double total = 0;
    for (const float p : heatmap) total += p;
    EXPECT_NEAR(total, 1.0, 1e-4);
  }
  const WorkspaceBox box;
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_GE(sample.action.target_W[axis], box.min_W[axis]);
    EXPECT_LE(sample.action.target_W[axis], box.max_W[axis]);
  }
  EXPECT_EQ(sample.rotation_logits.size(), 3u * 72u);
  EXPECT_NEAR(sample.action.quaternion_xyzw.norm(), 1.0, 1e-9);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_DOUBLE_EQ(sample.action.euler_xyz_deg[axis],
                     sample.action.rotation_bins[axis] * 5.0 - 180);
  }
  EXPECT_TRUE(output.warnings.empty());
  // Deterministic.
  EXPECT_EQ(policy.Infer(samples).samples[0].rotation_logits, sample.rotation_logits);
}

TEST(NetworkTest, FillTraceHasEveryViewBlockAndTheAction) {
  const Policy policy(ModelVariant::kGos, SmallConfig(), 9);
  const PolicySample sample = SampleWithCounts({20, 20, 6, 20, 20, 20}, 10);
  const PolicyOutput output = policy.Infer({sample}, {.record_blocks = true});
  Trace trace;
  FillTrace(policy, sample, output.samples[0], &trace);
  EXPECT_EQ(trace.model, "gos");
  EXPECT_EQ(trace.config, "small");
  EXPECT_EQ(trace.schedule, "B10,C8,B6,C5,A5,B4,A4");
  EXPECT_EQ(trace.language, sample.language);
  ASSERT_EQ(trace.views.size(), 6u);
  EXPECT_EQ(trace.views[0].camera, "front");
  EXPECT_EQ(trace.views[5].camera, "wrist");
  EXPECT_TRUE(trace.views[5].heatmap.empty());
  EXPECT_EQ(trace.views[0].heatmap.size(), 48u * 48u);
  EXPECT_EQ(trace.views[2].segments.size(), 6u);
  for (const TraceView& view : trace.views) {
    ASSERT_EQ(view.blocks.size(), 7u);
    std::set<int> ids;
    for (const TraceSegment& segment : view.segments) ids.insert(segment.id);
    for (const TraceBlock& block : view.blocks) {
      for (const TraceToken& token : block.tokens) {
        for (const int member : token.members) EXPECT_TRUE(ids.count(member)) << member;
      }
    }
  }
  // The first block merges 20 -> 10 and reports its groups; the second prunes 2.
  EXPECT_FALSE(trace.views[0].blocks[0].groups.empty());
  EXPECT_EQ(trace.views[0].blocks[1].pruned.size(), 2u);
  EXPECT_EQ(trace.action.target_W, output.samples[0].action.target_W);
}

// The counterfactual "keep" (PolicyView::forced_kept_segment_ids): a segment the first prune
// block dropped survives every prune block when forced, and the token counts stay the schedule's.
TEST(NetworkTest, AForcedKeptSegmentSurvivesEveryPrune) {
  const Policy policy(ModelVariant::kPrune, SmallConfig(), 9);
  PolicySample sample = SampleWithCounts({20, 20, 20, 20, 20, 20}, 10);
  const PolicyOutput before = policy.Infer({sample}, {.record_blocks = true});
  const std::vector<TraceBlock>& blocks = before.samples[0].blocks[0];
  int pruned_segment = -1;
  for (const TraceBlock& block : blocks) {
    if (!block.pruned.empty()) {
      pruned_segment = block.pruned[0].members.at(0);
      break;
    }
  }
  ASSERT_GE(pruned_segment, 0) << "the prune model prunes 20 -> 4 tokens";
  sample.views[0].forced_kept_segment_ids = {pruned_segment};
  const PolicyOutput after = policy.Infer({sample}, {.record_blocks = true});
  ASSERT_EQ(after.samples[0].blocks[0].size(), blocks.size());
  for (size_t k = 0; k < blocks.size(); ++k) {
    const TraceBlock& block = after.samples[0].blocks[0][k];
    EXPECT_EQ(block.tokens.size(), blocks[k].tokens.size()) << "block " << k;
    for (const TracePrunedToken& pruned : block.pruned) {
      for (const int member : pruned.members) EXPECT_NE(member, pruned_segment) << "block " << k;
    }
  }
  bool alive_at_the_end = false;
  for (const TraceToken& token : after.samples[0].blocks[0].back().tokens) {
    for (const int member : token.members) alive_at_the_end |= member == pruned_segment;
  }
  EXPECT_TRUE(alive_at_the_end);
  // The other views are untouched.
  EXPECT_EQ(after.samples[0].blocks[1].back().tokens.size(),
            before.samples[0].blocks[1].back().tokens.size());
  EXPECT_EQ(after.samples[0].blocks[1].back().pruned.size(),
            before.samples[0].blocks[1].back().pruned.size());
}

TEST(NetworkTest, ClipReportsAMissingRelevanceMap) {
  const Policy policy(ModelVariant::kClip, SmallConfig(), 0);
  PolicySample sample = SampleWithCounts({20, 20, 20, 20, 20, 20}, 12);
  EXPECT_EQ(policy.Infer({sample}).warnings.size(), 1u);
  for (PolicyView& view : sample.views) view.relevance.assign(kImagePx * kImagePx, 0.5f);
  EXPECT_TRUE(policy.Infer({sample}).warnings.empty());
}

TEST(NetworkTest, BadInputThrowsInputError) {
  const Policy policy(ModelVariant::kSam, SmallConfig(), 0);
  PolicySample sample = SampleWithCounts({20, 20, 20, 20, 20, 20}, 13);
  sample.proprio.pop_back();
  EXPECT_THROW(policy.Infer({sample}), InputError);
  sample = SampleWithCounts({20, 20, 20, 20, 20, 20}, 13);
  sample.views.pop_back();
  EXPECT_THROW(policy.Infer({sample}), InputError);
}

TEST(NetworkTest, ParameterNamesAreStable) {
  const Policy policy(ModelVariant::kGos, SmallConfig(), 0);
  std::set<std::string> names;
  for (const auto& item : policy.net().named_parameters()) names.insert(item.key());
  for (const char* name :
       {"mask_encoder.stem.weight", "mask_encoder.position",
        "mask_encoder.layers.0.attention.qkv.weight", "box_embedding.weight",
        "view_embedding.weight", "proprio_in.weight", "per_view_layers.0.fc1.weight",
        "cross_view_layers.0.norm1.weight", "text_encoder.embedding.weight",
        "blocks.0.layers.0.attention.proj.weight", "blocks.0.merge_map.weight",
        "blocks.2.merge_map.bias", "decoder.coarse.weight", "decoder.up.0.weight",
        "decoder.refine.2.weight", "decoder.combine.weight", "head.fc2.bias"}) {
    EXPECT_TRUE(names.count(name)) << name;
  }
  EXPECT_FALSE(names.count("blocks.1.merge_map.weight"));  // a prune block

  // default and clip: the grid decoder.
  const Policy grid(ModelVariant::kClip, SmallConfig(), 0);
  std::set<std::string> grid_names;
  for (const auto& item : grid.net().named_parameters()) grid_names.insert(item.key());
  for (const char* name : {"decoder.coarse.weight", "decoder.mask.weight", "decoder.out.weight",
                           "decoder.combine.weight"}) {
    EXPECT_TRUE(grid_names.count(name)) << name;
  }
  EXPECT_FALSE(grid_names.count("decoder.up.0.weight"));
  EXPECT_FALSE(grid_names.count("decoder.refine.0.weight"));
}

TEST(TextEncoderTest, VocabularyComesFromEveryTasksPhrasings) {
  const TextTokenizer tokenizer = TextTokenizer::FromAllTasks();
  EXPECT_EQ(tokenizer.words()[TextTokenizer::kPad], "<pad>");
  EXPECT_EQ(tokenizer.words()[TextTokenizer::kUnknown], "<unk>");
  const std::vector<std::string> goals = AllLanguageGoals();
  ASSERT_FALSE(goals.empty());
  for (const std::string& goal : goals) {
    for (const int id : tokenizer.Encode(goal, 64)) EXPECT_GT(id, TextTokenizer::kUnknown) << goal;
  }
  // Deterministic: the same vocabulary twice.
  EXPECT_EQ(TextTokenizer::FromAllTasks().words(), tokenizer.words());
}

TEST(TextEncoderTest, EncodeLowercasesCutsAndMapsUnknownWords) {
  const TextTokenizer tokenizer({"Open the oven", "close the grill"});
  EXPECT_EQ(tokenizer.words(),
            (std::vector<std::string>{"<pad>", "<unk>", "close", "grill", "open", "oven", "the"}));
  EXPECT_EQ(tokenizer.Encode("OPEN the  fridge!", 16), (std::vector<int>{4, 6, 1}));
  EXPECT_EQ(tokenizer.Encode("open the oven", 2), (std::vector<int>{4, 6}));
  EXPECT_EQ(tokenizer.Encode("", 16), (std::vector<int>{TextTokenizer::kUnknown}));
}

TEST(TextEncoderTest, TheGoalChangesTheOutput) {
  const Policy policy(ModelVariant::kGos, SmallConfig(), 0);
  PolicySample sample = SampleWithCounts({20, 20, 20, 20, 20, 20}, 14);
  const std::vector<float> open = policy.Infer({sample}).samples[0].rotation_logits;
  sample.language = "close the grill";
  EXPECT_NE(policy.Infer({sample}).samples[0].rotation_logits, open);
}

TEST(NetworkTest, TheGripperMarginOnlyMovesTheOpenDecision) {
  EXPECT_TRUE(DecodeGripperOpen({0.0f, 0.5f}, 0));
  EXPECT_FALSE(DecodeGripperOpen({0.0f, 0.5f}, 10));  // open needs a gap above 1.0
  EXPECT_TRUE(DecodeGripperOpen({0.0f, 1.5f}, 10));
  EXPECT_FALSE(DecodeGripperOpen({0.0f, 0.0f}, 0));  // a tie is closed, as the argmax was
  // Through Infer: the same weights decode the same logits; only the decision moves.
  ModelConfig config = SmallConfig();
  const Policy plain(ModelVariant::kGos, config, 0);
  config.gripper_open_margin_tenths = 100;
  const Policy biased(ModelVariant::kGos, config, 0);
  const PolicySample sample = SampleWithCounts({20, 20, 20, 20, 20, 20}, 14);
  const PolicySampleOutput a = plain.Infer({sample}).samples[0];
  const PolicySampleOutput b = biased.Infer({sample}).samples[0];
  EXPECT_EQ(a.gripper_logits, b.gripper_logits);
  EXPECT_EQ(a.action.gripper_open, a.gripper_logits[1] > a.gripper_logits[0]);
  EXPECT_EQ(b.action.gripper_open, b.gripper_logits[1] - b.gripper_logits[0] > 10.0f);
  EXPECT_EQ(a.action.target_W, b.action.target_W);
}

}  // namespace
}  // namespace gos
