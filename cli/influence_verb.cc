// gos influence: per-segment counterfactual influence for every step of a recorded trace
// (policy/influence.h): the checkpoint's network re-run from each step's traced input with one
// segment removed, and each pruned segment also forced back in; the target shift and heatmap
// change per segment, and the pruned segments that mattered.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "base/error.h"
#include "cli/output_paths.h"
#include "cli/verbs.h"
#include "policy/checkpoint.h"
#include "policy/influence.h"
#include "policy/trace.h"

namespace gos {
namespace {

struct InfluenceArgs {
  std::filesystem::path trace;       // gos record's trace.json
  std::filesystem::path inputs;      // its inputs.json (default: beside the trace)
  std::filesystem::path checkpoint;  // the network that made it
  std::filesystem::path out;         // the report (JSON)
  int max_steps = 0;                 // 0: every step
};

int RunInfluence(const InfluenceArgs& args) {
  CheckWritableOutputFile(args.out);
  const EpisodeTrace trace = ReadTrace(args.trace);
  if (trace.steps.front().model == kExpertTraceModel) {
    throw InputError(args.trace.string() + ": an expert trace has no network to re-run");
  }
  const std::filesystem::path inputs_path =
      args.inputs.empty() ? args.trace.parent_path() / "inputs.json" : args.inputs;
  const EpisodeInputs inputs = ReadEpisodeInputs(inputs_path);
  const Policy policy = std::move(LoadCheckpoint(args.checkpoint).policy);
  if (ModelVariantName(policy.variant()) != trace.steps.front().model) {
    throw InputError(args.checkpoint.string() + ": a " + ModelVariantName(policy.variant()) +
                     " network, but the trace is of " + trace.steps.front().model);
  }
  InfluenceReport report;
  report.trace = args.trace.string();
  const InferSample infer = RunPolicyOnSample(policy);
  for (const Trace& step : trace.steps) {
    if (args.max_steps > 0 && static_cast<int>(report.steps.size()) >= args.max_steps) break;
    const StepInput* input = nullptr;
    for (const StepInput& candidate : inputs.steps) {
      if (candidate.step == step.step) input = &candidate;
    }
    if (input == nullptr) {
      throw InputError(inputs_path.string() + ": no inputs for step " + std::to_string(step.step));
    }
    try {
      report.steps.push_back(ComputeStepInfluence(step, *input, infer));
    } catch (const InputError& error) {  // "trace step N: ...": name the file too
      throw InputError(args.trace.string() + ": " + error.what());
    }
    const std::vector<SegmentInfluence> pruned = ListInfluentialPruned(report.steps.back());
    std::fprintf(stderr, "gos influence: step %d: %zu segments, %zu pruned but influential\n",
                 step.step, report.steps.back().segments.size(), pruned.size());
    for (const SegmentInfluence& s : pruned) {
      std::fprintf(stderr,
                   "  %s %s (pruned in block %d): target moves %.0f mm without it, %.0f mm with "
                   "it forced back in\n",
                   s.camera.c_str(), s.name.c_str(), s.pruned_in_block, s.target_shift_mm,
                   s.kept_target_shift_mm);
    }
  }
  WriteInfluenceReport(args.out, report);
  std::printf("gos influence: %zu steps -> %s\n", report.steps.size(), args.out.c_str());
  return 0;
}

VerbRunner AddInfluenceFlags(CLI::App* command) {
  const auto args = std::make_shared<InfluenceArgs>();
  command->add_option("--trace", args->trace, "trace JSON written by gos record")->required();
  command->add_option("--inputs", args->inputs,
                      "the steps' cameras and proprio (gos record's inputs.json; default: "
                      "beside the trace)");
  command->add_option("--checkpoint", args->checkpoint, "the checkpoint that made the trace")
      ->required();
  command->add_option("--out", args->out, "influence report (JSON) to write")->required();
  command->add_option("--max-steps", args->max_steps, "the first N steps only (0: all)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  return [args] { return RunInfluence(*args); };
}

}  // namespace

Verb InfluenceVerb() {
  return {"influence",
          "per-segment counterfactual influence of a recorded trace: the network re-run with one "
          "segment removed, or a pruned one forced back in",
          AddInfluenceFlags};
}

}  // namespace gos
