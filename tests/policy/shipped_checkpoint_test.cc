// The shipped policy (assets/policy/gos_small.ckpt, README "Training and evaluation"): it
// loads as the small GoS network with the yaw-frame anchor head (small_anchor_yaw), says how it
// was trained, and acts on a task scene.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/renderer.h"
#include "policy/checkpoint.h"
#include "policy/model_config.h"
#include "policy/network.h"
#include "policy/observation.h"
#include "scenes/task_scene.h"

namespace gos {
namespace {

const std::filesystem::path kShipped =
    std::filesystem::path(GOS_SOURCE_DIR) / "assets" / "policy" / "gos_small.ckpt";

TEST(ShippedCheckpointTest, IsTheSmallAnchorGosNetworkTrainedOnAHundredDemosPerTask) {
  ASSERT_TRUE(std::filesystem::exists(kShipped)) << kShipped;
  // A few MB: the parameters without the optimizer state (tools/export_checkpoint).
  EXPECT_LT(std::filesystem::file_size(kShipped), 8u << 20);
  const LoadedCheckpoint loaded = LoadCheckpoint(kShipped, ModelVariant::kGos);
  EXPECT_EQ(loaded.policy.config().name, "small_anchor_yaw");
  EXPECT_EQ(loaded.policy.config().anchor_head, 1);
  EXPECT_EQ(loaded.policy.config().anchor_frame, 1);
  EXPECT_EQ(loaded.policy.schedule(), "B10,C8,B6,C5,A5,B4,A4");
  EXPECT_TRUE(loaded.meta.optimizer_state.empty());
  const nlohmann::json training = nlohmann::json::parse(loaded.meta.training_json);
  EXPECT_EQ(training.at("epoch"), training.at("epochs")) << "a finished schedule";
  EXPECT_GE(training.at("episodes").get<int>(), 495) << "100 demos per task";
  EXPECT_EQ(training.at("camera_size_px"), 192) << "gos eval renders at the demos' size";
  EXPECT_TRUE(training.at("advance_achieved").get<bool>()) << "the pairing it was trained with";
}

// Table 1's seven rows (docs/TABLE1.md): each a few MB, the variant its name says, trained to
// the recipe's 3 epochs on the 96 px demos it records, with both evaluations beside it.
TEST(ShippedCheckpointTest, TheSevenTableRowsAreShippedWithTheirEvaluations) {
  const std::filesystem::path dir = kShipped.parent_path() / "table1";
  for (const ModelVariant variant : kAllModelVariants) {
    const std::string name = ModelVariantName(variant);
    const std::filesystem::path checkpoint = dir / (name + "_small.ckpt");
    ASSERT_TRUE(std::filesystem::exists(checkpoint)) << checkpoint;
    EXPECT_LT(std::filesystem::file_size(checkpoint), 8u << 20) << checkpoint;
    const LoadedCheckpoint loaded = LoadCheckpoint(checkpoint, variant);
    EXPECT_EQ(loaded.policy.config().name, "small") << name;
    const nlohmann::json training = nlohmann::json::parse(loaded.meta.training_json);
    EXPECT_EQ(training.at("epoch"), 3) << name;
    EXPECT_EQ(training.at("camera_size_px"), 96) << name;
    for (const char* variant_name : {"canonical", "challenging"}) {
      EXPECT_TRUE(std::filesystem::exists(dir / (name + "_small_eval_" + variant_name + ".json")))
          << name << " " << variant_name;
    }
  }
}

TEST(ShippedCheckpointTest, PredictsAFiniteActionOnATaskScene) {
  const LoadedCheckpoint loaded = LoadCheckpoint(kShipped);
  const Policy& policy = loaded.policy;
  SceneOptions options;
  options.camera_size_px = policy.config().image_size_px;
  const TaskScene task_scene = MakeTaskScene("open_oven", Variant::kCanonical, 3, options);
  const auto renderer = Renderer::Create(task_scene.scene->render_model());
  SegmentOptions segment_options;
  segment_options.max_segments = policy.config().max_segments;
  const PolicySample sample = MakePolicySample(*task_scene.scene, task_scene, policy.variant(),
                                               "parts", *renderer, segment_options);
  const PolicyOutput output = policy.Infer({sample});
  ASSERT_EQ(output.samples.size(), 1u);
  const PolicyAction& action = output.samples[0].action;
  EXPECT_TRUE(action.target_W.allFinite());
  // Inside the workspace (RVT/PerAct bounds, world metres).
  EXPECT_GE(action.target_W.x(), -0.3);
  EXPECT_LE(action.target_W.x(), 0.7);
  EXPECT_GE(action.target_W.z(), 0.6);
  EXPECT_LE(action.target_W.z(), 1.6);
}

}  // namespace
}  // namespace gos
