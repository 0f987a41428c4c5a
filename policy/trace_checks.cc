// Expectations on an episode's trace (policy/trace_checks.h): the file's parser, then one
// function per kind of expectation.
#include "policy/trace_checks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "base/error.h"

namespace gos {
namespace {

using Json = nlohmann::json;

constexpr const char* kKnownKeys[] = {"success",
                                      "goal_parts_kept_until_block",
                                      "in_views_at_least",
                                      "no_goal_part_pruned",
                                      "max_tokens_after_block",
                                      "target_within_mm_of_reference",
                                      "goal_parts",
                                      "steps"};

std::string KnownKeys() {
  std::string text;
  for (const char* key : kKnownKeys) text += (text.empty() ? "" : ", ") + std::string(key);
  return text;
}

// ---- The file --------------------------------------------------------------------------------

// Errors name the file and the value's path: "<file>: <path>: <problem>".
class ExpectationParser {
 public:
  explicit ExpectationParser(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(const std::string& path, const std::string& problem) const {
    throw InputError(source_ + ": " + path + ": " + problem);
  }

  static std::string Shown(const Json& value) {
    std::string text = value.dump(-1, ' ', false, Json::error_handler_t::replace);
    if (text.size() > 40) text = text.substr(0, 37) + "...";
    return text;
  }

  bool Bool(const Json& value, const std::string& path) const {
    if (!value.is_boolean()) Fail(path, "expected true or false, got " + Shown(value));
    return value.get<bool>();
  }

  int Integer(const Json& value, const std::string& path, int minimum) const {
    if (!value.is_number_integer() || value.get<long long>() < minimum ||
        value.get<long long>() > 1000000) {
      Fail(path, "expected an integer >= " + std::to_string(minimum) + ", got " + Shown(value));
    }
    return static_cast<int>(value.get<long long>());
  }

  double Millimetres(const Json& value, const std::string& path) const {
    if (!value.is_number() || !std::isfinite(value.get<double>()) || value.get<double>() < 0) {
      Fail(path, "expected a distance in mm >= 0, got " + Shown(value));
    }
    return value.get<double>();
  }

  // An object of exactly `keys`.
  void ExpectKeys(const Json& value, const std::string& path,
                  const std::vector<std::string>& keys) const {
    if (!value.is_object()) Fail(path, "expected an object, got " + Shown(value));
    for (const auto& [key, unused] : value.items()) {
      if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
        Fail(path + "." + key, "unknown key (known: " + Joined(keys) + ")");
      }
    }
    for (const std::string& key : keys) {
      if (!value.contains(key)) Fail(path + "." + key, "missing");
    }
  }

  // One object or a list of them, each parsed by `parse`.
  template <typename T, typename Parse>
  std::vector<T> OneOrList(const Json& value, const std::string& path, Parse parse) const {
    std::vector<T> items;
    if (value.is_array()) {
      if (value.empty()) Fail(path, "an empty list");
      for (size_t i = 0; i < value.size(); ++i) {
        items.push_back(parse(value[i], path + "[" + std::to_string(i) + "]"));
      }
    } else {
      items.push_back(parse(value, path));
    }
    return items;
  }

  TokenBudgetExpectation TokenBudget(const Json& value, const std::string& path) const {
    ExpectKeys(value, path, {"block", "tokens"});
    return {Integer(value["block"], path + ".block", 0),
            Integer(value["tokens"], path + ".tokens", 0)};
  }

  TargetExpectation Target(const Json& value, const std::string& path) const {
    ExpectKeys(value, path, {"step", "mm"});
    TargetExpectation target;
    const Json& step = value["step"];
    if (step.is_string()) {
      if (step.get<std::string>() != "all") {
        Fail(path + ".step", "expected a step number or \"all\", got " + Shown(step));
      }
    } else {
      target.step = Integer(step, path + ".step", 0);
    }
    target.mm = Millimetres(value["mm"], path + ".mm");
    return target;
  }

  std::vector<std::string> Names(const Json& value, const std::string& path) const {
    if (!value.is_array() || value.empty()) {
      Fail(path, "expected a non-empty list of part names, got " + Shown(value));
    }
    std::vector<std::string> names;
    for (size_t i = 0; i < value.size(); ++i) {
      if (!value[i].is_string() || value[i].get<std::string>().empty()) {
        Fail(path + "[" + std::to_string(i) + "]", "expected a part name, got " + Shown(value[i]));
      }
      names.push_back(value[i].get<std::string>());
    }
    return names;
  }

  std::vector<int> Steps(const Json& value, const std::string& path) const {
    if (!value.is_array() || value.empty()) {
      Fail(path, "expected a non-empty list of step numbers, got " + Shown(value));
    }
    std::vector<int> steps;
    for (size_t i = 0; i < value.size(); ++i) {
      steps.push_back(Integer(value[i], path + "[" + std::to_string(i) + "]", 0));
    }
    return steps;
  }

 private:
  static std::string Joined(const std::vector<std::string>& keys) {
    std::string text;
    for (const std::string& key : keys) text += (text.empty() ? "" : ", ") + key;
    return text;
  }

  std::string source_;
};

// ---- Checking --------------------------------------------------------------------------------

std::string Where(const TraceViolation& violation) {
  std::string where;
  if (violation.step >= 0) where = "step " + std::to_string(violation.step);
  if (!violation.view.empty()) where += (where.empty() ? "" : ", ") + ("view " + violation.view);
  if (violation.block >= 0) {
    where += (where.empty() ? "" : ", ") + ("block " + std::to_string(violation.block));
  }
  return where;
}

std::string Quoted(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "'" : ", '") + name + "'";
  return text;
}

std::string Number(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", decimals, value);
  return text;
}

std::string Members(const std::vector<int>& members) {
  std::string text;
  for (int id : members) text += (text.empty() ? "" : ", ") + std::to_string(id);
  return text;
}

// What every token check needs: the steps to look at and the goal parts.
struct TokenContext {
  const EpisodeTrace& trace;
  std::vector<const Trace*> steps;  // the checked steps, in order
  std::set<std::string> goal_parts;
  std::string file;  // the expectation file, for InputErrors
};

// Refuses a token expectation the trace cannot answer: no blocks, or a block past the end.
void RequireBlocks(const TokenContext& context, const std::string& key, int block) {
  for (const Trace* step : context.steps) {
    for (const TraceView& view : step->views) {
      if (view.blocks.empty()) {
        throw InputError(context.file + ": " + key + ": the trace's step " +
                         std::to_string(step->step) + " has no blocks (model '" + step->model +
                         "'): token expectations need a policy's trace, not an expert's");
      }
      if (block > static_cast<int>(view.blocks.size())) {
        throw InputError(context.file + ": " + key + ": block " + std::to_string(block) +
                         " is past the schedule's " + std::to_string(view.blocks.size()) +
                         " blocks (" + step->schedule + ")");
      }
    }
  }
}

// The member lists alive after block `block` (0: every segment alone).
std::vector<std::vector<int>> AliveAfter(const TraceView& view, int block) {
  std::vector<std::vector<int>> alive;
  if (block == 0) {
    for (const TraceSegment& segment : view.segments) alive.push_back({segment.id});
  } else {
    for (const TraceToken& token : view.blocks[block - 1].tokens) alive.push_back(token.members);
  }
  return alive;
}

bool HoldsPart(const TraceView& view, const std::vector<int>& members, const std::string& part) {
  return std::any_of(members.begin(), members.end(), [&](int id) {
    return id >= 0 && id < static_cast<int>(view.segments.size()) && view.segments[id].name == part;
  });
}

bool HasPart(const TraceView& view, const std::string& part) {
  return std::any_of(view.segments.begin(), view.segments.end(),
                     [&](const TraceSegment& segment) { return segment.name == part; });
}

// The first block after which no alive token holds `part` (0 < block <= last); -1: kept.
int BlockLost(const TraceView& view, const std::string& part, int last) {
  for (int block = 1; block <= last; ++block) {
    const auto alive = AliveAfter(view, block);
    if (std::none_of(alive.begin(), alive.end(),
                     [&](const auto& members) { return HoldsPart(view, members, part); })) {
      return block;
    }
  }
  return -1;
}

TraceCheckResult CheckSuccess(const EpisodeTrace& trace, bool expected) {
  TraceCheckResult result{"success", expected ? "the episode succeeds" : "the episode fails", {}};
  const int last = trace.steps.empty() ? -1 : trace.steps.back().step;
  if (!trace.outcome) {
    result.violations.push_back({last, "", -1, "the trace has no outcome (unfinished episode)"});
  } else if (trace.outcome->success != expected) {
    result.violations.push_back({last, "", -1,
                                 std::string(trace.outcome->success ? "succeeded" : "failed") +
                                     " after " + std::to_string(trace.outcome->steps) +
                                     " steps: " + trace.outcome->reason});
  }
  return result;
}

TraceCheckResult CheckGoalPartsKept(const TokenContext& context, int block, int views_needed) {
  RequireBlocks(context, "goal_parts_kept_until_block", block);
  TraceCheckResult result{"goal_parts_kept_until_block",
                          "goal parts " +
                              Quoted({context.goal_parts.begin(), context.goal_parts.end()}) +
                              " keep a token until block " + std::to_string(block) +
                              " in at least " + std::to_string(views_needed) + " view(s)",
                          {}};
  for (const Trace* step : context.steps) {
    for (const std::string& part : context.goal_parts) {
      int visible = 0, kept = 0;
      std::string first_lost_view;
      int first_lost_block = -1;
      std::string lost_text;
      for (const TraceView& view : step->views) {
        if (!HasPart(view, part)) continue;
        ++visible;
        const int lost = BlockLost(view, part, block);
        if (lost < 0) {
          ++kept;
          continue;
        }
        if (first_lost_view.empty()) first_lost_view = view.camera, first_lost_block = lost;
        lost_text +=
            (lost_text.empty() ? "" : ", ") + view.camera + " at block " + std::to_string(lost);
      }
      if (kept >= views_needed) continue;
      std::string text = "'" + part + "' kept in " + std::to_string(kept) + " of the " +
                         std::to_string(visible) + " view(s) that show it, needs " +
                         std::to_string(views_needed);
      if (!lost_text.empty()) text += " (lost in " + lost_text + ")";
      result.violations.push_back({step->step, first_lost_view, first_lost_block, text});
    }
  }
  return result;
}

TraceCheckResult CheckNoGoalPartPruned(const TokenContext& context) {
  RequireBlocks(context, "no_goal_part_pruned", 0);
  TraceCheckResult result{"no_goal_part_pruned",
                          "no prune block drops a token of goal parts " +
                              Quoted({context.goal_parts.begin(), context.goal_parts.end()}),
                          {}};
  for (const Trace* step : context.steps) {
    for (const TraceView& view : step->views) {
      for (size_t b = 0; b < view.blocks.size(); ++b) {
        for (const TracePrunedToken& pruned : view.blocks[b].pruned) {
          std::vector<std::string> parts;
          for (const std::string& part : context.goal_parts) {
            if (HoldsPart(view, pruned.members, part)) parts.push_back(part);
          }
          if (parts.empty()) continue;
          result.violations.push_back({step->step, view.camera, static_cast<int>(b) + 1,
                                       Quoted(parts) + " pruned (a token of segments " +
                                           Members(pruned.members) + ", goal attention " +
                                           Number(pruned.score, 4) + ")"});
        }
      }
    }
  }
  return result;
}

TraceCheckResult CheckTokenBudget(const TokenContext& context,
                                  const TokenBudgetExpectation& budget) {
  RequireBlocks(context, "max_tokens_after_block", budget.block);
  TraceCheckResult result{"max_tokens_after_block",
                          "at most " + std::to_string(budget.tokens) + " token(s) after block " +
                              std::to_string(budget.block),
                          {}};
  for (const Trace* step : context.steps) {
    for (const TraceView& view : step->views) {
      const size_t alive = AliveAfter(view, budget.block).size();
      if (alive <= static_cast<size_t>(budget.tokens)) continue;
      result.violations.push_back(
          {step->step, view.camera, budget.block,
           std::to_string(alive) + " tokens alive, at most " + std::to_string(budget.tokens)});
    }
  }
  return result;
}

TraceCheckResult CheckTarget(const EpisodeTrace& trace, const TargetExpectation& target) {
  const std::string at = target.step ? "step " + std::to_string(*target.step) : "every step";
  TraceCheckResult result{
      "target_within_mm_of_reference",
      "the target lies within " + Number(target.mm, 1) + " mm of the expert's reference at " + at,
      {}};
  bool found = false;
  for (const Trace& step : trace.steps) {
    if (target.step && step.step != *target.step) continue;
    found = true;
    if (!step.result || !step.result->reference) {
      // "all" looks only at the steps that have a reference.
      if (target.step) {
        result.violations.push_back(
            {step.step, "", -1,
             step.result
                 ? "the expert had no reference here (phase '" + step.result->reference_phase + "')"
                 : "the step has no result (record the trace with gos record)"});
      }
      continue;
    }
    const double error_mm = step.result->translation_error_mm;
    if (error_mm <= target.mm) continue;
    result.violations.push_back({step.step, "", -1,
                                 "target " + Number(error_mm, 1) + " mm from the reference (" +
                                     Number(target.mm, 1) + " mm allowed)"});
  }
  if (target.step && !found) {
    const std::string range = trace.steps.empty()
                                  ? "none"
                                  : std::to_string(trace.steps.front().step) + ".." +
                                        std::to_string(trace.steps.back().step);
    result.violations.push_back(
        {*target.step, "", -1, "the episode has no such step (steps " + range + ")"});
  }
  return result;
}

}  // namespace

// ---- Public ----------------------------------------------------------------------------------

std::string TraceCheckResult::Summary() const {
  if (violations.empty()) return key + ": holds (" + description + ")";
  const TraceViolation& first = violations.front();
  const std::string where = Where(first);
  std::string text = key + ": " + (where.empty() ? "" : where + ": ") + first.text;
  if (violations.size() > 1) text += " (and " + std::to_string(violations.size() - 1) + " more)";
  return text;
}

TraceExpectations ParseTraceExpectationsJson(const std::string& text,
                                             const std::string& source_name) {
  Json json;
  try {
    json = Json::parse(text);
  } catch (const Json::parse_error& error) {
    std::string what = error.what();
    std::replace(what.begin(), what.end(), '\n', ' ');
    throw InputError(source_name + ": not JSON (" + what + ")");
  }
  if (!json.is_object()) {
    throw InputError(source_name +
                     ": expected a JSON object of expectations, e.g. "
                     "{\"success\": true}");
  }
  const ExpectationParser parse(source_name);
  for (const auto& item : json.items()) {
    const std::string& key = item.key();  // a structured binding: clang 14 cannot capture it
    if (std::find_if(std::begin(kKnownKeys), std::end(kKnownKeys),
                     [&](const char* known) { return key == known; }) == std::end(kKnownKeys)) {
      parse.Fail(key, "unknown key (known: " + KnownKeys() + ")");
    }
  }
  TraceExpectations expectations;
  if (json.contains("success")) expectations.success = parse.Bool(json["success"], "success");
  if (json.contains("goal_parts_kept_until_block")) {
    expectations.goal_parts_kept_until_block =
        parse.Integer(json["goal_parts_kept_until_block"], "goal_parts_kept_until_block", 0);
  }
  if (json.contains("in_views_at_least")) {
    if (!expectations.goal_parts_kept_until_block) {
      parse.Fail("in_views_at_least", "needs goal_parts_kept_until_block beside it");
    }
    expectations.in_views_at_least =
        parse.Integer(json["in_views_at_least"], "in_views_at_least", 1);
  }
  if (json.contains("no_goal_part_pruned")) {
    expectations.no_goal_part_pruned =
        parse.Bool(json["no_goal_part_pruned"], "no_goal_part_pruned");
  }
  if (json.contains("max_tokens_after_block")) {
    expectations.max_tokens_after_block = parse.OneOrList<TokenBudgetExpectation>(
        json["max_tokens_after_block"], "max_tokens_after_block",
        [&](const Json& value, const std::string& path) { return parse.TokenBudget(value, path); });
  }
  if (json.contains("target_within_mm_of_reference")) {
    expectations.target_within_mm_of_reference = parse.OneOrList<TargetExpectation>(
        json["target_within_mm_of_reference"], "target_within_mm_of_reference",
        [&](const Json& value, const std::string& path) { return parse.Target(value, path); });
  }
  if (json.contains("goal_parts")) {
    expectations.goal_parts = parse.Names(json["goal_parts"], "goal_parts");
  }
  if (json.contains("steps")) expectations.steps = parse.Steps(json["steps"], "steps");
  if (!expectations.success && !expectations.goal_parts_kept_until_block &&
      !expectations.no_goal_part_pruned && expectations.max_tokens_after_block.empty() &&
      expectations.target_within_mm_of_reference.empty()) {
    throw InputError(source_name +
                     ": no expectation (give at least one of success, "
                     "goal_parts_kept_until_block, no_goal_part_pruned, max_tokens_after_block, "
                     "target_within_mm_of_reference)");
  }
  return expectations;
}

TraceExpectations ReadTraceExpectations(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw InputError(path.string() + ": cannot read");
  const std::string text((std::istreambuf_iterator<char>(stream)), {});
  return ParseTraceExpectationsJson(text, path.string());
}

std::vector<TraceCheckResult> CheckTrace(const EpisodeTrace& trace,
                                         const TraceExpectations& expectations,
                                         const std::vector<std::string>& task_goal_parts,
                                         const std::string& expectations_name) {
  TokenContext context{trace, {}, {}, expectations_name};
  const std::vector<std::string>& goal_parts =
      expectations.goal_parts ? *expectations.goal_parts : task_goal_parts;
  context.goal_parts.insert(goal_parts.begin(), goal_parts.end());
  for (const Trace& step : trace.steps) {
    if (!expectations.steps ||
        std::count(expectations.steps->begin(), expectations.steps->end(), step.step) > 0) {
      context.steps.push_back(&step);
    }
  }
  if (expectations.steps) {
    for (int wanted : *expectations.steps) {
      if (std::none_of(trace.steps.begin(), trace.steps.end(),
                       [&](const Trace& step) { return step.step == wanted; })) {
        throw InputError(expectations_name + ": steps: the trace has no step " +
                         std::to_string(wanted));
      }
    }
  }
  const bool token_checks =
      expectations.goal_parts_kept_until_block || expectations.no_goal_part_pruned;
  if (token_checks && context.goal_parts.empty()) {
    throw InputError(expectations_name + ": goal_parts: the task '" +
                     (trace.steps.empty() ? "" : trace.steps.front().task) +
                     "' names no goal parts; list them under goal_parts");
  }

  std::vector<TraceCheckResult> results;
  if (expectations.success) results.push_back(CheckSuccess(trace, *expectations.success));
  if (expectations.goal_parts_kept_until_block) {
    results.push_back(CheckGoalPartsKept(context, *expectations.goal_parts_kept_until_block,
                                         expectations.in_views_at_least));
  }
  if (expectations.no_goal_part_pruned) results.push_back(CheckNoGoalPartPruned(context));
  for (const TokenBudgetExpectation& budget : expectations.max_tokens_after_block) {
    results.push_back(CheckTokenBudget(context, budget));
  }
  for (const TargetExpectation& target : expectations.target_within_mm_of_reference) {
    results.push_back(CheckTarget(trace, target));
  }
  return results;
}

}  // namespace gos
