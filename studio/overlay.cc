// Overlays and debug frames (studio/overlay.h). Sections:
//   1. Token groups     - GroupsAfterBlock: the view's blocks replayed up to block k, with
//                         each token's lineage (whose colour it carries)
//   2. Palette          - TokenColour, GroupColour (the colours are studio/visual_style.h's)
//   3. One view         - the images decoded, scaled and overlaid (DrawView)
//   4. The debug frame  - the grid of views, the legends, the caption (ComposeDebugFrame)
#include "studio/overlay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <optional>

#include "base/error.h"
#include "engine/image_io.h"
#include "studio/frame_text.h"
#include "studio/trace_review.h"
#include "studio/visual_style.h"

namespace gos {

namespace {

using Colour = std::array<uint8_t, 3>;

std::string ViewLabel(const TraceView& view) { return "trace view '" + view.camera + "'"; }

}  // namespace

// ---------------------------------------------------------------------------------------------
// 1. Token groups

std::vector<int> TokenLineage(const TraceView& view, int block) {
  const int num_blocks = static_cast<int>(view.blocks.size());
  GOS_CHECK(block >= 0 && block <= num_blocks);
  // Block 0: token i is segment i. Then per block: a merge group's token takes the lineage of
  // its input with the largest weight (the first on a tie); every other token is an input
  // passed on untouched (same members) and keeps its lineage.
  std::vector<int> lineage(view.segments.size());
  std::iota(lineage.begin(), lineage.end(), 0);
  std::vector<std::vector<int>> members(view.segments.size());
  for (size_t s = 0; s < members.size(); ++s) members[s] = {static_cast<int>(s)};
  for (int b = 0; b < block; ++b) {
    const TraceBlock& next = view.blocks[b];
    std::map<std::vector<int>, int> previous_of_members;
    for (size_t t = 0; t < members.size(); ++t) previous_of_members.emplace(members[t], t);
    std::vector<int> next_lineage(next.tokens.size(), -1);
    for (const TraceMergeGroup& group : next.groups) {
      if (group.token < 0 || group.token >= static_cast<int>(next_lineage.size())) continue;
      int best = -1;
      for (size_t i = 0; i < group.inputs.size(); ++i) {
        const int input = group.inputs[i];
        if (input < 0 || input >= static_cast<int>(lineage.size())) continue;
        const double weight = i < group.weights.size() ? group.weights[i] : 0.0;
        if (best < 0 || weight > group.weights[best]) best = static_cast<int>(i);
      }
      if (best >= 0) next_lineage[group.token] = lineage[group.inputs[best]];
    }
    for (size_t t = 0; t < next.tokens.size(); ++t) {
      if (next_lineage[t] >= 0) continue;
      const auto it = previous_of_members.find(next.tokens[t].members);
      if (it != previous_of_members.end()) {
        next_lineage[t] = lineage[it->second];
      } else if (!next.tokens[t].members.empty()) {  // not in the rules: its first member
        next_lineage[t] = next.tokens[t].members.front();
      } else {
        next_lineage[t] = 0;
      }
    }
    lineage = std::move(next_lineage);
    members.clear();
    for (const TraceToken& token : next.tokens) members.push_back(token.members);
  }
  return lineage;
}

SegmentGroups GroupsAfterBlock(const TraceView& view, int block) {
  const int num_blocks = static_cast<int>(view.blocks.size());
  if (block < 0 || block > num_blocks) {
    throw InputError("trace: view '" + view.camera + "': block " + std::to_string(block) +
                     " is out of range (0.." + std::to_string(num_blocks) + ")");
  }
  const int num_segments = static_cast<int>(view.segments.size());
  const auto check_member = [&](int member, int block_number) {
    if (member < 0 || member >= num_segments) {
      throw InputError("trace: view '" + view.camera + "': block " + std::to_string(block_number) +
                       " names segment " + std::to_string(member) + " of " +
                       std::to_string(num_segments));
    }
  };
  SegmentGroups groups;
  groups.block = block;
  groups.token_of_segment.assign(num_segments, -1);
  groups.pruned_in_block.assign(num_segments, 0);
  for (int b = 1; b <= block; ++b) {
    for (const TracePrunedToken& pruned : view.blocks[b - 1].pruned) {
      for (const int member : pruned.members) {
        check_member(member, b);
        groups.pruned_in_block[member] = b;
      }
    }
  }
  groups.token_lineage = TokenLineage(view, block);
  if (block == 0) {  // before the first block every segment is its own token
    std::iota(groups.token_of_segment.begin(), groups.token_of_segment.end(), 0);
    groups.token_attention.assign(num_segments, 0.0);
    return groups;
  }
  const std::vector<TraceToken>& tokens = view.blocks[block - 1].tokens;
  for (int token = 0; token < static_cast<int>(tokens.size()); ++token) {
    for (const int member : tokens[token].members) {
      check_member(member, block);
      groups.token_of_segment[member] = token;
    }
    groups.token_attention.push_back(tokens[token].goal_attention);
  }
  return groups;
}

// ---------------------------------------------------------------------------------------------
// 2. Palette

std::array<uint8_t, 3> TokenColour(int token) { return PaletteColour(token); }

std::array<uint8_t, 3> GroupColour(const SegmentGroups& groups, int token) {
  if (token < 0 || token >= static_cast<int>(groups.token_lineage.size())) {
    return PaletteColour(-1);
  }
  return PaletteColour(groups.token_lineage[token]);
}

const char* OverlayKindName(OverlayKind kind) {
  switch (kind) {
    case OverlayKind::kGroups:
      return "groups";
    case OverlayKind::kHeatmap:
      return "heatmap";
    case OverlayKind::kRgb:
      return "rgb";
    case OverlayKind::kDepth:
      return "depth";
  }
  return "?";
}

OverlayKind ParseOverlayKind(const std::string& name) {
  for (const OverlayKind kind :
       {OverlayKind::kGroups, OverlayKind::kHeatmap, OverlayKind::kRgb, OverlayKind::kDepth}) {
    if (name == OverlayKindName(kind)) return kind;
  }
  throw InputError("overlay: unknown kind '" + name + "' (known: groups, heatmap, rgb, depth)");
}

// ---------------------------------------------------------------------------------------------
// 3. One view

namespace {

constexpr Colour kMarkerColour = kPredictedColour;  // cyan: not on the heatmap ramp

// The view's RGB image, [height * width * 3], or empty when the trace has none.
std::vector<uint8_t> DecodeViewRgb(const TraceView& view) {
  if (view.rgb_png.empty()) return {};
  const PngImage png = DecodePngBytes(view.rgb_png, ViewLabel(view) + " rgb_png");
  if (png.width != view.width || png.height != view.height) {
    throw InputError(ViewLabel(view) + ": rgb_png is " + std::to_string(png.width) + "x" +
                     std::to_string(png.height) + ", the view " + std::to_string(view.width) + "x" +
                     std::to_string(view.height));
  }
  const int shift = png.bit_depth == 16 ? 8 : 0;
  const size_t pixels = static_cast<size_t>(png.width) * png.height;
  std::vector<uint8_t> rgb(pixels * 3);
  for (size_t p = 0; p < pixels; ++p) {
    for (int c = 0; c < 3; ++c) {
      const int source = png.channels >= 3 ? c : 0;  // gray is replicated
      rgb[p * 3 + c] = static_cast<uint8_t>(png.samples[p * png.channels + source] >> shift);
    }
  }
  return rgb;
}

// The view's depth in millimetres (0 = no hit), [height * width], or empty when it has none.
std::vector<uint16_t> DecodeViewDepth(const TraceView& view) {
  if (view.depth_png.empty()) return {};
  const PngImage png = DecodePngBytes(view.depth_png, ViewLabel(view) + " depth_png");
  if (png.width != view.width || png.height != view.height || png.channels != 1) {
    throw InputError(ViewLabel(view) + ": depth_png is not a " + std::to_string(view.width) + "x" +
                     std::to_string(view.height) + " gray image");
  }
  return png.samples;
}

void CheckLabels(const TraceView& view) {
  if (view.labels.empty()) return;
  if (view.labels.size() != static_cast<size_t>(view.width) * view.height) {
    throw InputError(ViewLabel(view) + ": labels hold " + std::to_string(view.labels.size()) +
                     " values, not width * height");
  }
  const int num_segments = static_cast<int>(view.segments.size());
  for (const int label : view.labels) {
    if (label < -1 || label >= num_segments) {
      throw InputError(ViewLabel(view) + ": label " + std::to_string(label) + " is not a segment");
    }
  }
}

uint8_t Mix(int over, int under, int over_percent) {
  return static_cast<uint8_t>((over * over_percent + under * (100 - over_percent) + 50) / 100);
}

// The image under every overlay, at the view's size: RGB, or black without one.
std::vector<uint8_t> BaseImage(const TraceView& view) {
  std::vector<uint8_t> rgb = DecodeViewRgb(view);
  if (rgb.empty()) rgb.assign(static_cast<size_t>(view.width) * view.height * 3, 0);
  return rgb;
}

RgbImage Upscaled(const std::vector<uint8_t>& rgb, int width, int height, int scale) {
  RgbImage out{width * scale, height * scale, {}};
  out.rgb.resize(static_cast<size_t>(out.width) * out.height * 3);
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      const uint8_t* source = &rgb[(static_cast<size_t>(y / scale) * width + x / scale) * 3];
      std::copy(source, source + 3, &out.rgb[(static_cast<size_t>(y) * out.width + x) * 3]);
    }
  }
  return out;
}

// Near bright, far dark (255 .. 55 over the image's range of hits), no hit black.
std::vector<uint8_t> DepthAsGrey(const TraceView& view) {
  const std::vector<uint16_t> depth_mm = DecodeViewDepth(view);
  std::vector<uint8_t> rgb(static_cast<size_t>(view.width) * view.height * 3, 0);
  if (depth_mm.empty()) return rgb;
  int nearest = 65536, farthest = 0;
  for (const uint16_t d : depth_mm) {
    if (d != 0) nearest = std::min<int>(nearest, d), farthest = std::max<int>(farthest, d);
  }
  for (size_t p = 0; p < depth_mm.size(); ++p) {
    if (depth_mm[p] == 0) continue;
    const int grey =
        farthest > nearest ? 255 - (depth_mm[p] - nearest) * 200 / (farthest - nearest) : 255;
    std::fill_n(&rgb[p * 3], 3, static_cast<uint8_t>(grey));
  }
  return rgb;
}

RgbImage DrawGroups(const TraceView& view, int block, int scale) {
  const std::vector<uint8_t> base = BaseImage(view);
  RgbImage out = Upscaled(base, view.width, view.height, scale);
  if (view.labels.empty()) return out;
  const SegmentGroups groups = GroupsAfterBlock(view, block);
  const auto label_at = [&](int x, int y) {  // output pixel -> segment index or -1
    return view.labels[static_cast<size_t>(y / scale) * view.width + x / scale];
  };
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      const int label = label_at(x, y);
      uint8_t* pixel = &out.rgb[(static_cast<size_t>(y) * out.width + x) * 3];
      if (label >= 0 && groups.token_of_segment[label] >= 0) {
        const Colour colour = GroupColour(groups, groups.token_of_segment[label]);
        for (int c = 0; c < 3; ++c) pixel[c] = Mix(colour[c], pixel[c], kBlendTokenPercent);
      } else if (label >= 0 && groups.pruned_in_block[label] > 0) {
        // Greyed (luma, lifted towards mid grey) and hatched with darker diagonals.
        const int luma = (pixel[0] * 299 + pixel[1] * 587 + pixel[2] * 114 + 500) / 1000;
        int grey = (luma + 128) / 2;
        if ((x + y) % kHatchPeriodPx == 0) grey /= 2;
        std::fill_n(pixel, 3, static_cast<uint8_t>(grey));
      }
      // A 1-px border on the last pixel of a segment before the label changes (right, down).
      const bool border = (x + 1 < out.width && label_at(x + 1, y) != label) ||
                          (y + 1 < out.height && label_at(x, y + 1) != label);
      if (border) {
        for (int c = 0; c < 3; ++c) pixel[c] = static_cast<uint8_t>(pixel[c] * 3 / 10);
      }
    }
  }
  return out;
}

void SetPixel(RgbImage* image, int x, int y, const Colour& colour) {
  if (x < 0 || y < 0 || x >= image->width || y >= image->height) return;
  std::copy(colour.begin(), colour.end(),
            &image->rgb[(static_cast<size_t>(y) * image->width + x) * 3]);
}

// A cross (outlined in black) inside a ring, centred on output pixel (cx, cy).
void DrawTargetMarker(RgbImage* image, int cx, int cy, int arm_px) {
  const int ring_px = arm_px + 3;
  for (int dy = -ring_px - 1; dy <= ring_px + 1; ++dy) {
    for (int dx = -ring_px - 1; dx <= ring_px + 1; ++dx) {
      const int ax = std::abs(dx), ay = std::abs(dy);
      const bool arm = (dx == 0 && ay <= arm_px) || (dy == 0 && ax <= arm_px);
      const bool outline = (ax <= 1 && ay <= arm_px + 1) || (ay <= 1 && ax <= arm_px + 1);
      // On the ring when |(dx, dy)| is within half a pixel of ring_px (squared, times 4).
      const int d2_times_4 = 4 * (dx * dx + dy * dy);
      const bool ring = d2_times_4 >= (2 * ring_px - 1) * (2 * ring_px - 1) &&
                        d2_times_4 <= (2 * ring_px + 1) * (2 * ring_px + 1);
      if (arm || ring) {
        SetPixel(image, cx + dx, cy + dy, kMarkerColour);
      } else if (outline) {
        SetPixel(image, cx + dx, cy + dy, kMarkerOutline);
      }
    }
  }
}

// An X (outlined in black) inside a square, centred on output pixel (cx, cy): the expert's
// reference target (DrawTargetMarker's ring is the policy's).
void DrawReferenceMarker(RgbImage* image, int cx, int cy, int arm_px) {
  const int box_px = arm_px + 2;
  for (int dy = -box_px - 1; dy <= box_px + 1; ++dy) {
    for (int dx = -box_px - 1; dx <= box_px + 1; ++dx) {
      const int ax = std::abs(dx), ay = std::abs(dy);
      const bool diagonal = ax == ay && ax <= arm_px;
      const bool outline = std::abs(ax - ay) <= 1 && std::max(ax, ay) <= arm_px + 1;
      const bool square = std::max(ax, ay) == box_px;
      if (diagonal || square) {
        SetPixel(image, cx + dx, cy + dy, kReferenceColour);
      } else if (outline || std::max(ax, ay) == box_px + 1) {
        SetPixel(image, cx + dx, cy + dy, kMarkerOutline);
      }
    }
  }
}

RgbImage DrawHeatmap(const TraceView& view, int scale) {
  RgbImage out = Upscaled(BaseImage(view), view.width, view.height, scale);
  const int size = view.heatmap_size;
  if (size <= 0 || view.heatmap.size() != static_cast<size_t>(size) * size) return out;
  // The visual style's normalisation (studio/visual_style.h), per cell, then bilinear between
  // cell centres (the rule is affine, so this is the level of the interpolated value).
  const HeatmapRange range = HeatmapRangeOf(view.heatmap);
  if (range.max_value > 0) {
    std::vector<double> level(view.heatmap.size());
    for (size_t i = 0; i < level.size(); ++i) level[i] = HeatmapLevel(view.heatmap[i], range);
    // Per output column/row: the two cells and the weight.
    struct Tap {
      int low, high;
      double f;
    };
    const auto taps = [size](int output_px) {
      std::vector<Tap> result(output_px);
      for (int i = 0; i < output_px; ++i) {
        const double position =
            std::clamp((i + 0.5) * size / output_px - 0.5, 0.0, static_cast<double>(size - 1));
        const int low = static_cast<int>(position);
        result[i] = {low, std::min(low + 1, size - 1), position - low};
      }
      return result;
    };
    const std::vector<Tap> columns = taps(out.width), rows = taps(out.height);
    const std::array<HeatLevel, 256>& levels = HeatLevels();
    for (int y = 0; y < out.height; ++y) {
      const Tap& row = rows[y];
      const double* top = &level[static_cast<size_t>(row.low) * size];
      const double* bottom = &level[static_cast<size_t>(row.high) * size];
      for (int x = 0; x < out.width; ++x) {
        const Tap& column = columns[x];
        const double upper = top[column.low] + column.f * (top[column.high] - top[column.low]);
        const double lower =
            bottom[column.low] + column.f * (bottom[column.high] - bottom[column.low]);
        const HeatLevel& heat = levels[HeatLevelIndex(upper + row.f * (lower - upper))];
        uint8_t* pixel = &out.rgb[(static_cast<size_t>(y) * out.width + x) * 3];
        for (int c = 0; c < 3; ++c) pixel[c] = BlendHeat(pixel[c], c, heat);
      }
    }
  }
  const int cx =
      std::clamp(static_cast<int>(std::floor(view.argmax_px[0] * scale)), 0, out.width - 1);
  const int cy =
      std::clamp(static_cast<int>(std::floor(view.argmax_px[1] * scale)), 0, out.height - 1);
  DrawTargetMarker(&out, cx, cy, 2 + 2 * scale);
  return out;
}

}  // namespace

RgbImage DrawView(const TraceView& view, OverlayKind kind, int block, int scale) {
  GOS_CHECK(scale >= 1);
  if (view.width <= 0 || view.height <= 0) {
    throw InputError(ViewLabel(view) + ": has no size");
  }
  CheckLabels(view);
  switch (kind) {
    case OverlayKind::kRgb:
      return Upscaled(BaseImage(view), view.width, view.height, scale);
    case OverlayKind::kDepth:
      return Upscaled(DepthAsGrey(view), view.width, view.height, scale);
    case OverlayKind::kGroups:
      return DrawGroups(view, block, scale);
    case OverlayKind::kHeatmap:
      return DrawHeatmap(view, scale);
  }
  return {};
}

void DrawStepTargets(RgbImage* image, const Trace& step, const TraceView& view, int scale,
                     bool predicted) {
  const auto marker_at = [&](const Eigen::Vector3d& p_W, int* cx, int* cy) {
    const std::optional<std::array<double, 2>> pixel = ProjectToView(view, p_W);
    if (!pixel) return false;
    *cx = static_cast<int>(std::floor((*pixel)[0] * scale));
    *cy = static_cast<int>(std::floor((*pixel)[1] * scale));
    return *cx >= 0 && *cy >= 0 && *cx < image->width && *cy < image->height;
  };
  const int arm_px = 2 + 2 * scale;
  int cx = 0, cy = 0;
  const bool expert = step.model == kExpertTraceModel;
  if (predicted && !expert && marker_at(step.action.target_W, &cx, &cy)) {
    DrawTargetMarker(image, cx, cy, arm_px);
  }
  // The reference; an expert step's own action is its reference.
  const std::optional<TraceAction>& reference =
      expert ? std::optional<TraceAction>(step.action)
             : (step.result ? step.result->reference : std::nullopt);
  if (reference && marker_at(reference->target_W, &cx, &cy)) {
    DrawReferenceMarker(image, cx, cy, arm_px);
  }
}

// ---------------------------------------------------------------------------------------------
// 4. The debug frame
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
