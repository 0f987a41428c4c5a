// The debug frame (studio/overlay.h ComposeDebugFrame, ComposeMotionFrame): the grid of views,
// the legends and the caption. The views themselves are drawn by studio/overlay.cc.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "base/error.h"
#include "studio/frame_text.h"
#include "studio/overlay.h"
#include "studio/trace_review.h"
#include "studio/visual_style.h"

namespace gos {
namespace {
using Colour = std::array<uint8_t, 3>;
}  // namespace

// ---------------------------------------------------------------------------------------------
// The debug frame
//
// Layout (pixels; P = the panel side: the largest view side times the integer scale that
// brings it nearest 192 from below; 192 for 96 px views at scale 2 and 192 px views at 1):
//
//   caption (52 high, three lines as wide as the frame): step N   task   "language goal";
//     the status (green / red); the step's result (StepResultLine, amber when it fails)
//   then, from y = 60, two cells per row (12 apart), rows 8 apart, margins 8:
//     title row (14):  camera: T tokens of S segments, block k/n L kind | goal attention; ...
//     panels (P high): groups overlay + both targets (P x P) | heatmap + reference (P x P) |
//                      legend (232 x P); 4 px between the two overlays, 8 before the legend; a
//                      view without a heatmap shows its depth (an expert step: its image).
//   legend rows (11 high): swatch 9x8, "token names" (alive) or "[bN] names" (pruned in block
//   N, grey and hatched), a 38 px bar (relative to the view's largest value), the value.
// Six 96 px views give a 1284 x 702 frame.
namespace {

constexpr int kTargetPanelPx = 192;  // views are scaled up (integer) to about this
constexpr int kMarginPx = 8;
constexpr int kCaptionHeightPx = 52;  // three lines: the step, the status, the result
constexpr int kTitleHeightPx = 14;
constexpr int kPanelGapPx = 4;   // between a view's groups and heatmap panels
constexpr int kLegendGapPx = 8;  // before the legend
constexpr int kLegendWidthPx = 232;
constexpr int kCellGapXPx = 12, kCellGapYPx = 8;  // between views' cells
constexpr int kCellsPerRow = 2;
constexpr int kLegendRowPx = 11;
constexpr int kBarWidthPx = 38;

constexpr Colour kBackground = {18, 18, 18};
constexpr Colour kCaptionBackground = {44, 44, 44};
constexpr Colour kText = {225, 225, 225};
constexpr Colour kDimText = {150, 150, 150};
constexpr Colour kPrunedText = {135, 135, 135};
constexpr Colour kBarBackground = {60, 60, 60};
constexpr Colour kPrunedBar = {110, 110, 110};
constexpr Colour kSuccess = kSuccessColour;
constexpr Colour kFailure = kFailureColour;
constexpr Colour kWarning = kWarningColour;

void FillRect(RgbImage* image, int x0, int y0, int width, int height, const Colour& colour) {
  for (int y = std::max(y0, 0); y < std::min(y0 + height, image->height); ++y) {
    for (int x = std::max(x0, 0); x < std::min(x0 + width, image->width); ++x) {
      SetPixel(image, x, y, colour);
    }
  }
}

void Blit(RgbImage* frame, const RgbImage& image, int x0, int y0) {
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const uint8_t* source = &image.rgb[(static_cast<size_t>(y) * image.width + x) * 3];
      SetPixel(frame, x0 + x, y0 + y, {source[0], source[1], source[2]});
    }
  }
}

// The member segments' names, shortened: duplicates once, consecutive parts of one object
// joined ("oven/door+handle table/top"), unnamed segments as "#id".
std::string MemberNames(const TraceView& view, const std::vector<int>& members) {
  std::vector<std::string> names;
  for (const int member : members) {
    const std::string& name = view.segments[member].name;
    const std::string shown = name.empty() ? std::string("#").append(std::to_string(member)) : name;
    if (std::find(names.begin(), names.end(), shown) == names.end()) names.push_back(shown);
  }
  std::string text, previous_object;
  for (const std::string& name : names) {
    const size_t slash = name.find('/');
    const std::string object = slash == std::string::npos ? "" : name.substr(0, slash);
    if (!text.empty() && !object.empty() && object == previous_object) {
      text.append("+").append(name, slash + 1);
    } else {
      text.append(text.empty() ? "" : " ").append(name);
    }
    previous_object = object;
  }
  return text;
}

struct LegendEntry {
  Colour swatch;
  bool pruned = false;
  std::string text;
  double value = 0;  // goal attention (alive) or prune score
};

std::vector<LegendEntry> LegendEntries(const TraceView& view, const SegmentGroups& groups) {
  std::vector<LegendEntry> entries;
  const int num_alive = static_cast<int>(groups.token_attention.size());
  for (int token = 0; token < num_alive; ++token) {
    const std::vector<int> members = groups.block == 0
                                         ? std::vector<int>{token}
                                         : view.blocks[groups.block - 1].tokens[token].members;
    entries.push_back({GroupColour(groups, token), false,
                       std::to_string(token) + " " + MemberNames(view, members),
                       groups.token_attention[token]});
  }
  for (int b = 1; b <= groups.block; ++b) {
    for (const TracePrunedToken& pruned : view.blocks[b - 1].pruned) {
      entries.push_back({TokenColour(-1), true,
                         "[b" + std::to_string(b) + "] " + MemberNames(view, pruned.members),
                         pruned.score});
    }
  }
  return entries;
}

// The legend in a width x height box at (x0, y0): one row per entry, "+N more" when they do
// not all fit.
void DrawLegend(RgbImage* frame, const std::vector<LegendEntry>& entries, int x0, int y0,
                int height) {
  const int rows = std::max(height / kLegendRowPx, 1);
  const int shown =
      static_cast<int>(entries.size()) <= rows ? static_cast<int>(entries.size()) : rows - 1;
  double max_value = 0;
  for (int i = 0; i < shown; ++i) max_value = std::max(max_value, entries[i].value);
  const int bar_x = x0 + kLegendWidthPx - 66;
  const int value_x = x0 + kLegendWidthPx - 25;
  for (int i = 0; i < shown; ++i) {
    const LegendEntry& entry = entries[i];
    const int top = y0 + i * kLegendRowPx;
    FillRect(frame, x0, top + 1, 9, 8, entry.swatch);
    if (entry.pruned) {  // hatched like the pruned segments
      for (int dy = 0; dy < 8; ++dy) {
        for (int dx = 0; dx < 9; ++dx) {
          if ((dx + dy) % 3 == 0) SetPixel(frame, x0 + dx, top + 1 + dy, {64, 64, 64});
        }
      }
    }
    const Colour& text_colour = entry.pruned ? kPrunedText : kText;
    DrawText(frame, x0 + 13, top + 8, FitText(entry.text, bar_x - 4 - (x0 + 13), TextSize::kSmall),
             text_colour, TextSize::kSmall);
    FillRect(frame, bar_x, top + 2, kBarWidthPx, 6, kBarBackground);
    const int bar_px =
        max_value > 0 ? static_cast<int>(std::lround(kBarWidthPx * entry.value / max_value)) : 0;
    FillRect(frame, bar_x, top + 2, std::clamp(bar_px, 0, kBarWidthPx), 6,
             entry.pruned ? kPrunedBar : entry.swatch);
    char value[16];
    std::snprintf(value, sizeof(value), "%.2f", std::clamp(entry.value, 0.0, 9.99));
    DrawText(frame, value_x, top + 8, value, text_colour, TextSize::kSmall);
  }
  if (shown < static_cast<int>(entries.size())) {
    DrawText(frame, x0 + 13, y0 + shown * kLegendRowPx + 8,
             std::string("+").append(std::to_string(entries.size() - shown)).append(" more"),
             kDimText, TextSize::kSmall);
  }
}

Colour StatusColour(const std::string& status) {
  if (status.rfind("success", 0) == 0) return kSuccess;
  if (status.rfind("fail", 0) == 0) return kFailure;
  return kText;
}

// Three lines, each as wide as the frame: the step, task and goal; the status (green on
// success, red on failure); the step's result against the reference (amber when the step
// fails or is stuck). A line longer than the frame ends in "..".
void DrawCaption(RgbImage* frame, const FrameCaption& caption, const Trace& step) {
  FillRect(frame, 0, 0, frame->width, kCaptionHeightPx, kCaptionBackground);
  const int width = frame->width - 2 * kMarginPx;
  const std::string first = "step " + std::to_string(caption.step) + "   " + caption.task +
                            "   \"" + caption.language + "\"";
  DrawText(frame, kMarginPx, 15, FitText(first, width, TextSize::kLarge), kText, TextSize::kLarge);
  DrawText(frame, kMarginPx, 31, FitText(caption.status, width, TextSize::kLarge),
           StatusColour(caption.status), TextSize::kLarge);
  const std::string result = StepResultLine(step);
  const bool bad = step.result && (StepFails(*step.result) || step.result->stuck);
  DrawText(frame, kMarginPx, 47,
           FitText(result.empty() ? "no step result (not a closed-loop step)" : result, width,
                   TextSize::kLarge),
           result.empty() ? kDimText : (bad ? kWarning : kText), TextSize::kLarge);
}

}  // namespace

DebugFrameLayout DebugFrameLayoutOf(const Trace& step) {
  int view_side_px = 1;
  for (const TraceView& view : step.views) {
    view_side_px = std::max({view_side_px, view.width, view.height});
  }
  DebugFrameLayout layout;
  layout.scale = std::max(1, kTargetPanelPx / view_side_px);
  const int panel = view_side_px * layout.scale;
  const int cell_width = 2 * panel + kPanelGapPx + kLegendGapPx + kLegendWidthPx;
  const int cell_height = kTitleHeightPx + panel;
  const int num_views = static_cast<int>(step.views.size());
  const int columns = std::clamp(num_views, 1, kCellsPerRow);
  const int rows = (num_views + kCellsPerRow - 1) / kCellsPerRow;
  layout.width = 2 * kMarginPx + columns * cell_width + (columns - 1) * kCellGapXPx;
  layout.height =
      kCaptionHeightPx + 2 * kMarginPx + rows * cell_height + std::max(rows - 1, 0) * kCellGapYPx;
  layout.width += layout.width % 2;  // H.264 wants even sizes
  layout.height += layout.height % 2;
  layout.caption = {0, 0, layout.width, kCaptionHeightPx};
  for (int v = 0; v < num_views; ++v) {
    const int x0 = kMarginPx + (v % kCellsPerRow) * (cell_width + kCellGapXPx);
    const int y0 = kCaptionHeightPx + kMarginPx + (v / kCellsPerRow) * (cell_height + kCellGapYPx);
    const int panel_y = y0 + kTitleHeightPx;
    const int second_x = x0 + panel + kPanelGapPx;
    layout.views.push_back({{x0, y0, cell_width, cell_height},
                            {x0, panel_y, panel, panel},
                            {second_x, panel_y, panel, panel},
                            {second_x + panel + kLegendGapPx, panel_y, kLegendWidthPx, panel}});
  }
  return layout;
}

namespace {

RgbImage BlankFrame(const DebugFrameLayout& layout) {
  RgbImage frame;
  frame.width = layout.width;
  frame.height = layout.height;
  frame.rgb.resize(static_cast<size_t>(frame.width) * frame.height * 3);
  for (size_t p = 0; p < frame.rgb.size(); p += 3) {
    std::copy(kBackground.begin(), kBackground.end(), &frame.rgb[p]);
  }
  return frame;
}

}  // namespace

RgbImage ComposeDebugFrame(const Trace& step, int block, const FrameCaption& caption) {
  const DebugFrameLayout layout = DebugFrameLayoutOf(step);
  const int scale = layout.scale;
  RgbImage frame = BlankFrame(layout);
  DrawCaption(&frame, caption, step);
  const bool expert = step.model == kExpertTraceModel;

  for (int v = 0; v < static_cast<int>(step.views.size()); ++v) {
    const TraceView& view = step.views[v];
    const DebugFrameLayout::View& cell = layout.views[v];
    const int view_block = block < 0 ? static_cast<int>(view.blocks.size()) : block;
    const SegmentGroups groups = GroupsAfterBlock(view, view_block);
    const int title_baseline = cell.cell.y + 9;
    const int panel = cell.groups.width;

    // The groups overlay with both targets, titled with the view, its token and segment
    // counts and the block (its letter and kind).
    std::string title = view.camera + ": " + std::to_string(groups.token_attention.size()) +
                        " tokens of " + std::to_string(view.segments.size()) + " segments";
    if (view_block > 0) {
      const BlockKind kind = view.blocks[view_block - 1].kind;
      title += ", block " + std::to_string(view_block) + "/" + std::to_string(view.blocks.size()) +
               " " + BlockLetter(kind) + " " + BlockKindName(kind);
    }
    DrawText(&frame, cell.groups.x, title_baseline, FitText(title, 2 * panel, TextSize::kSmall),
             kText, TextSize::kSmall);
    RgbImage groups_image = DrawView(view, OverlayKind::kGroups, view_block, scale);
    DrawStepTargets(&groups_image, step, view, scale, /*predicted=*/true);
    Blit(&frame, groups_image, cell.groups.x, cell.groups.y);

    // Beside it the heatmap with its argmax and the reference; without a heatmap (the wrist,
    // an expert step) the image with the expert's target, or the depth.
    const bool has_heatmap = view.heatmap_size > 0 && !view.heatmap.empty();
    RgbImage second;
    if (has_heatmap) {
      second = DrawView(view, OverlayKind::kHeatmap, view_block, scale);
    } else {
      second = DrawView(view, expert ? OverlayKind::kRgb : OverlayKind::kDepth, view_block, scale);
    }
    DrawStepTargets(&second, step, view, scale, /*predicted=*/false);
    Blit(&frame, second, cell.second.x, cell.second.y);

    // The legend: alive tokens, then the pruned ones ("[bN]": pruned in block N).
    const std::vector<LegendEntry> entries = LegendEntries(view, groups);
    const size_t num_alive = groups.token_attention.size();
    const std::string legend_title =
        expert ? std::string("segments (the expert has no network)")
               : "goal attention; " + std::to_string(entries.size() - num_alive) + " pruned";
    DrawText(&frame, cell.legend.x, title_baseline,
             FitText(legend_title, kLegendWidthPx, TextSize::kSmall), kDimText, TextSize::kSmall);
    DrawLegend(&frame, entries, cell.legend.x, cell.legend.y, panel);
  }
  return frame;
}

RgbImage ComposeMotionFrame(const Trace& step, const std::vector<RgbImage>& views,
                            const FrameCaption& caption, const std::string& what) {
  const DebugFrameLayout layout = DebugFrameLayoutOf(step);
  RgbImage frame = BlankFrame(layout);
  DrawCaption(&frame, caption, step);
  for (int v = 0; v < static_cast<int>(layout.views.size()) && v < static_cast<int>(views.size());
       ++v) {
    const DebugFrameLayout::View& cell = layout.views[v];
    const RgbImage& image = views[v];
    DrawText(&frame, cell.groups.x, cell.cell.y + 9,
             FitText(step.views[v].camera + ": " + what, cell.groups.width * 2, TextSize::kSmall),
             kDimText, TextSize::kSmall);
    if (image.width <= 0 || image.height <= 0) continue;
    // Nearest-neighbour to the panel's side.
    RgbImage scaled{cell.groups.width, cell.groups.height, {}};
    scaled.rgb.resize(static_cast<size_t>(scaled.width) * scaled.height * 3);
    for (int y = 0; y < scaled.height; ++y) {
      for (int x = 0; x < scaled.width; ++x) {
        const int sx = x * image.width / scaled.width, sy = y * image.height / scaled.height;
        std::copy_n(&image.rgb[(static_cast<size_t>(sy) * image.width + sx) * 3], 3,
                    &scaled.rgb[(static_cast<size_t>(y) * scaled.width + x) * 3]);
      }
    }
    Blit(&frame, scaled, cell.groups.x, cell.groups.y);
  }
  return frame;
}

}  // namespace gos
