#include "policy/flops.h"

#include <gtest/gtest.h>

#include <cstdio>

namespace gos {
namespace {

double ModuleGflops(const FlopReport& report, const std::string& module) {
  for (const ModuleFlops& entry : report.modules) {
    if (entry.module == module) return entry.gflops;
  }
  ADD_FAILURE() << "no module " << module;
  return 0;
}

TEST(FlopsTest, PerViewLayerMatchesAHandCount) {
  const ModelConfig config = SmallConfig();
  ASSERT_EQ(config.dim, 64);
  ASSERT_EQ(config.mlp_ratio, 2);
  ASSERT_EQ(config.per_view_layers, 1);
  // One layer over the 20 tokens of a view, D = 64, MLP hidden 128, in multiply-adds:
  const double qkv = 20.0 * 64 * (3 * 64);                             // 245760
  const double scores = 20.0 * 20 * 64;                                // q k^T: 25600
  const double mix = 20.0 * 20 * 64;                                   // p v: 25600
  const double projection = 20.0 * 64 * 64;                            // 81920
  const double mlp = 2 * 20.0 * 64 * 128;                              // 327680
  const double per_view_macs = qkv + scores + mix + projection + mlp;  // 706560
  ASSERT_EQ(per_view_macs, 706560.0);
  const double expected_gflops = 6 * per_view_macs * 2 / 1e9;  // six views, 2 FLOPs per MAC
  const FlopReport report = CountFlops(ModelVariant::kSam, config, 6, 20);
  EXPECT_NEAR(ModuleGflops(report, "per_view_layers"), expected_gflops, 1e-12);
  EXPECT_NEAR(TransformerLayerFlops(20, 64, 2), per_view_macs * 2, 1e-6);
}

TEST(FlopsTest, ModulesSumToTheTotal) {
  for (const ModelVariant variant : kAllModelVariants) {
    const FlopReport report = CountFlops(variant, PaperConfig());
    double sum = 0;
    for (const ModuleFlops& module : report.modules) {
      EXPECT_GE(module.gflops, 0) << module.module;
      sum += module.gflops;
    }
    EXPECT_NEAR(sum, report.total_gflops, 1e-9);
    EXPECT_EQ(report.model, ModelVariantName(variant));
  }
}

// The second pass (fine_zoom) runs the whole network again: one more module of the same total.
TEST(FlopsTest, ATwoPassConfigCostsTwoForwardPasses) {
  for (const ModelVariant variant : kAllModelVariants) {
    const FlopReport one = CountFlops(variant, SmallConfig());
    const FlopReport two = CountFlops(variant, SmallFineConfig());
    EXPECT_DOUBLE_EQ(two.total_gflops, 2 * one.total_gflops) << ModelVariantName(variant);
    ASSERT_EQ(two.modules.size(), one.modules.size() + 1);
    EXPECT_EQ(two.modules.back().module, "fine_pass");
    EXPECT_DOUBLE_EQ(two.modules.back().gflops, one.total_gflops);
  }
}

TEST(FlopsTest, GosNeedsAtLeastThreeTimesFewerFlopsThanSamInBothConfigs) {
  for (const ModelConfig& config : {SmallConfig(), PaperConfig()}) {
    const double sam = CountFlops(ModelVariant::kSam, config).total_gflops;
    const double gos = CountFlops(ModelVariant::kGos, config).total_gflops;
    EXPECT_GE(sam / gos, 3.0) << config.name << ": sam " << sam << " gos " << gos;
    // Merge-only and prune-only end at the same count, so they save about as much.
    EXPECT_LT(CountFlops(ModelVariant::kMerge, config).total_gflops, sam / 2.5);
    EXPECT_LT(CountFlops(ModelVariant::kPrune, config).total_gflops, sam / 2.5);
    // vlm runs sam's network on fewer segments.
    EXPECT_LT(CountFlops(ModelVariant::kVlm, config, 6, 8).total_gflops, sam);
  }
}

TEST(FlopsTest, DefaultAndClipCostNoMoreThanGosInBothConfigs) {
  // Issue 13: RVT's decoder (the token grid as one map per view) instead of decoding each of
  // the 36 grid cells; in the paper DEFAULT costs 0.76x GoS.
  for (const ModelConfig& config : {SmallConfig(), PaperConfig()}) {
    const double gos = CountFlops(ModelVariant::kGos, config).total_gflops;
    for (const ModelVariant variant : {ModelVariant::kDefault, ModelVariant::kClip}) {
      const FlopReport report = CountFlops(variant, config);
      EXPECT_LE(report.total_gflops, gos) << config.name << " " << report.model;
      // The decoder does not grow with the tokens: the same at any requested count.
      EXPECT_EQ(CountFlops(variant, config, 6, 3).total_gflops, report.total_gflops);
    }
  }
}

TEST(FlopsTest, TheSegmentVariantsCountsArePinned) {
  // Issue 13 changed default and clip only: the segment variants' networks (and so a gos
  // checkpoint trained before) and their counts are as they were.
  EXPECT_NEAR(CountFlops(ModelVariant::kGos, SmallConfig()).total_gflops, 0.684153984, 1e-9);
  EXPECT_NEAR(CountFlops(ModelVariant::kGos, PaperConfig()).total_gflops, 5.480159744, 1e-9);
  EXPECT_NEAR(CountFlops(ModelVariant::kSam, SmallConfig()).total_gflops, 3.02234688, 1e-9);
  EXPECT_NEAR(CountFlops(ModelVariant::kSam, PaperConfig()).total_gflops, 19.99369472, 1e-9);
}

TEST(FlopsTest, GridVariantsCountGridTokens) {
  const ModelConfig config = SmallConfig();
  const FlopReport report = CountFlops(ModelVariant::kDefault, config, 6, 20);
  EXPECT_EQ(report.tokens_per_view, GridTokensPerView(config));
  EXPECT_GT(CountFlops(ModelVariant::kClip, config).total_gflops, report.total_gflops);
}

TEST(FlopsTest, ReductionBlocksAreCheaperThanPlainOnes) {
  const ModelConfig config = SmallConfig();
  const FlopReport sam = CountFlops(ModelVariant::kSam, config);
  const FlopReport gos = CountFlops(ModelVariant::kGos, config);
  EXPECT_LT(ModuleGflops(gos, "blocks.1.prune"), ModuleGflops(sam, "blocks.1.plain"));
  EXPECT_NEAR(ModuleGflops(gos, "mask_encoder.layers"), ModuleGflops(sam, "mask_encoder.layers"),
              1e-12);
  EXPECT_NEAR(ModuleGflops(gos, "decoder.tokens") * 5, ModuleGflops(sam, "decoder.tokens"), 1e-9);
}

}  // namespace
}  // namespace gos
