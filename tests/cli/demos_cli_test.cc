// `gos demos`, `gos replay` and `gos render --task`, run as a user would: outputs, messages,
// exit codes, worker processes, resuming.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/cli/run_gos.h"
#include "tests/support/files.h"
#include "tests/support/subprocess.h"
#include "tests/support/temp_dir.h"

namespace gos {
namespace {

namespace fs = std::filesystem;

using gos::testing::CountLines;
using gos::testing::ExpectOneLineError;
using gos::testing::ExpectSameTree;
using gos::testing::ReadFile;
using gos::testing::RunGos;
using gos::testing::RunResult;

TEST(DemosCliTest, BadInputIsAOneLineError) {
  gos::testing::TempDir dir;
  const std::string out = " --out " + (dir.path() / "d").string();
  ExpectOneLineError(RunGos("demos --task open_ovn --episodes 1" + out), "unknown task 'open_ovn'");
  // A 100 KB name is not echoed whole.
  const RunResult long_name =
      RunGos("demos --task " + std::string(100'000, 'x') + " --episodes 1" + out);
  ExpectOneLineError(long_name, "unknown task 'xxxx");
  EXPECT_LT(long_name.stderr_text.size(), 600u);
  EXPECT_NE(long_name.stderr_text.find("bytes]..."), std::string::npos);
  ExpectOneLineError(RunGos("demos --task all --variant hard --episodes 1" + out),
                     "unknown variant 'hard'");
  ExpectOneLineError(RunGos("demos --task all --episodes -2" + out), "--episodes");
  ExpectOneLineError(RunGos("demos --task all --episodes 0" + out), "--episodes");
  ExpectOneLineError(RunGos("demos --task all --episodes 1"), "--out");
  ExpectOneLineError(RunGos("demos --task all --episodes 1 --jobs 0" + out), "--jobs");
  ExpectOneLineError(RunGos("demos --task all --episodes 1 --out /proc/gos_cannot_write_here"),
                     "/proc/gos_cannot_write_here");
  EXPECT_FALSE(fs::exists(dir.path() / "d"));  // nothing written for bad flags
  // Another run holding the dataset's lock (here: flock(1)) is refused.
  fs::create_directories(dir.path() / "locked");
  ExpectOneLineError(
      RunGos("demos --task open_oven --episodes 1 --out " + (dir.path() / "locked").string(),
             "flock " + (dir.path() / "locked" / ".lock").string()),
      "another gos demos is writing");
  ExpectOneLineError(RunGos("replay --demo " + (dir.path() / "none").string()), "meta.json");
  ExpectOneLineError(RunGos("replay"), "--demo");
  ExpectOneLineError(RunGos("render --scene panda_table --task open_oven" + out), "--task");
  ExpectOneLineError(RunGos("render --variant challenging" + out), "--variant");
  ExpectOneLineError(RunGos("render --task fly_away" + out), "unknown task 'fly_away'");
  ExpectOneLineError(RunGos("render --task open_oven --variant hard" + out), "unknown variant");
  const RunResult unknown = RunGos("fly");
  EXPECT_NE(unknown.stderr_text.find("demos, replay"), std::string::npos) << unknown.stderr_text;
}

TEST(DemosCliTest, HelpWorks) {
  for (const char* verb : {"demos", "replay"}) {
    const RunResult result = RunGos(std::string(verb) + " --help");
    EXPECT_EQ(result.exit_code, 0) << verb;
    EXPECT_NE(result.stdout_text.find("Usage"), std::string::npos) << verb << result.stdout_text;
  }
}

// `--policy`: the shipped checkpoint drives the episodes (loaded in each worker after the fork),
// the expert's reference labels every state.
TEST(DemosCliTest, PolicyDrivenEpisodesAreLabelledByTheExpertInWorkers) {
  gos::testing::TempDir dir;
  const fs::path out = dir.path() / "dagger";
  const std::string shipped =
      (fs::path(GOS_SOURCE_DIR) / "assets" / "policy" / "gos_small.ckpt").string();
  const RunResult result = RunGos("demos --task open_oven --episodes 2 --seed 7000 --jobs 2 "
                                  "--policy-steps 3 --policy " +
                                  shipped + " --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  for (const char* seed : {"7000", "7001"}) {
    const fs::path episode = out / "open_oven" / "canonical" / (std::string("episode_") + seed);
    const nlohmann::json meta = nlohmann::json::parse(ReadFile(episode / "meta.json"));
    EXPECT_EQ(meta.at("policy"), "gos_small.ckpt") << seed;
    EXPECT_GE(meta.at("keyframes").size(), 1u) << seed;
    EXPECT_LE(meta.at("keyframes").size(), 3u) << seed;
    // The start's label is the expert's first action.
    const nlohmann::json& start = meta.at("observations").at(0);
    ASSERT_TRUE(start.contains("label")) << seed;
    EXPECT_EQ(start.at("label").at("plan_index"), 0) << seed;
  }
  // The same folder with the expert's own actions is refused, as are bad combinations.
  ExpectOneLineError(
      RunGos("demos --task open_oven --episodes 1 --seed 7000 --out " + out.string()),
      "recorded with --policy 'gos_small.ckpt'");
  const std::string other = " --out " + (dir.path() / "other").string();
  ExpectOneLineError(
      RunGos("demos --task open_oven --episodes 1 --perturb 0.3 --policy " + shipped + other),
      "--policy and --perturb cannot be combined");
  ExpectOneLineError(RunGos("demos --task open_oven --episodes 1 --policy " +
                            (dir.path() / "none.ckpt").string() + other),
                     "none.ckpt");
  ExpectOneLineError(
      RunGos("demos --task open_oven --episodes 1 --size 96 --policy " + shipped + other),
      "trained on 192 px demos, not --size 96");
}

TEST(DemosCliTest, RecordsADatasetThatReplaysAndMatchesRender) {
  gos::testing::TempDir dir;
  const fs::path out = dir.path() / "demos";
  const RunResult result =
      RunGos("demos --task open_oven --episodes 1 --seed 0 --size 32 --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  EXPECT_EQ(CountLines(result.stderr_text), 1) << result.stderr_text;
  EXPECT_NE(result.stderr_text.find("[1/1] open_oven canonical seed 0: "), std::string::npos)
      << result.stderr_text;
  EXPECT_NE(result.stderr_text.find("ETA"), std::string::npos);
  EXPECT_NE(result.stdout_text.find(out.string()), std::string::npos);

  const fs::path episode = out / "open_oven" / "canonical" / "episode_0";
  const nlohmann::json meta = nlohmann::json::parse(ReadFile(episode / "meta.json"));
  EXPECT_EQ(meta["task"], "open_oven");
  EXPECT_EQ(meta["variant"], "canonical");
  EXPECT_EQ(meta["seed"], 0);
  EXPECT_FALSE(meta["language"].get<std::string>().empty());
  ASSERT_GE(meta["keyframes"].size(), 3u);
  for (const auto& keyframe : meta["keyframes"]) {
    EXPECT_EQ(keyframe["tcp_position"].size(), 3u);
    EXPECT_EQ(keyframe["tcp_quaternion_xyzw"].size(), 4u);
    EXPECT_EQ(keyframe["joint_positions"].size(), 9u);
    const std::string obs = meta["observations"][keyframe["observation"].get<int>()]["dir"];
    EXPECT_TRUE(fs::exists(episode / obs / "front_rgb.png")) << obs;
  }
  const nlohmann::json segments =
      nlohmann::json::parse(ReadFile(episode / "obs_0000" / "segments.json"));
  bool has_goal = false;
  for (const auto& [id, segment] : segments.items()) has_goal |= segment["role"] == "goal";
  EXPECT_TRUE(has_goal);
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(out / "summary.json"));
  EXPECT_EQ(summary["tasks"]["open_oven"]["canonical"]["attempts"], 1);
  EXPECT_EQ(summary["attempts"], 1);

  // Replay the recorded keyframes.
  const RunResult replay = RunGos("replay --demo " + episode.string());
  ASSERT_EQ(replay.exit_code, 0) << replay.stderr_text;
  const nlohmann::json replayed = nlohmann::json::parse(replay.stdout_text);
  EXPECT_FALSE(replayed["reason"].get<std::string>().empty());
  EXPECT_GT(replayed["steps"].get<int>(), 0);
  if (meta["success"].get<bool>()) {
    EXPECT_TRUE(replayed["success"].get<bool>()) << replayed["reason"];
  }
  // A demo whose images are gone is broken, not replayed (it used to "succeed").
  const fs::path copy = dir.path() / "broken" / "open_oven" / "canonical" / "episode_0";
  fs::create_directories(copy.parent_path());
  fs::copy(episode, copy, fs::copy_options::recursive);
  fs::remove(copy / "obs_0001" / "front_rgb.png");
  ExpectOneLineError(RunGos("replay --demo " + copy.string()),
                     copy.string() + ": obs_0001/front_rgb.png: missing");

  // `gos render --task` writes the demo's first observation.
  const fs::path render = dir.path() / "render";
  const RunResult rendered =
      RunGos("render --task open_oven --seed 0 --size 32 --out " + render.string());
  ASSERT_EQ(rendered.exit_code, 0) << rendered.stderr_text;
  ExpectSameTree(episode / "obs_0000", render);
}

TEST(DemosCliTest, WorkersAndResumingGiveTheSameBytes) {
  gos::testing::TempDir dir;
  const fs::path one = dir.path() / "one";
  const fs::path two = dir.path() / "two";
  const std::string args = "demos --task turn_oven_on --episodes 3 --seed 5 --size 32 --every 400";
  const RunResult single = RunGos(args + " --out " + one.string());
  ASSERT_EQ(single.exit_code, 0) << single.stderr_text;
  EXPECT_EQ(CountLines(single.stderr_text), 3) << single.stderr_text;

  // Leftovers of a killed run in the second folder: a partial episode and a stale summary.
  fs::create_directories(two / "turn_oven_on" / "canonical" / "episode_6.partial" / "obs_0000");
  std::ofstream(two / "turn_oven_on" / "canonical" / "episode_6.partial" / "obs_0000" /
                "front_rgb.png")
      << "half";
  std::ofstream(two / "summary.json") << "{\"stale\": true}";
  const RunResult workers = RunGos(args + " --jobs 2 --out " + two.string());
  ASSERT_EQ(workers.exit_code, 0) << workers.stderr_text;
  EXPECT_EQ(CountLines(workers.stderr_text), 3) << workers.stderr_text;
  ExpectSameTree(one, two);
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(two / "summary.json"));
  EXPECT_EQ(summary["tasks"]["turn_oven_on"]["canonical"]["attempts"], 3);

  // A rerun skips every finished episode and changes nothing.
  const RunResult rerun = RunGos(args + " --jobs 2 --out " + two.string());
  ASSERT_EQ(rerun.exit_code, 0) << rerun.stderr_text;
  EXPECT_NE(rerun.stderr_text.find("skipped"), std::string::npos) << rerun.stderr_text;
  EXPECT_NE(rerun.stdout_text.find("0 recorded, 3 skipped"), std::string::npos)
      << rerun.stdout_text;
  ExpectSameTree(one, two);
  // Another size into the same folder is refused rather than mixed in.
  ExpectOneLineError(
      RunGos("demos --task turn_oven_on --episodes 1 --seed 5 --size 48 --every 400 --out " +
             two.string()),
      "--size 32");
}

}  // namespace
}  // namespace gos
