// Segments per view: the object masks the policy turns into tokens. Three sources (DESIGN.md):
//   parts - the renderer's part ids split into connected regions, small regions dropped,
//           ranked by area (the fine-grained stand-in for MobileSAM);
//   auto  - OpenCV on the RGB-D image alone (no simulator ids), for real camera images;
//   vlm   - the `parts` segments whose part is on the task's oracle list of goal-related part
//           names (emulating GPT + Grounded-SAM, which miss constraint objects).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/render_model.h"
#include "scenes/dataset.h"

namespace gos {

enum class SegmentSource { kParts, kAuto, kVlm };
const char* SegmentSourceName(SegmentSource source);  // "parts", "auto", "vlm"
// Throws InputError("unknown segment source '...' (known: parts, auto, vlm)").
SegmentSource ParseSegmentSource(const std::string& name);

struct Segment {
  int id = 0;            // 0..n-1 within its view, in rank order (largest area first)
  std::string name;      // part name ("oven/handle") when known; "" for `auto`
  uint32_t part_id = 0;  // renderer part id; 0 for `auto`
  int area_px = 0;       // pixels in the mask
  std::array<int, 4> bbox_px{0, 0, 0, 0};  // x_min, y_min, x_max, y_max; max exclusive
  // Mean of the mask's back-projected pixels with depth (world, m); NaN when none has depth.
  Eigen::Vector3d centroid_W = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  std::vector<uint8_t> mask;  // [height * width] of the frame, 1 inside, 0 outside
};

struct SegmentOptions {
  int max_segments = 20;  // per view
  int min_area_px = 0;    // 0: a default that scales with the image (0.03% of it, at least 4)
  // `parts`: give the slots to border-clear parts first (below); false: the largest regions
  // (the rule before 2026-12-17, kept to measure it against).
  bool border_clear_first = true;
};

// `parts`: each part id's connected regions (8-connected) become segments; regions smaller
// than the minimum area are dropped. When there are more than max_segments, the slots go
// first to the largest region of each part clear of the image border, then to the largest
// region of each other part, then to further regions, by area within each tier (so walls and
// floor do not crowd out a handle); the kept segments are ranked by area. Names come from
// `parts` (segments.json); an id missing there is named "part_<id>".
std::vector<Segment> ExtractPartSegments(const Camera& camera, const RgbdFrame& frame,
                                         const std::vector<SegmentInfo>& parts,
                                         const SegmentOptions& options = {});

// `auto`: image-only segmentation of RGB + depth with OpenCV (no part ids are read; the frame's
// part_id may be empty). Graph segmentation (Felzenszwalb) of colour and depth normals; regions
// are split at depth discontinuities, similar neighbours and regions under the minimum area
// are merged, then the largest max_segments are kept, ranked by area. Deterministic.
std::vector<Segment> ExtractAutoSegments(const Camera& camera, const RgbdFrame& frame,
                                         const SegmentOptions& options = {});

// `vlm`: the `parts` segments whose name is in `goal_part_names` (TaskSpec::GoalPartNames()),
// renumbered 0..n-1.
std::vector<Segment> FilterGoalSegments(const std::vector<Segment>& segments,
                                        const std::vector<std::string>& goal_part_names);

// All views of one observation from one source (`vlm` needs the goal part names; it filters
// all part regions before keeping the largest max_segments, so a small goal part is kept).
// Bad input (InputError, one line naming the camera): an empty frame, a frame whose size
// differs from its camera's, a channel of the wrong length, cameras.size() != frames.size(),
// max_segments < 1 or min_area_px < 0.
std::vector<std::vector<Segment>> ExtractSegments(SegmentSource source,
                                                  const std::vector<Camera>& cameras,
                                                  const std::vector<RgbdFrame>& frames,
                                                  const std::vector<SegmentInfo>& parts,
                                                  const std::vector<std::string>& goal_part_names,
                                                  const SegmentOptions& options = {});

// Shrinks a view by an integer `factor` once its segments were found at full resolution (so
// that a part of 16 px at 192 px still owns a segment at the network's 96 px): RGB and depth by
// the mean of each factor x factor block (depth over the pixels that hit), part ids by the
// block's top-left pixel, each mask by "any pixel of the block" (a small part keeps at least
// one pixel; masks may then share a pixel), areas and boxes recomputed from the masks; the
// camera's size and intrinsics scaled (u' = u / factor). Segment ids, order and centroids are
// kept. InputError when the frame's size is not a multiple of `factor` or does not fit the
// camera; factor 1 changes nothing.
void DownsampleView(int factor, Camera* camera, RgbdFrame* frame, std::vector<Segment>* segments);

// The factor that brings a frame of `frame_px` to at most `network_px` (1 when it is already
// that small, or when network_px <= 0 or does not divide it).
int DownsampleFactor(int frame_px, int network_px);

// How many of a task's goal parts that are visible in a view own a segment there
// (MeasureGoalPartCoverage).
struct GoalPartCoverage {
  int visible = 0;  // (view, goal part) pairs with at least min_visible_px pixels
  int owned = 0;    // of those, the ones with a segment of that part name
};

// Over the first `views` views: a goal part (a name of goal_part_names, all its part ids) is
// visible in a view when it covers at least min_visible_px pixels of `visibility_frames`
// (rendered at full size), and owned when `segments[view]` (found however the caller likes,
// e.g. on another render's size) holds a segment of that name.
GoalPartCoverage MeasureGoalPartCoverage(const std::vector<RgbdFrame>& visibility_frames,
                                         const std::vector<SegmentInfo>& parts,
                                         const std::vector<std::string>& goal_part_names,
                                         const std::vector<std::vector<Segment>>& segments,
                                         int min_visible_px = 16, int views = 5);

}  // namespace gos
