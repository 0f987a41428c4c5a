// gos flops: the analytic FLOP count of a model variant and config, per module (policy/flops.h).
#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli/verbs.h"
#include "policy/flops.h"
#include "policy/model_config.h"

namespace gos {
namespace {

struct FlopsArgs {
  std::string model = "gos";
  std::string config = "small";
  int segments = 20;  // per view
  bool json = false;
};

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

VerbRunner AddFlopsFlags(CLI::App* command) {
  const auto args = std::make_shared<FlopsArgs>();
  command->add_option("--model", args->model, "default, clip, vlm, sam, merge, prune or gos")
      ->capture_default_str();
  command->add_option("--config", args->config, NamedModelConfigList())->capture_default_str();
  command->add_option("--segments", args->segments, "segments per view")
      ->capture_default_str()
      ->check(CLI::Range(1, 20));
  command->add_flag("--json", args->json, "print one JSON object");
  return [args] { return RunFlops(*args); };
}

}  // namespace

Verb FlopsVerb() {
  return {"flops", "analytic FLOP count of a model variant and config, per module", AddFlopsFlags};
}

}  // namespace gos
