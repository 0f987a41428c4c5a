// `gos recipe` run as a user would (issue 12): open_oven only, the demo sets scaled to 1-2
// episodes at 64 px, a tiny network with an anchor head, one epoch per training stage, one
// evaluation episode per variant. Every stage's file lands, a second run skips them all, a
// network trained again makes the later stages again, another recipe is refused; --status reads
// where a folder stands.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/duration_text.h"
#include "policy/checkpoint.h"
#include "policy/evaluation.h"
#include "policy/training.h"
#include "tests/cli/run_gos.h"
#include "tests/support/subprocess.h"
#include "tests/support/temp_dir.h"

namespace gos {
namespace {

namespace fs = std::filesystem;
using gos::testing::ExpectOneLineError;
using gos::testing::RunGos;
using gos::testing::RunResult;

// tests/cli/table_cli_test.cc's tiny network with small_anchor_yaw's anchor head.
const char* kTinyAnchorConfig =
    R"({"name":"tiny_anchor","image_size_px":32,"dim":32,"heads":2,"max_segments":6,)"
    R"("mask_crop_px":8,"mask_patch_px":4,"mask_stem_channels":4,)"
    R"("mask_encoder_dim":16,"heatmap_size_px":16,"decoder_stages":2,)"
    R"("decoder_channels":16,"decoder_features":8,"head_hidden":64,)"
    R"("workspace_grid":8,"text_dim":16,"anchor_head":1,"anchor_frame":1})";

std::string RecipeArgs(const gos::testing::TempDir& dir, int epochs) {
  return "recipe --out " + (dir.path() / "r").string() + " --config " +
         (dir.path() / "tiny.json").string() + " --task open_oven --size 64 --demo-scale 0.01 " +
         "--epochs " + std::to_string(epochs) +
         " --anchor-epochs 1 --batch 4 --threads 1 --jobs 1 --cache-mb 64 --eval-episodes 1 "
         "--eval-challenging-episodes 1 --eval-seed 100 --max-steps 2";
}

TrainerOptions StoredOptions(const fs::path& checkpoint, int* epoch) {
  TrainerOptions stored;
  *epoch = ParseTrainingState(LoadCheckpoint(checkpoint).meta.training_json, checkpoint.string(),
                              &stored)
               .epoch;
  return stored;
}

TEST(RecipeCliTest, EveryStageLandsASecondRunSkipsThemAndANewerNetworkRedoesTheRest) {
  gos::testing::TempDir dir;
  dir.Write("tiny.json", kTinyAnchorConfig);
  const fs::path out = dir.path() / "r";
  const RunResult first = RunGos(RecipeArgs(dir, 1));
  ASSERT_EQ(first.exit_code, 0) << first.stderr_text;
  for (const char* file :
       {"recipe.json", "network.ckpt", "network_runs.json", "anchor.ckpt", "anchor_runs.json",
        "policy.ckpt", "eval_canonical.json", "eval_challenging.json"}) {
    EXPECT_TRUE(fs::exists(out / file)) << file;
  }
  // The four demo sets: canonical 1 + 1 perturbed + 2, challenging_train 1 (open_oven only).
  int canonical = 0;
  for (const auto& entry : fs::directory_iterator(out / "demos" / "open_oven" / "canonical")) {
    canonical += entry.is_directory() ? 1 : 0;
  }
  EXPECT_EQ(canonical, 4);
  EXPECT_TRUE(fs::exists(out / "demos" / "open_oven" / "challenging_train" / "episode_2000"));
  EXPECT_TRUE(fs::exists(out / "demos" / "open_oven" / "canonical" / "episode_3000"));

  // Stage 3 trained the anchor head alone, from stage 2's weights.
  int epoch = 0;
  const TrainerOptions network = StoredOptions(out / "network.ckpt", &epoch);
  EXPECT_EQ(epoch, 1);
  EXPECT_TRUE(network.trainable_prefixes.empty());
  const TrainerOptions anchor = StoredOptions(out / "anchor.ckpt", &epoch);
  EXPECT_EQ(epoch, 1);
  ASSERT_EQ(anchor.trainable_prefixes.size(), 1u);
  EXPECT_EQ(anchor.trainable_prefixes[0], "anchor");
  // The export holds the anchor stage's weights and no optimizer state.
  const LoadedCheckpoint exported = LoadCheckpoint(out / "policy.ckpt");
  EXPECT_TRUE(exported.meta.optimizer_state.empty());
  EXPECT_FALSE(LoadCheckpoint(out / "anchor.ckpt").meta.optimizer_state.empty());
  EXPECT_EQ(exported.meta.training_json, LoadCheckpoint(out / "anchor.ckpt").meta.training_json);
  const EvalResults results = ReadEvalResults(out / "eval_challenging.json");
  ASSERT_EQ(results.episodes.size(), 1u);
  EXPECT_EQ(results.episodes[0].seed, 100u);
  EXPECT_EQ(results.episodes[0].variant, Variant::kChallenging);
  EXPECT_NE(first.stdout_text.find("gos recipe: finished"), std::string::npos) << first.stdout_text;
  EXPECT_NE(first.stdout_text.find("gos recipe: canonical: "), std::string::npos);

  // --status reads the folder's files and runs nothing.
  const std::string status_args = "recipe --out " + out.string() + " --status";
  const RunResult status = RunGos(status_args);
  ASSERT_EQ(status.exit_code, 0) << status.stderr_text;
  for (const char* line : {"2/5 network: 1/1 epochs (loss ", "3/5 anchor head: 1/1 epochs (loss ",
                           " in 1 process; done", "4/5 export: ", "5/5 eval canonical: ",
                           "5/5 eval challenging: ", "\n  finished\n"}) {
    EXPECT_NE(status.stdout_text.find(line), std::string::npos) << line << "\n"
                                                                << status.stdout_text;
  }
  EXPECT_TRUE(status.stderr_text.empty()) << status.stderr_text;

  // Everything is done: nothing is run again.
  const auto exported_at = fs::last_write_time(out / "policy.ckpt");
  const RunResult second = RunGos(RecipeArgs(dir, 1));
  ASSERT_EQ(second.exit_code, 0) << second.stderr_text;
  EXPECT_EQ(second.stderr_text.find("gos train"), std::string::npos) << second.stderr_text;
  EXPECT_EQ(second.stderr_text.find("gos eval"), std::string::npos) << second.stderr_text;
  EXPECT_NE(second.stderr_text.find("2/5 network: 1 epochs trained; skipped"), std::string::npos)
      << second.stderr_text;
  EXPECT_EQ(fs::last_write_time(out / "policy.ckpt"), exported_at);

  // An anchor head older than the network (the network trained again under it): the anchor stage,
  // the export and the evaluations are made again from it.
  fs::last_write_time(out / "anchor.ckpt",
                      fs::last_write_time(out / "network.ckpt") - std::chrono::hours(1));
  const RunResult third = RunGos(RecipeArgs(dir, 1));
  ASSERT_EQ(third.exit_code, 0) << third.stderr_text;
  EXPECT_NE(third.stderr_text.find("redoing anchor.ckpt: older than network.ckpt"),
            std::string::npos)
      << third.stderr_text;
  EXPECT_NE(third.stderr_text.find("3/5 anchor head: gos train"), std::string::npos);
  EXPECT_NE(third.stderr_text.find("--init " + (out / "network.ckpt").string()), std::string::npos);
  EXPECT_NE(third.stderr_text.find("5/5 eval: gos eval"), std::string::npos);
  EXPECT_GT(fs::last_write_time(out / "policy.ckpt"), exported_at);
  EXPECT_GE(fs::last_write_time(out / "eval_canonical.json"),
            fs::last_write_time(out / "policy.ckpt"));

  // Another recipe in the same folder is refused in one line.
  ExpectOneLineError(RunGos(RecipeArgs(dir, 2)), "holds another recipe: --epochs 1, not 2");

  // A sweep interrupted part-way (the recipe asks for 2 canonical episodes, the file holds 1 and
  // is marked unfinished, as gos eval leaves it): work left that gos eval resumes, not a file to
  // make again.
  nlohmann::json stored = nlohmann::json::parse(std::ifstream(out / "recipe.json"));
  stored["canonical_episodes"] = 2;
  std::ofstream(out / "recipe.json") << stored.dump();
  nlohmann::json sweep = nlohmann::json::parse(std::ifstream(out / "eval_canonical.json"));
  ASSERT_TRUE(sweep.contains("complete")) << sweep.dump();
  sweep["complete"] = false;
  std::ofstream(out / "eval_canonical.json") << sweep.dump();
  const RunResult interrupted = RunGos(status_args);
  ASSERT_EQ(interrupted.exit_code, 0) << interrupted.stderr_text;
  EXPECT_NE(interrupted.stdout_text.find("5/5 eval canonical: 1 of 2 episodes so far ("),
            std::string::npos)
      << interrupted.stdout_text;
  EXPECT_NE(interrupted.stdout_text.find("successes); resumes\n"), std::string::npos);
  EXPECT_EQ(interrupted.stdout_text.find("to be made again"), std::string::npos)
      << interrupted.stdout_text;
  EXPECT_NE(interrupted.stdout_text.find("not finished"), std::string::npos);

  // A folder part-way: its recipe asks for 3 epochs, its one epoch's training took 10 minutes
  // (the time left is the last epoch's speed: samples / samples_per_s); a sweep is missing.
  stored["epochs"] = 3;
  std::ofstream(out / "recipe.json") << stored.dump();
  std::ofstream(out / "network_runs.json")
      << R"([{"from_epoch": 0, "to_epoch": 1, "seconds": 600}])";
  fs::remove(out / "eval_challenging.json");
  const RunResult partway = RunGos(status_args);
  ASSERT_EQ(partway.exit_code, 0) << partway.stderr_text;
  for (const char* line :
       {"2/5 network: 1/3 epochs (loss ", " samples/s), trained 10:00 in 1 process; about ",
        " left at that speed\n", "5/5 eval challenging: not yet\n",
        "not finished: run the recipe again"}) {
    EXPECT_NE(partway.stdout_text.find(line), std::string::npos) << line << "\n"
                                                                 << partway.stdout_text;
  }
  const nlohmann::json training =
      nlohmann::json::parse(LoadCheckpoint(out / "network.ckpt").meta.training_json);
  const double left_s =
      2 * training["samples"].get<double>() / training["samples_per_s"].get<double>();
  EXPECT_NE(partway.stdout_text.find("about " + FormatDuration(left_s) + " left"),
            std::string::npos)
      << partway.stdout_text;
}

TEST(RecipeCliTest, BadInputIsOneLine) {
  gos::testing::TempDir dir;
  const std::string out = " --out " + (dir.path() / "r").string();
  ExpectOneLineError(RunGos("recipe" + out + " --task nothing"), "unknown task 'nothing'");
  ExpectOneLineError(RunGos("recipe" + out + " --model nonsense"), "unknown model 'nonsense'");
  ExpectOneLineError(RunGos("recipe" + out + " --eval-seed 1000"),
                     "--eval-seed 1000: the canonical evaluation (seeds 1000-1029) overlaps the "
                     "demos' seeds 1000-1099; choose held-out seeds");
  ExpectOneLineError(RunGos("recipe" + out + " --demo-scale 0"), "--demo-scale");
  EXPECT_FALSE(fs::exists(dir.path() / "r" / "recipe.json"));
  ExpectOneLineError(RunGos("recipe" + out + " --status"),
                     "no recipe.json, not a gos recipe folder");
}

}  // namespace
}  // namespace gos
