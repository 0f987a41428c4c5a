// The GL renderer: draws a RenderModel at a RenderPose from a list of Cameras into RgbdFrames
// (colour, linear z-depth, part ids) in one pass per camera. All cameras of a call share one
// atlas framebuffer and one readback per image kind. GL types stay in renderer.cc.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/egl_context.h"
#include "engine/render_model.h"

namespace gos {

class Renderer {
 public:
  // Uploads the model's geometry and textures once. Uses `context` when given, else creates
  // its own headless EGL context. Throws RenderSystemError when GL/EGL is unusable (including
  // a shader that does not compile, naming the shader and the first log line).
  static std::unique_ptr<Renderer> Create(std::shared_ptr<const RenderModel> model,
                                          std::shared_ptr<EglContext> context = nullptr);

  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders `cameras` at `pose` (pose.X_WorldPart.size() == model parts) into `frames`, which
  // is resized to cameras.size() and each frame to its camera's size (no allocation when the
  // sizes are unchanged since the last call). Background: rgb (38, 38, 38), depth 0, id 0.
  // Pixel (u, v) covers [u, u+1) x [v, v+1), row 0 at the top. Same inputs give identical
  // bytes. Makes the renderer's context current on the calling thread.
  void Render(const RenderPose& pose, const std::vector<Camera>& cameras,
              std::vector<RgbdFrame>* frames);

  const RenderModel& model() const;
  const std::string& gl_renderer() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, ...)"
  const std::string& gl_version() const;   // GL_VERSION
  size_t num_triangles() const;            // triangles uploaded (the whole model)

  // The background colour of every frame, 8-bit RGB.
  static constexpr uint8_t kBackgroundGray = 38;

 private:
  struct Impl;
  explicit Renderer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace gos
