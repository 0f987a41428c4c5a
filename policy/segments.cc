// Segment extraction. Sections:
//   1. Frame checks            - sizes against the camera, InputError on mismatch
//   2. Connected regions       - 8-connected flood fill under a "same region" predicate
//   3. Ranking                 - region stats, min-area filter, area order, masks, centroids
//   4. auto internals          - features, depth edges, region merging
//   5. parts / auto / vlm      - the three sources and the per-view dispatch
#include "policy/segments.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <tuple>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include <opencv2/core.hpp>
#include <opencv2/ximgproc/segmentation.hpp>

#include "base/error.h"

namespace gos {

namespace {

// ---------------------------------------------------------------------------------------------
// 1. Frame checks

std::string CameraLabel(const Camera& camera) { return "camera '" + camera.name + "'"; }

void CheckChannelSize(const Camera& camera, const char* channel, size_t size, size_t expected,
                      const RgbdFrame& frame) {
  if (size != expected) {
    throw InputError(CameraLabel(camera) + ": " + channel + " has " + std::to_string(size) +
                     " values (expected " + std::to_string(expected) + " for " +
                     std::to_string(frame.width) + "x" + std::to_string(frame.height) + ")");
  }
}

// Only the channels a source reads are checked: `parts` needs no colour, `auto` no part ids.
void CheckFrame(const Camera& camera, const RgbdFrame& frame, bool needs_rgb, bool needs_part_ids) {
  if (frame.width <= 0 || frame.height <= 0) {
    throw InputError(CameraLabel(camera) + ": empty frame (" + std::to_string(frame.width) + "x" +
                     std::to_string(frame.height) + ")");
  }
  if (frame.width != camera.width || frame.height != camera.height) {
    throw InputError(CameraLabel(camera) + ": frame is " + std::to_string(frame.width) + "x" +
                     std::to_string(frame.height) + " but the camera is " +
                     std::to_string(camera.width) + "x" + std::to_string(camera.height));
  }
  const size_t pixels = static_cast<size_t>(frame.width) * frame.height;
  CheckChannelSize(camera, "depth", frame.depth_m.size(), pixels, frame);
  if (needs_rgb) CheckChannelSize(camera, "rgb", frame.rgb.size(), pixels * 3, frame);
  if (needs_part_ids) CheckChannelSize(camera, "part_id", frame.part_id.size(), pixels, frame);
}

void CheckOptions(const SegmentOptions& options) {
  if (options.max_segments < 1) {
    throw InputError("segment options: max_segments must be at least 1 (got " +
                     std::to_string(options.max_segments) + ")");
  }
  if (options.min_area_px < 0) {
    throw InputError("segment options: min_area_px must be 0 (default) or positive (got " +
                     std::to_string(options.min_area_px) + ")");
  }
}

int MinAreaPx(const SegmentOptions& options, int width, int height) {
  if (options.min_area_px > 0) return options.min_area_px;
  // 0.03% of the image: 11 px at 192 px, so a goal part of 16 px (a cup's handle) is kept.
  const double pixels = static_cast<double>(width) * height;
  return std::max(4, static_cast<int>(std::ceil(0.0003 * pixels)));
}

bool HasDepth(float depth_m) { return depth_m > 0 && std::isfinite(depth_m); }

// ---------------------------------------------------------------------------------------------
// 2. Connected regions

struct Regions {
  std::vector<int> region_of_pixel;  // [height * width], -1 where no region
  int count = 0;
};

// Labels 8-connected regions: pixel i takes part when in_region(i); neighbours i, j join when
// same_region(i, j). Regions are numbered in raster order of their first pixel.
template <typename InRegion, typename SameRegion>
Regions LabelConnectedRegions(int width, int height, InRegion in_region, SameRegion same_region) {
  Regions regions;
  regions.region_of_pixel.assign(static_cast<size_t>(width) * height, -1);
  std::vector<int> stack;
  for (int seed = 0; seed < width * height; ++seed) {
    if (regions.region_of_pixel[seed] >= 0 || !in_region(seed)) continue;
    const int label = regions.count++;
    regions.region_of_pixel[seed] = label;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const int pixel = stack.back();
      stack.pop_back();
      const int u = pixel % width, v = pixel / width;
      for (int dv = -1; dv <= 1; ++dv) {
        for (int du = -1; du <= 1; ++du) {
          const int nu = u + du, nv = v + dv;
          if ((du == 0 && dv == 0) || nu < 0 || nv < 0 || nu >= width || nv >= height) continue;
          const int neighbour = nv * width + nu;
          if (regions.region_of_pixel[neighbour] >= 0 || !in_region(neighbour) ||
              !same_region(pixel, neighbour)) {
            continue;
          }
          regions.region_of_pixel[neighbour] = label;
          stack.push_back(neighbour);
        }
      }
    }
  }
  return regions;
}

// ---------------------------------------------------------------------------------------------
// 3. Ranking

struct RegionStats {
  uint32_t part_id = 0;
  int first_pixel = -1;  // raster index of its first pixel
  int area_px = 0;
  int u_min = 0, v_min = 0, u_max = 0, v_max = 0;  // max exclusive
};

std::vector<RegionStats> CalcRegionStats(const Regions& regions, int width,
                                         const std::vector<uint32_t>* part_ids) {
  std::vector<RegionStats> stats(regions.count);
  for (int pixel = 0; pixel < static_cast<int>(regions.region_of_pixel.size()); ++pixel) {
    const int label = regions.region_of_pixel[pixel];
    if (label < 0) continue;
    RegionStats& region = stats[label];
    const int u = pixel % width, v = pixel / width;
    if (region.area_px == 0) {
      region.first_pixel = pixel;
      region.part_id = part_ids ? (*part_ids)[pixel] : 0;
      region.u_min = u, region.v_min = v, region.u_max = u + 1, region.v_max = v + 1;
    }
    ++region.area_px;
    region.u_min = std::min(region.u_min, u), region.u_max = std::max(region.u_max, u + 1);
    region.v_min = std::min(region.v_min, v), region.v_max = std::max(region.v_max, v + 1);
  }
  return stats;
}

// Regions of at least `min_area_px`, largest first (ties: part id, then first pixel), at most
// `max_segments`, as segments with masks and world centroids. `names` maps part id -> name.
std::vector<Segment> RankRegions(const Camera& camera, const RgbdFrame& frame,
                                 const Regions& regions, const std::vector<RegionStats>& stats,
                                 int min_area_px, int max_segments,
                                 const std::unordered_map<uint32_t, std::string>* names,
                                 bool border_clear_first = true) {
  std::vector<int> order;
  for (int label = 0; label < regions.count; ++label) {
    if (stats[label].area_px >= min_area_px) order.push_back(label);
  }
  const auto by_area = [&](int a, int b) {
    const RegionStats &sa = stats[a], &sb = stats[b];
    if (sa.area_px != sb.area_px) return sa.area_px > sb.area_px;
    if (sa.part_id != sb.part_id) return sa.part_id < sb.part_id;
    return sa.first_pixel < sb.first_pixel;
  };
  std::sort(order.begin(), order.end(), by_area);
  if (names != nullptr && border_clear_first && static_cast<int>(order.size()) > max_segments) {
    // Which regions get the slots (parts only): walls, floor and table top fill the image's
    // border and come in several pieces, and ranked by area alone they crowd out a handle or a
    // knob. So: first the largest region of every part that stays clear of the image border
    // (objects in view), then the largest region of the other parts, then further regions of
    // a part; by area within each tier. The kept ones are ranked by area as before.
    std::vector<int> tier(regions.count, 2);
    std::unordered_map<uint32_t, bool> part_seen;
    for (const int label : order) {  // largest first
      const RegionStats& r = stats[label];
      if (part_seen[r.part_id]) continue;
      part_seen[r.part_id] = true;
      const bool touches_border =
          r.u_min <= 0 || r.v_min <= 0 || r.u_max >= frame.width || r.v_max >= frame.height;
      tier[label] = touches_border ? 1 : 0;
    }
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return tier[a] < tier[b]; });
    order.resize(max_segments);
    std::sort(order.begin(), order.end(), by_area);
  }
  if (static_cast<int>(order.size()) > max_segments) order.resize(max_segments);

  std::vector<int> segment_of_label(regions.count, -1);
  std::vector<Segment> segments(order.size());
  for (int rank = 0; rank < static_cast<int>(order.size()); ++rank) {
    const RegionStats& region = stats[order[rank]];
    Segment& segment = segments[rank];
    segment_of_label[order[rank]] = rank;
    segment.id = rank;
    segment.part_id = region.part_id;
    if (names) {
      const auto found = names->find(region.part_id);
      segment.name =
          found != names->end() ? found->second : "part_" + std::to_string(region.part_id);
    }
    segment.area_px = region.area_px;
    segment.bbox_px = {region.u_min, region.v_min, region.u_max, region.v_max};
    segment.mask.assign(regions.region_of_pixel.size(), 0);
  }

  std::vector<Eigen::Vector3d> sum_W(segments.size(), Eigen::Vector3d::Zero());
  std::vector<int> depth_pixels(segments.size(), 0);
  for (int pixel = 0; pixel < static_cast<int>(regions.region_of_pixel.size()); ++pixel) {
    const int label = regions.region_of_pixel[pixel];
    if (label < 0 || segment_of_label[label] < 0) continue;
    const int rank = segment_of_label[label];
    segments[rank].mask[pixel] = 1;
    const float depth_m = frame.depth_m[pixel];
    if (HasDepth(depth_m)) {
      const int u = pixel % frame.width, v = pixel / frame.width;
      sum_W[rank] += BackProjectPixel(camera, u + 0.5, v + 0.5, depth_m);
      ++depth_pixels[rank];
    }
  }
  for (size_t rank = 0; rank < segments.size(); ++rank) {
    if (depth_pixels[rank] > 0) segments[rank].centroid_W = sum_W[rank] / depth_pixels[rank];
  }
  return segments;
}

// ---------------------------------------------------------------------------------------------
// 4. auto: graph segmentation of colour and surface normals, split at depth edges, similar
// neighbours and slivers merged. Tuned on the rendered task scenes at 96-192 px.

// The auto source's parameters, tuned on the rendered task scenes (all six views, 96-192 px):
// the largest 20 segments cover over 90% of each view and occlusion boundaries between parts
// are ~98% separated (tests/policy/segments_test.cc measures both).
struct AutoParameters {
  // Felzenszwalb-Huttenlocher graph segmentation (OpenCV ximgproc) of a 6-channel image: RGB
  // (0..255) and the unit surface normal from depth times normal_weight, so that two faces of
  // one colour meeting at 90 degrees differ by ~85, like a clear colour edge. Raw depth is not
  // a channel: its constant gradient on a slanted plane cuts the plane into bands.
  double sigma_px = 0.5;  // Gaussian pre-smoothing of the feature image
  float k = 400.0f;       // Felzenszwalb's scale: larger gives larger regions
  double normal_weight = 60.0;
  // Depth edges: neighbours are never in one region across a step that a smooth surface does
  // not explain. Steps up to small_step_m always pass; steps over max_step_relative of the
  // nearer depth never do; in between, the step in inverse depth (linear in the pixel on a
  // plane) must continue the step beside it on one side to within slope_tolerance (relative),
  // since a table top or a floor at a grazing angle has 2-8 cm steps between rows.
  double small_step_m = 0.02;
  double max_step_relative = 0.1;
  double slope_tolerance = 0.3;
  // Adjacent regions (across a depth-continuous border) whose mean features differ by less
  // than this are merged: the graph cut leaves bands on slow shading gradients.
  double merge_feature_distance = 12.0;
};
constexpr AutoParameters kAuto;

constexpr int kFeatureChannels = 6;  // r, g, b, normal x, y, z (scaled)

// Depth as the auto source sees it.
struct DepthImage {
  int width = 0, height = 0;
  std::vector<float> depth_m;         // 0 where none (also for NaN or negative input)
  std::vector<double> inverse_depth;  // 1/m, 0 where none: linear in (u, v) on a plane
};

DepthImage MakeDepthImage(const RgbdFrame& frame) {
  DepthImage image{frame.width, frame.height, frame.depth_m, {}};
  image.inverse_depth.resize(frame.depth_m.size());
  for (size_t pixel = 0; pixel < frame.depth_m.size(); ++pixel) {
    if (!HasDepth(image.depth_m[pixel])) image.depth_m[pixel] = 0;
    image.inverse_depth[pixel] = image.depth_m[pixel] > 0 ? 1.0 / image.depth_m[pixel] : 0.0;
  }
  return image;
}

// True when neighbours a and b (any of the 8 directions) lie on one surface.
bool DepthContinuous(const DepthImage& image, int a, int b) {
  const double depth_a_m = image.depth_m[a], depth_b_m = image.depth_m[b];
  if ((depth_a_m > 0) != (depth_b_m > 0)) return false;
  if (depth_a_m == 0) return true;  // both without depth
  const double step_m = std::abs(depth_a_m - depth_b_m);
  if (step_m <= kAuto.small_step_m) return true;
  if (step_m > kAuto.max_step_relative * std::min(depth_a_m, depth_b_m)) return false;
  const int width = image.width;
  const int u_a = a % width, v_a = a / width, u_b = b % width, v_b = b / width;
  const int du = u_b - u_a, dv = v_b - v_a;
  const double step = image.inverse_depth[b] - image.inverse_depth[a];
  // Whether the step from `near` to `far` (the next pixel outwards) matches `step`.
  const auto continues = [&](int near, int far_u, int far_v, bool forward) {
    if (far_u < 0 || far_v < 0 || far_u >= width || far_v >= image.height) return false;
    const int far = far_v * width + far_u;
    if (image.inverse_depth[far] == 0) return false;
    const double side = forward ? image.inverse_depth[far] - image.inverse_depth[near]
                                : image.inverse_depth[near] - image.inverse_depth[far];
    return std::abs(step - side) <=
           kAuto.slope_tolerance * std::max(std::abs(step), std::abs(side));
  };
  return continues(a, u_a - du, v_a - dv, /*forward=*/false) ||
         continues(b, u_b + du, v_b + dv, /*forward=*/true);
}

// [height, width, 6] float features: RGB and the scaled surface normal in camera axes (0 where
// no depth). The normal comes from the back-projected neighbours on the same surface.
cv::Mat FeatureImage(const Camera& camera, const RgbdFrame& frame, const DepthImage& depth) {
  const int width = frame.width, height = frame.height;
  const auto point_C = [&](int u, int v) -> Eigen::Vector3d {
    const double depth_m = depth.depth_m[v * width + u];
    return Eigen::Vector3d((u + 0.5 - camera.cx) / camera.fx * depth_m,
                           (v + 0.5 - camera.cy) / camera.fy * depth_m, depth_m);
  };
  // Mean difference to the same-surface neighbours along (du, dv), zero when there is none.
  const auto tangent_C = [&](int u, int v, int du, int dv) -> Eigen::Vector3d {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int count = 0;
    for (const int sign : {1, -1}) {
      const int nu = u + sign * du, nv = v + sign * dv;
      if (nu < 0 || nv < 0 || nu >= width || nv >= height) continue;
      if (!DepthContinuous(depth, v * width + u, nv * width + nu)) continue;
      sum += sign * (point_C(nu, nv) - point_C(u, v));
      ++count;
    }
    return count > 0 ? Eigen::Vector3d(sum / count) : Eigen::Vector3d::Zero();
  };
  cv::Mat features(height, width, CV_32FC(kFeatureChannels));
  for (int v = 0; v < height; ++v) {
    float* row = features.ptr<float>(v);
    for (int u = 0; u < width; ++u) {
      const int pixel = v * width + u;
      float* out = row + kFeatureChannels * u;
      for (int c = 0; c < 3; ++c) out[c] = frame.rgb[3 * pixel + c];
      Eigen::Vector3d normal_C = Eigen::Vector3d::Zero();
      if (depth.depth_m[pixel] > 0) {
        const Eigen::Vector3d cross = tangent_C(u, v, 1, 0).cross(tangent_C(u, v, 0, 1));
        if (cross.norm() > 0) normal_C = cross.normalized();
      }
      for (int c = 0; c < 3; ++c)
        out[3 + c] = static_cast<float>(normal_C[c] * kAuto.normal_weight);
    }
  }
  return features;
}

// Adjacent regions across depth-continuous borders, with areas and feature sums, merged with
// union-find.
class RegionGraph {
 public:
  RegionGraph(const Regions& regions, const cv::Mat& features, const DepthImage& depth)
      : regions_(regions),
        parent_(regions.count),
        area_(regions.count, 0),
        feature_sum_(regions.count, FeatureVector::Zero()),
        borders_(regions.count) {
    std::iota(parent_.begin(), parent_.end(), 0);
    const int width = depth.width, height = depth.height;
    for (int v = 0; v < height; ++v) {
      const float* row = features.ptr<float>(v);
      for (int u = 0; u < width; ++u) {
        const int pixel = v * width + u;
        const int label = regions.region_of_pixel[pixel];
        if (label < 0) continue;
        ++area_[label];
        for (int c = 0; c < kFeatureChannels; ++c) {
          feature_sum_[label][c] += row[kFeatureChannels * u + c];
        }
        // The forward half of the 8-neighbourhood: each pair once.
        constexpr int kForward[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
        for (const auto& offset : kForward) {
          const int nu = u + offset[0], nv = v + offset[1];
          if (nu < 0 || nu >= width || nv >= height) continue;
          const int other = regions.region_of_pixel[nv * width + nu];
          if (other < 0 || other == label || !DepthContinuous(depth, pixel, nv * width + nu)) {
            continue;
          }
          ++borders_[label][other];
          ++borders_[other][label];
        }
      }
    }
  }

  // Repeatedly merges the most similar adjacent pair while their mean features are closer
  // than `max_distance`.
  void MergeSimilar(double max_distance) {
    for (bool merged = true; merged;) {
      merged = false;
      std::vector<std::tuple<double, int, int>> candidates;  // distance, region, region
      for (int label = 0; label < regions_.count; ++label) {
        if (Find(label) != label) continue;
        for (const auto& [other, length] : borders_[label]) {
          const int root = Find(other);
          if (root <= label) continue;
          const double distance = (Mean(label) - Mean(root)).norm();
          if (distance < max_distance) candidates.emplace_back(distance, label, root);
        }
      }
      std::sort(candidates.begin(), candidates.end());
      for (const auto& [distance, a, b] : candidates) {
        const int root_a = Find(a), root_b = Find(b);
        if (root_a == root_b || (Mean(root_a) - Mean(root_b)).norm() >= max_distance) continue;
        Join(root_a, root_b);
        merged = true;
      }
    }
  }

  // Joins each region below `min_area_px` into the neighbour it shares the longest border
  // with, smallest first. One with no depth-continuous neighbour (an isolated sliver) stays
  // and is dropped by the area filter later.
  void MergeSmall(int min_area_px) {
    std::vector<int> by_area(regions_.count);
    std::iota(by_area.begin(), by_area.end(), 0);
    std::stable_sort(by_area.begin(), by_area.end(),
                     [&](int a, int b) { return area_[a] < area_[b]; });
    for (const int label : by_area) {
      if (Find(label) != label || area_[label] >= min_area_px) continue;
      int best = -1, best_length = 0;
      for (const auto& [other, length] : borders_[label]) {
        const int root = Find(other);
        if (root != label && length > best_length) best = root, best_length = length;
      }
      if (best >= 0) Join(best, label);
    }
  }

  // The merged regions, numbered in raster order of their first pixel.
  Regions Relabel() {
    Regions merged;
    merged.region_of_pixel.assign(regions_.region_of_pixel.size(), -1);
    std::vector<int> dense(regions_.count, -1);
    for (size_t pixel = 0; pixel < regions_.region_of_pixel.size(); ++pixel) {
      const int label = regions_.region_of_pixel[pixel];
      if (label < 0) continue;
      const int root = Find(label);
      if (dense[root] < 0) dense[root] = merged.count++;
      merged.region_of_pixel[pixel] = dense[root];
    }
    return merged;
  }

 private:
  using FeatureVector = Eigen::Matrix<double, kFeatureChannels, 1>;

  int Find(int label) {
    while (parent_[label] != label) label = parent_[label] = parent_[parent_[label]];
    return label;
  }
  FeatureVector Mean(int root) const { return feature_sum_[root] / area_[root]; }
  // Joins root `from` into root `into`. Borders are summed per neighbour id; stale ids are
  // resolved with Find when read.
  void Join(int into, int from) {
    parent_[from] = into;
    area_[into] += area_[from];
    feature_sum_[into] += feature_sum_[from];
    for (const auto& [other, length] : borders_[from]) borders_[into][other] += length;
    borders_[from].clear();
  }

  const Regions& regions_;
  std::vector<int> parent_;
  std::vector<int> area_;
  std::vector<FeatureVector> feature_sum_;
  std::vector<std::map<int, int>> borders_;  // neighbour label -> border pixel pairs
};

}  // namespace

// ---------------------------------------------------------------------------------------------
// 5. parts / auto / vlm

const char* SegmentSourceName(SegmentSource source) {
  switch (source) {
    case SegmentSource::kParts:
      return "parts";
    case SegmentSource::kAuto:
      return "auto";
    case SegmentSource::kVlm:
      return "vlm";
  }
  return "?";
}

SegmentSource ParseSegmentSource(const std::string& name) {
  for (const SegmentSource source :
       {SegmentSource::kParts, SegmentSource::kAuto, SegmentSource::kVlm}) {
    if (name == SegmentSourceName(source)) return source;
  }
  throw InputError("unknown segment source '" + name + "' (known: parts, auto, vlm)");
}

std::vector<Segment> ExtractPartSegments(const Camera& camera, const RgbdFrame& frame,
                                         const std::vector<SegmentInfo>& parts,
                                         const SegmentOptions& options) {
  CheckOptions(options);
  CheckFrame(camera, frame, /*needs_rgb=*/false, /*needs_part_ids=*/true);
  std::unordered_map<uint32_t, std::string> names;
  for (const SegmentInfo& part : parts) names.emplace(part.id, part.name);  // first one wins
  const std::vector<uint32_t>& part_id = frame.part_id;
  const Regions regions = LabelConnectedRegions(
      frame.width, frame.height, [&](int pixel) { return part_id[pixel] != 0; },
      [&](int a, int b) { return part_id[a] == part_id[b]; });
  return RankRegions(camera, frame, regions, CalcRegionStats(regions, frame.width, &part_id),
                     MinAreaPx(options, frame.width, frame.height), options.max_segments, &names,
                     options.border_clear_first);
}

std::vector<Segment> ExtractAutoSegments(const Camera& camera, const RgbdFrame& frame,
                                         const SegmentOptions& options) {
  CheckOptions(options);
  CheckFrame(camera, frame, /*needs_rgb=*/true, /*needs_part_ids=*/false);
  const int min_area_px = MinAreaPx(options, frame.width, frame.height);
  const DepthImage depth = MakeDepthImage(frame);
  const cv::Mat features = FeatureImage(camera, frame, depth);

  // Colour and normals -> graph regions (CV_32SC1 labels).
  cv::Mat graph_labels;
  cv::ximgproc::segmentation::createGraphSegmentation(kAuto.sigma_px, kAuto.k, min_area_px)
      ->processImage(features, graph_labels);
  // Graph regions, split where they cross a depth edge.
  const Regions split = LabelConnectedRegions(
      frame.width, frame.height, [](int) { return true; },
      [&](int a, int b) {
        return graph_labels.at<int>(a) == graph_labels.at<int>(b) && DepthContinuous(depth, a, b);
      });
  // Bands of one surface joined, then slivers folded into a neighbour.
  RegionGraph graph(split, features, depth);
  graph.MergeSimilar(kAuto.merge_feature_distance);
  graph.MergeSmall(min_area_px);
  const Regions regions = graph.Relabel();
  return RankRegions(camera, frame, regions, CalcRegionStats(regions, frame.width, nullptr),
                     min_area_px, options.max_segments, nullptr);
}

std::vector<Segment> FilterGoalSegments(const std::vector<Segment>& segments,
                                        const std::vector<std::string>& goal_part_names) {
  std::vector<Segment> goal_segments;
  for (const Segment& segment : segments) {
    if (std::find(goal_part_names.begin(), goal_part_names.end(), segment.name) ==
        goal_part_names.end()) {
      continue;
    }
    goal_segments.push_back(segment);
    goal_segments.back().id = static_cast<int>(goal_segments.size()) - 1;
  }
  return goal_segments;
}

std::vector<std::vector<Segment>> ExtractSegments(SegmentSource source,
                                                  const std::vector<Camera>& cameras,
                                                  const std::vector<RgbdFrame>& frames,
                                                  const std::vector<SegmentInfo>& parts,
                                                  const std::vector<std::string>& goal_part_names,
                                                  const SegmentOptions& options) {
  if (cameras.size() != frames.size()) {
    throw InputError("segments: " + std::to_string(cameras.size()) + " cameras but " +
                     std::to_string(frames.size()) + " frames");
  }
  CheckOptions(options);
  std::vector<std::vector<Segment>> views;
  views.reserve(cameras.size());
  for (size_t view = 0; view < cameras.size(); ++view) {
    switch (source) {
      case SegmentSource::kParts:
        views.push_back(ExtractPartSegments(cameras[view], frames[view], parts, options));
        break;
      case SegmentSource::kAuto:
        views.push_back(ExtractAutoSegments(cameras[view], frames[view], options));
        break;
      case SegmentSource::kVlm: {
        // Filter all regions, then keep the largest: a goal part ranked below the first
        // max_segments of the whole image is still found (as a detector would find it).
        SegmentOptions all_regions = options;
        all_regions.max_segments = std::numeric_limits<int>::max();
        std::vector<Segment> goal_segments = FilterGoalSegments(
            ExtractPartSegments(cameras[view], frames[view], parts, all_regions), goal_part_names);
        if (static_cast<int>(goal_segments.size()) > options.max_segments) {
          goal_segments.resize(options.max_segments);
        }
        views.push_back(std::move(goal_segments));
        break;
      }
    }
  }
  return views;
}

int DownsampleFactor(int frame_px, int network_px) {
  if (network_px <= 0 || frame_px <= network_px || frame_px % network_px != 0) return 1;
  return frame_px / network_px;
}

void DownsampleView(int factor, Camera* camera, RgbdFrame* frame, std::vector<Segment>* segments) {
  GOS_CHECK(camera != nullptr && frame != nullptr && segments != nullptr && factor >= 1);
  if (factor == 1) return;
  const int w = frame->width, h = frame->height;
  if (w % factor != 0 || h % factor != 0 || camera->width != w || camera->height != h) {
    throw InputError("camera '" + camera->name + "': a " + std::to_string(w) + "x" +
                     std::to_string(h) + " frame cannot be shrunk by " + std::to_string(factor));
  }
  const int W = w / factor, H = h / factor;
  const size_t pixels = static_cast<size_t>(W) * H;
  RgbdFrame small;
  small.width = W;
  small.height = H;
  if (!frame->rgb.empty()) small.rgb.assign(pixels * 3, 0);
  if (!frame->depth_m.empty()) small.depth_m.assign(pixels, 0.0f);
  if (!frame->part_id.empty()) small.part_id.assign(pixels, 0);
  for (int V = 0; V < H; ++V) {
    for (int U = 0; U < W; ++U) {
      const size_t out = static_cast<size_t>(V) * W + U;
      int rgb_sum[3] = {0, 0, 0};
      double depth_sum = 0;
      int depth_hits = 0;
      for (int dv = 0; dv < factor; ++dv) {
        for (int du = 0; du < factor; ++du) {
          const size_t in = static_cast<size_t>(V * factor + dv) * w + (U * factor + du);
          if (!frame->rgb.empty()) {
            for (int c = 0; c < 3; ++c) rgb_sum[c] += frame->rgb[in * 3 + c];
          }
          if (!frame->depth_m.empty() && HasDepth(frame->depth_m[in])) {
            depth_sum += frame->depth_m[in];
            ++depth_hits;
          }
        }
      }
      const int block = factor * factor;
      if (!small.rgb.empty()) {
        for (int c = 0; c < 3; ++c) {
          small.rgb[out * 3 + c] = static_cast<uint8_t>((rgb_sum[c] + block / 2) / block);
        }
      }
      if (!small.depth_m.empty() && depth_hits > 0) {
        small.depth_m[out] = static_cast<float>(depth_sum / depth_hits);
      }
      if (!small.part_id.empty()) {
        small.part_id[out] = frame->part_id[static_cast<size_t>(V * factor) * w + U * factor];
      }
    }
  }
  for (Segment& segment : *segments) {
    std::vector<uint8_t> mask(pixels, 0);
    int area = 0, x0 = W, y0 = H, x1 = 0, y1 = 0;
    for (int v = segment.bbox_px[1]; v < segment.bbox_px[3]; ++v) {
      for (int u = segment.bbox_px[0]; u < segment.bbox_px[2]; ++u) {
        if (!segment.mask[static_cast<size_t>(v) * w + u]) continue;
        uint8_t& m = mask[static_cast<size_t>(v / factor) * W + u / factor];
        if (m) continue;
        m = 1;
        ++area;
        x0 = std::min(x0, u / factor);
        y0 = std::min(y0, v / factor);
        x1 = std::max(x1, u / factor + 1);
        y1 = std::max(y1, v / factor + 1);
      }
    }
    segment.mask = std::move(mask);
    segment.area_px = area;
    segment.bbox_px = {x0, y0, x1, y1};
  }
  *frame = std::move(small);
  camera->width = W;
  camera->height = H;
  camera->fx /= factor;
  camera->fy /= factor;
  camera->cx /= factor;
  camera->cy /= factor;
}

GoalPartCoverage MeasureGoalPartCoverage(const std::vector<RgbdFrame>& visibility_frames,
                                         const std::vector<SegmentInfo>& parts,
                                         const std::vector<std::string>& goal_part_names,
                                         const std::vector<std::vector<Segment>>& segments,
                                         int min_visible_px, int views) {
  GoalPartCoverage coverage;
  const int n = std::min(
      {views, static_cast<int>(visibility_frames.size()), static_cast<int>(segments.size())});
  for (const std::string& goal : goal_part_names) {
    std::unordered_set<uint32_t> ids;
    for (const SegmentInfo& part : parts) {
      if (part.name == goal) ids.insert(part.id);
    }
    for (int v = 0; v < n; ++v) {
      int pixels = 0;
      for (const uint32_t id : visibility_frames[v].part_id) pixels += ids.count(id) ? 1 : 0;
      if (pixels < min_visible_px) continue;
      ++coverage.visible;
      const bool owned = std::any_of(segments[v].begin(), segments[v].end(),
                                     [&](const Segment& segment) { return segment.name == goal; });
      coverage.owned += owned ? 1 : 0;
    }
  }
  return coverage;
}

}  // namespace gos
