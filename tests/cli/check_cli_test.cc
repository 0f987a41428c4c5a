// `gos check` run as a user's CI would, on traces built to pass and to fail each kind of
// expectation (tests/support/test_traces.h): exit codes, one stderr line per failed expectation
// naming step, view and block, the malformed file refused with the field named, the snapshot's
// checks section, the JUnit file read by junitparser.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "policy/trace.h"
#include "tests/cli/run_gos.h"
#include "tests/support/files.h"
#include "tests/support/junit_reader.h"
#include "tests/support/subprocess.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_traces.h"

namespace gos {
namespace {

namespace fs = std::filesystem;
using gos::testing::CountLines;
using gos::testing::ExpectOneLineError;
using gos::testing::RunGos;
using gos::testing::RunResult;

class CheckCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    WriteTrace(policy_trace(), gos::testing::MakeCheckTestTrace());
    WriteTrace(expert_trace(), gos::testing::MakeExpertCheckTestTrace());
  }
  fs::path policy_trace() const { return dir_.path() / "policy_trace.json"; }
  fs::path expert_trace() const { return dir_.path() / "expert_trace.json"; }
  RunResult Check(const fs::path& trace, const std::string& expectations,
                  const std::string& flags = "") {
    const fs::path expect = dir_.Write("expect.json", expectations);
    return RunGos("check --trace " + trace.string() + " --expect " + expect.string() + " " + flags);
  }

  gos::testing::TempDir dir_;
};

TEST_F(CheckCliTest, JustSuccessWorks) {
  const RunResult pass = Check(expert_trace(), R"({"success": true})");
  EXPECT_EQ(pass.exit_code, 0) << pass.stderr_text;
  EXPECT_EQ(pass.stderr_text, "");
  EXPECT_NE(pass.stdout_text.find("0 of 1 expectation(s) failed"), std::string::npos);

  const RunResult fail = Check(policy_trace(), R"({"success": true})");
  EXPECT_EQ(fail.exit_code, 1);
  EXPECT_EQ(fail.stderr_text,
            "gos check: FAIL: success: step 1: failed after 2 steps: no success after 2 steps: "
            "door at 0.10 rad\n");
}

TEST_F(CheckCliTest, EachKindPassesOnATraceBuiltToPass) {
  const RunResult result = Check(policy_trace(), R"({
      "success": false,
      "goal_parts_kept_until_block": 3, "in_views_at_least": 1,
      "max_tokens_after_block": {"block": 1, "tokens": 3},
      "target_within_mm_of_reference": {"step": 0, "mm": 15}})");
  EXPECT_EQ(result.exit_code, 0) << result.stderr_text;
  EXPECT_NE(result.stdout_text.find("0 of 4 expectation(s) failed"), std::string::npos)
      << result.stdout_text;
  const RunResult handle_only =
      Check(policy_trace(), R"({"no_goal_part_pruned": true, "goal_parts": ["oven/handle"]})");
  EXPECT_EQ(handle_only.exit_code, 0) << handle_only.stderr_text;
}

TEST_F(CheckCliTest, EachFailedExpectationIsOneLineNamingStepViewAndBlock) {
  const RunResult result = Check(policy_trace(), R"({
      "success": true,
      "goal_parts_kept_until_block": 3, "in_views_at_least": 2,
      "no_goal_part_pruned": true,
      "max_tokens_after_block": {"block": 1, "tokens": 2},
      "target_within_mm_of_reference": {"step": 1, "mm": 20}})");
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(CountLines(result.stderr_text), 5) << result.stderr_text;
  for (const char* line :
       {"FAIL: success: step 1: failed after 2 steps",
        "FAIL: goal_parts_kept_until_block: step 0, view front, block 2: 'oven/door' kept in 1",
        "FAIL: no_goal_part_pruned: step 0, view front, block 2: 'oven/door' pruned",
        "FAIL: max_tokens_after_block: step 0, view front, block 1: 3 tokens alive, at most 2",
        "FAIL: target_within_mm_of_reference: step 1: target 40.0 mm"}) {
    EXPECT_NE(result.stderr_text.find(line), std::string::npos) << line << "\n"
                                                                << result.stderr_text;
  }
  EXPECT_NE(result.stdout_text.find("5 of 5 expectation(s) failed"), std::string::npos);
}

TEST_F(CheckCliTest, MalformedExpectationFileIsRefusedWithTheFieldNamed) {
  const RunResult typo = Check(policy_trace(), R"({"success": true, "max_tokens": 3})");
  EXPECT_EQ(typo.exit_code, 2);
  ExpectOneLineError(typo, "expect.json: max_tokens: unknown key");
  const RunResult wrong_type =
      Check(policy_trace(), R"({"max_tokens_after_block": {"block": "3", "tokens": 6}})");
  EXPECT_EQ(wrong_type.exit_code, 2);
  ExpectOneLineError(wrong_type, "expect.json: max_tokens_after_block.block: expected an integer");
  const RunResult not_json = Check(policy_trace(), "{\"success\": true,");
  EXPECT_EQ(not_json.exit_code, 2);
  ExpectOneLineError(not_json, "expect.json: not JSON");
  // A token expectation on an expert's recording (no blocks) is a mistake, not a failure.
  const RunResult expert = Check(expert_trace(), R"({"no_goal_part_pruned": true})");
  EXPECT_EQ(expert.exit_code, 2);
  ExpectOneLineError(expert, "token expectations need a policy's trace");
  const RunResult empty = Check(policy_trace(), "{}");
  EXPECT_EQ(empty.exit_code, 2);
  ExpectOneLineError(empty, "expect.json: no expectation");
  const RunResult no_trace = Check(dir_.path() / "none.json", R"({"success": true})");
  EXPECT_EQ(no_trace.exit_code, 2);
  ExpectOneLineError(no_trace, "none.json");
}

TEST_F(CheckCliTest, SnapshotHighlightsTheFailingStepAndBlock) {
  const fs::path snapshot = dir_.path() / "checked.html";
  const RunResult result =
      Check(policy_trace(), R"({"success": false, "no_goal_part_pruned": true, "steps": [1]})",
            "--snapshot " + snapshot.string());
  EXPECT_EQ(result.exit_code, 1);
  const std::string html = gos::testing::ReadFile(snapshot);
  const size_t checks = html.find("<section id=\"gos-checks\" data-failed=\"1\">");
  ASSERT_NE(checks, std::string::npos);
  EXPECT_LT(checks, html.find("id=\"controls\"")) << "the section is above the viewer";
  EXPECT_NE(html.find("Checks: 1 of 2 failed"), std::string::npos);
  EXPECT_NE(html.find("<tr class=\"fail\"><td class=\"verdict\">FAIL</td><td>"
                      "no_goal_part_pruned</td>"),
            std::string::npos);
  // Step 1 is the trace's second step: index 1; the door was pruned in block 2.
  EXPECT_NE(html.find("<a href=\"#step=1&amp;block=2\">show</a>"), std::string::npos);
  EXPECT_NE(html.find("history.replaceState(null,'','#step=1&block=2')"), std::string::npos);
  EXPECT_NE(html.find("id=\"trace\""), std::string::npos) << "the viewer is still there";
}

TEST_F(CheckCliTest, JunitHasOneCasePerExpectationReadByJunitparser) {
  const fs::path junit = dir_.path() / "check.xml";
  const RunResult result = Check(policy_trace(), R"({
      "success": false, "no_goal_part_pruned": true,
      "max_tokens_after_block": [{"block": 1, "tokens": 3}, {"block": 1, "tokens": 2}]})",
                                 "--junit " + junit.string());
  EXPECT_EQ(result.exit_code, 1);
  const nlohmann::json read = gos::testing::ReadJunitWithJunitparser(junit);
  ASSERT_TRUE(read.is_object());
  gos::testing::ExpectJunitCountsMatch(read);
  EXPECT_EQ(read["stated"]["tests"], 4);
  EXPECT_EQ(read["stated"]["failures"], 2);
  const auto& cases = read["suites"][0]["cases"];
  ASSERT_EQ(cases.size(), 4u);
  EXPECT_EQ(cases[0]["classname"], "gos.check.open_oven.canonical.seed_7");
  EXPECT_EQ(cases[0]["name"], "success: the episode fails");
  EXPECT_EQ(cases[0]["kind"], "passed");
  EXPECT_EQ(cases[1]["kind"], "failure");
  EXPECT_NE(cases[1]["message"].get<std::string>().find("step 0, view front, block 2"),
            std::string::npos);
  // The details list every violation: both steps.
  EXPECT_NE(cases[1]["text"].get<std::string>().find("step 1, view front, block 2"),
            std::string::npos)
      << cases[1]["text"];
  EXPECT_EQ(cases[2]["kind"], "passed");
  EXPECT_EQ(cases[3]["kind"], "failure");
}

}  // namespace
}  // namespace gos
