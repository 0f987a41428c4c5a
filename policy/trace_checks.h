// Expectations on an episode's trace (`gos check`): what a user's CI asserts about a policy's
// behaviour -- the episode succeeds, the goal parts keep their tokens, no goal part is pruned,
// the token budget holds, the target is near the scripted expert's reference.
//
// The expectation file is one JSON object of plain keys (every key optional, at least one):
//
//   "success": true | false           the episode's outcome is this
//   "goal_parts_kept_until_block": K  in every checked step, every goal part keeps a token
//   "in_views_at_least": M            (default 1) after block K in at least M of the views
//                                     where it has a segment
//   "no_goal_part_pruned": true       no prune block of a checked step drops a token that holds
//                                     a segment of a goal part (false: not checked)
//   "max_tokens_after_block": {"block": K, "tokens": N}   (or a list of them) at most N tokens
//                                     alive after block K in every checked step and view
//   "target_within_mm_of_reference": {"step": S | "all", "mm": D}   (or a list of them) the
//                                     action's target lies within D mm of the expert's
//                                     reference (the step's result, translation_error_mm)
//   "goal_parts": ["oven/handle", ...]   the goal parts (default: the task's list,
//                                     TaskSpec::GoalPartNames())
//   "steps": [S, ...]                 the steps the token expectations look at (default: all)
//
// Blocks count as the snapshot's slider and `gos record --block` do: block K is the state after
// the K-th block of the schedule (1-based), block 0 the segments before the first block. A part
// is "kept" in a view after block K while some alive token holds one of its segments (segments
// carry part names, "oven/handle"; a part split into several regions has several).
//
// Refused, as InputError("<file>: <key>: <problem>") (`gos check` exits 2): malformed JSON, a
// key that is not one of the above, a value of the wrong type or range, no expectation at all;
// and, when checking, a token expectation on a trace without blocks (a `--expert` recording),
// a block past the schedule's end. Expectations that do not hold are results (exit 1).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "policy/trace.h"

namespace gos {

struct TokenBudgetExpectation {
  int block = 0;
  int tokens = 0;
  bool operator==(const TokenBudgetExpectation&) const = default;
};

struct TargetExpectation {
  std::optional<int> step;  // none: every step with a reference ("all")
  double mm = 0;
  bool operator==(const TargetExpectation&) const = default;
};

struct TraceExpectations {
  std::optional<bool> success;
  std::optional<int> goal_parts_kept_until_block;
  int in_views_at_least = 1;
  bool no_goal_part_pruned = false;
  std::vector<TokenBudgetExpectation> max_tokens_after_block;
  std::vector<TargetExpectation> target_within_mm_of_reference;
  std::optional<std::vector<std::string>> goal_parts;  // none: the task's
  std::optional<std::vector<int>> steps;               // none: every step
  bool operator==(const TraceExpectations&) const = default;
};

// Parses the file's text; InputError("<source_name>: <key>: <problem>") as above.
TraceExpectations ParseTraceExpectationsJson(const std::string& text,
                                             const std::string& source_name);
// Reads and parses a file; InputError names the file.
TraceExpectations ReadTraceExpectations(const std::filesystem::path& path);

// Where an expectation does not hold: a step, a view and a block where they apply.
struct TraceViolation {
  int step = -1;     // the episode step; -1: the episode as a whole
  std::string view;  // camera name; "" for none
  int block = -1;    // -1 for none
  std::string text;  // what is wrong there, e.g. "'oven/handle' pruned (goal attention 0.013)"
  bool operator==(const TraceViolation&) const = default;
};

struct TraceCheckResult {
  std::string key;          // the expectation's key, e.g. "max_tokens_after_block"
  std::string description;  // what is expected, e.g. "at most 6 tokens after block 3"
  std::vector<TraceViolation> violations;  // in step, view, block order; empty: it holds
  bool passed() const { return violations.empty(); }
  // One line: "<key>: step S, view V, block K: <text> (and N more)", or "<key>: holds".
  std::string Summary() const;
};

// Checks every expectation in the order of the keys above; `task_goal_parts` are the goal parts
// unless the expectations name their own. `expectations_name` names the file in InputErrors.
std::vector<TraceCheckResult> CheckTrace(const EpisodeTrace& trace,
                                         const TraceExpectations& expectations,
                                         const std::vector<std::string>& task_goal_parts,
                                         const std::string& expectations_name);

}  // namespace gos
