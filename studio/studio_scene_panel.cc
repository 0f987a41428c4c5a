// The ImGui studio's 3D panel (StudioApp::Impl::DrawScene): the table grid, the workspace box,
// the views' depth points coloured by the current overlay, the rig cameras' frusta and the
// predicted target, seen by the orbit camera of studio/studio_scene.h. Drawn in that order
// (painter's order: later things over earlier ones).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "policy/backproject.h"
#include "studio/studio_app_impl.h"
#include "studio/visual_style.h"

namespace gos {

bool SceneCanvas::Project(const Eigen::Vector3d& p_W, ImVec2* pixel, double* depth_m) const {
  Eigen::Vector2d p;
  if (!ProjectOrbit(orbit, p_W, size.x, size.y, &p, depth_m)) return false;
  *pixel = ToImVec(p, origin);
  return true;
}

void SceneCanvas::Line(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, ImU32 colour,
                       float thickness) const {
  ImVec2 a, b;
  double depth;
  if (Project(a_W, &a, &depth) && Project(b_W, &b, &depth)) {
    draw->AddLine(a, b, colour, thickness);
  }
}

// Text over the points stays readable on a dark box.
void SceneCanvas::Label(const ImVec2& at, ImU32 colour, const char* text) const {
  const ImVec2 text_size = ImGui::CalcTextSize(text);
  draw->AddRectFilled(ImVec2(at.x - 1, at.y), ImVec2(at.x + text_size.x + 1, at.y + text_size.y),
                      IM_COL32(0, 0, 0, 170));
  draw->AddText(at, colour, text);
}

namespace {

// The table-top plane (z = 0.75 m, scenes/camera_rig.h) as a grid, the world axes, and the
// translation workspace (policy/backproject.h): where a predicted target can lie.
void DrawTableAndWorkspace(const SceneCanvas& canvas) {
  const ImU32 grid_colour = IM_COL32(70, 74, 82, 255);
  for (double x = -0.5; x <= 1.0 + 1e-9; x += 0.25)
    canvas.Line({x, -0.75, 0.75}, {x, 0.75, 0.75}, grid_colour);
  for (double y = -0.75; y <= 0.75 + 1e-9; y += 0.25)
    canvas.Line({-0.5, y, 0.75}, {1.0, y, 0.75}, grid_colour);
  canvas.Line({0, 0, 0.75}, {0.2, 0, 0.75}, IM_COL32(220, 60, 60, 255), 2);  // world x
  canvas.Line({0, 0, 0.75}, {0, 0.2, 0.75}, IM_COL32(60, 200, 60, 255), 2);  // world y
  canvas.Line({0, 0, 0.75}, {0, 0, 0.95}, IM_COL32(70, 110, 240, 255), 2);   // world z
  const WorkspaceBox box;
  const ImU32 box_colour = IM_COL32(150, 150, 110, 255);
  for (int edge = 0; edge < 12; ++edge) {
    // Edges run along axis edge / 4; the other two axes take the corners' min/max.
    const int axis = edge / 4, a = (axis + 1) % 3, b = (axis + 2) % 3;
    Eigen::Vector3d from = box.min_W, to = box.min_W;
    to[axis] = box.max_W[axis];
    for (Eigen::Vector3d* end : {&from, &to}) {
      (*end)[a] = (edge & 1) ? box.max_W[a] : box.min_W[a];
      (*end)[b] = (edge & 2) ? box.max_W[b] : box.min_W[b];
    }
    canvas.Line(from, to, box_colour);
  }
}

}  // namespace

// Depth points, far first (painter's order), coloured by the current overlay.
void StudioApp::Impl::DrawDepthPoints(const SceneCanvas& canvas) {
  struct Splat {
    double depth_m;
    ImVec2 pixel;
    ImU32 colour;
  };
  std::vector<Splat> splats;
  for (int v = 0; v < static_cast<int>(step().views.size()); ++v) {
    const ViewPoints& view_points = Points(v);
    const DrawnView& drawn = Drawn(v, 1);
    if (drawn.image.width != view(v).width || drawn.image.height != view(v).height) continue;
    for (const ScenePoint& point : view_points.points) {
      Splat splat;
      if (!canvas.Project(point.p_W, &splat.pixel, &splat.depth_m)) continue;
      const uint8_t* rgb =
          &drawn.image.rgb[(static_cast<size_t>(point.v) * drawn.image.width + point.u) * 3];
      splat.colour = IM_COL32(rgb[0], rgb[1], rgb[2], 255);
      splats.push_back(splat);
    }
  }
  std::stable_sort(splats.begin(), splats.end(),
                   [](const Splat& a, const Splat& b) { return a.depth_m > b.depth_m; });
  for (const Splat& splat : splats) {
    const float radius = static_cast<float>(std::clamp(6.0 / splat.depth_m, 1.0, 3.0));
    canvas.draw->AddRectFilled(ImVec2(splat.pixel.x - radius, splat.pixel.y - radius),
                               ImVec2(splat.pixel.x + radius, splat.pixel.y + radius),
                               splat.colour);
  }
}

// The fixed cameras' frusta (0.2 m deep), the selected one highlighted.
void StudioApp::Impl::DrawCameraFrusta(const SceneCanvas& canvas) {
  for (int v = 0; v < static_cast<int>(step().views.size()); ++v) {
    const ViewPoints& view_points = Points(v);
    if (!view_points.camera) continue;
    const Camera& camera = *view_points.camera;
    const ImU32 colour = v == selection.view ? kSelectedColour : IM_COL32(120, 180, 255, 255);
    const Eigen::Vector3d apex = camera.X_WorldCamera.translation();
    const double w = camera.width, h = camera.height, d = 0.2;
    const Eigen::Vector3d corners[4] = {
        BackProjectPixel(camera, 0, 0, d), BackProjectPixel(camera, w, 0, d),
        BackProjectPixel(camera, w, h, d), BackProjectPixel(camera, 0, h, d)};
    for (int i = 0; i < 4; ++i) {
      canvas.Line(apex, corners[i], colour);
      canvas.Line(corners[i], corners[(i + 1) % 4], colour);
    }
    ImVec2 apex_pixel;
    double depth;
    if (canvas.Project(apex, &apex_pixel, &depth)) {
      canvas.Label(ImVec2(apex_pixel.x + 3, apex_pixel.y - 14), colour, view(v).camera.c_str());
    }
  }
}

// The predicted target (cyan: a 10 cm cross along the world axes and a ring) and the expert's
// reference (green: a cross and a square), joined by a line labelled with the error; an
// expert step's own action is drawn as the reference.
void StudioApp::Impl::DrawTarget(const SceneCanvas& canvas) {
  const Trace& s = step();
  const bool expert = s.model == kExpertTraceModel;
  const auto cross = [&](const Eigen::Vector3d& p_W, ImU32 colour) {
    for (int axis = 0; axis < 3; ++axis) {
      Eigen::Vector3d offset = Eigen::Vector3d::Zero();
      offset[axis] = 0.05;
      canvas.Line(p_W - offset, p_W + offset, colour, 2);
    }
  };
  ImVec2 pixel;
  double depth;
  const ImU32 predicted_colour = ToImColour(kPredictedColour);
  const ImU32 reference_colour = ToImColour(kReferenceColour);
  if (!expert) {
    cross(s.action.target_W, predicted_colour);
    if (canvas.Project(s.action.target_W, &pixel, &depth)) {
      canvas.draw->AddCircle(pixel, 7, predicted_colour, 16, 2);
      canvas.Label(ImVec2(pixel.x + 9, pixel.y - 6), predicted_colour, "predicted");
    }
  }
  const std::optional<TraceAction> reference =
      expert ? std::optional<TraceAction>(s.action)
             : (s.result ? s.result->reference : std::nullopt);
  if (!reference) return;
  cross(reference->target_W, reference_colour);
  if (canvas.Project(reference->target_W, &pixel, &depth)) {
    canvas.draw->AddRect(ImVec2(pixel.x - 7, pixel.y - 7), ImVec2(pixel.x + 7, pixel.y + 7),
                         reference_colour, 0, 0, 2);
    canvas.Label(ImVec2(pixel.x + 9, pixel.y + 4), reference_colour,
                 expert ? "expert action" : "reference");
  }
  if (!expert) {
    canvas.Line(s.action.target_W, reference->target_W, IM_COL32(250, 190, 40, 255), 1.5f);
    const Eigen::Vector3d middle = 0.5 * (s.action.target_W + reference->target_W);
    if (canvas.Project(middle, &pixel, &depth)) {
      char text[32];
      std::snprintf(text, sizeof(text), "%.0f mm",
                    (s.action.target_W - reference->target_W).norm() * 1000);
      canvas.Label(ImVec2(pixel.x + 4, pixel.y), IM_COL32(250, 190, 40, 255), text);
    }
  }
}

void StudioApp::Impl::DrawScene(const PanelRect& rect) {
  BeginPanel("3D scene (orbit)###scene", rect);
  const ImGuiIO& io = ImGui::GetIO();
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const ImVec2 available = ImGui::GetContentRegionAvail();
  const char* notes =
      "points: the trace's depth images back-projected through the rig's cameras (a trace has "
      "no physics scene; the wrist's pose is not traced). Drag to orbit, wheel to zoom.";
  const float notes_height =
      ImGui::CalcTextSize(notes, nullptr, false, available.x).y + ImGui::GetStyle().ItemSpacing.y;
  const ImVec2 size(std::max(1.0f, available.x), std::max(1.0f, available.y - notes_height));
  ImGui::InvisibleButton("##orbit", size);
  if (ImGui::IsItemActive() && ImGui::IsMouseDragging(ImGuiMouseButton_Left)) {
    orbit.yaw_deg -= io.MouseDelta.x * 0.4;
    orbit.pitch_deg = std::clamp(orbit.pitch_deg + io.MouseDelta.y * 0.4, -85.0, 85.0);
  }
  if (ImGui::IsItemHovered() && io.MouseWheel != 0) {
    orbit.distance_m = std::clamp(orbit.distance_m * std::pow(0.9, io.MouseWheel), 0.5, 10.0);
  }

  const SceneCanvas canvas{ImGui::GetWindowDrawList(), origin, size, orbit};
  const ImVec2 canvas_end(origin.x + size.x, origin.y + size.y);
  canvas.draw->PushClipRect(origin, canvas_end, true);
  canvas.draw->AddRectFilled(origin, canvas_end, IM_COL32(24, 26, 30, 255));
  DrawTableAndWorkspace(canvas);
  if (selection.trace) {
    DrawDepthPoints(canvas);
    DrawCameraFrusta(canvas);
    DrawTarget(canvas);
  }
  canvas.draw->PopClipRect();
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
  ImGui::TextWrapped("%s", notes);
  ImGui::PopStyleColor();
  ImGui::End();
}

}  // namespace gos
