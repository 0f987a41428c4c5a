// gos bench: rendering and physics speed on this machine, one JSON object on stdout.
#include <stdlib.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "base/bench_support.h"
#include "engine/panda.h"
#include "engine/renderer.h"
#include "policy/flops.h"
#include "policy/network.h"
#include "scenes/scene.h"
#include "studio/commands.h"

namespace gos {

namespace {

using Clock = std::chrono::steady_clock;

double MillisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace

int RunBench(const BenchArgs& args) {
  SceneOptions options;
  options.camera_size_px = args.size_px;
  std::unique_ptr<Scene> scene = MakePandaTableScene(0, options);
  const std::unique_ptr<Renderer> renderer = Renderer::Create(scene->render_model());

  // Rendering: the arm sweeps between observations so that every frame differs; only
  // Render() (six cameras, three targets, read back to host memory) is timed.
  RenderPose pose;
  std::vector<RgbdFrame> frames;
  std::vector<double> render_ms;
  const Eigen::VectorXd ready = PandaReadyPose();
  for (int i = -3; i < args.observations; ++i) {  // three warm-up frames, not counted
    Eigen::VectorXd q = ready;
    q[0] = 0.6 * std::sin(0.1 * i);
    q[3] = ready[3] + 0.3 * std::sin(0.07 * i);
    scene->panda().Reset(q, i % 2 == 0);
    scene->CalcRenderPose(&pose);
    const std::vector<Camera> cameras = scene->Cameras();
    const Clock::time_point start = Clock::now();
    renderer->Render(pose, cameras, &frames);
    if (i >= 0) render_ms.push_back(MillisecondsSince(start));
  }

  // Physics: the closed gripper presses on the cube, which rests on the table; the other
  // objects rest on the table too, so contacts are active every step.
  scene = MakePandaTableScene(0, options);
  PandaRobot& panda = scene->panda();
  const BodyId cube = scene->world().FindBody("cube");
  const Eigen::Vector3d p_WorldCube = scene->world().GetRootPose(cube).translation();
  Eigen::Isometry3d X_WorldTcp = panda.X_WorldTcp();
  X_WorldTcp.translation() = p_WorldCube + Eigen::Vector3d(0, 0, 0.01);
  const Eigen::Isometry3d X_BaseTcp = panda.X_WorldBase().inverse() * X_WorldTcp;
  const IkResult ik = panda.arm().SolveIk(X_BaseTcp, panda.arm_positions());
  panda.SetArmTargets(ik.q);
  panda.SetGripperOpen(false);
  scene->Step(240);  // reach the cube before timing
  int64_t contact_samples = 0;
  const Clock::time_point physics_start = Clock::now();
  for (int s = 0; s < args.physics_steps; ++s) {
    scene->Step(1);
    if (s % 240 == 0) contact_samples += scene->world().Contacts().size();
  }
  const double physics_s = MillisecondsSince(physics_start) / 1000.0;
  const double steps_per_s = args.physics_steps / physics_s;
  const double samples = std::max(1, args.physics_steps / 240);

  nlohmann::ordered_json json;
  json["render_ms_per_observation"] = Median(render_ms);
  json["render_ms_min"] = *std::min_element(render_ms.begin(), render_ms.end());
  json["render_ms_max"] = *std::max_element(render_ms.begin(), render_ms.end());
  json["observations"] = args.observations;
  json["cameras"] = frames.size();
  json["camera_size_px"] = args.size_px;
  json["physics_steps_per_s"] = steps_per_s;
  json["physics_real_time_factor"] = steps_per_s * scene->world().time_step_s();
  json["physics_steps"] = args.physics_steps;
  json["mean_contacts"] = contact_samples / samples;
  json["grasped"] = panda.grasped().has_value();
  json["triangles"] = renderer->num_triangles();
  json["parts"] = scene->render_model()->parts.size();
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
  json["gl_renderer"] = renderer->gl_renderer();
  json["gl_version"] = renderer->gl_version();
  json["cpu"] = CpuModelName();
  json["cpu_threads"] = std::thread::hardware_concurrency();
  std::printf("%s\n", json.dump(2).c_str());
  return 0;
}

}  // namespace gos
