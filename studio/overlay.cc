// Overlays (studio/overlay.h). Sections:
//   1. Token groups     - GroupsAfterBlock: the view's blocks replayed up to block k, with
//                         each token's lineage (whose colour it carries)
//   2. Palette          - TokenColour, GroupColour (the colours are studio/visual_style.h's)
//   3. One view         - the images decoded, scaled and overlaid (DrawView)
// The debug frame (the grid of views, the legends, the caption: ComposeDebugFrame) is in
// studio/debug_frame.cc.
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

void SetPixel(RgbImage* image, int x, int y, const std::array<uint8_t, 3>& colour) {
  if (x < 0 || y < 0 || x >= image->width || y >= image->height) return;
  std::copy(colour.begin(), colour.end(),
            &image->rgb[(static_cast<size_t>(y) * image->width + x) * 3]);
}

}  // namespace gos
