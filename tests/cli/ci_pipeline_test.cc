// scripts/ci-snapshots.sh, the pipeline of docs/CI.md, run as a user's CI runs it (on a small
// episode set, with the committed expectation files), and .ci/run running it on the shipped
// checkpoint.
#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "engine/image_io.h"
#include "policy/checkpoint.h"
#include "policy/model_config.h"
#include "policy/network.h"
#include "tests/support/files.h"
#include "tests/support/junit_reader.h"
#include "tests/support/subprocess.h"
#include "tests/support/temp_dir.h"

namespace gos {
namespace {

namespace fs = std::filesystem;
using gos::testing::RunCommand;
using gos::testing::RunResult;

const fs::path kSource = GOS_SOURCE_DIR;

// The non-comment lines of a script.
std::vector<std::string> CommandLines(const fs::path& script) {
  std::istringstream text(gos::testing::ReadFile(script));
  std::vector<std::string> lines;
  for (std::string line; std::getline(text, line);) {
    if (!line.empty() && line[0] != '#') lines.push_back(line);
  }
  return lines;
}

TEST(CiPipelineTest, CiRunRunsTheReadmeTestCommandThenThePipelineOnTheShippedCheckpoint) {
  const std::vector<std::string> lines = CommandLines(kSource / ".ci/run");
  const std::string readme = gos::testing::ReadFile(kSource / "README.md");
  const std::string test_command =
      "scripts/install-deps.sh && scripts/build.sh && ctest --test-dir build --output-on-failure "
      "-j 2";
  EXPECT_NE(readme.find("\n" + test_command + "\n"), std::string::npos) << "the README's command";
  const auto test_line = std::find(lines.begin(), lines.end(), test_command);
  ASSERT_NE(test_line, lines.end());
  const auto pipeline_line =
      std::find(lines.begin(), lines.end(),
                "scripts/ci-snapshots.sh assets/policy/gos_small.ckpt build/ci-snapshots");
  ASSERT_NE(pipeline_line, lines.end());
  EXPECT_GT(pipeline_line, test_line) << "after the build";
  EXPECT_TRUE(fs::exists(kSource / "assets/policy/gos_small.ckpt"));
}

// The paths they upload are the ones CiPipelineRunTest sees the script write.
TEST(CiPipelineTest, ExampleWorkflowsInstallRunUploadAndPublishWhatTheScriptWrites) {
  for (const char* workflow : {"docs/ci/github-actions.yml", "docs/ci/gitlab-ci.yml"}) {
    const std::string text = gos::testing::ReadFile(kSource / workflow);
    for (const char* fragment :
         {"scripts/install-deps.sh && scripts/build.sh",
          "scripts/ci-snapshots.sh \"$CKPT\" \"$OUT\"", "/snapshots/", "/episodes/*/frames/",
          "/golden/report/", "/junit/*.xml", "CKPT: assets/policy/gos_small.ckpt"}) {
      EXPECT_NE(text.find(fragment), std::string::npos) << workflow << " lacks " << fragment;
    }
    EXPECT_EQ(text.find('\t'), std::string::npos) << workflow << ": YAML has no tabs";
  }
}

class CiPipelineRunTest : public ::testing::Test {
 protected:
  void SetUp() override {
    checkpoint_ = dir_.path() / "untrained.ckpt";
    SaveCheckpoint(checkpoint_, Policy(ModelVariant::kGos, SmallConfig(), 0));
  }
  // One policy episode (2 steps of an untrained GoS) and one expert episode, the committed
  // expectation files, a temporary expected set.
  RunResult Pipeline(const std::string& extra = "") const {
    return RunCommand("cd '" + kSource.string() + "' && UPDATE_GOLDEN=0 GOS='" +
                      std::string(GOS_BINARY) + "' scripts/ci-snapshots.sh '" +
                      checkpoint_.string() + "' '" + out().string() +
                      "' --policy-episodes open_oven:canonical:3 --expert-episodes "
                      "open_oven:canonical:0 --max-steps 2 --expected '" +
                      expected().string() + "' " + extra);
  }
  fs::path out() const { return dir_.path() / "out"; }
  fs::path expected() const { return dir_.path() / "expected"; }

  gos::testing::TempDir dir_;
  fs::path checkpoint_;
};

TEST_F(CiPipelineRunTest, RecordsChecksAndGuardsTheRendersWithReports) {
  // No expected set yet: bad input, and the message says how to make one.
  const RunResult first = Pipeline();
  EXPECT_EQ(first.exit_code, 2) << first.stdout_text << first.stderr_text;
  EXPECT_NE(first.stderr_text.find("no expected set at " + expected().string() +
                                   " (run with --update-golden to make one)"),
            std::string::npos)
      << first.stderr_text;

  const RunResult update = Pipeline("--update-golden");
  ASSERT_EQ(update.exit_code, 0) << update.stdout_text << update.stderr_text;
  const fs::path frames = expected() / "expert_open_oven_canonical_0" / "frames";
  ASSERT_TRUE(fs::exists(frames / "step_000.png"));
  int frame_count = 0;
  for (const auto& entry : fs::directory_iterator(frames)) frame_count += entry.is_regular_file();
  EXPECT_EQ(frame_count, 2) << "the first and the last frame of the expert's episode";

  const RunResult pass = Pipeline();
  ASSERT_EQ(pass.exit_code, 0) << pass.stdout_text << pass.stderr_text;
  EXPECT_NE(pass.stdout_text.find("ci-snapshots: passed: 2 episode(s) in"), std::string::npos)
      << pass.stdout_text;
  for (const char* file : {"snapshots/policy_open_oven_canonical_3.html",
                           "snapshots/expert_open_oven_canonical_0.html",
                           "episodes/policy_open_oven_canonical_3/frames/step_000.png",
                           "episodes/expert_open_oven_canonical_0/trace.json", "junit/golden.xml",
                           "junit/check_policy_open_oven_canonical_3.xml",
                           "junit/check_expert_open_oven_canonical_0.xml", "summary.txt"}) {
    EXPECT_TRUE(fs::exists(out() / file)) << file;
  }
  const std::string snapshot =
      gos::testing::ReadFile(out() / "snapshots/policy_open_oven_canonical_3.html");
  EXPECT_NE(snapshot.find("<section id=\"gos-checks\" data-failed=\"0\">"), std::string::npos);
  const nlohmann::json check = gos::testing::ReadJunitWithJunitparser(
      out() / "junit/check_policy_open_oven_canonical_3.xml");
  ASSERT_TRUE(check.is_object());
  EXPECT_EQ(check["stated"]["failures"], 0);
  EXPECT_GE(check["stated"]["tests"], 2);

  // A render that drifts: one frame's corner painted over.
  PngImage drifted = ReadPng(frames / "step_000.png");
  for (int y = 0; y < drifted.height / 4; ++y) {
    for (int x = 0; x < drifted.width / 4; ++x) {
      for (int c = 0; c < drifted.channels; ++c) {
        drifted.samples[(size_t(y) * drifted.width + x) * drifted.channels + c] = 255 - 40 * c;
      }
    }
  }
  WritePng(frames / "step_000.png", drifted);
  const RunResult fail = Pipeline();
  EXPECT_EQ(fail.exit_code, 1) << fail.stdout_text << fail.stderr_text;
  EXPECT_NE(fail.stdout_text.find("ci-snapshots: FAILED"), std::string::npos);
  EXPECT_NE(fail.stdout_text.find("golden diff " + (out() / "golden/report/report.html").string()),
            std::string::npos)
      << fail.stdout_text;
  EXPECT_TRUE(
      fs::exists(out() / "golden/report/expert_open_oven_canonical_0__frames__step_000_diff.png"));
  const nlohmann::json golden = gos::testing::ReadJunitWithJunitparser(out() / "junit/golden.xml");
  ASSERT_TRUE(golden.is_object());
  gos::testing::ExpectJunitCountsMatch(golden);
  EXPECT_EQ(golden["stated"]["tests"], 2);
  EXPECT_EQ(golden["stated"]["failures"], 1);
}

TEST_F(CiPipelineRunTest, BadArgumentsAreOneLine) {
  const RunResult result = Pipeline("--max-steps zero");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(result.stderr_text, "ci-snapshots: --max-steps: 'zero' is not a positive integer\n");
  const RunResult episode = RunCommand(
      "cd '" + kSource.string() + "' && GOS='" + std::string(GOS_BINARY) +
      "' scripts/ci-snapshots.sh --expert '" + out().string() + "' --policy-episodes open_oven");
  EXPECT_EQ(episode.exit_code, 2);
  EXPECT_EQ(episode.stderr_text, "ci-snapshots: episode 'open_oven': expected TASK:VARIANT:SEED\n");
}

}  // namespace
}  // namespace gos
