// Token overlays and debug frames, drawn from a trace alone (policy/trace.h): the label maps
// say which segment each pixel shows, the blocks say which token holds each segment after
// block k. Used by `gos record` (frames, video), the ImGui studio and the golden tests; the
// HTML snapshot draws the same thing in JavaScript (studio/snapshot_viewer_data.js).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "policy/trace.h"

namespace gos {

// An 8-bit RGB image, row 0 at the top.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;  // [height * width * 3]
};

// Which token holds each of a view's segments after block k (ToMe's source map read back).
// k = 0 is before the first block (every segment its own token); k = view.blocks.size() is
// after the last.
struct SegmentGroups {
  int block = 0;
  std::vector<int> token_of_segment;    // [segments]: token index alive after block k, -1 pruned
  std::vector<int> pruned_in_block;     // [segments]: the 1-based block that pruned it, 0 if alive
  std::vector<double> token_attention;  // [alive tokens]: goal attention after block k (0 at k=0)
  std::vector<int> token_lineage;       // [alive tokens]: TokenLineage(view, k)
};
// Throws InputError("trace: ...") when k is out of range.
SegmentGroups GroupsAfterBlock(const TraceView& view, int block);

// Lineage (ToMe's group colouring): per alive token after block k, the segment whose colour it
// carries. Before the first block token i carries segment i; a merge group's token carries its
// dominant input's (the largest merge weight, the first on a tie); a token passed on untouched
// keeps its own. So a token that is never merged keeps one colour through every block, whatever
// its index, and a merged group shows the colour of the member that dominates it. Aborts when k
// is out of range (GroupsAfterBlock checks it).
std::vector<int> TokenLineage(const TraceView& view, int block);

// The palette colour of index n (studio/visual_style.h PaletteColour; negative: pruned grey).
std::array<uint8_t, 3> TokenColour(int token);
// The colour alive token `token` shows after groups.block: its lineage's palette colour.
std::array<uint8_t, 3> GroupColour(const SegmentGroups& groups, int token);

enum class OverlayKind { kGroups, kHeatmap, kRgb, kDepth };
// "groups" | "heatmap" | "rgb" | "depth"; Parse throws InputError for anything else.
const char* OverlayKindName(OverlayKind kind);
OverlayKind ParseOverlayKind(const std::string& name);

// One view drawn at `scale` x its size (nearest neighbour): kRgb the image; kGroups every
// segment filled with its token's colour blended over the image, segment borders, pruned
// segments greyed and hatched; kHeatmap the heatmap over the image with the predicted target
// (argmax_px) marked; kDepth the depth image as grey. A view without an image is drawn on
// black. Throws InputError naming the view when its images or labels do not decode.
RgbImage DrawView(const TraceView& view, OverlayKind kind, int block, int scale);

// Sets pixel (x, y) of `image` to `colour` (RGB); nothing outside the image.
void SetPixel(RgbImage* image, int x, int y, const std::array<uint8_t, 3>& colour);

// The step's targets on `image`, a drawing of `view` at `scale`: the expert's reference (a green
// X in a square; an expert step's own action) and, with `predicted`, the policy's 3D target
// (a cyan cross in a ring), each projected through the view's rig camera (studio/trace_review.h
// ProjectToView); nothing where a target does not project into the image (the wrist).
void DrawStepTargets(RgbImage* image, const Trace& step, const TraceView& view, int scale,
                     bool predicted);

// What a debug frame says besides the views.
struct FrameCaption {
  std::string task;
  std::string language;
  int step = 0;
  std::string status;  // "running", "success: ...", "failed: ..."
};

// A `gos record` frame: a caption of three lines (step, task and language goal; the status;
// the step's result against the expert's reference, studio/trace_review.h StepResultLine),
// then the views in a grid: per view the groups overlay at `block` (-1 = the last) with the
// predicted and reference targets, beside it the heatmap with the reference (the wrist: depth;
// an expert step: its image with the expert's target), a legend with the part names of its
// tokens and goal-attention bars. Deterministic: the same trace and caption give the same
// pixels. Width and height are even (H.264 needs them so).
RgbImage ComposeDebugFrame(const Trace& step, int block, const FrameCaption& caption);

// Where ComposeDebugFrame puts things, px (x, y of the top-left corner, width, height).
struct FrameRect {
  int x = 0, y = 0, width = 0, height = 0;
};
struct DebugFrameLayout {
  int width = 0, height = 0;
  int scale = 1;  // output pixels per view pixel
  FrameRect caption;
  struct View {
    FrameRect cell, groups, second, legend;
  };
  std::vector<View> views;  // in the step's order
};
DebugFrameLayout DebugFrameLayoutOf(const Trace& step);

// A frame of the scene as rendered now (`gos record` puts one after each step's debug frame:
// the cameras once the step's action has been executed; the last: the final state), the same
// size as the step's debug frame so that a video mixes them: the caption, and per view the
// image `views[v]` (any size, scaled nearest-neighbour to the panel) where the debug frame has
// its groups overlay, titled "<camera>: <what>" (e.g. "after the action", "final state"); the
// other panels stay background.
RgbImage ComposeMotionFrame(const Trace& step, const std::vector<RgbImage>& views,
                            const FrameCaption& caption, const std::string& what);

}  // namespace gos
