// `gos train` run as a user would: a tiny dataset recorded by `gos demos` (open_oven, one
// episode, 64 px) and a tiny network config; checkpoints, --resume, two data-parallel ranks,
// and one-line errors for bad input.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "policy/checkpoint.h"
#include "policy/distributed.h"
#include "policy/evaluation.h"
#include "policy/model_config.h"
#include "policy/training.h"
#include "tests/cli/run_gos.h"
#include "tests/support/files.h"
#include "tests/support/subprocess.h"
#include "tests/support/temp_dir.h"

namespace gos {
namespace {

namespace fs = std::filesystem;
using gos::testing::ExpectOneLineError;
using gos::testing::RunGos;
using gos::testing::RunResult;

// The dataset and the config file, made on first use and removed at exit.
const gos::testing::TempDir& Shared() {
  static gos::testing::TempDir* dir = [] {
    auto* temp = new gos::testing::TempDir();
    const RunResult demos = RunGos(
        "demos --task open_oven --variant canonical --episodes 1 "
        "--seed 0 --size 64 --out " +
        (temp->path() / "data").string());
    EXPECT_EQ(demos.exit_code, 0) << demos.stderr_text;
    temp->Write("tiny.json",
                R"({"name":"tiny","image_size_px":32,"dim":32,"heads":2,"max_segments":6,)"
                R"("mask_crop_px":8,"mask_patch_px":4,"mask_stem_channels":4,)"
                R"("mask_encoder_dim":16,"heatmap_size_px":16,"decoder_stages":2,)"
                R"("decoder_channels":16,"decoder_features":8,"head_hidden":64,)"
                R"("workspace_grid":8,"text_dim":16})");
    return temp;
  }();
  static const struct Cleanup {
    ~Cleanup() { delete dir; }
  } cleanup;
  return *dir;
}

std::string Data() { return (Shared().path() / "data").string(); }
std::string TinyConfig() { return (Shared().path() / "tiny.json").string(); }

std::string TrainArgs(const fs::path& out, const std::string& extra = "") {
  return "train --data " + Data() + " --model gos --config " + TinyConfig() + " --out " +
         out.string() + " --batch 4 --threads 1 " + extra;
}

TEST(TrainCliTest, WritesALoadableCheckpointEveryEpochAndResumes) {
  gos::testing::TempDir dir;
  const fs::path out = dir.path() / "gos.ckpt";
  const RunResult first = RunGos(TrainArgs(out, "--epochs 1"));
  ASSERT_EQ(first.exit_code, 0) << first.stderr_text;
  for (const char* fragment :
       {"epoch 1/1", "heatmap", "rotation", "gripper", "collision", "samples/s", "ETA", "wrote"}) {
    EXPECT_NE(first.stderr_text.find(fragment), std::string::npos) << fragment << "\n"
                                                                   << first.stderr_text;
  }
  EXPECT_NE(first.stdout_text.find("after epoch 1"), std::string::npos) << first.stdout_text;
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));

  LoadedCheckpoint loaded = LoadCheckpoint(out, ModelVariant::kGos);
  EXPECT_EQ(loaded.policy.config().name, "tiny");
  EXPECT_EQ(loaded.policy.config().heatmap_size_px, 16);
  EXPECT_FALSE(loaded.meta.optimizer_state.empty());
  TrainerOptions stored;
  TrainingProgress progress = ParseTrainingState(loaded.meta.training_json, "gos.ckpt", &stored);
  EXPECT_EQ(progress.epoch, 1);
  const int64_t steps_per_epoch = progress.step;
  EXPECT_GE(steps_per_epoch, 1);
  EXPECT_EQ(stored.batch_size, 4);
  // The trained network runs.
  const PolicySample sample = MakeSyntheticSample(loaded.policy.config(), 4, 32, 1);
  EXPECT_EQ(loaded.policy.Infer({sample}).samples.size(), 1u);
  // It records its demos' camera size, and gos eval renders at it unless --size says otherwise
  // (at 192 px it would see other segments than in training).
  EXPECT_EQ(TrainedCameraSizePx(loaded.meta.training_json), 64);
  const fs::path results = dir.path() / "results.json";
  const std::string eval = "eval --checkpoint " + out.string() +
                           " --task open_oven --episodes 1 --seed 100 --max-steps 1 --out " +
                           results.string();
  const RunResult evaluated = RunGos(eval);
  ASSERT_EQ(evaluated.exit_code, 0) << evaluated.stderr_text;
  EXPECT_NE(evaluated.stderr_text.find("cameras at 64 px, the size of the checkpoint's demos"),
            std::string::npos)
      << evaluated.stderr_text;
  EXPECT_EQ(ReadEvalResults(results).camera_size_px, 64);
  const RunResult asked = RunGos(eval + " --size 32");
  ASSERT_EQ(asked.exit_code, 0) << asked.stderr_text;
  EXPECT_NE(asked.stderr_text.find("note: cameras at 32 px, the checkpoint was trained on 64 px"),
            std::string::npos)
      << asked.stderr_text;
  EXPECT_EQ(ReadEvalResults(results).camera_size_px, 32);

  // --resume takes the stored schedule; --epochs raises the total.
  const RunResult resumed = RunGos(TrainArgs(out, "--epochs 2 --resume"));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.stderr_text;
  EXPECT_NE(resumed.stderr_text.find("resuming"), std::string::npos) << resumed.stderr_text;
  progress = ParseTrainingState(LoadCheckpoint(out).meta.training_json, "gos.ckpt", &stored);
  EXPECT_EQ(progress.epoch, 2);
  EXPECT_EQ(progress.step, 2 * steps_per_epoch);
  // Nothing left to do is not an error.
  const RunResult done = RunGos(TrainArgs(out, "--epochs 2 --resume"));
  EXPECT_EQ(done.exit_code, 0) << done.stderr_text;
  EXPECT_NE(done.stderr_text.find("nothing to do"), std::string::npos) << done.stderr_text;
}

TEST(TrainCliTest, TwoRanksTrainLikeOneProcess) {
  if (!DataParallel::Available()) GTEST_SKIP() << "built without the Gloo headers";
  gos::testing::TempDir dir;
  const fs::path single = dir.path() / "single.ckpt";
  const fs::path parallel = dir.path() / "parallel.ckpt";
  const RunResult one = RunGos(TrainArgs(single, "--epochs 1 --seed 3"));
  ASSERT_EQ(one.exit_code, 0) << one.stderr_text;
  const std::string master = "127.0.0.1:" + std::to_string(20000 + getpid() % 30000);
  const std::string common =
      TrainArgs(parallel, "--epochs 1 --seed 3 --world-size 2 --master " + master);
  const RunResult two = gos::testing::RunCommand(
      "{ " + std::string(GOS_BINARY) + " " + common + " --rank 1 >/dev/null 2>&1 & " + GOS_BINARY +
      " " + common + " --rank 0; status=$?; wait $! || exit 1; exit $status; }");
  ASSERT_EQ(two.exit_code, 0) << two.stderr_text;
  EXPECT_NE(two.stderr_text.find("rank 0 of 2"), std::string::npos) << two.stderr_text;

  // The same samples, steps and gradients (up to float sums in another order).
  const LoadedCheckpoint a = LoadCheckpoint(single), b = LoadCheckpoint(parallel);
  const PolicySample sample = MakeSyntheticSample(a.policy.config(), 4, 32, 2);
  const PolicySampleOutput x = a.policy.Infer({sample}).samples[0];
  const PolicySampleOutput y = b.policy.Infer({sample}).samples[0];
  ASSERT_EQ(x.rotation_logits.size(), y.rotation_logits.size());
  double worst = 0;
  for (size_t i = 0; i < x.rotation_logits.size(); ++i) {
    worst =
        std::max(worst, static_cast<double>(std::abs(x.rotation_logits[i] - y.rotation_logits[i])));
  }
  EXPECT_LT(worst, 1e-4);
}

TEST(TrainCliTest, BadFlagsAndDataGiveOneLineErrors) {
  gos::testing::TempDir dir;
  const fs::path out = dir.path() / "gos.ckpt";
  ExpectOneLineError(
      RunGos("train --data " + (dir.path() / "absent").string() + " --out " + out.string()),
      "no such dataset folder");
  fs::create_directories(dir.path() / "empty");
  ExpectOneLineError(RunGos("train --data " + (dir.path() / "empty").string() + " --config " +
                            TinyConfig() + " --out " + out.string()),
                     "no training samples");
  ExpectOneLineError(RunGos(TrainArgs(out, "--resume")), "no checkpoint to resume");
  ExpectOneLineError(RunGos(TrainArgs(out, "--batch 0")), "--batch");
  ExpectOneLineError(RunGos(TrainArgs(out, "--label-sigma 0.1")), "--label-sigma");
  ExpectOneLineError(RunGos(TrainArgs(out, "--init-partial")), "--init-partial needs --init");
  ExpectOneLineError(RunGos(TrainArgs(out, "--tasks open_oven,fly")), "unknown task 'fly'");
  ExpectOneLineError(RunGos(TrainArgs(out, "--tasks open_oven,")), "--tasks: empty task name");
  ExpectOneLineError(RunGos(TrainArgs(out, "--tasks close_grill")), "no episodes of 'close_grill'");
  ExpectOneLineError(RunGos(TrainArgs(out, "--anchor-assign part")),
                     "--anchor-assign: config 'tiny' has no anchor head");
  ExpectOneLineError(RunGos(TrainArgs(out, "--anchor-assign closest")), "--anchor-assign");
  ExpectOneLineError(RunGos(TrainArgs(out, "--train-only head,")), "--train-only: empty name");
  ExpectOneLineError(RunGos(TrainArgs(out, "--train-only anchor")),
                     "no parameter of the tiny network is named 'anchor...'");
  ExpectOneLineError(RunGos(TrainArgs(out, "--world-size 2 --rank 2")), "--rank 2 is not below");
  ExpectOneLineError(RunGos(TrainArgs(out, "--world-size 2 --master nowhere")),
                     "--master: 'nowhere' is not HOST:PORT");
  ExpectOneLineError(RunGos("train --data " + Data() + " --config huge --out " + out.string()),
                     "is neither a named config (" + NamedModelConfigList() + ") nor a JSON file");
  ExpectOneLineError(RunGos("train --data " + Data() + " --model gpt --out " + out.string()),
                     "unknown model 'gpt'");
  // An --out that cannot be written fails at the start (it failed after the first epoch), even
  // for root, before the dataset is read; nothing is left behind.
  const auto started = std::chrono::steady_clock::now();
  ExpectOneLineError(RunGos(TrainArgs("/proc/gos_train.ckpt", "--epochs 50")),
                     "--out /proc/gos_train.ckpt: cannot create a file in /proc (");
  ExpectOneLineError(RunGos(TrainArgs(dir.path() / "absent" / "gos.ckpt")),
                     "--out " + (dir.path() / "absent" / "gos.ckpt").string() + ": folder " +
                         (dir.path() / "absent").string() + " does not exist");
  ExpectOneLineError(RunGos(TrainArgs(dir.path())), "is a folder, not a file");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(), 60);
  EXPECT_FALSE(fs::exists(out));
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().filename().string().find(".gos-write-probe"), std::string::npos);
  }
}

double FinalLoss(const RunResult& run) {
  const size_t at = run.stdout_text.find(": loss ");
  return at == std::string::npos ? NAN : std::stod(run.stdout_text.substr(at + 7));
}

TEST(TrainCliTest, InitStartsAFreshRunFromAnotherCheckpointsWeights) {
  gos::testing::TempDir dir;
  const fs::path first = dir.path() / "first.ckpt", tuned = dir.path() / "tuned.ckpt";
  const RunResult trained = RunGos(TrainArgs(first, "--epochs 2"));
  ASSERT_EQ(trained.exit_code, 0) << trained.stderr_text;
  const RunResult init = RunGos(TrainArgs(tuned, "--epochs 1 --init " + first.string()));
  ASSERT_EQ(init.exit_code, 0) << init.stderr_text;
  // A fresh schedule (one epoch of its own) from the trained weights: its loss starts where the
  // first run ended, below the first run's, which started from random weights.
  LoadedCheckpoint loaded = LoadCheckpoint(tuned, ModelVariant::kGos);
  TrainerOptions stored;
  const TrainingProgress progress =
      ParseTrainingState(loaded.meta.training_json, "tuned.ckpt", &stored);
  EXPECT_EQ(progress.epoch, 1);
  EXPECT_NE(loaded.meta.training_json.find("\"initialised_from\""), std::string::npos);
  const RunResult fresh = RunGos(TrainArgs(dir.path() / "fresh.ckpt", "--epochs 1"));
  ASSERT_EQ(fresh.exit_code, 0) << fresh.stderr_text;
  EXPECT_LT(FinalLoss(init), FinalLoss(fresh)) << init.stdout_text << fresh.stdout_text;
  // Refused: with --resume, a missing file, another config, another model.
  ExpectOneLineError(RunGos(TrainArgs(tuned, "--resume --init " + first.string())),
                     "--init and --resume");
  ExpectOneLineError(
      RunGos(TrainArgs(dir.path() / "x.ckpt", "--init " + (dir.path() / "absent").string())),
      "no such checkpoint file");
  ExpectOneLineError(RunGos("train --data " + Data() + " --config small --out " +
                            (dir.path() / "y.ckpt").string() + " --init " + first.string()),
                     "holds a network of config 'tiny', not 'small'");
  ExpectOneLineError(
      RunGos("train --data " + Data() + " --model sam --config " + TinyConfig() + " --out " +
             (dir.path() / "z.ckpt").string() + " --init " + first.string()),
      "holds a 'gos' network, not 'sam'");
}

TEST(TrainCliTest, ACacheLargerThanTheFreeMemoryIsWarnedOfNotRefused) {
  gos::testing::TempDir dir;
  // 16 TiB, the flag's maximum: more than any machine this runs on has free.
  const RunResult huge =
      RunGos(TrainArgs(dir.path() / "huge.ckpt", "--epochs 1 --cache-mb 16777216"));
  ASSERT_EQ(huge.exit_code, 0) << huge.stderr_text;
  EXPECT_NE(huge.stderr_text.find("gos train: warning: --cache-mb 16777216 is more than the "),
            std::string::npos)
      << huge.stderr_text;
  EXPECT_TRUE(fs::exists(dir.path() / "huge.ckpt"));
  const RunResult small = RunGos(TrainArgs(dir.path() / "small.ckpt", "--epochs 1 --cache-mb 16"));
  ASSERT_EQ(small.exit_code, 0) << small.stderr_text;
  EXPECT_EQ(small.stderr_text.find("--cache-mb"), std::string::npos) << small.stderr_text;
}

TEST(TrainCliTest, DemosOfAnotherExpertRevisionAreWarnedOf) {
  gos::testing::TempDir dir;
  const fs::path data = dir.path() / "data";
  fs::copy(Data(), data, fs::copy_options::recursive);
  const fs::path meta = data / "open_oven" / "canonical" / "episode_0" / "meta.json";
  nlohmann::json json = nlohmann::json::parse(gos::testing::ReadFile(meta));
  json["expert_revision"] = 5;
  std::ofstream(meta) << json.dump();
  const RunResult run =
      RunGos("train --data " + data.string() + " --model gos --config " + TinyConfig() + " --out " +
             (dir.path() / "a.ckpt").string() + " --batch 4 --threads 1 --epochs 1");
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("gos train: warning: " + data.string() +
                                 ": open_oven: 1 episode by expert revision 5 (the current is 1)"),
            std::string::npos)
      << run.stderr_text;
  const RunResult current = RunGos(TrainArgs(dir.path() / "b.ckpt", "--epochs 1"));
  ASSERT_EQ(current.exit_code, 0) << current.stderr_text;
  EXPECT_EQ(current.stderr_text.find("expert revision"), std::string::npos) << current.stderr_text;
}

TEST(TrainCliTest, BadCheckpointsGiveOneLineErrors) {
  gos::testing::TempDir dir;
  const fs::path out = dir.path() / "gos.ckpt";
  // A trained checkpoint: another variant, another config, a second run without --resume.
  ASSERT_EQ(RunGos(TrainArgs(out, "--epochs 1")).exit_code, 0);
  ExpectOneLineError(RunGos("train --data " + Data() + " --model sam --config " + TinyConfig() +
                            " --out " + out.string() + " --resume"),
                     "holds a 'gos' network, not 'sam'");
  ExpectOneLineError(
      RunGos("train --data " + Data() + " --config small --out " + out.string() + " --resume"),
      "holds a network of config 'tiny', not 'small'");
  ExpectOneLineError(RunGos(TrainArgs(out, "--epochs 1")), "exists (pass --resume");
  ExpectOneLineError(RunGos(TrainArgs(out, "--epochs 2 --resume --lr 0.1")),
                     "trained with learning rate 0.0005, not 0.1");
  // Truncated and foreign files at --out.
  const fs::path truncated = dir.path() / "truncated.ckpt";
  {
    std::ifstream in(out, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(truncated, std::ios::binary).write(bytes.data(), bytes.size() / 2);
  }
  ExpectOneLineError(RunGos(TrainArgs(truncated, "--resume")),
                     "truncated.ckpt: not a GoS checkpoint");
  const fs::path text = dir.Write("notes.ckpt", "hello\n");
  ExpectOneLineError(RunGos(TrainArgs(text, "--resume")), "notes.ckpt: not a GoS checkpoint");
}

}  // namespace
}  // namespace gos
