// Running the ImGui studio (studio/studio_app.h): in a GLFW window until it is closed, or
// headless on an EGL framebuffer through a script, each `capture` written as a PNG. Both own
// the ImGui context, its backends and the GL context for the run; no GL or ImGui type appears
// here.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "studio/studio_app.h"
#include "studio/studio_script.h"

namespace gos {

struct HeadlessStudioRun {
  int captures = 0;         // PNGs written
  std::string gl_renderer;  // GL_RENDERER of the context that drew them
  // Per capture, where the big view's image lies in it (StudioApp::big_view_image_rect).
  std::vector<StudioImageRect> big_view_rects;
  // Per capture, the counterfactual it shows (StudioApp::counterfactual_result), if any.
  std::vector<std::optional<StudioCounterfactualResult>> counterfactuals;
};

// Told after each capture's PNG is written: its script line, the file and the counterfactual
// it shows (null when none).
using StudioCaptureCallback =
    std::function<void(const StudioCommand& capture, const std::filesystem::path& png,
                       const StudioCounterfactualResult* counterfactual)>;

// Runs `script` (checked by CheckStudioScript) from `initial` on a width x height framebuffer:
// `out` is created, and each `capture NAME` writes out/NAME.png (8-bit RGB). Throws
// RenderSystemError when EGL or OpenGL 3.3 core is missing.
HeadlessStudioRun RunStudioHeadless(const StudioScript& script, const StudioSelection& initial,
                                    int width, int height, const std::filesystem::path& out,
                                    const StudioCaptureCallback& on_capture = {});

// Opens a width x height window showing `initial` and returns when it is closed. Throws
// RenderSystemError when there is no display or no OpenGL 3.3 core window (the message points
// to --headless).
void RunStudioWindow(const StudioSelection& initial, int width, int height);

}  // namespace gos
