// PlanTrainingResume (policy/training.h): which options a resumed run keeps from its checkpoint,
// and the network it refuses.
#include <string>

#include <gtest/gtest.h>

#include "base/error.h"
#include "policy/checkpoint.h"
#include "policy/model_config.h"
#include "policy/network.h"
#include "policy/training.h"

namespace gos {
namespace {

ModelConfig TinyConfig() {
  ModelConfig config = SmallConfig();
  config.name = "tiny";
  config.image_size_px = 32;
  config.dim = 32;
  config.heads = 2;
  config.max_segments = 6;
  config.mask_crop_px = 8;
  config.mask_patch_px = 4;
  config.mask_stem_channels = 4;
  config.mask_encoder_dim = 16;
  config.heatmap_size_px = 16;
  config.decoder_stages = 2;
  config.decoder_channels = 16;
  config.decoder_features = 8;
  config.head_hidden = 64;
  config.workspace_grid = 8;
  config.text_dim = 16;
  return config;
}

// A checkpoint of a tiny gos network trained 3 of 6 epochs with a schedule unlike the defaults.
LoadedCheckpoint StoredRun() {
  TrainerOptions stored;
  stored.epochs = 6;
  stored.batch_size = 4;
  stored.learning_rate = 1e-3;
  stored.weight_decay = 0.05;
  stored.warmup_steps = 10;
  stored.final_lr_fraction = 0.1;
  stored.gradient_clip_norm = 2.0;
  stored.seed = 7;
  stored.augment = false;
  stored.label_sigma_cells = 0.75;
  LoadedCheckpoint checkpoint{Policy(ModelVariant::kGos, TinyConfig(), 0), {}};
  checkpoint.meta.training_json = TrainingStateJson(stored, {3, 30});
  return checkpoint;
}

TEST(TrainingResumeTest, OptionsNotGivenComeFromTheCheckpoint) {
  TrainerOptions requested;  // the defaults, as gos train passes them without flags
  requested.threads = 1;
  requested.checkpoint = "run.ckpt";
  const TrainingResumePlan plan =
      PlanTrainingResume(StoredRun(), TinyConfig(), requested, {}, "run.ckpt");
  EXPECT_EQ(plan.progress.epoch, 3);
  EXPECT_EQ(plan.progress.step, 30);
  EXPECT_EQ(plan.options.epochs, 6);
  EXPECT_EQ(plan.options.batch_size, 4);
  EXPECT_EQ(plan.options.learning_rate, 1e-3);
  EXPECT_EQ(plan.options.weight_decay, 0.05);
  EXPECT_EQ(plan.options.warmup_steps, 10);
  EXPECT_EQ(plan.options.seed, 7u);
  EXPECT_FALSE(plan.options.augment);
  EXPECT_EQ(plan.options.final_lr_fraction, 0.1);
  EXPECT_EQ(plan.options.gradient_clip_norm, 2.0);
  EXPECT_EQ(plan.options.label_sigma_cells, 0.75);
  // What the checkpoint does not hold stays the caller's.
  EXPECT_EQ(plan.options.threads, 1);
  EXPECT_EQ(plan.options.checkpoint, "run.ckpt");
  EXPECT_FALSE(plan.finished());
}

TEST(TrainingResumeTest, GivenOptionsKeepTheirValuesButNotTheUnsettableOnes) {
  TrainerOptions requested;
  requested.epochs = 8;
  requested.learning_rate = 2e-3;
  requested.augment = true;
  requested.final_lr_fraction = 0.5;  // no flag sets these: the checkpoint's win
  requested.gradient_clip_norm = 9.0;
  ExplicitTrainerOptions given;
  given.epochs = true;
  given.learning_rate = true;
  given.augment = true;
  const TrainingResumePlan plan =
      PlanTrainingResume(StoredRun(), TinyConfig(), requested, given, "run.ckpt");
  EXPECT_EQ(plan.options.epochs, 8);
  EXPECT_EQ(plan.options.learning_rate,
            2e-3);  // Trainer::Resume refuses it later
  EXPECT_TRUE(plan.options.augment);
  EXPECT_EQ(plan.options.batch_size, 4);
  EXPECT_EQ(plan.options.final_lr_fraction, 0.1);
  EXPECT_EQ(plan.options.gradient_clip_norm, 2.0);
}

// A checkpoint from before --label-sigma was trained on labels of kHeatmapSigmaCells; one that
// holds a width that is not one is refused naming the field.
TEST(TrainingResumeTest, TheLabelSigmaOfOlderCheckpointsIsTheDefault) {
  TrainerOptions options;
  options.label_sigma_cells = 3;
  ParseTrainingState(R"({"epoch":1,"step":2,"epochs":3,"batch_size":4,"learning_rate":0.001,
      "weight_decay":0.01,"warmup_steps":5,"final_lr_fraction":0.01,"gradient_clip_norm":1,
      "seed":0,"augment":true})",
                     "old.ckpt", &options);
  EXPECT_EQ(options.label_sigma_cells, kHeatmapSigmaCells);
  TrainerOptions stored;
  stored.label_sigma_cells = 0.5;
  ParseTrainingState(TrainingStateJson(stored, {1, 2}), "new.ckpt", &options);
  EXPECT_EQ(options.label_sigma_cells, 0.5);
  std::string json = TrainingStateJson(stored, {1, 2});
  json.replace(json.find("0.5"), 3, "-1.0");
  try {
    ParseTrainingState(json, "bad.ckpt", &options);
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("bad.ckpt: checkpoint training.label_sigma_cells"),
              std::string::npos)
        << error.what();
  }
}

TEST(TrainingResumeTest, AReachedEpochCountIsFinished) {
  TrainerOptions requested;
  requested.epochs = 3;
  ExplicitTrainerOptions given;
  given.epochs = true;
  EXPECT_TRUE(PlanTrainingResume(StoredRun(), TinyConfig(), requested, given, "r").finished());
}

TEST(TrainingResumeTest, AnotherConfigIsRefused) {
  ModelConfig other = TinyConfig();
  other.name = "wider";
  other.dim = 48;
  try {
    PlanTrainingResume(StoredRun(), other, TrainerOptions{}, {}, "run.ckpt");
    FAIL() << "no InputError";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()),
              "run.ckpt: holds a network of config 'tiny', not 'wider' (the "
              "sizes differ)");
  }
}

TEST(TrainingResumeTest, ACheckpointWithoutTrainingStateIsRefused) {
  LoadedCheckpoint checkpoint = StoredRun();
  checkpoint.meta.training_json = "{}";
  EXPECT_THROW(PlanTrainingResume(checkpoint, TinyConfig(), TrainerOptions{}, {}, "run.ckpt"),
               InputError);
}

}  // namespace
}  // namespace gos
