#include "tests/support/test_traces.h"

namespace gos::testing {
namespace {

TraceView FrontView() {
  TraceView front;
  front.camera = "front";
  front.width = 96;
  front.height = 64;
  front.segments = {{0, "table/top", 2000, {0, 30, 96, 64}},
                    {1, "oven/door", 400, {10, 10, 40, 30}},
                    {2, "oven/handle", 30, {15, 12, 35, 14}},
                    {3, "", 25, {50, 5, 55, 10}},
                    {4, "panda/hand", 12, {60, 0, 64, 3}}};
  const TraceBlock merge{BlockKind::kMerge,
                         {{{0, 3}, 0.5}, {{1, 4}, 1.0 / 3}, {{2}, 0.125}},
                         {{0, {0, 3}, {0.25, 0.75}}, {1, {1, 4}, {0.6, 0.4}}},
                         {}};
  const TraceBlock prune{BlockKind::kPrune, {{{0, 3}, 0.7}, {{2}, 0.25}}, {}, {{1, {1, 4}, 0.05}}};
  const TraceBlock plain{BlockKind::kPlain, {{{0, 3}, 0.6}, {{2}, 0.4}}, {}, {}};
  front.blocks = {merge, prune, plain};
  return front;
}

TraceView WristView() {
  TraceView wrist;
  wrist.camera = "wrist";
  wrist.width = 96;
  wrist.height = 64;
  wrist.segments = {{0, "oven/handle", 900, {0, 0, 60, 30}},
                    {1, "oven/door", 800, {0, 30, 96, 64}},
                    {2, "", 10, {90, 0, 95, 2}}};
  wrist.blocks = {
      {BlockKind::kMerge, {{{0}, 0.4}, {{1}, 0.3}, {{2}, 0.1}}, {}, {}},
      {BlockKind::kPrune, {{{0}, 0.5}, {{1}, 0.4}}, {}, {{2, {2}, 0.1}}},
      {BlockKind::kPlain, {{{0}, 0.55}, {{1}, 0.45}}, {}, {}},
  };
  return wrist;
}

Trace Step(int step, double translation_error_mm) {
  Trace trace;
  trace.model = "gos";
  trace.config = "small";
  trace.schedule = "B3,C2,A";
  trace.segment_source = "parts";
  trace.task = "open_oven";
  trace.variant = "canonical";
  trace.language = "open the oven door";
  trace.seed = 7;
  trace.step = step;
  trace.views = {FrontView(), WristView()};
  trace.action.target_W = Eigen::Vector3d(0.31, -0.125, 0.98);
  TraceStepResult result;
  result.reference = trace.action;
  result.reference->target_W.x() += translation_error_mm / 1000.0;
  result.reference_phase = "plan";
  result.translation_error_mm = translation_error_mm;
  result.executor = "reached";
  result.check = "door at 0.10 rad, needs > 1.20";
  trace.result = result;
  return trace;
}

}  // namespace

EpisodeTrace MakeCheckTestTrace() {
  EpisodeTrace trace;
  trace.steps = {Step(0, 12.5), Step(1, 40.0)};
  trace.outcome = TraceOutcome{false, "no success after 2 steps: door at 0.10 rad", 2};
  return trace;
}

EpisodeTrace MakeExpertCheckTestTrace() {
  EpisodeTrace trace = MakeCheckTestTrace();
  for (Trace& step : trace.steps) {
    step.model = kExpertTraceModel;
    step.config = "";
    step.schedule = "";
    for (TraceView& view : step.views) view.blocks.clear();
    step.result->translation_error_mm = 0;
    step.result->reference = step.action;
  }
  trace.outcome = TraceOutcome{true, "door opened to 1.31 rad (needs > 1.20)", 2};
  return trace;
}

}  // namespace gos::testing
