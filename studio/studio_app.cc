// The ImGui studio's panels.
//
// Sections: layout (panel rectangles from the display size) | caches (views drawn by
// studio/overlay.h and uploaded as GL textures, heatmap textures, depth points; all dropped
// when the trace changes) | panels: toolbar, 3D scene, big view, camera grid, block stepper,
// token table, heatmaps, timeline | StudioApp.
#include "studio/studio_app.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/glcorearb.h>
#include <imgui.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "base/error.h"
#include "policy/backproject.h"
#include "policy/model_config.h"
#include "policy/trace.h"
#include "studio/overlay.h"
#include "studio/studio_scene.h"

namespace gos {
namespace {

// ---------------------------------------------------------------------------------------------
// Layout

constexpr ImGuiWindowFlags kPanelFlags =
    ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
    ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus |
    ImGuiWindowFlags_NoFocusOnAppearing;

const ImU32 kSelectedColour = IM_COL32(255, 210, 40, 255);
const ImVec4 kSelectedButton(0.85f, 0.62f, 0.10f, 1.0f);
const ImVec4 kSuccessText(0.35f, 0.85f, 0.35f, 1.0f);
const ImVec4 kFailureText(0.95f, 0.35f, 0.30f, 1.0f);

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

SquareGrid LayOutSquareGrid(int count) {
  SquareGrid grid;
  const int rows = std::max(1, (count + SquareGrid::kColumns - 1) / SquareGrid::kColumns);
  grid.origin = ImGui::GetCursorScreenPos();
  const ImVec2 available = ImGui::GetContentRegionAvail();
  grid.cell_width = available.x / SquareGrid::kColumns;
  grid.cell_height = available.y / rows;
  const float caption = ImGui::GetTextLineHeightWithSpacing();
  grid.side = std::max(8.0f, std::min(grid.cell_width - 6, grid.cell_height - caption - 4));
  return grid;
}

struct PanelRect {
  ImVec2 position, size;
};

// Toolbar across the top; below it three columns: the 3D scene over the block stepper and the
// timeline, the big view over the token table, the camera grid over the heatmaps.
struct Layout {
  PanelRect toolbar, scene, view, cameras, blocks, timeline, tokens, heatmaps;
};

Layout MakeLayout(float width, float height) {
  const float toolbar_height = 54;
  const float body_height = std::max(0.0f, height - toolbar_height);
  const float top_height = std::round(body_height * 0.58f);
  const float bottom_height = body_height - top_height;
  const float left_width = std::round(width * 0.34f);
  const float middle_width = std::round(width * 0.33f);
  const float right_width = width - left_width - middle_width;
  const float blocks_height = std::round(bottom_height * 0.5f);
  const float top_y = toolbar_height, bottom_y = toolbar_height + top_height;
  const float middle_x = left_width, right_x = left_width + middle_width;
  Layout layout;
  layout.toolbar = {{0, 0}, {width, toolbar_height}};
  layout.scene = {{0, top_y}, {left_width, top_height}};
  layout.view = {{middle_x, top_y}, {middle_width, top_height}};
  layout.cameras = {{right_x, top_y}, {right_width, top_height}};
  layout.blocks = {{0, bottom_y}, {left_width, blocks_height}};
  layout.timeline = {{0, bottom_y + blocks_height}, {left_width, bottom_height - blocks_height}};
  layout.tokens = {{middle_x, bottom_y}, {middle_width, bottom_height}};
  layout.heatmaps = {{right_x, bottom_y}, {right_width, bottom_height}};
  return layout;
}

// Begin() at a fixed place; the caller always calls ImGui::End().
void BeginPanel(const std::string& title_and_id, const PanelRect& rect,
                ImGuiWindowFlags extra_flags = 0) {
  ImGui::SetNextWindowPos(rect.position, ImGuiCond_Always);
  ImGui::SetNextWindowSize(rect.size, ImGuiCond_Always);
  ImGui::Begin(title_and_id.c_str(), nullptr, kPanelFlags | extra_flags);
}

ImU32 ToImColour(const std::array<uint8_t, 3>& rgb, uint8_t alpha = 255) {
  return IM_COL32(rgb[0], rgb[1], rgb[2], alpha);
}

ImVec2 ToImVec(const Eigen::Vector2d& p, const ImVec2& origin) {
  return ImVec2(origin.x + static_cast<float>(p.x()), origin.y + static_cast<float>(p.y()));
}

std::string SegmentLabel(const TraceView& view, int segment) {
  const TraceSegment& s = view.segments[segment];
  if (!s.name.empty()) return s.name;
  std::string label = "#";
  label += std::to_string(s.id);
  return label;
}

// "oven/door, panda/hand x2": a part split into several regions is several segments.
std::string JoinSegmentLabels(const TraceView& view, const std::vector<int>& segments) {
  std::vector<std::pair<std::string, int>> labels;  // in first-seen order, with counts
  for (const int segment : segments) {
    if (segment < 0 || segment >= static_cast<int>(view.segments.size())) continue;
    const std::string label = SegmentLabel(view, segment);
    auto it = std::find_if(labels.begin(), labels.end(),
                           [&](const auto& entry) { return entry.first == label; });
    if (it == labels.end()) {
      labels.emplace_back(label, 1);
    } else {
      ++it->second;
    }
  }
  std::string text;
  for (const auto& [label, count] : labels) {
    if (!text.empty()) text += ", ";
    text += label;
    if (count > 1) {
      text += " x";
      text += std::to_string(count);
    }
  }
  return text;
}

// Tokens alive after block k of a view (k = 0: its segments).
int TokensAfterBlock(const TraceView& view, int block) {
  return block == 0 ? static_cast<int>(view.segments.size())
                    : static_cast<int>(view.blocks[block - 1].tokens.size());
}

char BlockKindLetter(BlockKind kind) {
  switch (kind) {
    case BlockKind::kPlain:
      return 'A';
    case BlockKind::kMerge:
      return 'B';
    case BlockKind::kPrune:
      return 'C';
  }
  return '?';
}

// A magma-like ramp for heatmaps: t in [0, 1].
std::array<uint8_t, 3> HeatColour(double t) {
  static constexpr double kStops[5][3] = {
      {0, 0, 4}, {80, 18, 123}, {182, 54, 121}, {251, 136, 97}, {252, 253, 191}};
  t = std::clamp(t, 0.0, 1.0) * 4.0;
  const int i = std::min(3, static_cast<int>(t));
  const double f = t - i;
  std::array<uint8_t, 3> rgb;
  for (int c = 0; c < 3; ++c) {
    rgb[c] =
        static_cast<uint8_t>(std::lround(kStops[i][c] + f * (kStops[i + 1][c] - kStops[i][c])));
  }
  return rgb;
}

// ---------------------------------------------------------------------------------------------
// Caches

struct GlTexture {
  GLuint id = 0;
  int width = 0, height = 0;
  ImTextureID imgui_id() const { return reinterpret_cast<ImTextureID>(static_cast<intptr_t>(id)); }
};

// Nearest-neighbour sampling: scaled views keep their pixel edges, and no filtering differs
// between GL drivers.
GlTexture UploadTexture(const RgbImage& image) {
  GlTexture texture;
  if (image.width <= 0 || image.height <= 0) return texture;
  texture.width = image.width;
  texture.height = image.height;
  glGenTextures(1, &texture.id);
  glBindTexture(GL_TEXTURE_2D, texture.id);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, image.width, image.height, 0, GL_RGB, GL_UNSIGNED_BYTE,
               image.rgb.data());
  glBindTexture(GL_TEXTURE_2D, 0);
  return texture;
}

// A view drawn with an overlay, on the CPU and as a texture; or why it could not be drawn.
struct DrawnView {
  RgbImage image;
  GlTexture texture;
  std::string error;
};

// The heatmap of a view as a colour image (heatmap_size square), stretched from its lowest to
// its highest value: an untrained network's nearly flat map still shows where it leans.
RgbImage HeatmapImage(const TraceView& view) {
  RgbImage image;
  const int size = view.heatmap_size;
  if (size <= 0 || view.heatmap.size() != static_cast<size_t>(size) * size) return image;
  const auto [low, high] = std::minmax_element(view.heatmap.begin(), view.heatmap.end());
  const double range = *high - *low;
  image.width = image.height = size;
  image.rgb.resize(static_cast<size_t>(size) * size * 3);
  for (size_t i = 0; i < view.heatmap.size(); ++i) {
    const std::array<uint8_t, 3> rgb = HeatColour(range > 0 ? (view.heatmap[i] - *low) / range : 0);
    std::copy(rgb.begin(), rgb.end(), image.rgb.begin() + i * 3);
  }
  return image;
}

// A view's back-projected depth points, through the rig camera that took it.
struct ViewPoints {
  std::optional<Camera> camera;
  std::vector<ScenePoint> points;
  std::string error;
};

// Every 2nd pixel in u and v: a quarter of the points reads the same and draws faster.
constexpr int kPointStride = 2;
// Cached views beyond this are all dropped (a window session stepping through many blocks).
constexpr size_t kMaxCachedViews = 512;

}  // namespace

// ---------------------------------------------------------------------------------------------
// StudioApp::Impl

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

  ~Impl() { ClearCaches(); }

  void ClearCaches() {
    for (auto& [key, drawn] : views) glDeleteTextures(1, &drawn.texture.id);
    for (auto& [key, texture] : heatmaps) glDeleteTextures(1, &texture.id);
    views.clear();
    heatmaps.clear();
    points.clear();
  }

  // Drops the caches when the trace changed (loaded in the window, or by a script line). Call
  // at the start of a frame (or before anything of the frame used them).
  void SyncWithTrace() {
    // Indices stay valid whatever set them.
    if (selection.trace) {
      const int steps = static_cast<int>(selection.trace->steps.size());
      selection.step = std::clamp(selection.step, 0, std::max(0, steps - 1));
      const int views = steps > 0 ? static_cast<int>(step().views.size()) : 0;
      selection.view = std::clamp(selection.view, 0, std::max(0, views - 1));
      selection.block = std::clamp(selection.block, 0, NumBlocks(selection));
    }
    // A long window session fills the cache; it empties only here, at the start of a frame,
    // so no reference into it outlives an entry.
    if (views.size() >= kMaxCachedViews) ClearCaches();
    if (cached_trace == selection.trace.get()) return;
    ClearCaches();
    cached_trace = selection.trace.get();
    std::snprintf(trace_path, sizeof(trace_path), "%s", selection.trace_name.c_str());
  }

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

  const DrawnView& Drawn(int view_index, int scale) {
    const TraceView& trace_view = view(view_index);
    const int block = BlockOf(trace_view);
    const auto key = std::make_tuple(selection.step, view_index,
                                     static_cast<int>(selection.overlay), block, scale);
    auto it = views.find(key);
    if (it != views.end()) return it->second;
    DrawnView drawn;
    try {
      drawn.image = DrawView(trace_view, selection.overlay, block, scale);
      drawn.texture = UploadTexture(drawn.image);
    } catch (const InputError& error) {
      drawn.error = error.what();
    }
    return views.emplace(key, std::move(drawn)).first->second;
  }

  const GlTexture& Heatmap(int view_index) {
    const auto key = std::make_pair(selection.step, view_index);
    auto it = heatmaps.find(key);
    if (it == heatmaps.end()) {
      it = heatmaps.emplace(key, UploadTexture(HeatmapImage(view(view_index)))).first;
    }
    return it->second;
  }

  const ViewPoints& Points(int view_index) {
    const auto key = std::make_pair(selection.step, view_index);
    auto it = points.find(key);
    if (it != points.end()) return it->second;
    ViewPoints view_points;
    view_points.camera = RigCameraForView(view(view_index));
    if (view_points.camera) {
      try {
        view_points.points =
            BackProjectViewDepth(view(view_index), *view_points.camera, kPointStride);
      } catch (const InputError& error) {
        view_points.error = error.what();
      }
    }
    return points.emplace(key, std::move(view_points)).first->second;
  }

  // The widgets change the selection through the script's commands, so both agree on it.
  void Apply(StudioCommandKind kind, int index, const std::string& argument = "") {
    StudioCommand command;
    command.kind = kind;
    command.index = index;
    command.argument = argument;
    ApplyStudioCommand(command, &selection);
  }

  void LoadTypedPath() {
    try {
      SelectTrace(std::make_shared<const EpisodeTrace>(ReadTrace(trace_path)), trace_path,
                  &selection);
      load_error.clear();
      SyncWithTrace();  // the rest of this frame draws the new trace
    } catch (const InputError& error) {
      load_error = error.what();
    }
  }

  void DrawToolbar(const PanelRect& rect);
  void DrawScene(const PanelRect& rect);
  void DrawBigView(const PanelRect& rect);
  void DrawCameraGrid(const PanelRect& rect);
  void DrawBlockStepper(const PanelRect& rect);
  void DrawTokenTable(const PanelRect& rect);
  void DrawHeatmaps(const PanelRect& rect);
  void DrawTimeline(const PanelRect& rect);
};

// ---------------------------------------------------------------------------------------------
// Panels

void StudioApp::Impl::DrawToolbar(const PanelRect& rect) {
  // Left alone, ImGui focuses the topmost window after the first frame (its title bar would
  // light up); the toolbar, which has none, takes the focus instead.
  if (first_frame) ImGui::SetNextWindowFocus();
  first_frame = false;
  BeginPanel("GoS Studio###toolbar", rect, ImGuiWindowFlags_NoTitleBar);
  ImGui::AlignTextToFramePadding();
  ImGui::TextUnformatted("trace");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(rect.size.x * 0.35f);
  if (ImGui::InputText("##trace", trace_path, sizeof(trace_path),
                       ImGuiInputTextFlags_EnterReturnsTrue)) {
    LoadTypedPath();
  }
  ImGui::SameLine();
  if (ImGui::Button("Load")) LoadTypedPath();
  ImGui::SameLine(0, 24);
  ImGui::TextUnformatted("overlay");
  for (const OverlayKind kind :
       {OverlayKind::kGroups, OverlayKind::kHeatmap, OverlayKind::kRgb, OverlayKind::kDepth}) {
    ImGui::SameLine();
    if (ImGui::RadioButton(OverlayKindName(kind), selection.overlay == kind)) {
      selection.overlay = kind;
    }
  }
  if (!load_error.empty()) {
    ImGui::SameLine(0, 24);
    ImGui::TextColored(kFailureText, "%s", load_error.c_str());
  }
  if (selection.trace) {
    const Trace& s = step();
    const std::string model =
        s.config.empty() ? s.model : s.model + " " + s.config;  // expert: none
    ImGui::Text("%s %s seed %llu | %s, %s segments | \"%s\"", s.task.c_str(), s.variant.c_str(),
                static_cast<unsigned long long>(s.seed), model.c_str(), s.segment_source.c_str(),
                s.language.c_str());
  } else {
    ImGui::TextDisabled(
        "no trace loaded: type a trace's path (gos infer --trace, gos record) "
        "and Load");
  }
  ImGui::End();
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
  const ImVec2 canvas(std::max(1.0f, available.x), std::max(1.0f, available.y - notes_height));
  ImGui::InvisibleButton("##orbit", canvas);
  if (ImGui::IsItemActive() && ImGui::IsMouseDragging(ImGuiMouseButton_Left)) {
    orbit.yaw_deg -= io.MouseDelta.x * 0.4;
    orbit.pitch_deg = std::clamp(orbit.pitch_deg + io.MouseDelta.y * 0.4, -85.0, 85.0);
  }
  if (ImGui::IsItemHovered() && io.MouseWheel != 0) {
    orbit.distance_m = std::clamp(orbit.distance_m * std::pow(0.9, io.MouseWheel), 0.5, 10.0);
  }

  ImDrawList* draw = ImGui::GetWindowDrawList();
  const ImVec2 canvas_end(origin.x + canvas.x, origin.y + canvas.y);
  draw->PushClipRect(origin, canvas_end, true);
  draw->AddRectFilled(origin, canvas_end, IM_COL32(24, 26, 30, 255));
  const auto project = [&](const Eigen::Vector3d& p_W, ImVec2* pixel, double* depth_m) {
    Eigen::Vector2d p;
    if (!ProjectOrbit(orbit, p_W, canvas.x, canvas.y, &p, depth_m)) return false;
    *pixel = ToImVec(p, origin);
    return true;
  };
  // Text over the points stays readable on a dark box.
  const auto label = [&](const ImVec2& at, ImU32 colour, const char* text) {
    const ImVec2 size = ImGui::CalcTextSize(text);
    draw->AddRectFilled(ImVec2(at.x - 1, at.y), ImVec2(at.x + size.x + 1, at.y + size.y),
                        IM_COL32(0, 0, 0, 170));
    draw->AddText(at, colour, text);
  };
  const auto line = [&](const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, ImU32 colour,
                        float thickness = 1.0f) {
    ImVec2 a, b;
    double depth;
    if (project(a_W, &a, &depth) && project(b_W, &b, &depth)) {
      draw->AddLine(a, b, colour, thickness);
    }
  };

  // The table-top plane (z = 0.75 m, scenes/camera_rig.h) as a grid, and the workspace box.
  const ImU32 grid_colour = IM_COL32(70, 74, 82, 255);
  for (double x = -0.5; x <= 1.0 + 1e-9; x += 0.25)
    line({x, -0.75, 0.75}, {x, 0.75, 0.75}, grid_colour);
  for (double y = -0.75; y <= 0.75 + 1e-9; y += 0.25)
    line({-0.5, y, 0.75}, {1.0, y, 0.75}, grid_colour);
  line({0, 0, 0.75}, {0.2, 0, 0.75}, IM_COL32(220, 60, 60, 255), 2);  // world x
  line({0, 0, 0.75}, {0, 0.2, 0.75}, IM_COL32(60, 200, 60, 255), 2);  // world y
  line({0, 0, 0.75}, {0, 0, 0.95}, IM_COL32(70, 110, 240, 255), 2);   // world z
  // The translation workspace (policy/backproject.h): where a predicted target can lie.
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
    line(from, to, box_colour);
  }

  if (selection.trace) {
    // Depth points, far first (painter's order), coloured by the current overlay.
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
        if (!project(point.p_W, &splat.pixel, &splat.depth_m)) continue;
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
      draw->AddRectFilled(ImVec2(splat.pixel.x - radius, splat.pixel.y - radius),
                          ImVec2(splat.pixel.x + radius, splat.pixel.y + radius), splat.colour);
    }

    // The fixed cameras' frusta (0.2 m deep), the selected one highlighted.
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
        line(apex, corners[i], colour);
        line(corners[i], corners[(i + 1) % 4], colour);
      }
      ImVec2 apex_pixel;
      double depth;
      if (project(apex, &apex_pixel, &depth)) {
        label(ImVec2(apex_pixel.x + 3, apex_pixel.y - 14), colour, view(v).camera.c_str());
      }
    }

    // The predicted target: a 10 cm cross along the world axes and a ring.
    const Eigen::Vector3d target = step().action.target_W;
    const ImU32 target_colour = IM_COL32(255, 70, 70, 255);
    for (int axis = 0; axis < 3; ++axis) {
      Eigen::Vector3d offset = Eigen::Vector3d::Zero();
      offset[axis] = 0.05;
      line(target - offset, target + offset, target_colour, 2);
    }
    ImVec2 target_pixel;
    double depth;
    if (project(target, &target_pixel, &depth)) {
      draw->AddCircle(target_pixel, 7, target_colour, 16, 2);
      label(ImVec2(target_pixel.x + 9, target_pixel.y - 6), target_colour, "target");
    }
  }
  draw->PopClipRect();
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
  ImGui::TextWrapped("%s", notes);
  ImGui::PopStyleColor();
  ImGui::End();
}

void StudioApp::Impl::DrawBigView(const PanelRect& rect) {
  if (!HasView()) {
    BeginPanel("View###view", rect);
    ImGui::TextDisabled("no trace loaded");
    ImGui::End();
    return;
  }
  const TraceView& trace_view = view(selection.view);
  const int block = BlockOf(trace_view);
  const std::string title = trace_view.camera + ": " + OverlayKindName(selection.overlay) +
                            " after block " + std::to_string(block) + "/" +
                            std::to_string(trace_view.blocks.size()) + "###view";
  BeginPanel(title, rect);
  const ImVec2 available = ImGui::GetContentRegionAvail();
  const float text_height = 2 * ImGui::GetTextLineHeightWithSpacing();
  const int longest = std::max(trace_view.width, trace_view.height);
  // Whole multiples of the view's size keep its pixels square.
  const int scale = std::max(
      1, static_cast<int>(std::min(available.x, available.y - text_height)) / std::max(1, longest));
  const DrawnView& drawn = Drawn(selection.view, scale);
  if (!drawn.error.empty()) {
    ImGui::TextColored(kFailureText, "%s", drawn.error.c_str());
  } else {
    const ImVec2 size(static_cast<float>(drawn.texture.width),
                      static_cast<float>(drawn.texture.height));
    ImGui::SetCursorPosX(ImGui::GetCursorPosX() + std::max(0.0f, (available.x - size.x) / 2));
    ImGui::Image(drawn.texture.imgui_id(), size);
  }
  const SegmentGroups groups = GroupsAfterBlock(trace_view, block);
  const int pruned = static_cast<int>(std::count_if(
      groups.pruned_in_block.begin(), groups.pruned_in_block.end(), [](int b) { return b > 0; }));
  ImGui::Text("%zu segments -> %d tokens after block %d, %d segments pruned",
              trace_view.segments.size(), TokensAfterBlock(trace_view, block), block, pruned);
  if (trace_view.heatmap_size > 0) {
    ImGui::Text("predicted target at (%.1f, %.1f) px", trace_view.argmax_px[0],
                trace_view.argmax_px[1]);
  } else {
    ImGui::TextDisabled("no heatmap for this view");
  }
  ImGui::End();
}

void StudioApp::Impl::DrawCameraGrid(const PanelRect& rect) {
  BeginPanel("Cameras###cameras", rect);
  if (selection.trace) {
    const int num_views = static_cast<int>(step().views.size());
    const SquareGrid grid = LayOutSquareGrid(num_views);
    const float side = grid.side;
    ImDrawList* draw = ImGui::GetWindowDrawList();
    for (int v = 0; v < num_views; ++v) {
      const ImVec2 cell = grid.Cell(v);
      ImGui::SetCursorScreenPos(cell);
      ImGui::PushID(v);
      if (ImGui::InvisibleButton("##camera", ImVec2(side, side))) {
        Apply(StudioCommandKind::kView, 0, view(v).camera);
      }
      ImGui::PopID();
      const DrawnView& drawn = Drawn(v, 1);
      const ImVec2 end(cell.x + side, cell.y + side);
      if (drawn.texture.id != 0) {
        draw->AddImage(drawn.texture.imgui_id(), cell, end);
      } else {
        draw->AddRectFilled(cell, end, IM_COL32(60, 20, 20, 255));
      }
      if (v == selection.view) draw->AddRect(cell, end, kSelectedColour, 0, 0, 2);
      // The caption stays inside its cell when the panel is narrow.
      ImGui::SetCursorScreenPos(ImVec2(cell.x, cell.y + side + 2));
      const TraceView& trace_view = view(v);
      ImGui::PushClipRect(cell, ImVec2(cell.x + grid.cell_width - 4, cell.y + grid.cell_height),
                          true);
      ImGui::Text("%s: %d tokens", trace_view.camera.c_str(),
                  TokensAfterBlock(trace_view, BlockOf(trace_view)));
      ImGui::PopClipRect();
    }
  }
  ImGui::End();
}

void StudioApp::Impl::DrawBlockStepper(const PanelRect& rect) {
  BeginPanel("Blocks###blocks", rect);
  if (HasView()) {
    const int blocks = NumBlocks(selection);
    int block = std::clamp(selection.block, 0, blocks);
    const ImGuiIO& io = ImGui::GetIO();
    if (ImGui::Button("|<")) block = 0;
    ImGui::SameLine();
    if (ImGui::Button("<")) block -= 1;
    ImGui::SameLine();
    const float buttons_width = ImGui::CalcTextSize("> >|").x +
                                4 * ImGui::GetStyle().FramePadding.x +
                                2 * ImGui::GetStyle().ItemSpacing.x;
    ImGui::SetNextItemWidth(std::max(40.0f, ImGui::GetContentRegionAvail().x - buttons_width));
    ImGui::SliderInt("##block", &block, 0, blocks, "block %d");
    ImGui::SameLine();
    if (ImGui::Button(">")) block += 1;
    ImGui::SameLine();
    if (ImGui::Button(">|")) block = blocks;
    // Arrow keys step the blocks too (a window only; a headless frame has no keys).
    if (!io.WantTextInput) {
      if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_LeftArrow))) block -= 1;
      if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_RightArrow))) block += 1;
    }

    const TraceView& trace_view = view(selection.view);
    ImGui::Text("schedule %s",
                step().schedule.empty() ? "(none: an expert step)" : step().schedule.c_str());
    // One chip per block: its kind (A plain, B merge, C prune) and the tokens after it.
    const float right_edge = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
    for (int k = 0; k <= blocks; ++k) {
      char label[32];
      if (k == 0 || k > static_cast<int>(trace_view.blocks.size())) {
        std::snprintf(label, sizeof(label), "in %zu##%d", trace_view.segments.size(), k);
      } else {
        std::snprintf(label, sizeof(label), "%c%d %d",
                      BlockKindLetter(trace_view.blocks[k - 1].kind), k,
                      TokensAfterBlock(trace_view, k));
      }
      const float width =
          ImGui::CalcTextSize(label, nullptr, true).x + 2 * ImGui::GetStyle().FramePadding.x;
      if (k > 0) {
        ImGui::SameLine();
        if (ImGui::GetCursorScreenPos().x + width > right_edge) ImGui::NewLine();
      }
      const bool selected = k == block;
      if (selected) ImGui::PushStyleColor(ImGuiCol_Button, kSelectedButton);
      if (ImGui::Button(label)) block = k;
      if (selected) ImGui::PopStyleColor();
    }
    const int shown = BlockOf(trace_view);
    if (shown == 0) {
      ImGui::TextWrapped("before the first block: every segment is its own token (%zu)",
                         trace_view.segments.size());
    } else {
      const TraceBlock& b = trace_view.blocks[shown - 1];
      ImGui::TextWrapped("block %d (%s): %d -> %d tokens in %s, %zu merge groups, %zu pruned",
                         shown, BlockKindName(b.kind), TokensAfterBlock(trace_view, shown - 1),
                         TokensAfterBlock(trace_view, shown), trace_view.camera.c_str(),
                         b.groups.size(), b.pruned.size());
    }
    block = std::clamp(block, 0, blocks);
    if (block != selection.block) Apply(StudioCommandKind::kBlock, block);
  }
  ImGui::End();
}

void StudioApp::Impl::DrawTokenTable(const PanelRect& rect) {
  if (!HasView()) {
    BeginPanel("Tokens###tokens", rect);
    ImGui::End();
    return;
  }
  const TraceView& trace_view = view(selection.view);
  const int block = BlockOf(trace_view);
  BeginPanel("Tokens: " + trace_view.camera + " after block " + std::to_string(block) + "###tokens",
             rect);
  const SegmentGroups groups = GroupsAfterBlock(trace_view, block);
  int num_tokens = static_cast<int>(groups.token_attention.size());
  for (const int token : groups.token_of_segment) num_tokens = std::max(num_tokens, token + 1);
  std::vector<std::vector<int>> members(num_tokens);
  for (int s = 0; s < static_cast<int>(groups.token_of_segment.size()); ++s) {
    if (groups.token_of_segment[s] >= 0) members[groups.token_of_segment[s]].push_back(s);
  }

  const ImGuiTableFlags flags = ImGuiTableFlags_ScrollY | ImGuiTableFlags_RowBg |
                                ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_SizingFixedFit;
  if (ImGui::BeginTable("##tokens", 4, flags, ImVec2(0, ImGui::GetContentRegionAvail().y))) {
    ImGui::TableSetupScrollFreeze(0, 1);
    ImGui::TableSetupColumn("token", ImGuiTableColumnFlags_WidthFixed, 44);
    ImGui::TableSetupColumn("members (part names)", ImGuiTableColumnFlags_WidthStretch);
    ImGui::TableSetupColumn("goal attn", ImGuiTableColumnFlags_WidthFixed, 64);
    ImGui::TableSetupColumn("status", ImGuiTableColumnFlags_WidthFixed, 84);
    ImGui::TableHeadersRow();
    ImDrawList* draw = ImGui::GetWindowDrawList();
    const float swatch = ImGui::GetTextLineHeight();
    const auto swatch_cell = [&](ImU32 colour, const char* text) {
      const ImVec2 p = ImGui::GetCursorScreenPos();
      draw->AddRectFilled(p, ImVec2(p.x + swatch, p.y + swatch), colour);
      ImGui::SetCursorScreenPos(ImVec2(p.x + swatch + 4, p.y));
      ImGui::TextUnformatted(text);
    };
    for (int t = 0; t < num_tokens; ++t) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      swatch_cell(ToImColour(TokenColour(t)), std::to_string(t).c_str());
      ImGui::TableNextColumn();
      ImGui::TextWrapped("%s", JoinSegmentLabels(trace_view, members[t]).c_str());
      ImGui::TableNextColumn();
      if (block == 0 || t >= static_cast<int>(groups.token_attention.size())) {
        ImGui::TextDisabled("-");  // no attention before the first block
      } else {
        char text[16];
        std::snprintf(text, sizeof(text), "%.3f", groups.token_attention[t]);
        ImGui::ProgressBar(static_cast<float>(groups.token_attention[t]), ImVec2(-FLT_MIN, 0),
                           text);
      }
      ImGui::TableNextColumn();
      if (members[t].size() > 1) {
        ImGui::Text("merged (%zu)", members[t].size());
      } else {
        ImGui::TextUnformatted("kept");
      }
    }
    // What the prune blocks so far dropped, with the goal attention they were dropped at.
    for (int b = 0; b < block; ++b) {
      for (const TracePrunedToken& pruned : trace_view.blocks[b].pruned) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        swatch_cell(IM_COL32(90, 90, 90, 255), "-");
        ImGui::TableNextColumn();
        std::vector<int> segments;
        for (const int id : pruned.members) {
          for (int s = 0; s < static_cast<int>(trace_view.segments.size()); ++s) {
            if (trace_view.segments[s].id == id) segments.push_back(s);
          }
        }
        ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
        ImGui::TextWrapped("%s", JoinSegmentLabels(trace_view, segments).c_str());
        ImGui::TableNextColumn();
        ImGui::Text("%.3f", pruned.score);
        ImGui::TableNextColumn();
        ImGui::Text("pruned @%d", b + 1);
        ImGui::PopStyleColor();
      }
    }
    ImGui::EndTable();
  }
  ImGui::End();
}

void StudioApp::Impl::DrawHeatmaps(const PanelRect& rect) {
  BeginPanel("Heatmaps (the step's output, each min..max)###heatmaps", rect);
  if (selection.trace) {
    std::vector<int> with_heatmap;
    for (int v = 0; v < static_cast<int>(step().views.size()); ++v) {
      if (view(v).heatmap_size > 0) with_heatmap.push_back(v);
    }
    if (with_heatmap.empty()) {
      ImGui::TextDisabled("no heatmaps in this step (expert steps have none)");
    }
    const SquareGrid grid = LayOutSquareGrid(static_cast<int>(with_heatmap.size()));
    const float side = grid.side;
    ImDrawList* draw = ImGui::GetWindowDrawList();
    for (size_t i = 0; i < with_heatmap.size(); ++i) {
      const int v = with_heatmap[i];
      const TraceView& trace_view = view(v);
      const ImVec2 cell = grid.Cell(static_cast<int>(i));
      const ImVec2 end(cell.x + side, cell.y + side);
      draw->AddImage(Heatmap(v).imgui_id(), cell, end);
      // The predicted target (argmax, image pixels) on the heatmap's square.
      const ImVec2 target(
          cell.x + static_cast<float>(trace_view.argmax_px[0] / trace_view.width) * side,
          cell.y + static_cast<float>(trace_view.argmax_px[1] / trace_view.height) * side);
      draw->AddCircle(target, 5, IM_COL32(80, 220, 255, 255), 12, 2);
      if (v == selection.view) draw->AddRect(cell, end, kSelectedColour, 0, 0, 2);
      ImGui::SetCursorScreenPos(ImVec2(cell.x, cell.y + side + 2));
      ImGui::TextUnformatted(trace_view.camera.c_str());
      ImGui::SetCursorScreenPos(cell);
      ImGui::PushID(v);
      ImGui::InvisibleButton("##heatmap", ImVec2(side, side));
      ImGui::PopID();
      if (ImGui::IsItemHovered()) {
        const auto [low, high] =
            std::minmax_element(trace_view.heatmap.begin(), trace_view.heatmap.end());
        ImGui::SetTooltip("%s: %dx%d, p from %.3g to %.3g, argmax (%.1f, %.1f) px",
                          trace_view.camera.c_str(), trace_view.heatmap_size,
                          trace_view.heatmap_size, *low, *high, trace_view.argmax_px[0],
                          trace_view.argmax_px[1]);
      }
    }
  }
  ImGui::End();
}

void StudioApp::Impl::DrawTimeline(const PanelRect& rect) {
  BeginPanel("Timeline###timeline", rect);
  if (selection.trace) {
    const EpisodeTrace& trace = *selection.trace;
    const float right_edge = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
    for (int s = 0; s < static_cast<int>(trace.steps.size()); ++s) {
      char label[32];
      std::snprintf(label, sizeof(label), "step %d##%d", trace.steps[s].step, s);
      const float width =
          ImGui::CalcTextSize(label, nullptr, true).x + 2 * ImGui::GetStyle().FramePadding.x;
      if (s > 0) {
        ImGui::SameLine();
        if (ImGui::GetCursorScreenPos().x + width > right_edge) ImGui::NewLine();
      }
      const bool selected = s == selection.step;
      if (selected) ImGui::PushStyleColor(ImGuiCol_Button, kSelectedButton);
      if (ImGui::Button(label) && !selected) Apply(StudioCommandKind::kStep, s);
      if (selected) ImGui::PopStyleColor();
    }
    if (trace.outcome) {
      ImGui::PushStyleColor(ImGuiCol_Text, trace.outcome->success ? kSuccessText : kFailureText);
      ImGui::TextWrapped("%s: %s (%d steps)", trace.outcome->success ? "success" : "failed",
                         trace.outcome->reason.c_str(), trace.outcome->steps);
      ImGui::PopStyleColor();
    } else {
      ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
      ImGui::TextWrapped("no outcome: one inference (gos infer), not a closed-loop episode");
      ImGui::PopStyleColor();
    }
    const TraceAction& action = step().action;
    ImGui::TextWrapped(
        "step %d action: target (%.3f, %.3f, %.3f) m, euler (%.0f, %.0f, %.0f) deg, gripper %s, "
        "collisions %s",
        step().step, action.target_W.x(), action.target_W.y(), action.target_W.z(),
        action.euler_xyz_deg.x(), action.euler_xyz_deg.y(), action.euler_xyz_deg.z(),
        action.gripper_open ? "open" : "closed", action.ignore_collisions ? "ignored" : "avoided");
  }
  ImGui::End();
}

// ---------------------------------------------------------------------------------------------
// StudioApp

void ConfigureStudioImGui() {
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // the layout is fixed; nothing to restore
  io.LogFilename = nullptr;
  ImGui::StyleColorsDark();
  ImGuiStyle& style = ImGui::GetStyle();
  style.WindowRounding = 0;
  style.FrameRounding = 0;
  style.ScrollbarRounding = 0;
  style.GrabRounding = 0;
}

StudioApp::StudioApp(StudioSelection selection) : impl_(std::make_unique<Impl>()) {
  impl_->selection = std::move(selection);
}

StudioApp::~StudioApp() = default;

StudioSelection& StudioApp::selection() { return impl_->selection; }

void StudioApp::DrawFrame() {
  Impl& impl = *impl_;
  impl.SyncWithTrace();
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  const Layout layout = MakeLayout(display.x, display.y);
  impl.DrawToolbar(layout.toolbar);
  impl.DrawScene(layout.scene);
  impl.DrawBigView(layout.view);
  impl.DrawCameraGrid(layout.cameras);
  impl.DrawBlockStepper(layout.blocks);
  impl.DrawTokenTable(layout.tokens);
  impl.DrawHeatmaps(layout.heatmaps);
  impl.DrawTimeline(layout.timeline);
}

}  // namespace gos
