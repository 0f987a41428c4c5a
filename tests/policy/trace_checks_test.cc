// policy/trace_checks.h on traces built so that each kind of expectation holds or fails
// (tests/support/test_traces.h), and the expectation file's refusals, each naming the field.
#include "policy/trace_checks.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "base/error.h"
#include "tests/support/test_traces.h"

namespace gos {
namespace {

using gos::testing::MakeCheckTestTrace;
using gos::testing::MakeExpertCheckTestTrace;

const std::vector<std::string> kOvenGoalParts = {"oven/door", "oven/handle"};

// The results of `json` on `trace` with the oven's goal parts.
std::vector<TraceCheckResult> Check(const std::string& json,
                                    const EpisodeTrace& trace = MakeCheckTestTrace()) {
  return CheckTrace(trace, ParseTraceExpectationsJson(json, "expect.json"), kOvenGoalParts,
                    "expect.json");
}

// The one result of an expectation file with one expectation.
TraceCheckResult CheckOne(const std::string& json,
                          const EpisodeTrace& trace = MakeCheckTestTrace()) {
  std::vector<TraceCheckResult> results = Check(json, trace);
  EXPECT_EQ(results.size(), 1u) << json;
  return results.empty() ? TraceCheckResult{} : results.front();
}

void ExpectRefused(const std::string& json, const std::string& message) {
  try {
    ParseTraceExpectationsJson(json, "expect.json");
    ADD_FAILURE() << "accepted " << json;
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()), message);
  }
}

TEST(TraceChecksTest, SuccessHoldsOrNamesTheLastStepAndTheReason) {
  EXPECT_TRUE(CheckOne(R"({"success": true})", MakeExpertCheckTestTrace()).passed());
  EXPECT_TRUE(CheckOne(R"({"success": false})").passed());
  const TraceCheckResult failed = CheckOne(R"({"success": true})");
  ASSERT_FALSE(failed.passed());
  EXPECT_EQ(failed.Summary(),
            "success: step 1: failed after 2 steps: no success after 2 steps: door at 0.10 rad");
  EpisodeTrace unfinished = MakeCheckTestTrace();
  unfinished.outcome.reset();
  EXPECT_NE(CheckOne(R"({"success": false})", unfinished).Summary().find("no outcome"),
            std::string::npos);
}

TEST(TraceChecksTest, GoalPartsKeptUntilBlockCountsTheViewsThatShowThePart) {
  // The door is lost in front at block 2, kept in the wrist view; the handle kept in both.
  EXPECT_TRUE(CheckOne(R"({"goal_parts_kept_until_block": 1, "in_views_at_least": 2})").passed());
  EXPECT_TRUE(CheckOne(R"({"goal_parts_kept_until_block": 3, "in_views_at_least": 1})").passed());
  EXPECT_TRUE(CheckOne(R"({"goal_parts_kept_until_block": 3})").passed()) << "M defaults to 1";
  const TraceCheckResult failed =
      CheckOne(R"({"goal_parts_kept_until_block": 3, "in_views_at_least": 2})");
  ASSERT_EQ(failed.violations.size(), 2u) << "the door, at each of the two steps";
  EXPECT_EQ(failed.violations[0], (TraceViolation{0, "front", 2,
                                                  "'oven/door' kept in 1 of the 2 view(s) that "
                                                  "show it, needs 2 (lost in front at block 2)"}));
  EXPECT_EQ(failed.Summary(),
            "goal_parts_kept_until_block: step 0, view front, block 2: 'oven/door' kept in 1 of "
            "the 2 view(s) that show it, needs 2 (lost in front at block 2) (and 1 more)");
  // Only the handle: kept in both views.
  EXPECT_TRUE(CheckOne(R"({"goal_parts": ["oven/handle"], "goal_parts_kept_until_block": 3,
                           "in_views_at_least": 2})")
                  .passed());
  // A part no view shows is not kept.
  const TraceCheckResult unseen =
      CheckOne(R"({"goal_parts": ["oven/knob_0"], "goal_parts_kept_until_block": 1})");
  ASSERT_FALSE(unseen.passed());
  EXPECT_NE(unseen.Summary().find("kept in 0 of the 0 view(s)"), std::string::npos);
}

TEST(TraceChecksTest, NoGoalPartPrunedNamesStepViewBlockAndScore) {
  const TraceCheckResult failed = CheckOne(R"({"no_goal_part_pruned": true})");
  ASSERT_EQ(failed.violations.size(), 2u);
  EXPECT_EQ(
      failed.violations[0],
      (TraceViolation{0, "front", 2,
                      "'oven/door' pruned (a token of segments 1, 4, goal attention 0.0500)"}));
  EXPECT_EQ(failed.violations[1].step, 1);
  EXPECT_TRUE(CheckOne(R"({"no_goal_part_pruned": true, "goal_parts": ["oven/handle"]})").passed());
  EXPECT_TRUE(Check(R"({"no_goal_part_pruned": false, "success": false})").size() == 1u)
      << "false: not checked";
  // Only the listed steps are looked at.
  EXPECT_EQ(CheckOne(R"({"no_goal_part_pruned": true, "steps": [1]})").violations.size(), 1u);
}

TEST(TraceChecksTest, MaxTokensAfterBlock) {
  EXPECT_TRUE(CheckOne(R"({"max_tokens_after_block": {"block": 1, "tokens": 3}})").passed());
  EXPECT_TRUE(CheckOne(R"({"max_tokens_after_block": {"block": 0, "tokens": 5}})").passed());
  const TraceCheckResult failed =
      CheckOne(R"({"max_tokens_after_block": {"block": 1, "tokens": 2}})");
  ASSERT_EQ(failed.violations.size(), 4u) << "two views, two steps";
  EXPECT_EQ(failed.Summary(),
            "max_tokens_after_block: step 0, view front, block 1: 3 tokens alive, at most 2 "
            "(and 3 more)");
  // A list: one result each.
  const std::vector<TraceCheckResult> list = Check(
      R"({"max_tokens_after_block": [{"block": 2, "tokens": 2}, {"block": 3, "tokens": 1}]})");
  ASSERT_EQ(list.size(), 2u);
  EXPECT_TRUE(list[0].passed());
  EXPECT_FALSE(list[1].passed());
}

TEST(TraceChecksTest, TargetWithinMillimetresOfTheExpertsReference) {
  EXPECT_TRUE(CheckOne(R"({"target_within_mm_of_reference": {"step": 0, "mm": 12.5}})").passed());
  const TraceCheckResult failed =
      CheckOne(R"({"target_within_mm_of_reference": {"step": 1, "mm": 20}})");
  EXPECT_EQ(failed.Summary(),
            "target_within_mm_of_reference: step 1: target 40.0 mm from the reference (20.0 mm "
            "allowed)");
  EXPECT_TRUE(CheckOne(R"({"target_within_mm_of_reference": {"step": "all", "mm": 40}})").passed());
  EXPECT_FALSE(
      CheckOne(R"({"target_within_mm_of_reference": {"step": "all", "mm": 39}})").passed());
  const TraceCheckResult absent =
      CheckOne(R"({"target_within_mm_of_reference": {"step": 9, "mm": 20}})");
  EXPECT_EQ(absent.Summary(),
            "target_within_mm_of_reference: step 9: the episode has no such step (steps 0..1)");
  EpisodeTrace no_reference = MakeCheckTestTrace();
  no_reference.steps[0].result->reference.reset();
  no_reference.steps[0].result->reference_phase = "done";
  EXPECT_NE(CheckOne(R"({"target_within_mm_of_reference": {"step": 0, "mm": 20}})", no_reference)
                .Summary()
                .find("no reference here (phase 'done')"),
            std::string::npos);
}

TEST(TraceChecksTest, ResultsComeInTheDocumentedOrder) {
  const std::vector<TraceCheckResult> results = Check(R"({
      "target_within_mm_of_reference": {"step": 0, "mm": 20},
      "max_tokens_after_block": {"block": 3, "tokens": 2},
      "no_goal_part_pruned": true,
      "goal_parts_kept_until_block": 3, "in_views_at_least": 1,
      "success": true})");
  std::vector<std::string> keys;
  for (const TraceCheckResult& result : results) keys.push_back(result.key);
  EXPECT_EQ(keys, (std::vector<std::string>{"success", "goal_parts_kept_until_block",
                                            "no_goal_part_pruned", "max_tokens_after_block",
                                            "target_within_mm_of_reference"}));
}

TEST(TraceChecksTest, NotJsonIsRefusedOnOneLine) {
  try {
    ParseTraceExpectationsJson("{\"success\": tru}\n", "expect.json");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& error) {
    const std::string what = error.what();
    EXPECT_EQ(what.rfind("expect.json: not JSON (", 0), 0u) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST(TraceChecksTest, MalformedFieldsAreNamed) {
  ExpectRefused(R"({"sucess": true})",
                "expect.json: sucess: unknown key (known: success, goal_parts_kept_until_block, "
                "in_views_at_least, no_goal_part_pruned, max_tokens_after_block, "
                "target_within_mm_of_reference, goal_parts, steps)");
  ExpectRefused(R"({"success": "yes"})",
                "expect.json: success: expected true or false, got \"yes\"");
  ExpectRefused(R"({"goal_parts_kept_until_block": -1})",
                "expect.json: goal_parts_kept_until_block: expected an integer >= 0, got -1");
  ExpectRefused(R"({"in_views_at_least": 2, "success": true})",
                "expect.json: in_views_at_least: needs goal_parts_kept_until_block beside it");
  ExpectRefused(R"({"goal_parts_kept_until_block": 2, "in_views_at_least": 0})",
                "expect.json: in_views_at_least: expected an integer >= 1, got 0");
  ExpectRefused(R"({"max_tokens_after_block": {"block": 3}})",
                "expect.json: max_tokens_after_block.tokens: missing");
  ExpectRefused(R"({"max_tokens_after_block": [{"block": 3, "tokens": 6, "views": 2}]})",
                "expect.json: max_tokens_after_block[0].views: unknown key (known: block, tokens)");
  ExpectRefused(R"({"max_tokens_after_block": {"block": 3, "tokens": 2.5}})",
                "expect.json: max_tokens_after_block.tokens: expected an integer >= 0, got 2.5");
  ExpectRefused(R"({"target_within_mm_of_reference": {"step": "last", "mm": 5}})",
                "expect.json: target_within_mm_of_reference.step: expected a step number or "
                "\"all\", got \"last\"");
  ExpectRefused(R"({"target_within_mm_of_reference": {"step": 0, "mm": -5}})",
                "expect.json: target_within_mm_of_reference.mm: expected a distance in mm >= 0, "
                "got -5");
  ExpectRefused(R"({"goal_parts": [], "success": true})",
                "expect.json: goal_parts: expected a non-empty list of part names, got []");
  ExpectRefused(R"({"steps": [0, "1"], "success": true})",
                "expect.json: steps[1]: expected an integer >= 0, got \"1\"");
  ExpectRefused(R"([{"success": true}])",
                "expect.json: expected a JSON object of expectations, e.g. {\"success\": true}");
  ExpectRefused(R"({"goal_parts": ["oven/door"]})",
                "expect.json: no expectation (give at least one of success, "
                "goal_parts_kept_until_block, no_goal_part_pruned, max_tokens_after_block, "
                "target_within_mm_of_reference)");
}

TEST(TraceChecksTest, TokenExpectationsTheTraceCannotAnswerAreRefused) {
  try {
    Check(R"({"no_goal_part_pruned": true})", MakeExpertCheckTestTrace());
    ADD_FAILURE() << "accepted a token expectation on an expert trace";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()),
              "expect.json: no_goal_part_pruned: the trace's step 0 has no blocks (model "
              "'expert'): token expectations need a policy's trace, not an expert's");
  }
  try {
    Check(R"({"max_tokens_after_block": {"block": 4, "tokens": 2}})");
    ADD_FAILURE() << "accepted block 4 of 3";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()),
              "expect.json: max_tokens_after_block: block 4 is past the schedule's 3 blocks "
              "(B3,C2,A)");
  }
  EXPECT_THROW(Check(R"({"success": true, "steps": [5]})"), InputError);
}

}  // namespace
}  // namespace gos
