// gos infer (one forward pass on a task scene's first observation, written as a trace) and
// gos flops (the analytic FLOP count of a model variant and config).
#include <cstdio>

#include <nlohmann/json.hpp>

#include "base/error.h"
#include "policy/checkpoint.h"
#include "policy/flops.h"
#include "policy/network.h"
#include "policy/scene_inference.h"
#include "policy/trace.h"
#include "scenes/task.h"
#include "studio/commands.h"

namespace gos {

EpisodeTrace InferEpisodeTrace(const InferArgs& args) {
  // A checkpoint brings its own variant and config; otherwise an untrained network.
  const Policy policy =
      args.checkpoint.empty()
          ? Policy(ParseModelVariant(args.model), ParseModelConfig(args.config), args.init_seed)
          : std::move(LoadCheckpoint(args.checkpoint).policy);
  if (args.segments != "parts" && args.segments != "auto") {
    throw InputError("--segments: unknown source '" + args.segments + "' (known: parts, auto)");
  }
  SceneInferenceOptions options;
  options.task = args.task;
  options.variant = ParseVariant(args.variant);
  options.seed = args.seed;
  options.segments = args.segments;
  options.camera_size_px = args.size_px;
  return InferFirstObservationTrace(policy, options, [](const std::string& warning) {
    std::fprintf(stderr, "gos infer: warning: %s\n", warning.c_str());
  });
}

int RunInfer(const InferArgs& args) {
  const EpisodeTrace episode = InferEpisodeTrace(args);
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

int RunFlops(const FlopsArgs& args) {
  const ModelVariant variant = ParseModelVariant(args.model);
  const ModelConfig config = ParseModelConfig(args.config);
  const FlopReport report = CountFlops(variant, config, config.num_views, args.segments);
  if (args.json) {
    nlohmann::ordered_json json;
    json["model"] = report.model;
    json["config"] = report.config;
    json["views"] = report.num_views;
    json["tokens_per_view"] = report.tokens_per_view;
    nlohmann::ordered_json modules = nlohmann::ordered_json::object();
    for (const ModuleFlops& module : report.modules) modules[module.module] = module.gflops;
    json["modules_gflops"] = modules;
    json["total_gflops"] = report.total_gflops;
    std::printf("%s\n", json.dump(2).c_str());
    return 0;
  }
  std::printf("%s (%s): %d views x %d tokens, %.3f GFLOPs (1 multiply-add = 2 FLOPs)\n",
              report.model.c_str(), report.config.c_str(), report.num_views, report.tokens_per_view,
              report.total_gflops);
  for (const ModuleFlops& module : report.modules) {
    std::printf("  %-40s %10.4f\n", module.module.c_str(), module.gflops);
  }
  return 0;
}

}  // namespace gos
