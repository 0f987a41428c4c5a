// Token overlays and debug frames, drawn from a trace alone (policy/trace.h): the label maps
// say which segment each pixel shows, the blocks say which token holds each segment after
// block k. Used by `gos record` (frames, video), the ImGui studio and the golden tests; the
// HTML snapshot draws the same thing in JavaScript (studio/snapshot_viewer.js).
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
};
// Throws InputError("trace: ...") when k is out of range.
SegmentGroups GroupsAfterBlock(const TraceView& view, int block);

// A stable colour per token: the same index gives the same colour in every view and block
// (the HTML snapshot's palette is the same table).
std::array<uint8_t, 3> TokenColour(int token);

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

// What a debug frame says besides the views.
struct FrameCaption {
  std::string task;
  std::string language;
  int step = 0;
  std::string status;  // "running", "success: ...", "failed: ..."
};

// A `gos record` frame: the views in a grid (groups overlay at `block`, -1 = the last, with
// the heatmap beside each translation view), a legend per view with the part names of its
// tokens and goal-attention bars, and a caption line with step, task, language goal and
// status. Deterministic: the same trace and caption give the same pixels. Width and height are
// even (H.264 needs them so).
RgbImage ComposeDebugFrame(const Trace& step, int block, const FrameCaption& caption);

}  // namespace gos
