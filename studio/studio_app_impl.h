// StudioApp's insides, shared by studio_app.cc (the caches and the app) and studio_panels.cc
// (the panels). Internal: only those two files include it, since it brings in GL and ImGui.
#pragma once

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES
#endif
#include <GL/glcorearb.h>
#include <imgui.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "policy/trace.h"
#include "studio/counterfactual.h"
#include "studio/overlay.h"
#include "studio/studio_app.h"
#include "studio/studio_scene.h"
#include "studio/studio_script.h"

namespace gos {

// A panel's place on the display, px.
struct PanelRect {
  ImVec2 position, size;
};

struct GlTexture {
  GLuint id = 0;
  int width = 0, height = 0;
  ImTextureID imgui_id() const { return reinterpret_cast<ImTextureID>(static_cast<intptr_t>(id)); }
};

// A view drawn with an overlay, on the CPU and as a texture; or why it could not be drawn.
struct DrawnView {
  RgbImage image;
  GlTexture texture;
  std::string error;
};

// A view's back-projected depth points, through the rig camera that took it.
struct ViewPoints {
  std::optional<Camera> camera;
  std::vector<ScenePoint> points;
  std::string error;
};

// ---- Layout and labels shared by the panels (studio_app.cc)

inline constexpr ImGuiWindowFlags kPanelFlags =
    ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
    ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus |
    ImGuiWindowFlags_NoFocusOnAppearing;

inline constexpr ImU32 kSelectedColour = IM_COL32(255, 210, 40, 255);
inline const ImVec4 kSelectedButton(0.85f, 0.62f, 0.10f, 1.0f);
inline const ImVec4 kSuccessText(0.35f, 0.85f, 0.35f, 1.0f);
inline const ImVec4 kFailureText(0.95f, 0.35f, 0.30f, 1.0f);

// `count` square images with a caption line each, three to a row, filling the panel's content
// region from the cursor (the camera grid and the heatmaps).
struct SquareGrid {
  ImVec2 origin;
  float cell_width = 0, cell_height = 0;
  float side = 0;  // of each image, px
  ImVec2 Cell(int index) const {
    return ImVec2(origin.x + (index % kColumns) * cell_width,
                  origin.y + (index / kColumns) * cell_height);
  }
  static constexpr int kColumns = 3;
};
SquareGrid LayOutSquareGrid(int count);

// Begin() at a fixed place; the caller always calls ImGui::End().
void BeginPanel(const std::string& title_and_id, const PanelRect& rect,
                ImGuiWindowFlags extra_flags = 0);

ImU32 ToImColour(const std::array<uint8_t, 3>& rgb, uint8_t alpha = 255);
ImVec2 ToImVec(const Eigen::Vector2d& p, const ImVec2& origin);

// "oven/door, panda/hand x2": a part split into several regions is several segments.
std::string JoinSegmentLabels(const TraceView& view, const std::vector<int>& segments);
// Tokens alive after block k of a view (k = 0: its segments).
int TokensAfterBlock(const TraceView& view, int block);

// The step's targets on a view drawn at `origin` with `pixels_per_view_pixel`: the reference
// (a green X in a square; an expert step's own action) and with `predicted` the policy's 3D
// target projected (a cyan cross in a ring), as the frames draw them (studio/overlay.h).
void DrawTargetsOnView(ImDrawList* draw, const Trace& step, const TraceView& view,
                       const ImVec2& origin, float pixels_per_view_pixel, bool predicted = true);

// A counterfactual pass's 3D target projected on a view (a magenta diamond), when it projects.
void DrawCounterfactualTarget(ImDrawList* draw, const TraceView& view, const Eigen::Vector3d& p_W,
                              const ImVec2& origin, float pixels_per_view_pixel);

// The 3D panel's drawing area: world points seen by the orbit camera, drawn into `draw`.
struct SceneCanvas {
  ImDrawList* draw;
  ImVec2 origin, size;  // of the area on the display, px
  const OrbitCamera& orbit;

  // False when p_W is behind the orbit camera.
  bool Project(const Eigen::Vector3d& p_W, ImVec2* pixel, double* depth_m) const;
  // A world segment, when both ends project.
  void Line(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, ImU32 colour,
            float thickness = 1.0f) const;
  void Label(const ImVec2& at, ImU32 colour, const char* text) const;
};

struct StudioApp::Impl {
  StudioSelection selection;
  OrbitCamera orbit;
  char trace_path[1024] = {};
  bool first_frame = true;
  std::string load_error;

  // Caches of `cached_trace`'s views.
  const EpisodeTrace* cached_trace = nullptr;
  std::map<std::tuple<int, int, int, int, int>, DrawnView> views;  // step, view, kind, block, scale
  std::map<std::pair<int, int>, GlTexture> heatmaps;               // step, view
  std::map<std::pair<int, int>, ViewPoints> points;                // step, view
  std::map<std::tuple<int, int, int>, DrawnView> compare_views;    // step, view, block
  const EpisodeTrace* cached_compare = nullptr;
  PanelRect big_view_image;  // where the big view's image was last drawn (display px)
  // selection.counterfactual's result, run when the request changes (a pass takes ~0.1 s).
  std::optional<StudioCounterfactualResult> counterfactual_result;

  ~Impl() { ClearCaches(); }

  // ---- Caches (studio_app.cc)

  void ClearCaches();
  // Drops the caches when the trace changed (loaded in the window, or by a script line). Call
  // at the start of a frame (or before anything of the frame used them).
  void SyncWithTrace();

  const Trace& step() const { return selection.trace->steps[selection.step]; }
  // A trace is loaded and its step has the selected view (ReadTrace allows none).
  bool HasView() const {
    return selection.trace && selection.step < static_cast<int>(selection.trace->steps.size()) &&
           selection.view < static_cast<int>(step().views.size());
  }
  const TraceView& view(int index) const { return step().views[index]; }
  int BlockOf(const TraceView& view) const {
    return std::clamp(selection.block, 0, static_cast<int>(view.blocks.size()));
  }

  // The selected step's view `view_index` with the selected overlay and block, at `scale`.
  const DrawnView& Drawn(int view_index, int scale);
  const GlTexture& Heatmap(int view_index);
  // The compared trace (selection.compare): its step at the selected index (clamped), the
  // number of its views shown in the camera grid, and one of them drawn at the same block.
  const Trace* CompareStep() const;
  int CompareViewCount() const;
  const DrawnView& CompareDrawn(int view_index);
  void DrawCompareCell(int view_index, const ImVec2& cell, const SquareGrid& grid);
  const ViewPoints& Points(int view_index);

  // Runs selection.counterfactual when it differs from the last result's request (or drops
  // the result when none is asked for); returns the result, null without one.
  const StudioCounterfactualResult* Counterfactual();
  // Whether the selection's network can re-run the selected trace's passes.
  bool CanRunCounterfactuals() const {
    return selection.counterfactuals && selection.counterfactuals->trace() == selection.trace.get();
  }
  // The segment (index into the view's segments) under the mouse in a view drawn at `origin`
  // with `pixels_per_view_pixel`; -1 when none.
  int SegmentUnderMouse(const TraceView& trace_view, const ImVec2& origin,
                        float pixels_per_view_pixel) const;

  // The widgets change the selection through the script's commands, so both agree on it.
  void Apply(StudioCommandKind kind, int index, const std::string& argument = "");
  void LoadTypedPath();

  // ---- Panels (studio_panels.cc; the 3D scene: studio_scene_panel.cc)

  void DrawToolbar(const PanelRect& rect);
  void DrawScene(const PanelRect& rect);
  void DrawDepthPoints(const SceneCanvas& canvas);
  void DrawCameraFrusta(const SceneCanvas& canvas);
  void DrawTarget(const SceneCanvas& canvas);
  void DrawBigView(const PanelRect& rect);
  void DrawCameraGrid(const PanelRect& rect);
  void DrawBlockStepper(const PanelRect& rect);
  void DrawTokenTable(const PanelRect& rect);
  void DrawHeatmaps(const PanelRect& rect);
  void DrawTimeline(const PanelRect& rect);
  // The step's result against the reference, both traces' when comparing, and the plots
  // across steps (studio_review_panels.cc).
  void DrawReview(const PanelRect& rect);
  void DrawGoalParts(const PanelRect& rect);
  // The big view's hover: the segment under the mouse, its token, the members and weights.
  void DrawViewHover(const TraceView& trace_view, int block, const ImVec2& image_origin,
                     float pixels_per_view_pixel);
};

}  // namespace gos
