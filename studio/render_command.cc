// gos render: one observation of a scene, six cameras, in the format of DESIGN.md.
#include <cstdio>

#include "engine/renderer.h"
#include "scenes/observation_io.h"
#include "scenes/scene.h"
#include "studio/commands.h"

namespace gos {

int RunRender(const RenderArgs& args) {
  SceneOptions options;
  options.camera_size_px = args.size_px;
  options.robot_urdf = args.robot_urdf;
  options.robot_root = args.robot_root;
  const std::unique_ptr<Scene> scene = MakeScene(args.scene, args.seed, options);
  const std::unique_ptr<Renderer> renderer = Renderer::Create(scene->render_model());
  RenderPose pose;
  scene->CalcRenderPose(&pose);
  const std::vector<Camera> cameras = scene->Cameras();
  std::vector<RgbdFrame> frames;
  renderer->Render(pose, cameras, &frames);
  WriteObservation(args.out, cameras, frames, *scene->render_model());
  std::printf("gos render: %s seed %llu, %zu cameras at %dx%d px -> %s\n", args.scene.c_str(),
              static_cast<unsigned long long>(args.seed), cameras.size(), args.size_px,
              args.size_px, args.out.c_str());
  return 0;
}

}  // namespace gos
