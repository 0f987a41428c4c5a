// `gos eval --junit`: one test case per episode, a failed episode a failure with its reason,
// read by a real consumer (python3-junitparser); the exit code stays 0 (a result, not an error).
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "tests/cli/run_gos.h"
#include "tests/support/junit_reader.h"
#include "tests/support/subprocess.h"
#include "tests/support/temp_dir.h"

namespace gos {
namespace {

namespace fs = std::filesystem;
using gos::testing::ExpectOneLineError;
using gos::testing::RunGos;
using gos::testing::RunResult;

TEST(EvalJunitCliTest, OneCasePerEpisode) {
  gos::testing::TempDir dir;
  const fs::path junit = dir.path() / "eval.xml";
  // The expert opens the oven in 5 steps: with one step allowed both episodes fail.
  const std::string sweep =
      "eval --expert --task open_oven --variant canonical --episodes 2 "
      "--seed 3 --size 32 --out " +
      (dir.path() / "r.json").string();
  const RunResult failing = RunGos(sweep + " --max-steps 1 --junit " + junit.string());
  ASSERT_EQ(failing.exit_code, 0) << failing.stderr_text;
  nlohmann::json read = gos::testing::ReadJunitWithJunitparser(junit);
  ASSERT_TRUE(read.is_object());
  gos::testing::ExpectJunitCountsMatch(read);
  EXPECT_EQ(read["stated"]["tests"], 2);
  EXPECT_EQ(read["stated"]["failures"], 2);
  const auto& cases = read["suites"][0]["cases"];
  ASSERT_EQ(cases.size(), 2u);
  EXPECT_EQ(cases[0]["classname"], "gos.eval.open_oven.canonical");
  EXPECT_EQ(cases[0]["name"], "seed 3");
  EXPECT_EQ(cases[1]["name"], "seed 4");
  EXPECT_EQ(cases[0]["kind"], "failure");
  EXPECT_NE(cases[0]["message"].get<std::string>().find("after 1 steps"), std::string::npos)
      << cases[0]["message"];

  const RunResult passing = RunGos(sweep + " --junit " + junit.string());
  ASSERT_EQ(passing.exit_code, 0) << passing.stderr_text;
  read = gos::testing::ReadJunitWithJunitparser(junit);
  ASSERT_TRUE(read.is_object());
  gos::testing::ExpectJunitCountsMatch(read);
  EXPECT_EQ(read["stated"]["tests"], 2);
  EXPECT_EQ(read["stated"]["failures"], 0);
}

TEST(EvalJunitCliTest, UnwritableJunitIsRefusedBeforeTheFirstEpisode) {
  gos::testing::TempDir dir;
  const RunResult result =
      RunGos("eval --expert --task open_oven --episodes 1 --out " +
             (dir.path() / "r.json").string() + " --junit " + (dir.path() / "no/x.xml").string());
  EXPECT_EQ(result.exit_code, 2);
  ExpectOneLineError(result, "--junit");
  EXPECT_FALSE(fs::exists(dir.path() / "r.json"));
}

}  // namespace
}  // namespace gos
