// gos studio: the ImGui studio (studio/studio_session.h) in a window, or --headless driven by a
// script. The script is read and checked whole, its traces loaded, before a GL context exists or a
// file is written.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "base/error.h"
#include "cli/verbs.h"
#include "policy/checkpoint.h"
#include "policy/influence.h"
#include "policy/network.h"
#include "policy/scene_inference.h"
#include "policy/trace.h"
#include "scenes/task.h"
#include "studio/counterfactual.h"
#include "studio/studio_script.h"
#include "studio/studio_session.h"

namespace gos {
namespace {

struct StudioArgs {
  std::filesystem::path trace;    // load this trace at start
  std::filesystem::path compare;  // and show this one beside it (same step index and block)
  // With --trace: the network that re-runs its passes (counterfactuals: drop / keep a segment),
  // reading the steps' cameras and proprio from `inputs` (default: inputs.json beside the trace).
  // Without: one forward pass of this checkpoint on a task scene's first observation (gos infer).
  std::filesystem::path checkpoint;
  std::filesystem::path inputs;
  std::string task;
  std::string variant = "canonical";
  uint64_t seed = 0;
  bool headless = false;  // draw offscreen (EGL); needs --script and --out
  std::filesystem::path script;
  std::filesystem::path out;
  int width = 1600, height = 900;  // the UI's framebuffer, px: every panel fits
};

std::shared_ptr<const EpisodeTrace> LoadTrace(const std::filesystem::path& path) {
  return std::make_shared<const EpisodeTrace>(ReadTrace(path));
}

// One forward pass of --checkpoint on the task scene (what gos infer writes), as the trace to open.
std::shared_ptr<const EpisodeTrace> InferTrace(const StudioArgs& args) {
  const Policy policy = std::move(LoadCheckpoint(args.checkpoint).policy);
  SceneInferenceOptions options;
  options.task = args.task;
  options.variant = ParseVariant(args.variant);
  options.seed = args.seed;
  return std::make_shared<const EpisodeTrace>(
      InferFirstObservationTrace(policy, options, [](const std::string& warning) {
        std::fprintf(stderr, "gos infer: warning: %s\n", warning.c_str());
      }));
}

// --checkpoint's network for the counterfactuals on --trace, with the trace's inputs file.
std::shared_ptr<const StudioCounterfactuals> LoadCounterfactuals(
    const StudioArgs& args, std::shared_ptr<const EpisodeTrace> trace) {
  const std::filesystem::path inputs_path =
      args.inputs.empty() ? args.trace.parent_path() / "inputs.json" : args.inputs;
  if (!std::filesystem::exists(inputs_path)) {
    throw InputError(inputs_path.string() +
                     ": no inputs file (gos record writes it beside the trace; a trace of gos "
                     "infer or of the expert has none): pass --inputs FILE");
  }
  EpisodeInputs inputs = ReadEpisodeInputs(inputs_path);
  auto policy = std::make_shared<const Policy>(std::move(LoadCheckpoint(args.checkpoint).policy));
  if (!trace->steps.empty() && trace->steps[0].model != ModelVariantName(policy->variant())) {
    throw InputError(args.checkpoint.string() + ": a " + ModelVariantName(policy->variant()) +
                     " network, but " + args.trace.string() + " was made by " +
                     trace->steps[0].model);
  }
  InferSample infer = [policy](const PolicySample& sample) {
    return policy->Infer({sample}).samples.at(0);
  };
  return std::make_shared<const StudioCounterfactuals>(std::move(infer), std::move(trace),
                                                       std::move(inputs));
}

int RunStudio(const StudioArgs& args) {
  if (args.headless && (args.script.empty() || args.out.empty())) {
    throw InputError("--headless needs --script FILE and --out DIR");
  }
  // The whole script is read and checked, its traces loaded, before a GL context exists or a
  // file is written: a bad line fails fast and leaves nothing behind.
  StudioScript script;
  if (args.headless) script = ReadStudioScript(args.script);
  StudioSelection selection;
  if (!args.trace.empty()) SelectTrace(LoadTrace(args.trace), args.trace.string(), &selection);
  if (!args.inputs.empty() && (args.trace.empty() || args.checkpoint.empty())) {
    throw InputError("--inputs goes with --trace and --checkpoint (the counterfactuals' input)");
  }
  if (!args.checkpoint.empty() && !args.trace.empty()) {
    if (!args.task.empty())
      throw InputError("--task runs --checkpoint on a scene; with --trace leave it out");
    selection.counterfactuals = LoadCounterfactuals(args, selection.trace);
  } else if (!args.checkpoint.empty()) {
    if (args.task.empty()) throw InputError("--checkpoint needs --task or --trace");
    const std::string name = args.checkpoint.filename().string() + " on " + args.task + " " +
                             args.variant + " seed " + std::to_string(args.seed);
    SelectTrace(InferTrace(args), name, &selection);
  }
  if (!args.compare.empty()) {
    selection.compare = LoadTrace(args.compare);
    selection.compare_name = args.compare.string();
  }
  if (!args.headless) {
    RunStudioWindow(selection, args.width, args.height);
    return 0;
  }
  CheckStudioScript(selection, LoadTrace, &script);
  const HeadlessStudioRun run = RunStudioHeadless(
      script, selection, args.width, args.height, args.out,
      [&](const StudioCommand& capture, const std::filesystem::path& png,
          const StudioCounterfactualResult* counterfactual) {
        std::fprintf(stderr, "gos studio: %s:%d: wrote %s%s%s%s\n", script.source_name.c_str(),
                     capture.line, png.c_str(), counterfactual ? " (" : "",
                     counterfactual ? DescribeCounterfactual(*counterfactual).c_str() : "",
                     counterfactual ? ")" : "");
      });
  std::printf("gos studio: %d capture%s of %dx%d px in %s (%s)\n", run.captures,
              run.captures == 1 ? "" : "s", args.width, args.height, args.out.c_str(),
              run.gl_renderer.c_str());
  return 0;
}

VerbRunner AddStudioFlags(CLI::App* command) {
  const auto args = std::make_shared<StudioArgs>();
  command->add_option("--trace", args->trace, "trace JSON to open");
  command
      ->add_option("--compare", args->compare,
                   "a second trace shown beside the first (the same step and block): two "
                   "variants on one scene, or a policy and the expert")
      ->check(CLI::ExistingFile);
  CLI::Option* checkpoint = command->add_option(
      "--checkpoint", args->checkpoint,
      "with --trace: the network that made it, re-run for counterfactuals (click a segment, or "
      "the script's drop N / keep N); without: run this policy once on --task's scene (gos "
      "infer)");
  command->add_option("--inputs", args->inputs,
                      "with --trace and --checkpoint: the steps' cameras and proprio (default: "
                      "inputs.json beside the trace)");
  command->add_option("--task", args->task, "with --checkpoint alone: task name")
      ->needs(checkpoint);
  command
      ->add_option("--variant", args->variant,
                   "with --checkpoint: canonical, challenging or "
                   "challenging_train")
      ->capture_default_str()
      ->needs(checkpoint);
  command->add_option("--seed", args->seed, "with --checkpoint: scene seed")
      ->capture_default_str()
      ->needs(checkpoint);
  CLI::Option* headless = command->add_flag(
      "--headless", args->headless, "draw offscreen (EGL) and run --script; captures go to --out");
  command
      ->add_option("--script", args->script,
                   "one command per line: load TRACE, step N, block K, view NAME, overlay "
                   "groups|heatmap|rgb|depth, capture NAME, drop N, keep N")
      ->needs(headless);
  command->add_option("--out", args->out, "folder for captures")->needs(headless);
  command->add_option("--width", args->width, "framebuffer width, px")
      ->capture_default_str()
      ->check(CLI::Range(320, 8192));
  command->add_option("--height", args->height, "framebuffer height, px")
      ->capture_default_str()
      ->check(CLI::Range(240, 8192));
  return [args] { return RunStudio(*args); };
}

}  // namespace

Verb StudioVerb() {
  return {
      "studio",
      "the interactive token studio (Dear ImGui): a window when a display exists, or --headless "
      "driven by a script",
      AddStudioFlags};
}

}  // namespace gos
