// `gos table` run as a user would (issue 13): a tiny dataset (open_oven, one episode, 64 px), a
// tiny network config and a one-epoch recipe; two rows give all three outputs, a second run
// skips them, a run killed during training resumes from its checkpoint.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "policy/checkpoint.h"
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

const gos::testing::TempDir& Shared() {
  static gos::testing::TempDir* dir = [] {
    auto* temp = new gos::testing::TempDir();
    const RunResult demos =
        RunGos("demos --task open_oven --variant canonical --episodes 1 --seed 0 --size 64 --out " +
               (temp->path() / "data").string());
    EXPECT_EQ(demos.exit_code, 0) << demos.stderr_text;
    // As tests/cli/train_cli_test.cc's, with a 2 x 2 token grid for default and clip (32 px in
    // 16 px cells) that the 16 px heatmap's side divides.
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

std::string TableArgs(const fs::path& out, const std::string& rows, int epochs) {
  return "table --data " + (Shared().path() / "data").string() + " --out " + out.string() +
         " --rows " + rows + " --config " + (Shared().path() / "tiny.json").string() +
         " --epochs " + std::to_string(epochs) +
         " --batch 4 --threads 1 --cache-mb 64 --eval-tasks open_oven --eval-episodes 1 "
         "--eval-challenging-episodes 1 --eval-seed 100 --eval-size 32 --max-steps 2 "
         "--forward-repeats 1";
}

nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

int TrainedEpochs(const fs::path& checkpoint) {
  TrainerOptions stored;
  return ParseTrainingState(LoadCheckpoint(checkpoint).meta.training_json, checkpoint.string(),
                            &stored)
      .epoch;
}

TEST(TableCliTest, TwoRowsGiveAllThreeOutputsAndASecondRunSkipsThem) {
  gos::testing::TempDir dir;
  const fs::path out = dir.path() / "table";
  const RunResult first = RunGos(TableArgs(out, "gos,default", 1));
  ASSERT_EQ(first.exit_code, 0) << first.stderr_text;
  EXPECT_NE(first.stdout_text.find("2 of 2 rows finished"), std::string::npos) << first.stdout_text;
  for (const char* file : {"table1.json", "TABLE1.md", "table1.png", "recipe.json",
                           "gos/model.ckpt", "gos/canonical.json", "gos/challenging.json",
                           "gos/bench.json", "gos/train_runs.json", "default/model.ckpt"}) {
    EXPECT_TRUE(fs::exists(out / file)) << file;
  }
  const nlohmann::json table = ReadJson(out / "table1.json");
  EXPECT_EQ(table["format"], "gos-table1-1");
  ASSERT_EQ(table["rows"].size(), 2u);
  for (const nlohmann::json& row : table["rows"]) {
    EXPECT_TRUE(row["finished"].get<bool>()) << row.dump();
    EXPECT_EQ(row["trained_epochs"], 1);
    EXPECT_GT(row["gflops"].get<double>(), 0);
    EXPECT_GT(row["forward_ms"].get<double>(), 0);
    EXPECT_GT(row["train"]["samples_per_s"].get<double>(), 0);
    EXPECT_GT(row["train"]["wall_s"].get<double>(), 0);
    for (const char* variant : {"canonical", "challenging"}) {
      const nlohmann::json& stats = row[variant]["tasks"]["open_oven"];
      EXPECT_EQ(stats["episodes"], 1) << row.dump();
      EXPECT_EQ(stats["ci95"].size(), 2u);
      EXPECT_TRUE(row[variant]["overall"].contains("ci95"));
    }
    EXPECT_GT(row["paper"]["gflops"].get<double>(), 0);
  }
  EXPECT_EQ(table["rows"][1]["tokens_per_view"], 4.0);  // default: the 2 x 2 grid
  std::ifstream md_file(out / "TABLE1.md");
  const std::string md((std::istreambuf_iterator<char>(md_file)), std::istreambuf_iterator<char>());
  for (const char* fragment : {"| OURS-GOS (`gos`) |", "| DEFAULT (`default`) |", "41.1", "16.6",
                               "## Canonical", "## Challenging", "## Cost"}) {
    EXPECT_NE(md.find(fragment), std::string::npos) << fragment << "\n" << md;
  }
  std::ifstream png(out / "table1.png", std::ios::binary);
  std::string magic(8, '\0');
  png.read(magic.data(), 8);
  EXPECT_EQ(magic, "\x89PNG\r\n\x1a\n");

  // Everything is done: skipped, nothing retrained.
  const auto written = fs::last_write_time(out / "gos" / "model.ckpt");
  const RunResult second = RunGos(TableArgs(out, "gos,default", 1));
  ASSERT_EQ(second.exit_code, 0) << second.stderr_text;
  EXPECT_NE(second.stderr_text.find("gos: finished (checkpoint and results valid); skipped"),
            std::string::npos)
      << second.stderr_text;
  EXPECT_NE(second.stderr_text.find("default: finished"), std::string::npos) << second.stderr_text;
  EXPECT_EQ(second.stderr_text.find("gos train"), std::string::npos) << second.stderr_text;
  EXPECT_EQ(fs::last_write_time(out / "gos" / "model.ckpt"), written);

  // Another recipe in the same folder is refused in one line.
  ExpectOneLineError(RunGos(TableArgs(out, "gos", 2)),
                     "recipe.json: this table was started with --epochs 1, not 2");
}

TEST(TableCliTest, AKilledRunResumesFromItsLastCheckpoint) {
  gos::testing::TempDir dir;
  const fs::path out = dir.path() / "table";
  const fs::path checkpoint = out / "gos" / "model.ckpt";
  // Killed (SIGKILL, with its gos train child: PR_SET_PDEATHSIG) once the first epoch's
  // checkpoint is written.
  const RunResult killed = gos::testing::RunCommand(
      std::string(GOS_BINARY) + " " + TableArgs(out, "gos", 4) + " >/dev/null 2>&1 & p=$!; " +
      "i=0; while [ ! -f " + checkpoint.string() + " ] && [ $i -lt 6000 ]; do sleep 0.05; " +
      "i=$((i+1)); done; kill -9 $p; wait $p; " + "sleep 1; exit 0");
  ASSERT_EQ(killed.exit_code, 0) << killed.stderr_text;
  ASSERT_TRUE(fs::exists(checkpoint));
  const int epochs_at_kill = TrainedEpochs(checkpoint);
  EXPECT_GE(epochs_at_kill, 1);
  EXPECT_FALSE(fs::exists(out / "table1.json"));

  const RunResult resumed = RunGos(TableArgs(out, "gos", 4));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.stderr_text;
  if (epochs_at_kill < 4) {
    EXPECT_NE(resumed.stderr_text.find("--resume"), std::string::npos) << resumed.stderr_text;
    EXPECT_NE(resumed.stderr_text.find("resuming " + checkpoint.string() + " at epoch"),
              std::string::npos)
        << resumed.stderr_text;
  }
  EXPECT_EQ(TrainedEpochs(checkpoint), 4);
  const nlohmann::json table = ReadJson(out / "table1.json");
  ASSERT_EQ(table["rows"].size(), 1u);
  EXPECT_TRUE(table["rows"][0]["finished"].get<bool>());
  EXPECT_TRUE(fs::exists(out / "TABLE1.md"));
  EXPECT_TRUE(fs::exists(out / "table1.png"));
}

TEST(TableCliTest, BadInputIsOneLine) {
  gos::testing::TempDir dir;
  const std::string data = " --data " + (Shared().path() / "data").string();
  const std::string out = " --out " + (dir.path() / "t").string();
  ExpectOneLineError(RunGos("table" + data + out + " --rows gos,nonsense"),
                     "--rows: unknown model 'nonsense'");
  ExpectOneLineError(RunGos("table" + data + out + " --rows gos,gos"),
                     "--rows: 'gos' is listed twice");
  ExpectOneLineError(RunGos("table --data /nonexistent" + out), "no such dataset folder");
  ExpectOneLineError(RunGos("table" + data + out + " --eval-tasks nothing"),
                     "--eval-tasks: unknown task 'nothing'");
  // The demo (open_oven canonical seed 0) is among the evaluation's seeds (0 on, the default):
  // the rows would be evaluated on a training scene.
  ExpectOneLineError(
      RunGos("table" + data + out + " --eval-tasks open_oven"),
      "--eval-seed 0: the canonical evaluation of open_oven would run on training scenes (" +
          (Shared().path() / "data" / "open_oven" / "canonical" / "episode_0").string() +
          " is a demo of --data); choose held-out seeds");
  EXPECT_FALSE(fs::exists(dir.path() / "t" / "recipe.json"));
  // A folder without demos cannot say at what size to evaluate.
  fs::create_directories(dir.path() / "empty");
  ExpectOneLineError(RunGos("table --data " + (dir.path() / "empty").string() + out +
                            " --eval-tasks open_oven --eval-seed 100"),
                     "no episodes");
}

// Without --eval-size the rows are evaluated at the camera size of --data's demos (64 px
// here), the size they were trained on.
TEST(TableCliTest, TheEvaluationSizeIsTheDemosUnlessGiven) {
  gos::testing::TempDir dir;
  const std::string base = "table --data " + (Shared().path() / "data").string() +
                           " --eval-tasks open_oven --eval-seed 100 --summary-only --out ";
  const auto table_md = [](const fs::path& folder) {
    std::ifstream in(folder / "TABLE1.md");
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  ASSERT_EQ(RunGos(base + (dir.path() / "demos_size").string()).exit_code, 0);
  EXPECT_NE(table_md(dir.path() / "demos_size").find("per task, 64 px cameras"), std::string::npos)
      << table_md(dir.path() / "demos_size");
  ASSERT_EQ(RunGos(base + (dir.path() / "given").string() + " --eval-size 48").exit_code, 0);
  EXPECT_NE(table_md(dir.path() / "given").find("per task, 48 px cameras"), std::string::npos)
      << table_md(dir.path() / "given");
}

}  // namespace
}  // namespace gos
