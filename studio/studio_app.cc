// The ImGui studio's app: the layout of its panels, the caches the panels draw from, and
// StudioApp. The panels themselves are in studio_panels.cc; both share studio_app_impl.h.
//
// Sections: layout (panel rectangles from the display size, the labels the panels share) |
// caches (views drawn by studio/overlay.h and uploaded as GL textures, heatmap textures, depth
// points; all dropped when the trace changes) | StudioApp.
#include "studio/studio_app.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "base/error.h"
#include "studio/studio_app_impl.h"
#include "studio/visual_style.h"

namespace gos {
namespace {

// ---------------------------------------------------------------------------------------------
// Layout

// Toolbar across the top; below it four columns: the 3D scene over the block stepper and the
// timeline, the big view over the token table, the camera grid over the heatmaps, the step
// review (results against the reference, plots) over the goal-part tracking. At the default
// window size (gos studio: 1600 x 900) every panel shows its contents without scrolling.
struct Layout {
  PanelRect toolbar, scene, view, cameras, blocks, timeline, tokens, heatmaps, review, goal_parts;
};

Layout MakeLayout(float width, float height) {
  const float toolbar_height = 54;
  const float body_height = std::max(0.0f, height - toolbar_height);
  const float top_height = std::round(body_height * 0.56f);
  const float bottom_height = body_height - top_height;
  const float left_width = std::round(width * 0.27f);
  const float middle_width = std::round(width * 0.26f);
  const float right_width = std::round(width * 0.22f);
  const float review_width = width - left_width - middle_width - right_width;
  const float blocks_height = std::round(bottom_height * 0.5f);
  const float top_y = toolbar_height, bottom_y = toolbar_height + top_height;
  const float middle_x = left_width, right_x = left_width + middle_width;
  const float review_x = right_x + right_width;
  Layout layout;
  layout.toolbar = {{0, 0}, {width, toolbar_height}};
  layout.scene = {{0, top_y}, {left_width, top_height}};
  layout.view = {{middle_x, top_y}, {middle_width, top_height}};
  layout.cameras = {{right_x, top_y}, {right_width, top_height}};
  layout.review = {{review_x, top_y}, {review_width, top_height}};
  layout.blocks = {{0, bottom_y}, {left_width, blocks_height}};
  layout.timeline = {{0, bottom_y + blocks_height}, {left_width, bottom_height - blocks_height}};
  layout.tokens = {{middle_x, bottom_y}, {middle_width, bottom_height}};
  layout.heatmaps = {{right_x, bottom_y}, {right_width, bottom_height}};
  layout.goal_parts = {{review_x, bottom_y}, {review_width, bottom_height}};
  return layout;
}

std::string SegmentLabel(const TraceView& view, int segment) {
  const TraceSegment& s = view.segments[segment];
  if (!s.name.empty()) return s.name;
  std::string label = "#";
  label += std::to_string(s.id);
  return label;
}

}  // namespace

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

void BeginPanel(const std::string& title_and_id, const PanelRect& rect,
                ImGuiWindowFlags extra_flags) {
  ImGui::SetNextWindowPos(rect.position, ImGuiCond_Always);
  ImGui::SetNextWindowSize(rect.size, ImGuiCond_Always);
  ImGui::Begin(title_and_id.c_str(), nullptr, kPanelFlags | extra_flags);
}

ImU32 ToImColour(const std::array<uint8_t, 3>& rgb, uint8_t alpha) {
  return IM_COL32(rgb[0], rgb[1], rgb[2], alpha);
}

ImVec2 ToImVec(const Eigen::Vector2d& p, const ImVec2& origin) {
  return ImVec2(origin.x + static_cast<float>(p.x()), origin.y + static_cast<float>(p.y()));
}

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

int TokensAfterBlock(const TraceView& view, int block) {
  return block == 0 ? static_cast<int>(view.segments.size())
                    : static_cast<int>(view.blocks[block - 1].tokens.size());
}

namespace {

// ---------------------------------------------------------------------------------------------
// Caches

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

// The heatmap of a view as a colour image (heatmap_size square): the visual style's
// normalisation and ramp (studio/visual_style.h), the same levels as the frames and the
// snapshot draw, without the image under them.
RgbImage HeatmapImage(const TraceView& view) {
  RgbImage image;
  const int size = view.heatmap_size;
  if (size <= 0 || view.heatmap.size() != static_cast<size_t>(size) * size) return image;
  const HeatmapRange range = HeatmapRangeOf(view.heatmap);
  image.width = image.height = size;
  image.rgb.resize(static_cast<size_t>(size) * size * 3);
  for (size_t i = 0; i < view.heatmap.size(); ++i) {
    const StyleColour& rgb =
        HeatLevels()[HeatLevelIndex(HeatmapLevel(view.heatmap[i], range))].colour;
    std::copy(rgb.begin(), rgb.end(), image.rgb.begin() + i * 3);
  }
  return image;
}

// Every 2nd pixel in u and v: a quarter of the points reads the same and draws faster.
constexpr int kPointStride = 2;
// Cached views beyond this are all dropped (a window session stepping through many blocks).
constexpr size_t kMaxCachedViews = 512;

}  // namespace

void StudioApp::Impl::ClearCaches() {
  for (auto& [key, drawn] : views) glDeleteTextures(1, &drawn.texture.id);
  for (auto& [key, texture] : heatmaps) glDeleteTextures(1, &texture.id);
  for (auto& [key, drawn] : compare_views) glDeleteTextures(1, &drawn.texture.id);
  views.clear();
  heatmaps.clear();
  points.clear();
  compare_views.clear();
}

void StudioApp::Impl::SyncWithTrace() {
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
  if (views.size() + compare_views.size() >= kMaxCachedViews) ClearCaches();
  if (cached_trace == selection.trace.get() && cached_compare == selection.compare.get()) return;
  ClearCaches();
  cached_trace = selection.trace.get();
  cached_compare = selection.compare.get();
  std::snprintf(trace_path, sizeof(trace_path), "%s", selection.trace_name.c_str());
}

const DrawnView& StudioApp::Impl::Drawn(int view_index, int scale) {
  const TraceView& trace_view = view(view_index);
  const int block = BlockOf(trace_view);
  const auto key = std::make_tuple(selection.step, view_index, static_cast<int>(selection.overlay),
                                   block, scale);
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

const GlTexture& StudioApp::Impl::Heatmap(int view_index) {
  const auto key = std::make_pair(selection.step, view_index);
  auto it = heatmaps.find(key);
  if (it == heatmaps.end()) {
    it = heatmaps.emplace(key, UploadTexture(HeatmapImage(view(view_index)))).first;
  }
  return it->second;
}

const Trace* StudioApp::Impl::CompareStep() const {
  if (!selection.compare || selection.compare->steps.empty()) return nullptr;
  const int steps = static_cast<int>(selection.compare->steps.size());
  return &selection.compare->steps[std::clamp(selection.step, 0, steps - 1)];
}

int StudioApp::Impl::CompareViewCount() const {
  const Trace* compare = CompareStep();
  return compare ? static_cast<int>(compare->views.size()) : 0;
}

const DrawnView& StudioApp::Impl::CompareDrawn(int view_index) {
  const TraceView& compare_view = CompareStep()->views[view_index];
  const int block = std::clamp(selection.block, 0, static_cast<int>(compare_view.blocks.size()));
  const auto key = std::make_tuple(selection.step, view_index, block);
  auto it = compare_views.find(key);
  if (it != compare_views.end()) return it->second;
  DrawnView drawn;
  try {
    drawn.image = DrawView(compare_view, selection.overlay, block, 1);
    drawn.texture = UploadTexture(drawn.image);
  } catch (const InputError& error) {
    drawn.error = error.what();
  }
  return compare_views.emplace(key, std::move(drawn)).first->second;
}

const ViewPoints& StudioApp::Impl::Points(int view_index) {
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

void StudioApp::Impl::Apply(StudioCommandKind kind, int index, const std::string& argument) {
  StudioCommand command;
  command.kind = kind;
  command.index = index;
  command.argument = argument;
  ApplyStudioCommand(command, &selection);
}

void StudioApp::Impl::LoadTypedPath() {
  try {
    SelectTrace(std::make_shared<const EpisodeTrace>(ReadTrace(trace_path)), trace_path,
                &selection);
    load_error.clear();
    SyncWithTrace();  // the rest of this frame draws the new trace
  } catch (const InputError& error) {
    load_error = error.what();
  }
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

StudioImageRect StudioApp::big_view_image_rect() const {
  const PanelRect& rect = impl_->big_view_image;
  return {static_cast<int>(rect.position.x), static_cast<int>(rect.position.y),
          static_cast<int>(rect.size.x), static_cast<int>(rect.size.y)};
}

const StudioCounterfactualResult* StudioApp::counterfactual_result() const {
  return impl_->counterfactual_result ? &*impl_->counterfactual_result : nullptr;
}

const StudioCounterfactualResult* StudioApp::Impl::Counterfactual() {
  if (!selection.counterfactual || !CanRunCounterfactuals()) {
    counterfactual_result.reset();
    return nullptr;
  }
  if (!counterfactual_result || !(counterfactual_result->request == *selection.counterfactual)) {
    counterfactual_result = selection.counterfactuals->Run(*selection.counterfactual);
  }
  return &*counterfactual_result;
}

void StudioApp::DrawFrame() {
  Impl& impl = *impl_;
  impl.SyncWithTrace();
  impl.Counterfactual();
  impl.big_view_image = {};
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
  impl.DrawReview(layout.review);
  impl.DrawGoalParts(layout.goal_parts);
}

}  // namespace gos
