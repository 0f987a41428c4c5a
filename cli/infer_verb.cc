// gos infer: one forward pass of a policy (a checkpoint, or an untrained network) on a task scene's
// first observation (policy/scene_inference.h), written as a trace, with a summary of the tokens
// after each block.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "cli/flag_checks.h"
#include "cli/verbs.h"
#include "policy/checkpoint.h"
#include "policy/model_config.h"
#include "policy/network.h"
#include "policy/scene_inference.h"
#include "policy/trace.h"
#include "scenes/task.h"

namespace gos {
namespace {

struct InferArgs {
  std::string task;
  std::string variant = "canonical";
  uint64_t seed = 0;
  std::filesystem::path checkpoint;  // set: its network; else --model/--config, untrained
  std::string model = "gos";
  std::string config = "small";
  uint64_t init_seed = 0;           // parameter initialisation when no checkpoint is given
  std::string segments = "parts";   // parts | auto (vlm always filters parts)
  int size_px = 0;                  // 0: the config's image size
  std::filesystem::path relevance;  // clip: DIR/<camera>.png instead of the CLIP stand-in
  std::filesystem::path trace;
};

// The trace RunInfer writes (args.trace unused): one step, no outcome.
EpisodeTrace InferTrace(const InferArgs& args) {
  // A checkpoint brings its own variant and config; otherwise an untrained network.
  const Policy policy =
      args.checkpoint.empty()
          ? Policy(ParseModelVariant(args.model), ParseModelConfig(args.config), args.init_seed)
          : std::move(LoadCheckpoint(args.checkpoint).policy);
  CheckSegmentsFlag(args.segments);
  SceneInferenceOptions options;
  options.task = args.task;
  options.variant = ParseVariant(args.variant);
  options.seed = args.seed;
  options.segments = args.segments;
  options.camera_size_px = args.size_px;
  options.relevance_dir = args.relevance;
  return InferFirstObservationTrace(policy, options, [](const std::string& warning) {
    std::fprintf(stderr, "gos infer: warning: %s\n", warning.c_str());
  });
}

int RunInfer(const InferArgs& args) {
  const EpisodeTrace episode = InferTrace(args);
  WriteTrace(args.trace, episode);
  const Trace& trace = episode.steps[0];

  // A one-line summary per view: tokens after each block.
  std::printf("gos infer: %s (%s, %s) on %s %s seed %llu (\"%s\") -> %s\n", trace.model.c_str(),
              trace.config.c_str(), trace.schedule.c_str(), args.task.c_str(),
              trace.variant.c_str(), static_cast<unsigned long long>(args.seed),
              trace.language.c_str(), args.trace.c_str());
  for (const TraceView& view : trace.views) {
    std::string counts = std::to_string(view.segments.size());
    for (const TraceBlock& block : view.blocks)
      counts += " -> " + std::to_string(block.tokens.size());
    std::printf("  %-8s tokens %s\n", view.camera.c_str(), counts.c_str());
  }
  const TraceAction& action = trace.action;
  std::printf(
      "  action: target (%.3f, %.3f, %.3f) m, euler (%.0f, %.0f, %.0f) deg, gripper %s, "
      "collisions %s\n",
      action.target_W.x(), action.target_W.y(), action.target_W.z(), action.euler_xyz_deg.x(),
      action.euler_xyz_deg.y(), action.euler_xyz_deg.z(), action.gripper_open ? "open" : "closed",
      action.ignore_collisions ? "ignored" : "avoided");
  return 0;
}

VerbRunner AddInferFlags(CLI::App* command) {
  const auto args = std::make_shared<InferArgs>();
  command->add_option("--task", args->task, "task name")->required();
  command->add_option("--variant", args->variant, "canonical, challenging or challenging_train")
      ->capture_default_str();
  command->add_option("--seed", args->seed, "scene seed")->capture_default_str();
  CLI::Option* checkpoint =
      command->add_option("--checkpoint", args->checkpoint, "a trained policy (gos train)");
  command
      ->add_option("--model", args->model,
                   "without --checkpoint: default, clip, vlm, sam, merge, prune or gos (untrained)")
      ->capture_default_str()
      ->excludes(checkpoint);
  command->add_option("--config", args->config, "without --checkpoint: " + NamedModelConfigList())
      ->capture_default_str()
      ->excludes(checkpoint);
  command
      ->add_option("--init-seed", args->init_seed,
                   "seed of the parameter initialisation (untrained network)")
      ->capture_default_str()
      ->excludes(checkpoint);
  command->add_option("--segments", args->segments, "segment source: parts or auto")
      ->capture_default_str();
  command->add_option("--size", args->size_px, "camera size, px (default: the config's)")
      ->check(CLI::Range(8, 4096));
  command->add_option("--relevance", args->relevance,
                      "clip only: a folder of relevance maps, <camera>.png per view (grayscale, "
                      "8 or 16 bit, the camera size or a whole multiple), used instead of the "
                      "CLIP stand-in");
  command->add_option("--trace", args->trace, "trace JSON to write")->required();
  return [args] { return RunInfer(*args); };
}

}  // namespace

Verb InferVerb() {
  return {"infer",
          "one policy forward pass on a task scene's first observation, written as a trace",
          AddInferFlags};
}

}  // namespace gos
