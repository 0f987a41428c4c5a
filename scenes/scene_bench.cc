#include "scenes/scene_bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/panda.h"
#include "engine/renderer.h"
#include "scenes/scene.h"

namespace gos {

namespace {

using Clock = std::chrono::steady_clock;

double MillisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace

RenderBenchResult BenchSceneRendering(int observations, int camera_size_px) {
  SceneOptions options;
  options.camera_size_px = camera_size_px;
  const std::unique_ptr<Scene> scene = MakePandaTableScene(0, options);
  const std::unique_ptr<Renderer> renderer = Renderer::Create(scene->render_model());
  RenderPose pose;
  std::vector<RgbdFrame> frames;
  RenderBenchResult result;
  const Eigen::VectorXd ready = PandaReadyPose();
  for (int i = -3; i < observations; ++i) {  // three warm-up frames, not counted
    Eigen::VectorXd q = ready;
    q[0] = 0.6 * std::sin(0.1 * i);
    q[3] = ready[3] + 0.3 * std::sin(0.07 * i);
    scene->panda().Reset(q, i % 2 == 0);
    scene->CalcRenderPose(&pose);
    const std::vector<Camera> cameras = scene->Cameras();
    const Clock::time_point start = Clock::now();
    renderer->Render(pose, cameras, &frames);
    if (i >= 0) result.render_ms.push_back(MillisecondsSince(start));
  }
  result.cameras = frames.size();
  result.triangles = renderer->num_triangles();
  result.parts = scene->render_model()->parts.size();
  result.gl_renderer = renderer->gl_renderer();
  result.gl_version = renderer->gl_version();
  return result;
}

PhysicsBenchResult BenchScenePhysics(int steps, int camera_size_px) {
  SceneOptions options;
  options.camera_size_px = camera_size_px;
  const std::unique_ptr<Scene> scene = MakePandaTableScene(0, options);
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
  const Clock::time_point start = Clock::now();
  for (int s = 0; s < steps; ++s) {
    scene->Step(1);
    if (s % 240 == 0) contact_samples += scene->world().Contacts().size();
  }
  const double seconds = MillisecondsSince(start) / 1000.0;
  PhysicsBenchResult result;
  result.steps = steps;
  result.steps_per_s = steps / seconds;
  result.real_time_factor = result.steps_per_s * scene->world().time_step_s();
  result.mean_contacts = contact_samples / static_cast<double>(std::max(1, steps / 240));
  result.grasped = panda.grasped().has_value();
  return result;
}

}  // namespace gos
