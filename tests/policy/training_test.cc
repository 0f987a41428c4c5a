// Training: the heatmap labels and the loss, the schedule, overfitting a handful of samples,
// determinism, checkpoints with the optimizer state and --resume, and data-parallel gradients
// over two ProcessGroupGloo ranks. A tiny config (32 px, D = 32, 16 x 16 heatmaps) on synthetic
// samples keeps each test to seconds.
#include "policy/training.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <map>
#include <numeric>
#include <string>
#include <thread>

#include "base/error.h"
#include "policy/backproject.h"
#include "policy/checkpoint.h"
#include "policy/distributed.h"
#include "policy/torch_network.h"
#include "policy/torch_training.h"
#include "tests/support/temp_dir.h"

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

// A synthetic observation with a label: the target somewhere in the workspace, seen by most
// views; rotation bins, gripper and collision flags varying with the seed.
TrainingSample MakeSample(const ModelConfig& config, uint64_t seed) {
  TrainingSample sample;
  sample.input = MakeSyntheticSample(config, /*segments_per_view=*/5, config.image_size_px, seed);
  const WorkspaceBox box;
  const Eigen::Vector3d fraction(0.3 + 0.1 * (seed % 4), 0.35 + 0.1 * (seed % 3),
                                 0.2 + 0.05 * (seed % 5));
  sample.target.target_W = box.min_W + fraction.cwiseProduct(box.max_W - box.min_W);
  sample.target.num_bins = config.rotation_bins;
  sample.target.rotation_bins = {static_cast<int>(seed * 7 % 72), static_cast<int>(36 + seed % 5),
                                 static_cast<int>(seed * 13 % 72)};
  sample.target.rotation_W = QuaternionFromRotationBins(sample.target.rotation_bins);
  sample.target.gripper_open = seed % 2 == 0;
  sample.target.ignore_collisions = seed % 3 == 0;
  sample.seed = seed;
  return sample;
}

std::vector<TrainingSample> MakeSamples(const ModelConfig& config, int count, uint64_t first = 1) {
  std::vector<TrainingSample> samples;
  for (int i = 0; i < count; ++i) samples.push_back(MakeSample(config, first + i));
  return samples;
}

TrainerOptions QuietOptions() {
  TrainerOptions options;
  options.progress = false;
  options.threads = 0;  // leave the process's setting alone
  options.prefetch = false;
  return options;
}

std::vector<float> Parameters(const Policy& policy) {
  std::vector<float> values;
  for (const at::Tensor& parameter : policy.net().parameters()) {
    const at::Tensor flat = parameter.detach().contiguous().reshape(-1);
    values.insert(values.end(), flat.data_ptr<float>(), flat.data_ptr<float>() + flat.numel());
  }
  return values;
}

double MaxAbsDifference(const std::vector<float>& a, const std::vector<float>& b) {
  EXPECT_EQ(a.size(), b.size());
  double worst = 0;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    worst = std::max(worst, static_cast<double>(std::abs(a[i] - b[i])));
  }
  return worst;
}

void ExpectInputError(const std::function<void()>& run, const std::string& fragment) {
  try {
    run();
    ADD_FAILURE() << "no error; expected one containing '" << fragment << "'";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(fragment), std::string::npos) << error.what();
    EXPECT_EQ(std::string(error.what()).find('\n'), std::string::npos) << error.what();
  }
}

// ---- Labels and the loss
// --------------------------------------------------------------------------

TEST(HeatmapLabelTest, GaussianSumsToOneAndPeaksAtTheTarget) {
  const std::vector<float> label = GaussianHeatmap(16, 5.2, 9.7);
  EXPECT_NEAR(std::accumulate(label.begin(), label.end(), 0.0), 1.0, 1e-5);
  const int best = static_cast<int>(std::max_element(label.begin(), label.end()) - label.begin());
  EXPECT_EQ(best % 16, 5);  // cell 5 spans x in [5, 6), its centre 5.5
  EXPECT_EQ(best / 16, 9);
  // sigma 1.5 cells: one cell to the side carries exp(-1 / 4.5) of the peak (up to the offset).
  const std::vector<float> centred = GaussianHeatmap(16, 8.5, 8.5);
  EXPECT_NEAR(centred[8 * 16 + 9] / centred[8 * 16 + 8], std::exp(-1.0 / (2 * 1.5 * 1.5)), 1e-5);
}

TEST(HeatmapLabelTest, TargetCoordinatesFollowTheNetworksConvention) {
  const ModelConfig config = TinyConfig();
  const TrainingSample sample = MakeSample(config, 1);
  int seen = 0;
  for (int v = 0; v < config.translation_views; ++v) {
    const Camera& camera = sample.input.views[v].camera;
    const auto xy = HeatmapTargetCoordinates(camera, 16, sample.target.target_W);
    if (!xy) continue;
    ++seen;
    // The label's argmax cell, read back as the network reads a heatmap, lands within half a
    // cell of the target's image projection.
    const std::vector<float> label = GaussianHeatmap(16, (*xy)[0], (*xy)[1]);
    const std::array<double, 2> pixel = HeatmapArgmaxPixel(label, 16, camera);
    const Eigen::Vector3d p_C = camera.X_WorldCamera.inverse() * sample.target.target_W;
    const double u = camera.fx * p_C.x() / p_C.z() + camera.cx;
    const double v_px = camera.fy * p_C.y() / p_C.z() + camera.cy;
    EXPECT_LE(std::abs(pixel[0] - u), 0.5 * camera.width / 16 + 1e-9);
    EXPECT_LE(std::abs(pixel[1] - v_px), 0.5 * camera.height / 16 + 1e-9);
  }
  EXPECT_GE(seen, 3);
  // Behind the camera, or outside the image: no label.
  const Camera& front = sample.input.views[0].camera;
  const Eigen::Vector3d behind = front.X_WorldCamera * Eigen::Vector3d(0, 0, -1);
  EXPECT_FALSE(HeatmapTargetCoordinates(front, 16, behind));
  const Eigen::Vector3d aside = front.X_WorldCamera * Eigen::Vector3d(10, 0, 1);
  EXPECT_FALSE(HeatmapTargetCoordinates(front, 16, aside));
}

TEST(TrainingLossTest, PerfectLogitsGiveZeroAndViewsWithoutTheTargetAreSkipped) {
  const ModelConfig config = TinyConfig();
  std::vector<TrainingSample> samples = MakeSamples(config, 2);
  // Sample 1's target far above the scene, outside every view: no heatmap term at all.
  samples[1].target.target_W = Eigen::Vector3d(0, 0, 1000);
  const TrainingTargets targets = BuildTrainingTargets(samples, config);
  EXPECT_GE(targets.heatmap_valid[0].sum().item<int64_t>(), 3);
  EXPECT_EQ(targets.heatmap_valid[1].sum().item<int64_t>(), 0);

  const int64_t Vt = config.translation_views, H = config.heatmap_size_px,
                bins = config.rotation_bins;
  PolicyTensors tensors;
  tensors.heatmap_logits = at::log(targets.heatmap.clamp_min(1e-30)).view({2, Vt, H, H});
  tensors.rotation_logits = at::zeros({2, 3, bins});
  tensors.rotation_logits.scatter_(2, targets.rotation.unsqueeze(2), 50.0);
  tensors.gripper_logits = at::zeros({2, 2}).scatter_(1, targets.gripper.unsqueeze(1), 50.0);
  tensors.collision_logits = at::zeros({2, 2}).scatter_(1, targets.collision.unsqueeze(1), 50.0);
  const LossSums perfect = SumPolicyLoss(tensors, targets);
  EXPECT_NEAR(perfect.heatmap.item<double>(), 0, 1e-3);
  EXPECT_NEAR(perfect.total.item<double>(), 0, 1e-3);

  // Uniform logits: heatmap KL = log(H^2) - entropy(label) for sample 0, nothing for sample 1;
  // rotation 3 log(bins) per sample, gripper and collision log 2.
  tensors.heatmap_logits = at::zeros({2, Vt, H, H});
  tensors.rotation_logits = at::zeros({2, 3, bins});
  tensors.gripper_logits = at::zeros({2, 2});
  tensors.collision_logits = at::zeros({2, 2});
  const LossSums uniform = SumPolicyLoss(tensors, targets);
  const at::Tensor valid = targets.heatmap_valid[0];
  const double entropy = (targets.heatmap_entropy[0] * valid.to(at::kFloat)).sum().item<double>() /
                         valid.sum().item<double>();
  EXPECT_NEAR(uniform.heatmap.item<double>(), std::log(H * H) - entropy, 1e-4);
  EXPECT_NEAR(uniform.rotation.item<double>(), 2 * 3 * std::log(bins), 1e-4);
  EXPECT_NEAR(uniform.gripper.item<double>(), 2 * std::log(2.0), 1e-5);
  EXPECT_NEAR(uniform.collision.item<double>(), 2 * std::log(2.0), 1e-5);
}

// --label-sigma: a narrower Gaussian at the same place (its peak cell higher, its entropy lower),
// still summing to 1 in every view.
TEST(TrainingLossTest, TheLabelSigmaNarrowsTheHeatmapLabel) {
  const ModelConfig config = TinyConfig();
  const std::vector<TrainingSample> samples = MakeSamples(config, 1);
  const TrainingTargets wide = BuildTrainingTargets(samples, config);
  const TrainingTargets narrow = BuildTrainingTargets(samples, config, 0.75);
  ASSERT_TRUE(at::equal(wide.heatmap_valid, narrow.heatmap_valid));
  int checked = 0;
  for (int64_t v = 0; v < config.translation_views; ++v) {
    if (!wide.heatmap_valid[0][v].item<bool>()) continue;
    const at::Tensor a = wide.heatmap[0][v], b = narrow.heatmap[0][v];
    EXPECT_NEAR(b.sum().item<double>(), 1.0, 1e-5);
    EXPECT_EQ(a.argmax().item<int64_t>(), b.argmax().item<int64_t>());
    EXPECT_GT(b.max().item<double>(), 2.0 * a.max().item<double>());
    EXPECT_LT(narrow.heatmap_entropy[0][v].item<double>(),
              wide.heatmap_entropy[0][v].item<double>() - 0.8);
    ++checked;
  }
  EXPECT_GE(checked, 3);
}

TEST(LearningRateTest, WarmsUpLinearlyThenDecaysByCosine) {
  const LearningRateSchedule schedule{1e-3, 10, 110, 0.01};
  EXPECT_DOUBLE_EQ(schedule.At(0), 1e-4);
  EXPECT_DOUBLE_EQ(schedule.At(9), 1e-3);
  EXPECT_NEAR(schedule.At(10), 1e-3, 1e-12);
  EXPECT_NEAR(schedule.At(109), 1e-5, 1e-12);
  EXPECT_NEAR(schedule.At(500), 1e-5, 1e-12);
  EXPECT_NEAR(schedule.At(10 + 99 / 2.0), 0.5 * (1e-3 + 1e-5), 1e-5);
  for (int64_t step = 10; step < 109; ++step) EXPECT_GE(schedule.At(step), schedule.At(step + 1));
}

// ---- Training -----------------------------------------------------------------------------------

TEST(TrainerTest, TinyModelOverfitsAHandfulOfSamples) {
  const ModelConfig config = TinyConfig();
  const std::vector<TrainingSample> samples = MakeSamples(config, 4);
  TrainerOptions options = QuietOptions();
  options.epochs = 120;
  options.batch_size = 4;
  options.learning_rate = 3e-3;
  options.warmup_steps = 10;
  options.weight_decay = 0;
  options.augment = false;
  Trainer trainer(Policy(ModelVariant::kGos, config, 1), samples, options);
  const HeadLosses before = EvaluateLoss(trainer.policy(), samples);
  trainer.Run();
  const HeadLosses after = EvaluateLoss(trainer.policy(), samples);
  EXPECT_EQ(trainer.progress().epoch, 120);
  EXPECT_EQ(trainer.progress().step, 120);
  EXPECT_LT(after.heatmap * 3, before.heatmap) << before.heatmap << " -> " << after.heatmap;
  EXPECT_LT(after.total * 10, before.total)
      << "before " << before.total << " (heatmap " << before.heatmap << ", rotation "
      << before.rotation << ") after " << after.total << " (heatmap " << after.heatmap
      << ", rotation " << after.rotation << ", gripper " << after.gripper << ", collision "
      << after.collision << ")";
}

TEST(TrainerTest, SameSeedSameParametersAndResumeContinuesExactly) {
  const ModelConfig config = TinyConfig();
  const std::vector<TrainingSample> samples = MakeSamples(config, 6);
  TrainerOptions options = QuietOptions();
  options.epochs = 2;
  options.batch_size = 4;  // 2 steps per epoch, the second one short
  options.warmup_steps = 2;
  options.seed = 5;
  options.augment = true;

  Trainer straight(Policy(ModelVariant::kGos, config, 3), samples, options);
  straight.Run();
  Trainer again(Policy(ModelVariant::kGos, config, 3), samples, options);
  again.Run();
  EXPECT_EQ(Parameters(straight.policy()), Parameters(again.policy()));

  gos::testing::TempDir dir;
  const std::filesystem::path path = dir.path() / "run.ckpt";
  TrainerOptions first_options = options;
  first_options.checkpoint = path;
  {
    Trainer first(Policy(ModelVariant::kGos, config, 3), samples, first_options);
    first.RunEpoch();
  }
  LoadedCheckpoint loaded = LoadCheckpoint(path, ModelVariant::kGos);
  EXPECT_FALSE(loaded.meta.optimizer_state.empty());
  TrainerOptions stored;
  const TrainingProgress progress =
      ParseTrainingState(loaded.meta.training_json, "run.ckpt", &stored);
  EXPECT_EQ(progress.epoch, 1);
  EXPECT_EQ(progress.step, 2);
  EXPECT_EQ(stored.batch_size, 4);
  EXPECT_EQ(stored.seed, 5u);
  EXPECT_TRUE(stored.augment);

  Trainer second(std::move(loaded.policy), samples, options);
  second.Resume(loaded.meta, path.string());
  EXPECT_EQ(second.progress().epoch, 1);
  second.RunEpoch();
  EXPECT_EQ(second.progress().step, 4);
  EXPECT_LE(MaxAbsDifference(Parameters(second.policy()), Parameters(straight.policy())), 1e-6);
  // Without the optimizer state the run would differ: the comparison above can fail.
  Trainer fresh_optimizer(std::move(LoadCheckpoint(path).policy), samples, options);
  fresh_optimizer.RunEpoch();
  EXPECT_GT(MaxAbsDifference(Parameters(fresh_optimizer.policy()), Parameters(straight.policy())),
            1e-5);
}

TEST(TrainerTest, ResumeRefusesOtherOptionsAndCheckpointsWithoutTrainingState) {
  const ModelConfig config = TinyConfig();
  const std::vector<TrainingSample> samples = MakeSamples(config, 2);
  gos::testing::TempDir dir;
  TrainerOptions options = QuietOptions();
  options.epochs = 1;
  options.batch_size = 2;
  options.checkpoint = dir.path() / "a.ckpt";
  {
    Trainer trainer(Policy(ModelVariant::kGos, config, 1), samples, options);
    trainer.Run();
  }
  LoadedCheckpoint loaded = LoadCheckpoint(options.checkpoint);
  TrainerOptions other = options;
  other.batch_size = 1;
  Trainer trainer(std::move(loaded.policy), samples, other);
  ExpectInputError([&] { trainer.Resume(loaded.meta, "a.ckpt"); },
                   "a.ckpt: the checkpoint was trained with batch size 2, not 1");
  TrainerOptions sharper = options;
  sharper.label_sigma_cells = 0.75;
  LoadedCheckpoint again = LoadCheckpoint(options.checkpoint);
  Trainer sharper_trainer(std::move(again.policy), samples, sharper);
  ExpectInputError([&] { sharper_trainer.Resume(again.meta, "a.ckpt"); },
                   "a.ckpt: the checkpoint was trained with label sigma 1.5, not 0.75");
  // The pairing rule is recorded; a checkpoint from before it paired with the keyframe reached.
  TrainerOptions reached = options;
  reached.advance_achieved = false;
  LoadedCheckpoint third = LoadCheckpoint(options.checkpoint);
  Trainer reached_trainer(std::move(third.policy), samples, reached);
  ExpectInputError(
      [&] { reached_trainer.Resume(third.meta, "a.ckpt"); },
      "a.ckpt: the checkpoint was trained with pairing of achieved --every frames with "
      "the next keyframe, not with the keyframe reached");
  nlohmann::json old_state = nlohmann::json::parse(third.meta.training_json);
  ASSERT_TRUE(old_state.at("advance_achieved").get<bool>());
  old_state.erase("advance_achieved");
  TrainerOptions parsed;
  ParseTrainingState(old_state.dump(), "old.ckpt", &parsed);
  EXPECT_FALSE(parsed.advance_achieved);

  const Policy plain(ModelVariant::kGos, config, 1);
  SaveCheckpoint(dir.path() / "plain.ckpt", plain);
  LoadedCheckpoint untrained = LoadCheckpoint(dir.path() / "plain.ckpt");
  Trainer from_plain(std::move(untrained.policy), samples, options);
  ExpectInputError([&] { from_plain.Resume(untrained.meta, "plain.ckpt"); },
                   "plain.ckpt: checkpoint holds no training state");
}

TEST(TrainerTest, TrainOnlyChangesTheNamedParametersAndResumeKeepsTheChoice) {
  const ModelConfig config = TinyConfig();
  const std::vector<TrainingSample> samples = MakeSamples(config, 4);
  gos::testing::TempDir dir;
  TrainerOptions options = QuietOptions();
  options.epochs = 1;
  options.batch_size = 2;
  options.warmup_steps = 0;
  options.trainable_prefixes = {"head."};
  options.checkpoint = dir.path() / "head.ckpt";
  const Policy start(ModelVariant::kGos, config, 4);
  std::map<std::string, at::Tensor> before;
  for (const auto& item : start.net().named_parameters())
    before[item.key()] = item.value().detach().clone();
  Trainer trainer(Policy(ModelVariant::kGos, config, 4), samples, options);
  trainer.Run();
  int changed = 0, frozen = 0;
  for (const auto& item : trainer.policy().net().named_parameters()) {
    const bool moved = !at::equal(item.value().detach(), before.at(item.key()));
    if (item.key().rfind("head.", 0) == 0) {
      changed += moved;
    } else {
      EXPECT_FALSE(moved) << item.key() << " is not under head. but was trained";
      ++frozen;
    }
  }
  EXPECT_GT(changed, 0);
  EXPECT_GT(frozen, changed);

  LoadedCheckpoint loaded = LoadCheckpoint(options.checkpoint);
  TrainerOptions stored;
  ParseTrainingState(loaded.meta.training_json, "head.ckpt", &stored);
  EXPECT_EQ(stored.trainable_prefixes, std::vector<std::string>{"head."});
  TrainerOptions everything = options;
  everything.trainable_prefixes.clear();
  Trainer all(std::move(loaded.policy), samples, everything);
  ExpectInputError([&] { all.Resume(loaded.meta, "head.ckpt"); },
                   "head.ckpt: the checkpoint was trained with --train-only head., not all "
                   "parameters");

  TrainerOptions unknown = options;
  unknown.trainable_prefixes = {"nonesuch"};
  ExpectInputError([&] { Trainer(Policy(ModelVariant::kGos, config, 4), samples, unknown); },
                   "no parameter of the tiny network is named 'nonesuch...' (its modules: ");
}

// ---- Data parallel ------------------------------------------------------------------------------

TEST(DataParallelTest, TwoRanksAverageToOneProcessesGradient) {
  if (!DataParallel::Available()) GTEST_SKIP() << "built without the Gloo headers";
  const ModelConfig config = TinyConfig();
  const std::vector<TrainingSample> samples = MakeSamples(config, 5);
  const std::vector<size_t> batch = {4, 0, 3, 1, 2};  // odd: the ranks get 3 and 2 samples
  TrainerOptions options = QuietOptions();
  options.augment = true;

  std::vector<float> single;
  {
    Trainer trainer(Policy(ModelVariant::kGos, config, 9), samples, options);
    single = trainer.BatchGradientForTesting(batch);
  }
  ASSERT_FALSE(single.empty());

  gos::testing::TempDir dir;
  std::vector<Policy> policies;
  for (int rank = 0; rank < 2; ++rank) policies.emplace_back(ModelVariant::kGos, config, 9);
  std::vector<std::vector<float>> gradients(2);
  std::vector<std::string> failures(2);
  std::vector<std::thread> ranks;
  for (int rank = 0; rank < 2; ++rank) {
    ranks.emplace_back([&, rank] {
      try {
        DataParallel parallel(dir.path() / "store", rank, 2, /*timeout_s=*/60);
        TrainerOptions rank_options = options;
        rank_options.parallel = &parallel;
        Trainer trainer(std::move(policies[rank]), samples, rank_options);
        gradients[rank] = trainer.BatchGradientForTesting(batch);
        parallel.Barrier();
      } catch (const std::exception& error) {
        failures[rank] = error.what();
      }
    });
  }
  for (std::thread& thread : ranks) thread.join();
  ASSERT_EQ(failures[0], "");
  ASSERT_EQ(failures[1], "");
  EXPECT_EQ(gradients[0], gradients[1]);  // every rank steps with the same gradient
  double scale = 0;
  for (const float g : single) scale = std::max(scale, static_cast<double>(std::abs(g)));
  ASSERT_GT(scale, 0);
  EXPECT_LE(MaxAbsDifference(gradients[0], single), 1e-5 * std::max(1.0, scale))
      << "largest gradient " << scale;
}

// The timeouts (DataParallelOptions::timeout_s, 300 s in gos train): a rank whose peers never
// come, or whose peer has left, throws instead of waiting for ever.
TEST(DataParallelTest, ALoneRankGivesUpAfterItsTimeout) {
  if (!DataParallel::Available()) GTEST_SKIP() << "built without the Gloo headers";
  gos::testing::TempDir dir;
  const auto start = std::chrono::steady_clock::now();
  std::string failure;
  try {
    DataParallel parallel(dir.path() / "store", 0, 2, /*timeout_s=*/2);
  } catch (const std::exception& error) {
    failure = error.what();
  }
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_NE(failure.find("data-parallel group over " + (dir.path() / "store").string()),
            std::string::npos)
      << failure;
  EXPECT_GE(waited, 1.5) << "it waited for the other rank first";
}

TEST(DataParallelTest, ACollectiveWhosePeerLeftThrows) {
  if (!DataParallel::Available()) GTEST_SKIP() << "built without the Gloo headers";
  gos::testing::TempDir dir;
  std::atomic<bool> peer_gone{false};
  std::string failure, joined_failure;
  std::thread peer([&] {
    try {
      DataParallel parallel(dir.path() / "store", 1, 2, /*timeout_s=*/5);
      parallel.Barrier();
    } catch (const std::exception& error) {
      joined_failure = error.what();
    }
    peer_gone = true;  // its group is destroyed: it will not all-reduce
  });
  try {
    DataParallel parallel(dir.path() / "store", 0, 2, /*timeout_s=*/5);
    parallel.Barrier();
    while (!peer_gone) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::vector<float> values(16, 1.0f);
    parallel.AllReduceSum(values.data(), static_cast<int64_t>(values.size()));
  } catch (const std::exception& error) {
    failure = error.what();
  }
  peer.join();
  EXPECT_EQ(joined_failure, "");
  EXPECT_NE(failure, "") << "the all-reduce with a rank gone returned";
}

TEST(DataParallelTest, MasterAddressIsParsed) {
  std::string host;
  int port = 0;
  ParseMasterAddress("node-3:29501", &host, &port);
  EXPECT_EQ(host, "node-3");
  EXPECT_EQ(port, 29501);
  ExpectInputError([&] { ParseMasterAddress("node-3", &host, &port); },
                   "--master: 'node-3' is not HOST:PORT");
  ExpectInputError([&] { ParseMasterAddress("node:99999", &host, &port); }, "port '99999'");
}

}  // namespace
}  // namespace gos
