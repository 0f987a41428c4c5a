// `gos diagnose` as a user runs it: the scripted expert through the loop has zero error against
// its own reference and succeeds; shards resume and merge into one report; bad flags are one
// line.
#include <filesystem>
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
using gos::testing::ExpectOneLineError;
using gos::testing::RunGos;
using gos::testing::RunResult;

TEST(DiagnoseCliTest, TheExpertReportsZeroErrorAndSuccessInJsonAndHtml) {
  gos::testing::TempDir dir;
  const fs::path out = dir.path() / "diag";
  const RunResult result = RunGos(
      "diagnose --expert --task open_oven --variant canonical --episodes 2 --seed 5 --size 32 "
      "--out " +
      out.string());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const nlohmann::json json = nlohmann::json::parse(gos::testing::ReadFile(out / "diagnosis.json"));
  EXPECT_EQ(json["format"], "gos-diagnosis-1");
  EXPECT_EQ(json["model"], "expert");
  ASSERT_EQ(json["episodes"].size(), 2u);
  for (const auto& episode : json["episodes"]) {
    EXPECT_TRUE(episode["success"].get<bool>()) << episode["reason"];
    EXPECT_EQ(episode["cause"], "success");
    EXPECT_EQ(episode["first_failing_step"], -1);
    ASSERT_FALSE(episode["trace"].empty());
    for (const auto& step : episode["trace"]) {
      EXPECT_FALSE(step["reference"].is_null());
      EXPECT_EQ(step["translation_error_mm"].get<double>(), 0.0);
      EXPECT_EQ(step["rotation_error_deg"].get<double>(), 0.0);
      EXPECT_TRUE(step["gripper_agrees"].get<bool>());
      EXPECT_EQ(step["executor"], "reached");
    }
  }
  EXPECT_EQ(json["summary"]["tasks"]["open_oven"]["successes"], 2);
  const std::string html = gos::testing::ReadFile(out / "report.html");
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_NE(html.find("open_oven"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);  // no script needed
}

TEST(DiagnoseCliTest, ShardsResumeAndTheLastOneWritesTheMergedReport) {
  gos::testing::TempDir dir;
  const fs::path out = dir.path() / "diag";
  const std::string sweep =
      "diagnose --expert --task turn_oven_on --episodes 3 --seed 0 --size 32 --out " + out.string();
  RunResult first = RunGos(sweep + " --shard 0/2");
  ASSERT_EQ(first.exit_code, 0) << first.stderr_text;
  EXPECT_TRUE(fs::exists(out / "shard_0_of_2.json"));
  EXPECT_FALSE(fs::exists(out / "report.html"));  // shard 1 has not run
  // Run shard 0 again: every episode is on file, none is run again.
  first = RunGos(sweep + " --shard 0/2");
  ASSERT_EQ(first.exit_code, 0) << first.stderr_text;
  EXPECT_EQ(first.stderr_text.find("seed 0:"), std::string::npos) << first.stderr_text;
  const RunResult second = RunGos(sweep + " --shard 1/2");
  ASSERT_EQ(second.exit_code, 0) << second.stderr_text;
  const nlohmann::json json = nlohmann::json::parse(gos::testing::ReadFile(out / "diagnosis.json"));
  EXPECT_EQ(json["shard"], "merged");
  EXPECT_EQ(json["episodes"].size(), 3u);
  EXPECT_TRUE(fs::exists(out / "report.html"));
}

TEST(DiagnoseCliTest, BadInputIsAOneLineError) {
  gos::testing::TempDir dir;
  const std::string out = " --out " + (dir.path() / "d").string();
  ExpectOneLineError(RunGos("diagnose --task open_oven --episodes 1" + out),
                     "--checkpoint and --expert");
  ExpectOneLineError(RunGos("diagnose --expert --task no_such --episodes 1" + out),
                     "unknown task 'no_such'");
  ExpectOneLineError(RunGos("diagnose --expert --task open_oven --episodes 1 --shard 2/2" + out),
                     "--shard");
  ExpectOneLineError(RunGos("diagnose --checkpoint " + (dir.path() / "missing.ckpt").string() +
                            " --task open_oven --episodes 1" + out),
                     "missing.ckpt");
}

}  // namespace
}  // namespace gos
