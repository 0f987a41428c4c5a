// `gos eval` and `gos eval-merge` run as a user would: results.json, shards that merge to one
// run's results, and one-line errors for bad input.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "policy/checkpoint.h"
#include "policy/model_config.h"
#include "policy/network.h"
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

nlohmann::json ReadJson(const fs::path& path) {
  return nlohmann::json::parse(gos::testing::ReadFile(path));
}

// The per-episode fields that do not depend on the machine's speed.
nlohmann::json WithoutTimes(nlohmann::json episodes) {
  for (auto& episode : episodes) {
    for (const char* field : {"wall_s", "action_s", "execute_s"}) episode.erase(field);
  }
  return episodes;
}

nlohmann::json CountsOf(const nlohmann::json& stats) {
  return {stats.at("episodes"), stats.at("successes"), stats.at("success_rate"), stats.at("ci95")};
}

class EvalCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    checkpoint_ = dir_.path() / "untrained.ckpt";
    SaveCheckpoint(checkpoint_, Policy(ModelVariant::kGos, SmallConfig(), 0));
  }
  gos::testing::TempDir dir_;
  fs::path checkpoint_;
};

TEST_F(EvalCliTest, EvalWritesEpisodesAndAggregates) {
  const fs::path out = dir_.path() / "results.json";
  const RunResult result =
      RunGos("eval --checkpoint " + checkpoint_.string() +
             " --task open_oven --variant canonical --episodes 2 --seed 5 --size 32 "
             "--max-steps 2 --out " +
             out.string());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  EXPECT_NE(result.stderr_text.find("ETA"), std::string::npos) << result.stderr_text;
  const nlohmann::json json = ReadJson(out);
  EXPECT_EQ(json.at("format"), "gos-eval-1");
  EXPECT_EQ(json.at("model"), "gos");
  EXPECT_EQ(json.at("config"), "small");
  ASSERT_EQ(json.at("episodes").size(), 2u);
  for (const auto& episode : json.at("episodes")) {
    EXPECT_EQ(episode.at("task"), "open_oven");
    EXPECT_EQ(episode.at("variant"), "canonical");
    EXPECT_TRUE(episode.at("success").is_boolean());
    EXPECT_FALSE(episode.at("reason").get<std::string>().empty());
    EXPECT_GE(episode.at("steps").get<int>(), 1);
    EXPECT_LE(episode.at("steps").get<int>(), 2);
    EXPECT_GT(episode.at("wall_s").get<double>(), 0);
  }
  EXPECT_EQ(json.at("episodes")[0].at("seed"), 5);
  EXPECT_EQ(json.at("episodes")[1].at("seed"), 6);
  const auto& overall = json.at("aggregates").at("overall");
  EXPECT_EQ(overall.at("episodes"), 2);
  EXPECT_EQ(json.at("aggregates").at("tasks").at("open_oven").at("episodes"), 2);
  EXPECT_FALSE(fs::exists(out.string() + ".tmp"));
}

TEST_F(EvalCliTest, AnInterruptedRunResumesPerEpisode) {
  const fs::path out = dir_.path() / "results.json";
  const std::string sweep =
      "eval --expert --task turn_oven_on --episodes 3 --seed 0 --size 32 --out " + out.string();
  ASSERT_EQ(RunGos(sweep).exit_code, 0);
  const nlohmann::json full = ReadJson(out);
  EXPECT_TRUE(full.at("complete").get<bool>());
  // As a kill after the first episode leaves it: unfinished, one episode on file.
  nlohmann::json partial = full;
  partial["complete"] = false;
  partial["episodes"].erase(partial["episodes"].begin() + 1, partial["episodes"].end());
  {
    std::ofstream file(out);
    file << partial.dump();
  }
  const RunResult resumed = RunGos(sweep);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.stderr_text;
  EXPECT_EQ(resumed.stderr_text.find("seed 0:"), std::string::npos) << "seed 0 was done";
  EXPECT_NE(resumed.stderr_text.find("seed 1:"), std::string::npos) << resumed.stderr_text;
  const nlohmann::json again = ReadJson(out);
  EXPECT_EQ(WithoutTimes(again.at("episodes")).size(), 3u);
  EXPECT_EQ(again.at("episodes")[0], full.at("episodes")[0]);  // kept as it was
  EXPECT_TRUE(again.at("complete").get<bool>());
  // An unfinished run of another sweep is refused; it cannot be merged either.
  partial["max_steps"] = 7;
  {
    std::ofstream file(out);
    file << partial.dump();
  }
  ExpectOneLineError(RunGos(sweep), "another sweep");
  ExpectOneLineError(
      RunGos("eval-merge " + out.string() + " --out " + (dir_.path() / "m.json").string()),
      "unfinished");
}

// The expert through the loop with a step limit that cuts some tasks short: a mix of
// successes and failures. Three shards merged give the one run's episodes and aggregates.
TEST_F(EvalCliTest, ShardsMergeToTheSameAggregatesAsOneRun) {
  const std::string sweep =
      "eval --expert --task all --episodes 1 --seed 3 --max-steps 5 --size 16";
  const fs::path whole = dir_.path() / "whole.json";
  ASSERT_EQ(RunGos(sweep + " --out " + whole.string()).exit_code, 0);
  std::string shards;
  for (int i = 0; i < 3; ++i) {
    const fs::path shard = dir_.path() / ("shard_" + std::to_string(i) + ".json");
    const RunResult result =
        RunGos(sweep + " --shard " + std::to_string(i) + "/3 --out " + shard.string());
    ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
    shards += ' ';
    shards += shard.string();
  }
  const fs::path merged_path = dir_.path() / "merged.json";
  std::string merge_args = "eval-merge";
  merge_args += shards;
  merge_args += " --out " + merged_path.string();
  const RunResult merge = RunGos(merge_args);
  ASSERT_EQ(merge.exit_code, 0) << merge.stderr_text;

  const nlohmann::json one = ReadJson(whole);
  const nlohmann::json merged = ReadJson(merged_path);
  ASSERT_EQ(merged.at("episodes").size(), 5u);
  EXPECT_EQ(WithoutTimes(merged.at("episodes")), WithoutTimes(one.at("episodes")));
  const auto& a = one.at("aggregates");
  const auto& b = merged.at("aggregates");
  EXPECT_EQ(CountsOf(b.at("overall")), CountsOf(a.at("overall")));
  EXPECT_EQ(b.at("mean_task_success_rate"), a.at("mean_task_success_rate"));
  for (const auto& [task, stats] : a.at("tasks").items()) {
    EXPECT_EQ(CountsOf(b.at("tasks").at(task)), CountsOf(stats)) << task;
  }
  const int successes = a.at("overall").at("successes");
  EXPECT_GT(successes, 0);
  EXPECT_LT(successes, 5);  // the grills need 6 steps (two lid strokes)

  // The same shard twice is refused, naming the file.
  const fs::path shard_0 = dir_.path() / "shard_0.json";
  ExpectOneLineError(RunGos("eval-merge " + shard_0.string() + " " + shard_0.string() + " --out " +
                            (dir_.path() / "dup.json").string()),
                     "is also in " + shard_0.string());
  EXPECT_FALSE(fs::exists(dir_.path() / "dup.json"));
  const fs::path broken = dir_.Write("broken.json", "{\"format\": ");
  ExpectOneLineError(RunGos("eval-merge " + shard_0.string() + " " + broken.string() + " --out " +
                            (dir_.path() / "bad.json").string()),
                     broken.string() + ": not valid JSON");
}

TEST_F(EvalCliTest, BadInputIsOneLineAndNonZero) {
  const std::string out = " --out " + (dir_.path() / "r.json").string();
  const std::string ckpt = " --checkpoint " + checkpoint_.string();
  ExpectOneLineError(RunGos("eval" + ckpt + " --task no_task --episodes 1" + out),
                     "unknown task 'no_task'");
  ExpectOneLineError(RunGos("eval" + ckpt + " --task open_oven --variant hard --episodes 1" + out),
                     "unknown variant 'hard'");
  for (const char* shard : {"2/2", "a/b", "0/0"}) {
    ExpectOneLineError(RunGos("eval" + ckpt + " --task open_oven --episodes 1 --shard " +
                              std::string(shard) + out),
                       std::string("--shard: '") + shard + "'");
  }
  ExpectOneLineError(RunGos("eval --checkpoint " + (dir_.path() / "none.ckpt").string() +
                            " --task open_oven --episodes 1" + out),
                     "none.ckpt");
  ExpectOneLineError(RunGos("eval" + ckpt + " --task open_oven --episodes 1 --out " +
                            (dir_.path() / "no_folder" / "r.json").string()),
                     "does not exist");
  ExpectOneLineError(
      RunGos("eval" + ckpt + " --task open_oven --episodes 1 --out " + dir_.path().string()),
      "is a folder");
  ExpectOneLineError(RunGos("eval --task open_oven --episodes 1" + out),
                     "exactly one of --checkpoint and --expert");
  ExpectOneLineError(RunGos("eval-merge " + (dir_.path() / "missing.json").string() + out),
                     "missing.json");
  EXPECT_FALSE(fs::exists(dir_.path() / "r.json"));
}

}  // namespace
}  // namespace gos
