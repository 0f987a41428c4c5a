// gos check: expectations from a plain-key JSON file (policy/trace_checks.h lists the keys) on
// an episode's trace (gos record): the episode succeeds, the goal parts keep their tokens, no
// goal part is pruned, a token budget, the target near the expert's reference. --junit writes
// one test case per expectation; --snapshot writes the trace's HTML snapshot with the results
// at the top, the first failure's step and block opened (studio/snapshot_checks.h).
//
// Exit codes: 0 every expectation holds; 1 one holds not -- one line on stderr per failed
// expectation, naming the step, view and block of its first violation; 2 bad input (a
// malformed expectation file, named with the field; an unreadable trace; a token expectation
// on a trace without blocks).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/junit_xml.h"
#include "cli/output_paths.h"
#include "cli/verbs.h"
#include "policy/trace.h"
#include "policy/trace_checks.h"
#include "scenes/task.h"
#include "studio/snapshot.h"
#include "studio/snapshot_checks.h"

namespace gos {
namespace {

namespace fs = std::filesystem;

struct CheckArgs {
  fs::path trace;     // trace.json (gos record)
  fs::path expect;    // the expectations
  fs::path junit;     // JUnit XML; empty: none
  fs::path snapshot;  // HTML snapshot with the results; empty: none
};

// The task's goal parts, when an expectation needs them and the file names none.
std::vector<std::string> TaskGoalParts(const EpisodeTrace& trace,
                                       const TraceExpectations& expectations) {
  const bool needed = expectations.goal_parts_kept_until_block || expectations.no_goal_part_pruned;
  if (!needed || expectations.goal_parts || trace.steps.empty()) return {};
  return FindTask(trace.steps.front().task)->GoalPartNames();
}

void WriteJunit(const CheckArgs& args, const EpisodeTrace& trace,
                const std::vector<TraceCheckResult>& results) {
  if (args.junit.empty()) return;
  const Trace& first = trace.steps.front();
  JunitSuite suite;
  suite.name = "gos check " + args.trace.string();
  const std::string classname =
      "gos.check." + first.task + "." + first.variant + ".seed_" + std::to_string(first.seed);
  for (const TraceCheckResult& result : results) {
    JunitCase test_case;
    test_case.classname = classname;
    test_case.name = result.key + ": " + result.description;
    if (!result.passed()) {
      test_case.status = JunitCase::Status::kFailed;
      test_case.type = "expectation";
      test_case.message = result.Summary();
      for (const TraceViolation& violation : result.violations) {
        TraceCheckResult one{result.key, result.description, {violation}};
        test_case.details += one.Summary() + "\n";
      }
    }
    suite.cases.push_back(test_case);
  }
  WriteJunitXml(args.junit, "gos check", {suite});
}

int RunCheck(const CheckArgs& args) {
  if (!args.junit.empty()) CheckWritableOutputFile(args.junit, "--junit");
  if (!args.snapshot.empty()) CheckWritableOutputFile(args.snapshot, "--snapshot");
  const TraceExpectations expectations = ReadTraceExpectations(args.expect);
  const EpisodeTrace trace = ReadTrace(args.trace);
  const std::vector<TraceCheckResult> results =
      CheckTrace(trace, expectations, TaskGoalParts(trace, expectations), args.expect.string());

  int failed = 0;
  for (const TraceCheckResult& result : results) {
    if (result.passed()) {
      std::printf("gos check: pass: %s: %s\n", result.key.c_str(), result.description.c_str());
    } else {
      ++failed;
      std::fprintf(stderr, "gos check: FAIL: %s\n", result.Summary().c_str());
    }
  }
  WriteJunit(args, trace, results);
  if (!args.snapshot.empty()) {
    SnapshotExtras extras;
    extras.checks_html = SnapshotChecksHtml(trace, results, args.expect.string());
    WriteSnapshot(args.snapshot, trace, "", extras);
  }
  std::printf("gos check: %d of %zu expectation(s) failed (%s on %s)%s%s\n", failed, results.size(),
              args.expect.c_str(), args.trace.c_str(), args.snapshot.empty() ? "" : "; snapshot ",
              args.snapshot.c_str());
  return failed > 0 ? kExitFailure : 0;
}

VerbRunner AddCheckFlags(CLI::App* command) {
  const auto args = std::make_shared<CheckArgs>();
  command->add_option("--trace", args->trace, "trace JSON of an episode (gos record)")->required();
  command
      ->add_option("--expect", args->expect,
                   "expectations, a JSON object of plain keys, e.g. {\"success\": true} "
                   "(docs/CI.md lists them)")
      ->required();
  command->add_option("--junit", args->junit, "JUnit XML file: one test case per expectation");
  command->add_option("--snapshot", args->snapshot,
                      "HTML snapshot of the trace with the results at the top");
  return [args] { return RunCheck(*args); };
}

}  // namespace

Verb CheckVerb() {
  return {"check",
          "check expectations (success, goal-part tokens, token budget, distance to the expert's "
          "reference) on an episode's trace; exit 1 naming the step, view and block of each "
          "failure",
          AddCheckFlags};
}

}  // namespace gos
