// gos render: one observation of a scene, six cameras, in the format of DESIGN.md; with --task, a
// task scene's first observation (what a demo's obs_0000 holds).
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/robot_flags.h"
#include "cli/verbs.h"
#include "engine/renderer.h"
#include "scenes/observation_io.h"
#include "scenes/scene.h"
#include "scenes/task_scene.h"

namespace gos {
namespace {

struct RenderArgs {
  std::string scene = "panda_table";
  std::string task;                   // set: render this task's scene instead of `scene`
  std::string variant = "canonical";  // with `task`
  uint64_t seed = 0;
  std::filesystem::path out;
  int size_px = 192;
  std::filesystem::path robot_urdf;
  std::filesystem::path robot_root;
};

SceneOptions SceneOptionsOf(const RenderArgs& args) {
  SceneOptions options;
  options.camera_size_px = args.size_px;
  options.robot_urdf = args.robot_urdf;
  options.robot_root = args.robot_root;
  return options;
}

// Renders the scene's cameras and writes them into args.out; returns how many.
size_t RenderObservation(const Scene& scene, const std::filesystem::path& out) {
  const std::unique_ptr<Renderer> renderer = Renderer::Create(scene.render_model());
  RenderPose pose;
  scene.CalcRenderPose(&pose);
  const std::vector<Camera> cameras = scene.Cameras();
  std::vector<RgbdFrame> frames;
  renderer->Render(pose, cameras, &frames);
  WriteObservation(out, cameras, frames, *scene.render_model());
  return cameras.size();
}

int RunRender(const RenderArgs& args) {
  const std::unique_ptr<Scene> scene = MakeScene(args.scene, args.seed, SceneOptionsOf(args));
  const size_t cameras = RenderObservation(*scene, args.out);
  std::printf("gos render: %s seed %llu, %zu cameras at %dx%d px -> %s\n", args.scene.c_str(),
              static_cast<unsigned long long>(args.seed), cameras, args.size_px, args.size_px,
              args.out.c_str());
  return 0;
}

int RunRenderTask(const RenderArgs& args) {
  const TaskScene task_scene =
      MakeTaskScene(args.task, ParseVariant(args.variant), args.seed, SceneOptionsOf(args));
  const size_t cameras = RenderObservation(*task_scene.scene, args.out);
  std::printf("gos render: %s %s seed %llu (\"%s\"), %zu cameras at %dx%d px -> %s\n",
              args.task.c_str(), args.variant.c_str(), static_cast<unsigned long long>(args.seed),
              task_scene.episode.language_goal.c_str(), cameras, args.size_px, args.size_px,
              args.out.c_str());
  return 0;
}

VerbRunner AddRenderFlags(CLI::App* command) {
  const auto args = std::make_shared<RenderArgs>();
  CLI::Option* scene = command->add_option("--scene", args->scene, "scene name")
                           ->capture_default_str()
                           ->check(CLI::IsMember({"panda_table"}));
  CLI::Option* task =
      command->add_option("--task", args->task, "render a task's scene instead of --scene");
  scene->excludes(task);
  command
      ->add_option("--variant", args->variant,
                   "canonical, challenging or challenging_train (with --task)")
      ->capture_default_str()
      ->needs(task);
  command->add_option("--seed", args->seed, "randomisation seed")->capture_default_str();
  command->add_option("--out", args->out, "output folder")->required();
  command->add_option("--size", args->size_px, "image width and height, px")
      ->capture_default_str()
      ->check(CLI::Range(8, 4096));
  AddRobotModelFlags(command, &args->robot_urdf, &args->robot_root);
  return [args] { return args->task.empty() ? RunRender(*args) : RunRenderTask(*args); };
}

}  // namespace

Verb RenderVerb() {
  return {"render", "render a scene's six cameras (RGB, depth, part ids)", AddRenderFlags};
}

}  // namespace gos
