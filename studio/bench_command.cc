// gos bench: rendering and physics speed on this machine (scenes/scene_bench.h), optionally the
// policy's forward pass and gos record, as one JSON object on stdout.
#include <stdlib.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "base/bench_support.h"
#include "policy/flops.h"
#include "policy/network.h"
#include "scenes/scene_bench.h"
#include "studio/commands.h"

namespace gos {

namespace {

using Clock = std::chrono::steady_clock;

double MillisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace

int RunBench(const BenchArgs& args) {
  const RenderBenchResult render = BenchSceneRendering(args.observations, args.size_px);
  const PhysicsBenchResult physics = BenchScenePhysics(args.physics_steps, args.size_px);
  nlohmann::ordered_json json;
  json["render_ms_per_observation"] = Median(render.render_ms);
  json["render_ms_min"] = *std::min_element(render.render_ms.begin(), render.render_ms.end());
  json["render_ms_max"] = *std::max_element(render.render_ms.begin(), render.render_ms.end());
  json["observations"] = args.observations;
  json["cameras"] = render.cameras;
  json["camera_size_px"] = args.size_px;
  json["physics_steps_per_s"] = physics.steps_per_s;
  json["physics_real_time_factor"] = physics.real_time_factor;
  json["physics_steps"] = args.physics_steps;
  json["mean_contacts"] = physics.mean_contacts;
  json["grasped"] = physics.grasped;
  json["triangles"] = render.triangles;
  json["parts"] = render.parts;
  if (args.policy) {
    // One sample of 6 views x 20 segments, two threads (the CI machine's cores).
    const ModelConfig config = SmallConfig();
    // Medians of 40 passes each, after a warm-up pass.
    const PolicyBenchResult gos = BenchPolicyForward(ModelVariant::kGos, config, 40, 2, 20);
    const PolicyBenchResult sam = BenchPolicyForward(ModelVariant::kSam, config, 40, 2, 20);
    json["policy_config"] = config.name;
    json["policy_threads"] = gos.threads;
    json["gos_forward_ms"] = gos.median_ms;
    json["gos_forward_ms_min"] = gos.min_ms;
    json["sam_forward_ms"] = sam.median_ms;
    json["sam_forward_ms_min"] = sam.min_ms;
    json["sam_over_gos_time"] = sam.median_ms / gos.median_ms;
    const double gos_gflops = CountFlops(ModelVariant::kGos, config).total_gflops;
    const double sam_gflops = CountFlops(ModelVariant::kSam, config).total_gflops;
    json["gos_gflops"] = gos_gflops;
    json["sam_gflops"] = sam_gflops;
    json["sam_over_gos_flops"] = sam_gflops / gos_gflops;
  }
  if (args.record) {
    // `gos record` of the scripted expert's first 10 steps of open_oven (challenging, seed 0):
    // the whole command (scene, render, segments, frames, trace, video, HTML), into a
    // temporary folder removed afterwards.
    char pattern[] = "/tmp/gos_bench_record_XXXXXX";
    if (::mkdtemp(pattern) == nullptr) throw std::runtime_error("cannot create a temporary folder");
    const std::filesystem::path dir = pattern;
    RecordArgs record;
    record.expert = true;
    record.task = "open_oven";
    record.variant = "challenging";
    record.seed = 0;
    record.max_steps = 10;
    record.out = dir / "rec";
    record.quiet = true;
    const Clock::time_point start = Clock::now();
    RunRecord(record);
    json["record_10_steps_s"] = MillisecondsSince(start) / 1000.0;
    json["record_html_bytes"] = std::filesystem::file_size(record.out / "snapshot.html");
    json["record_video_bytes"] = std::filesystem::file_size(record.out / "episode.mp4");
    json["record_trace_bytes"] = std::filesystem::file_size(record.out / "trace.json");
    std::filesystem::remove_all(dir);
  }
  json["gl_renderer"] = render.gl_renderer;
  json["gl_version"] = render.gl_version;
  json["cpu"] = CpuModelName();
  json["cpu_threads"] = std::thread::hardware_concurrency();
  std::printf("%s\n", json.dump(2).c_str());
  return 0;
}

}  // namespace gos
