#include "policy/anchor_head.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include <ATen/ATen.h>
#include <torch/optim/adamw.h>

#include "base/error.h"
#include "policy/anchor_parts.h"
#include "policy/backproject.h"
#include "policy/network.h"
#include "policy/torch_network.h"
#include "policy/torch_training.h"
#include "policy/training.h"

namespace gos {
namespace {

constexpr int kImagePx = 64;

AnchorCandidate Candidate(int view, double probability, const Eigen::Vector3d& mean_W) {
  AnchorCandidate candidate;
  candidate.view = view;
  candidate.probability = probability;
  candidate.mean_W = mean_W;
  candidate.centroid_W = mean_W;
  return candidate;
}

TEST(AnchorHeadTest, PenaltyIsQuadraticNearAndLinearFar) {
  EXPECT_DOUBLE_EQ(AnchorPenalty(0), 0);
  const double near = 0.003;  // 3 mm: d^2 / (2 sigma^2) = 0.005
  EXPECT_NEAR(AnchorPenalty(near), near * near / (2 * kAnchorSigmaM * kAnchorSigmaM), 1e-4);
  EXPECT_NEAR(AnchorPenalty(1.0), 1.0 / kAnchorSigmaM - 1, 0.02);
  EXPECT_LT(AnchorPenalty(0.01), AnchorPenalty(0.02));
}

// Three views agreeing on a point outvote one more confident view elsewhere, and the
// mean-shift step lands on the agreeing views' probability-weighted mean.
TEST(AnchorHeadTest, AgreeingViewsOutvoteAConfidentOutlier) {
  const Eigen::Vector3d handle(0.40, 0.10, 1.05);
  std::vector<AnchorCandidate> candidates = {
      Candidate(0, 0.40, Eigen::Vector3d(0.10, -0.30, 1.30)),
      Candidate(1, 0.20, handle + Eigen::Vector3d(0.004, 0, 0)),
      Candidate(2, 0.20, handle + Eigen::Vector3d(-0.004, 0.002, 0)),
      Candidate(3, 0.20, handle + Eigen::Vector3d(0, -0.002, 0.003)),
  };
  const AnchorDecision decision = DecodeAnchors(candidates);
  ASSERT_GE(decision.best, 1);
  EXPECT_LT((decision.target_W - handle).norm(), 0.003);
  EXPECT_GT(decision.density, 0.4);

  // Alone, the outlier is the answer.
  candidates.resize(1);
  const AnchorDecision alone = DecodeAnchors(candidates);
  EXPECT_EQ(alone.best, 0);
  EXPECT_LT((alone.target_W - candidates[0].mean_W).norm(), 1e-12);
}

TEST(AnchorHeadTest, NoCandidatesNoDecisionAndTinyProbabilitiesStillDecide) {
  EXPECT_EQ(DecodeAnchors({}).best, -1);
  const AnchorDecision tiny = DecodeAnchors({Candidate(0, 1e-6, Eigen::Vector3d(0.2, 0, 1)),
                                             Candidate(1, 2e-6, Eigen::Vector3d(0.5, 0, 1))});
  EXPECT_EQ(tiny.best, 1);
}

// The synthetic sample with the centroids of some segments unknown (no depth).
PolicySample SampleWithUnknownCentroids(uint64_t seed) {
  PolicySample sample = MakeSyntheticSample(SmallAnchorConfig(), 20, kImagePx, seed);
  for (PolicyView& view : sample.views) {
    view.segments[3].centroid_W.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
  return sample;
}

TEST(AnchorHeadTest, HeldSegmentsWithCentroidsPropose) {
  at::manual_seed(3);
  const ModelConfig config = SmallAnchorConfig();
  const Policy policy(ModelVariant::kGos, config, 1);
  const PolicySample sample = SampleWithUnknownCentroids(5);
  const PolicyBatch batch =
      BuildPolicyBatch({sample}, ModelVariant::kGos, config, policy.tokenizer());
  const PolicyTensors out = policy.net().forward(batch);
  const int64_t K = config.translation_views * batch.slots;
  ASSERT_TRUE(out.anchor_logits.defined());
  EXPECT_EQ(out.anchor_logits.sizes(), (std::vector<int64_t>{1, K}));
  EXPECT_EQ(out.anchor_means.sizes(), (std::vector<int64_t>{1, K, 3}));
  const at::Tensor valid = out.anchor_valid.view({config.translation_views, batch.slots});
  // The segment without a centroid never proposes; GoS's prune blocks drop some segments, so
  // fewer than the 19 with centroids per view propose, but every view has some.
  EXPECT_FALSE(valid.select(1, 3).any().item<bool>());
  const int64_t proposing = valid.sum().item<int64_t>();
  EXPECT_LT(proposing, config.translation_views * 19);
  EXPECT_GT(proposing, config.translation_views * 5);
  // A held segment's mean starts within a few offsets' scale of its centroid.
  const at::Tensor centroids =
      batch.centroids.slice(1, 0, config.translation_views).reshape({K, 3});
  const at::Tensor offsets = (out.anchor_means.view({K, 3}) - centroids).norm(2, 1);
  EXPECT_LT(offsets.masked_select(out.anchor_valid.view({K})).max().item<double>(),
            5 * kAnchorOffsetScaleM);

  // Infer: the components most probable first, the target their mode inside the workspace.
  const PolicyOutput inferred = policy.Infer({sample});
  const PolicySampleOutput& result = inferred.samples[0];
  EXPECT_EQ(static_cast<int64_t>(result.anchors.size()), proposing);
  ASSERT_GE(result.anchor_best, 0);
  for (size_t i = 1; i < result.anchors.size(); ++i) {
    EXPECT_GE(result.anchors[i - 1].probability, result.anchors[i].probability);
  }
  const AnchorDecision decision = DecodeAnchors(result.anchors);
  const WorkspaceBox workspace;
  EXPECT_LT((result.action.target_W -
             decision.target_W.cwiseMax(workspace.min_W).cwiseMin(workspace.max_W))
                .norm(),
            1e-9);
}

// The gate: the same weights decoded with a 1 mm gate act on the heatmaps' target (the mode
// is never that close), with a 1 m gate on the mode; the components are the same.
TEST(AnchorHeadTest, GateFallsBackToTheHeatmapsTargetWhenTheModeIsFar) {
  const PolicySample sample = SampleWithUnknownCentroids(13);
  ModelConfig tight = SmallAnchorGatedConfig();
  tight.anchor_gate_mm = 1;
  ModelConfig wide = SmallAnchorGatedConfig();
  wide.anchor_gate_mm = 1000;
  const PolicySampleOutput gated = Policy(ModelVariant::kGos, tight, 5).Infer({sample}).samples[0];
  const PolicySampleOutput kept = Policy(ModelVariant::kGos, wide, 5).Infer({sample}).samples[0];
  ASSERT_GE(gated.anchor_best, 0);
  ASSERT_EQ(gated.anchors.size(), kept.anchors.size());
  EXPECT_LT((gated.heatmap_target_W - kept.heatmap_target_W).norm(), 1e-9);

  EXPECT_TRUE(gated.anchor_gated);
  EXPECT_LT((gated.action.target_W - gated.heatmap_target_W).norm(), 1e-12);
  EXPECT_FALSE(kept.anchor_gated);
  const WorkspaceBox workspace;
  const Eigen::Vector3d mode_W = DecodeAnchors(kept.anchors).target_W;
  EXPECT_LT(
      (kept.action.target_W - mode_W.cwiseMax(workspace.min_W).cwiseMin(workspace.max_W)).norm(),
      1e-9);
  EXPECT_GT((kept.action.target_W - gated.action.target_W).norm(), 1e-3);
}

TEST(AnchorHeadTest, WeightsFromAnotherExpertOverruleAConfidentComponent) {
  // Two views agree near x = 0.2; a third, more probable on its own, sits at x = 0.5.
  const std::vector<AnchorCandidate> candidates = {Candidate(0, 0.25, Eigen::Vector3d(0.2, 0, 1)),
                                                   Candidate(1, 0.25, Eigen::Vector3d(0.201, 0, 1)),
                                                   Candidate(2, 0.5, Eigen::Vector3d(0.5, 0, 1))};
  EXPECT_GE(DecodeAnchors(candidates).best, 2);
  // The heatmaps give the lone component almost nothing: the pair wins.
  const AnchorDecision product = DecodeAnchors(candidates, 1e-3, {1.0, 1.0, 0.01});
  EXPECT_LT(product.best, 2);
  EXPECT_LT((product.target_W - Eigen::Vector3d(0.2005, 0, 1)).norm(), 2e-3);
  EXPECT_DOUBLE_EQ(AnchorHeatmapWeight(0.5, 1.0), 0.5);
  EXPECT_DOUBLE_EQ(AnchorHeatmapWeight(0, 1.0), kAnchorMinHeatmapWeight);
  EXPECT_DOUBLE_EQ(AnchorHeatmapWeight(1.2, 1.0), 1.0);  // bicubic overshoot
  EXPECT_DOUBLE_EQ(AnchorHeatmapWeight(0.3, 0), 1.0);    // no heatmap belief: no weighting
}

// Infer with the product decoding: the target is DecodeAnchors of the components weighted by
// the heatmaps' scores at their means, relative to the score at the heatmaps' own target.
TEST(AnchorHeadTest, ProductDecodingWeightsTheComponentsByTheHeatmaps) {
  const PolicySample sample = SampleWithUnknownCentroids(17);
  const ModelConfig config = SmallAnchorProductConfig();
  const PolicySampleOutput out = Policy(ModelVariant::kGos, config, 6).Infer({sample}).samples[0];
  ASSERT_GE(out.anchor_best, 0);
  std::vector<Camera> cameras;
  for (int v = 0; v < config.translation_views; ++v) cameras.push_back(sample.views[v].camera);
  const double at_target =
      HeatmapScoreAt(cameras, out.heatmaps, out.heatmap_size, out.heatmap_target_W);
  EXPECT_GT(at_target, 0);
  std::vector<double> weights;
  for (const AnchorCandidate& candidate : out.anchors) {
    weights.push_back(AnchorHeatmapWeight(
        HeatmapScoreAt(cameras, out.heatmaps, out.heatmap_size, candidate.mean_W), at_target));
  }
  const AnchorDecision decision = DecodeAnchors(out.anchors, 1e-3, weights);
  EXPECT_EQ(decision.best, out.anchor_best);
  const WorkspaceBox workspace;
  EXPECT_LT(
      (out.action.target_W - decision.target_W.cwiseMax(workspace.min_W).cwiseMin(workspace.max_W))
          .norm(),
      1e-9);
  ModelConfig plain = SmallConfig();
  plain.anchor_heatmap_product = 1;
  EXPECT_THROW(ValidateModelConfig(plain, "x.json"), InputError);
}

TEST(AnchorHeadTest, GateNeedsTheAnchorHead) {
  ModelConfig config = SmallConfig();
  config.anchor_gate_mm = 60;
  EXPECT_THROW(ValidateModelConfig(config, "x.json"), InputError);
  EXPECT_EQ(ParseModelConfig("small_anchor_gated").anchor_gate_mm, 60);
  EXPECT_EQ(ParseModelConfig("small_anchor_gated").anchor_head, 1);
  EXPECT_EQ(SmallAnchorConfig().anchor_gate_mm, 0);
}

TEST(AnchorHeadTest, GradientReachesTheAnchorHeadAndTheEncoder) {
  at::manual_seed(4);
  const ModelConfig config = SmallAnchorConfig();
  const Policy policy(ModelVariant::kGos, config, 1);
  GosNetImpl& net = policy.net();
  net.train();
  TrainingSample sample;
  sample.input = SampleWithUnknownCentroids(6);
  sample.target.target_W = Eigen::Vector3d(0.35, 0.05, 1.1);
  const TrainingTargets targets = BuildTrainingTargets({sample}, config);
  const LossSums loss = SumPolicyLoss(
      net.forward(BuildPolicyBatch({sample.input}, ModelVariant::kGos, config, policy.tokenizer())),
      targets);
  EXPECT_GT(loss.anchor.item<double>(), 0);
  loss.anchor.backward();
  for (const char* name : {"anchor.fc1.weight", "anchor.fc2.weight", "mask_encoder.out.weight"}) {
    const at::Tensor* parameter = net.named_parameters().find(name);
    ASSERT_NE(parameter, nullptr) << name;
    ASSERT_TRUE(parameter->grad().defined()) << name;
    EXPECT_GT(parameter->grad().abs().sum().item<double>(), 0) << name;
  }
  net.eval();
}

// The head learns a target set off a segment: 200 steps on one sample bring the decoded target
// within 2 cm of a label 8 cm from the segment it is set off (after 120 steps the assigned
// components' means were still 2-5 cm off).
TEST(AnchorHeadTest, LearnsAnOffsetFromASegment) {
  at::manual_seed(7);
  const ModelConfig config = SmallAnchorConfig();
  const Policy policy(ModelVariant::kGos, config, 1);
  GosNetImpl& net = policy.net();
  TrainingSample sample;
  sample.input = MakeSyntheticSample(config, 12, kImagePx, 8);
  sample.target.target_W =
      sample.input.views[0].segments[0].centroid_W + Eigen::Vector3d(0.05, -0.04, 0.05);
  const TrainingTargets targets = BuildTrainingTargets({sample}, config);
  const PolicyBatch batch =
      BuildPolicyBatch({sample.input}, ModelVariant::kGos, config, policy.tokenizer());
  torch::optim::AdamW optimizer(net.parameters(), torch::optim::AdamWOptions(1e-3));
  net.train();
  double first = 0, last = 0;
  for (int step = 0; step < 200; ++step) {
    optimizer.zero_grad();
    const LossSums loss = SumPolicyLoss(net.forward(batch), targets);
    (loss.anchor).backward();
    optimizer.step();
    (step == 0 ? first : last) = loss.anchor.item<double>();
  }
  net.eval();
  EXPECT_LT(last, 0.5 * first);
  const PolicyOutput out = policy.Infer({sample.input});
  EXPECT_LT((out.samples[0].action.target_W - sample.target.target_W).norm(), 0.02);
}

// With a part table the label is assigned to the named part's slot, not to the segment whose
// centroid is nearest: the head learns the longer offset from the assigned part and the decoded
// target comes from that component.
TEST(AnchorHeadTest, LearnsTheAssignedPartsOffsetNotTheNearestSegments) {
  at::manual_seed(9);
  const ModelConfig config = SmallAnchorConfig();
  const Policy policy(ModelVariant::kGos, config, 1);
  GosNetImpl& net = policy.net();
  TrainingSample sample;
  sample.input = MakeSyntheticSample(config, 12, kImagePx, 8);
  sample.task = "synthetic";
  sample.keyframe = 0;
  std::vector<Segment>& front = sample.input.views[0].segments;
  front[0].name = "goal/handle";
  // 1 cm from segment 1's centroid: the nearest rule would assign segment 1.
  sample.target.target_W = front[1].centroid_W + Eigen::Vector3d(0.01, 0, 0);
  ASSERT_GT((front[0].centroid_W - sample.target.target_W).norm(), 0.03);
  AnchorPartTable table;
  table.parts["synthetic"] = {"goal/handle"};
  const TrainingTargets targets =
      BuildTrainingTargets({sample}, config, kHeatmapSigmaCells, &table);
  ASSERT_TRUE(targets.anchor_assign.defined());
  EXPECT_EQ(targets.anchor_assign.sum().item<float>(), 1.0f);
  EXPECT_EQ(targets.anchor_assign[0][0][0].item<float>(), 1.0f);  // view 0, slot 0
  EXPECT_FALSE(BuildTrainingTargets({sample}, config).anchor_assign.defined());

  const PolicyBatch batch =
      BuildPolicyBatch({sample.input}, ModelVariant::kGos, config, policy.tokenizer());
  // The head alone (as `gos train --train-only anchor`): the prune decisions stay as they are,
  // so the assigned segment stays held (a pruned one would fall back to the nearest rule).
  std::vector<at::Tensor> head;
  for (const auto& item : net.named_parameters())
    if (item.key().rfind("anchor.", 0) == 0) head.push_back(item.value());
  torch::optim::AdamW optimizer(head, torch::optim::AdamWOptions(3e-3));
  net.train();
  for (int step = 0; step < 200; ++step) {
    optimizer.zero_grad();
    const PolicyTensors tensors = net.forward(batch);
    ASSERT_TRUE(tensors.anchor_valid[0][0].item<bool>());
    SumPolicyLoss(tensors, targets).anchor.backward();
    optimizer.step();
  }
  net.eval();
  const PolicySampleOutput out = policy.Infer({sample.input}).samples[0];
  ASSERT_GE(out.anchor_best, 0);
  const AnchorCandidate& chosen = out.anchors[out.anchor_best];
  EXPECT_EQ(chosen.view, 0);
  EXPECT_EQ(chosen.segment_id, front[0].id);
  EXPECT_GT(chosen.probability, 0.5);
  EXPECT_LT((out.action.target_W - sample.target.target_W).norm(), 0.02);
}

// ModelConfig::anchor_frame: the batch carries each translation-view slot's yaw axis (unit,
// SegmentYawFrame's where the segment has one, (1, 0) elsewhere and in the wrist view), and the
// head turns its offsets by it: the same weights give, with every axis at 90 deg, the world
// offsets turned by 90 deg about z.
TEST(AnchorHeadTest, YawFrameTurnsTheOffsetsIntoWorldAxes) {
  at::manual_seed(4);
  const ModelConfig config = SmallAnchorYawConfig();
  EXPECT_EQ(config.anchor_frame, 1);
  EXPECT_EQ(ParseModelConfig("small_anchor_yaw").anchor_frame, 1);
  EXPECT_EQ(ParseModelConfig("small_anchor_yaw_fixed").anchor_frame, 2);
  ModelConfig without_head = SmallConfig();
  without_head.anchor_frame = 1;
  EXPECT_THROW(ValidateModelConfig(without_head, "x.json"), InputError);

  const Policy policy(ModelVariant::kGos, config, 1);
  policy.net().eval();
  const PolicySample sample = SampleWithUnknownCentroids(6);
  PolicyBatch batch = BuildPolicyBatch({sample}, ModelVariant::kGos, config, policy.tokenizer());
  EXPECT_FALSE(
      BuildPolicyBatch({sample}, ModelVariant::kGos, SmallAnchorConfig(), policy.tokenizer())
          .segment_yaw.defined());
  ASSERT_TRUE(batch.segment_yaw.defined());
  const int V = config.num_views, S = batch.slots;
  ASSERT_EQ(batch.segment_yaw.sizes(), (std::vector<int64_t>{1, V, S, 2}));
  int framed = 0;
  for (int v = 0; v < V; ++v) {
    for (int s = 0; s < static_cast<int>(sample.views[v].segments.size()) && s < S; ++s) {
      const at::Tensor axis = batch.segment_yaw[0][v][s];
      const std::optional<Eigen::Matrix3d> frame = SegmentYawFrame(
          sample.views[v], sample.views[v].segments[s], AnchorOffsetFrame::kYawCameraSign);
      if (v < config.translation_views && frame) {
        ++framed;
        EXPECT_NEAR(axis[0].item<double>(), (*frame)(0, 0), 1e-6);
        EXPECT_NEAR(axis[1].item<double>(), (*frame)(1, 0), 1e-6);
      } else {
        EXPECT_EQ(axis[0].item<double>(), 1.0);
        EXPECT_EQ(axis[1].item<double>(), 0.0);
      }
    }
  }
  EXPECT_GT(framed, 0);

  at::NoGradGuard no_grad;
  batch.segment_yaw.select(-1, 0).fill_(1);
  batch.segment_yaw.select(-1, 1).fill_(0);
  const PolicyTensors world = policy.net().forward(batch);
  batch.segment_yaw.select(-1, 0).fill_(0);
  batch.segment_yaw.select(-1, 1).fill_(1);
  const PolicyTensors turned = policy.net().forward(batch);
  ASSERT_TRUE(at::equal(world.anchor_logits, turned.anchor_logits));
  const int64_t K = config.translation_views * S;
  const at::Tensor centroids = world.anchor_centroids.view({K, 3});
  const at::Tensor offset = world.anchor_means.view({K, 3}) - centroids;
  const at::Tensor expected = at::stack(
      {-offset.select(1, 1), offset.select(1, 0), offset.select(1, 2)}, 1);  // 90 deg about z
  const at::Tensor valid = world.anchor_valid.view({K});
  EXPECT_LT((turned.anchor_means.view({K, 3}) - centroids - expected)
                .masked_select(valid.unsqueeze(1).expand({K, 3}))
                .abs()
                .max()
                .item<double>(),
            1e-6);
}

// ModelConfig::anchor_frame_input (small_anchor_framed): the batch marks the slots whose segment
// has its own frame, and the head reads (cos, sin, has_frame), so the same segment with its
// frame and with the world fallback at the same angle gets different offsets and logits.
TEST(AnchorHeadTest, FramedHeadReadsWhetherAnOffsetIsInItsSegmentsFrame) {
  at::manual_seed(5);
  const ModelConfig config = SmallAnchorFramedConfig();
  EXPECT_EQ(config.anchor_frame, 2);
  EXPECT_EQ(config.anchor_frame_input, 1);
  EXPECT_EQ(ParseModelConfig("small_anchor_framed").anchor_frame_input, 1);
  ModelConfig unframed = SmallAnchorConfig();
  unframed.anchor_frame_input = 1;
  EXPECT_THROW(ValidateModelConfig(unframed, "x.json"), InputError);

  const Policy policy(ModelVariant::kGos, config, 1);
  const Policy plain(ModelVariant::kGos, SmallAnchorYawFixedConfig(), 1);
  const int64_t D = config.dim;
  EXPECT_EQ(policy.net().named_parameters()["anchor.fc1.weight"].size(1), 3 * D + 6);
  EXPECT_EQ(plain.net().named_parameters()["anchor.fc1.weight"].size(1), 3 * D + 3);
  policy.net().eval();
  const PolicySample sample = SampleWithUnknownCentroids(6);
  PolicyBatch batch = BuildPolicyBatch({sample}, ModelVariant::kGos, config, policy.tokenizer());
  ASSERT_TRUE(batch.segment_has_frame.defined());
  const int V = config.num_views, S = batch.slots;
  ASSERT_EQ(batch.segment_has_frame.sizes(), (std::vector<int64_t>{1, V, S}));
  int framed = 0;
  for (int v = 0; v < V; ++v) {
    for (int s = 0; s < static_cast<int>(sample.views[v].segments.size()) && s < S; ++s) {
      const bool has = SegmentYawFrame(sample.views[v], sample.views[v].segments[s],
                                       AnchorOffsetFrame::kYawFixedSign)
                           .has_value() &&
                       v < config.translation_views;
      EXPECT_EQ(batch.segment_has_frame[0][v][s].item<float>(), has ? 1.0f : 0.0f);
      framed += has;
    }
  }
  EXPECT_GT(framed, 0);

  at::NoGradGuard no_grad;
  batch.segment_yaw.select(-1, 0).fill_(1);
  batch.segment_yaw.select(-1, 1).fill_(0);
  batch.segment_has_frame.fill_(1);
  const PolicyTensors own = policy.net().forward(batch);
  batch.segment_has_frame.fill_(0);
  const PolicyTensors fallback = policy.net().forward(batch);
  const at::Tensor valid = own.anchor_valid.view({-1});
  ASSERT_GT(valid.sum().item<int64_t>(), 0);
  const at::Tensor logit_change =
      (own.anchor_logits.view({-1}) - fallback.anchor_logits.view({-1})).masked_select(valid);
  EXPECT_GT(logit_change.abs().max().item<double>(), 1e-4);
  const int64_t K = valid.size(0);
  const at::Tensor mean_change =
      (own.anchor_means.view({K, 3}) - fallback.anchor_means.view({K, 3}))
          .masked_select(valid.unsqueeze(1).expand({K, 3}));
  EXPECT_GT(mean_change.abs().max().item<double>(), 1e-5);
}

TEST(AnchorHeadTest, GridVariantsAreRefused) {
  EXPECT_THROW(Policy(ModelVariant::kDefault, SmallAnchorConfig(), 1), InputError);
  EXPECT_NO_THROW(Policy(ModelVariant::kSam, SmallAnchorConfig(), 1));
}

TEST(AnchorHeadTest, WithoutTheHeadNothingChanges) {
  const Policy policy(ModelVariant::kGos, SmallConfig(), 1);
  EXPECT_EQ(policy.net().named_parameters().find("anchor.fc1.weight"), nullptr);
  const PolicyOutput out = policy.Infer({MakeSyntheticSample(SmallConfig(), 8, kImagePx, 2)});
  EXPECT_TRUE(out.samples[0].anchors.empty());
  EXPECT_EQ(out.samples[0].anchor_best, -1);
}

}  // namespace
}  // namespace gos
