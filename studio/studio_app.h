// The ImGui studio's UI: one function of the selection (studio/studio_script.h), redrawn every
// frame, the same in a GLFW window and in the headless EGL framebuffer (studio_session.h
// drives both). Panels, laid out at fixed places from the display size (no imgui.ini): a
// toolbar, the 3D scene, the selected view big, the camera grid, the block stepper, the token
// table, the heatmaps and the timeline of steps.
//
// No ImGui or GL type appears here: the caller owns the ImGui context, its OpenGL3 backend and
// the GL context; the app owns only the GL textures of the views it shows.
#pragma once

#include <memory>

#include "studio/counterfactual.h"
#include "studio/studio_script.h"

namespace gos {

// The ImGui settings the studio draws with (and its goldens were made with): the dark style,
// square corners, no imgui.ini, no log file. Call once after ImGui::CreateContext().
void ConfigureStudioImGui();

// A rectangle of the display, whole pixels (x right, y down from the top-left corner).
struct StudioImageRect {
  int x = 0, y = 0, width = 0, height = 0;
};

class StudioApp {
 public:
  explicit StudioApp(StudioSelection selection = {});
  // Deletes the app's GL textures: the GL context must still be current.
  ~StudioApp();
  StudioApp(const StudioApp&) = delete;
  StudioApp& operator=(const StudioApp&) = delete;

  StudioSelection& selection();

  // Builds the frame's windows for ImGui::GetIO().DisplaySize; call between ImGui::NewFrame()
  // and ImGui::Render(), with the GL context current (views are uploaded as textures). Mouse
  // and keys (when the frame has any) change the selection and the 3D panel's orbit; a
  // headless frame has none, so it is a pure function of the selection.
  void DrawFrame();

  // Where the last frame drew the big view's image (the overlay at a whole scale, pixel for
  // pixel DrawView's); all zero before a frame or without a trace.
  StudioImageRect big_view_image_rect() const;

  // The counterfactual the selection asks for (selection().counterfactual), run by the last
  // frame with the selection's network; null when none is asked for or there is no network.
  const StudioCounterfactualResult* counterfactual_result() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gos
