// The coarse-to-fine second pass (after RVT-2; ModelConfig::fine_zoom): the network's first
// pass reads whole views shrunk to its image size and places a coarse target; the second
// reads, per translation view, a window of the full-resolution render 1 / fine_zoom as wide,
// centred on the coarse target's projection, at the same image size. Its heatmap cells are then
// fine_zoom times smaller at the workspace (small config, 192 px renders, zoom 2: 16-18 mm
// instead of 31-35 mm). The window's camera is the full camera with its principal point moved
// (cx' = cx - x0), so back-projection and the training labels need nothing else. Segments are
// found again inside the window, at full resolution, as for the whole view. Torch-free.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/render_model.h"
#include "policy/network.h"
#include "policy/segments.h"
#include "scenes/dataset.h"

namespace gos {

// How a view's segments (and clip's relevance map) are made: what MakeFineView needs besides
// the frame. `source` nullopt: no segments (default and clip read a grid of patches).
struct ViewSegmenter {
  std::optional<SegmentSource> source;
  std::vector<SegmentInfo> parts;            // segments.json / the render model's parts
  std::vector<std::string> goal_part_names;  // vlm's filter and clip's relevance stand-in
  SegmentOptions options;
  bool relevance = false;  // clip: the CLIP stand-in's map of the window
};

// The window [x0, y0, x0 + size, y0 + size) (full-resolution pixels) that the fine pass reads
// of a view around p_W: size = width / zoom, centred on p_W's projection (rounded), moved to lie
// inside the image; the image's centre when p_W is behind the camera. InputError when the
// camera is not square or its width is not a multiple of zoom.
std::array<int, 4> FineWindow(const Camera& camera, int zoom, const Eigen::Vector3d& p_W);

// Refuses (InputError) renders of `camera_px` that a second pass of `zoom` cannot read at
// `network_px`: the window camera_px / zoom must be a whole multiple of network_px.
void CheckFinePassCameraSize(int camera_px, int zoom, int network_px);

// The fine view of one full-resolution view (frame with part ids; camera of the frame's size):
// the window around center_W cropped (RGB, depth, part ids), its segments found there, then
// shrunk to network_px (DownsampleView), clip's relevance map made, the part ids dropped. The
// camera keeps its pose and focal length; cx, cy move by the window's corner. InputError (one
// line naming the camera) when the window is not a multiple of network_px or the frame does
// not fit its camera.
PolicyView MakeFineView(const Camera& camera, const RgbdFrame& frame,
                        const Eigen::Vector3d& center_W, int zoom, int network_px,
                        const ViewSegmenter& segmenter);

// A deterministic offset (m) of the fine window's centre from the label for training: each axis
// Gaussian with `sigma_m`, clipped to +-3 sigma; so the fine pass learns to find the target
// when the coarse pass missed it by a few centimetres, as it does.
Eigen::Vector3d FineWindowJitter(uint64_t seed, double sigma_m);

}  // namespace gos
