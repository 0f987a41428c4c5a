// gos bench: rendering and physics speed on this machine (scenes/scene_bench.h), optionally the
// policy's forward pass and gos record, as one JSON object on stdout.
#include <stdlib.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "base/bench_support.h"
#include "base/error.h"
#include "cli/output_paths.h"
#include "cli/verbs.h"
#include "policy/flops.h"
#include "policy/network.h"
#include "scenes/scene_bench.h"
#include "studio/episode_recorder.h"

namespace gos {
namespace {

using Clock = std::chrono::steady_clock;
using Json = nlohmann::ordered_json;

struct BenchArgs {
  int observations = 60;     // rendered observations; the median is reported
  int physics_steps = 4800;  // 20 s of simulated time at 240 Hz
  int size_px = 192;
  bool policy = false;  // also time the gos and sam forward passes (small config)
  bool record = false;  // also time `gos record` of a 10-step episode (expert, open_grill)
};

double MillisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// One sample of 6 views x 20 segments, two threads (the CI machine's cores).
void BenchPolicy(Json* json) {
  const ModelConfig config = SmallConfig();
  // Medians of 40 passes each, after a warm-up pass.
  const PolicyBenchResult gos = BenchPolicyForward(ModelVariant::kGos, config, 40, 2, 20);
  const PolicyBenchResult sam = BenchPolicyForward(ModelVariant::kSam, config, 40, 2, 20);
  (*json)["policy_config"] = config.name;
  (*json)["policy_threads"] = gos.threads;
  (*json)["gos_forward_ms"] = gos.median_ms;
  (*json)["gos_forward_ms_min"] = gos.min_ms;
  (*json)["sam_forward_ms"] = sam.median_ms;
  (*json)["sam_forward_ms_min"] = sam.min_ms;
  (*json)["sam_over_gos_time"] = sam.median_ms / gos.median_ms;
  const double gos_gflops = CountFlops(ModelVariant::kGos, config).total_gflops;
  const double sam_gflops = CountFlops(ModelVariant::kSam, config).total_gflops;
  (*json)["gos_gflops"] = gos_gflops;
  (*json)["sam_gflops"] = sam_gflops;
  (*json)["sam_over_gos_flops"] = sam_gflops / gos_gflops;
}

// `gos record` of the scripted expert's 10 steps of open_grill (canonical, seed 0; its plan has
// 10 keyframes, where open_oven's expert is done after 3-5): the
// whole recording (scene, render, segments, frames, trace, the video with its motion frames at
// 10 per simulated second, HTML), into a temporary folder removed afterwards.
void BenchRecord(Json* json) {
  char pattern[] = "/tmp/gos_bench_record_XXXXXX";
  if (::mkdtemp(pattern) == nullptr) throw std::runtime_error("cannot create a temporary folder");
  const std::filesystem::path dir = pattern;
  EpisodeRecordingOptions record;
  record.task = "open_grill";
  record.variant = Variant::kCanonical;
  record.seed = 0;
  record.max_steps = 10;
  record.out = dir / "rec";
  const Clock::time_point start = Clock::now();
  PrepareOutputFolder(record.out, "frames");
  const EpisodeRecording recording = RecordEpisode(/*policy=*/nullptr, record);
  if (recording.frames == 0) {
    throw InputError("gos record: the episode ended before its first step (" +
                     recording.result.reason + ")");
  }
  (*json)["record_10_steps_s"] = MillisecondsSince(start) / 1000.0;
  (*json)["record_steps"] = recording.frames;
  (*json)["record_motion_frames"] = recording.motion_frames;
  (*json)["record_video_frames"] = recording.video_frames;
  (*json)["record_html_bytes"] = std::filesystem::file_size(record.out / "snapshot.html");
  (*json)["record_video_bytes"] = std::filesystem::file_size(record.out / "episode.mp4");
  (*json)["record_trace_bytes"] = std::filesystem::file_size(record.out / "trace.json");
  std::filesystem::remove_all(dir);
}

int RunBench(const BenchArgs& args) {
  const RenderBenchResult render = BenchSceneRendering(args.observations, args.size_px);
  const PhysicsBenchResult physics = BenchScenePhysics(args.physics_steps, args.size_px);
  Json json;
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
  if (args.policy) BenchPolicy(&json);
  if (args.record) BenchRecord(&json);
  json["gl_renderer"] = render.gl_renderer;
  json["gl_version"] = render.gl_version;
  json["cpu"] = CpuModelName();
  json["cpu_threads"] = std::thread::hardware_concurrency();
  // How LibTorch's and OpenBLAS's idle workers wait (main.cc sets both when unset).
  for (const char* name : {"OMP_WAIT_POLICY", "OPENBLAS_THREAD_TIMEOUT"}) {
    const char* value = std::getenv(name);
    json["environment"][name] = value ? value : "";
  }
  std::printf("%s\n", json.dump(2).c_str());
  return 0;
}

VerbRunner AddBenchFlags(CLI::App* command) {
  const auto args = std::make_shared<BenchArgs>();
  command
      ->add_option("--observations", args->observations, "observations rendered (median reported)")
      ->capture_default_str()
      ->check(CLI::Range(30, 100000));
  command->add_option("--physics-steps", args->physics_steps, "physics steps timed")
      ->capture_default_str()
      ->check(CLI::Range(240, 10000000));
  command->add_option("--size", args->size_px, "camera size, px")
      ->capture_default_str()
      ->check(CLI::Range(8, 4096));

  command->add_flag("--policy", args->policy,
                    "also time the gos and sam forward passes (small config, 6 views x 20 "
                    "segments, 2 threads) and count their FLOPs");
  command->add_flag("--record", args->record,
                    "also time gos record of a 10-step episode (scripted expert, "
                    "open_grill canonical seed 0: frames, video with motion frames, trace, HTML)");
  return [args] { return RunBench(*args); };
}

}  // namespace

Verb BenchVerb() {
  return {"bench", "measure rendering and physics speed; prints one JSON object", AddBenchFlags};
}

}  // namespace gos
