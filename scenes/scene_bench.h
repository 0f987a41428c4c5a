// What `gos bench` times on the panda_table scene (seed 0): rendering an observation and
// stepping the physics with contacts active. The callers add the machine (base/bench_support.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace gos {

struct RenderBenchResult {
  std::vector<double> render_ms;  // per observation, warm-up frames excluded
  size_t cameras = 0;             // per observation
  size_t triangles = 0;           // uploaded to the renderer (the whole model)
  size_t parts = 0;               // of the scene's render model
  std::string gl_renderer, gl_version;
};

// Renders `observations` observations (after three warm-up ones) at camera_size_px, the arm
// sweeping between them so that every frame differs; only Renderer::Render (six cameras, three
// targets, read back to host memory) is timed.
RenderBenchResult BenchSceneRendering(int observations, int camera_size_px);

struct PhysicsBenchResult {
  int steps = 0;
  double steps_per_s = 0;
  double real_time_factor = 0;  // simulated seconds per wall second
  double mean_contacts = 0;     // sampled once per simulated second
  bool grasped = false;         // the gripper holds the cube at the end
};

// Times `steps` physics steps (240 Hz) with the closed gripper pressing on the cube, which
// rests on the table with the other objects, so that contacts are active every step.
PhysicsBenchResult BenchScenePhysics(int steps, int camera_size_px);

}  // namespace gos
