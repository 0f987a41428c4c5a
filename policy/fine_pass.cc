#include "policy/fine_pass.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <Eigen/Geometry>

#include "base/error.h"
#include "policy/relevance.h"
#include "policy/training_data.h"

namespace gos {

namespace {

template <typename T>
std::vector<T> CropChannels(const std::vector<T>& image, int width, int channels,
                            const std::array<int, 4>& window) {
  const int w = window[2] - window[0], h = window[3] - window[1];
  std::vector<T> out(static_cast<size_t>(w) * h * channels);
  for (int y = 0; y < h; ++y) {
    const auto first =
        image.begin() + ((static_cast<size_t>(window[1] + y) * width + window[0]) * channels);
    std::copy(first, first + static_cast<size_t>(w) * channels,
              out.begin() + static_cast<size_t>(y) * w * channels);
  }
  return out;
}

}  // namespace

std::array<int, 4> FineWindow(const Camera& camera, int zoom, const Eigen::Vector3d& p_W) {
  if (camera.width != camera.height) {
    throw InputError("camera '" + camera.name + "': the fine pass needs a square view (" +
                     std::to_string(camera.width) + " x " + std::to_string(camera.height) + ")");
  }
  if (zoom < 1 || camera.width % zoom != 0) {
    throw InputError("camera '" + camera.name + "': a " + std::to_string(camera.width) +
                     " px view cannot be zoomed " + std::to_string(zoom) + "x (not a divisor)");
  }
  const int size = camera.width / zoom;
  double u = camera.width / 2.0, v = camera.height / 2.0;
  const Eigen::Vector3d p_C = camera.X_WorldCamera.inverse() * p_W;
  if (p_C.z() > 1e-6) {
    u = camera.fx * p_C.x() / p_C.z() + camera.cx;
    v = camera.fy * p_C.y() / p_C.z() + camera.cy;
  }
  // Clamp before rounding: a point far outside the view (or a huge u) must not overflow int.
  const auto corner = [&](double centre, int extent) {
    const double first = std::clamp(centre - size / 2.0, 0.0, static_cast<double>(extent - size));
    return static_cast<int>(std::lround(first));
  };
  const int x0 = corner(u, camera.width), y0 = corner(v, camera.height);
  return {x0, y0, x0 + size, y0 + size};
}

void CheckFinePassCameraSize(int camera_px, int zoom, int network_px) {
  if (zoom < 1 || network_px < 1 || camera_px % zoom != 0 || (camera_px / zoom) % network_px != 0) {
    throw InputError("the second pass (fine_zoom " + std::to_string(zoom) + ") reads " +
                     std::to_string(network_px) + " px windows of renders " + std::to_string(zoom) +
                     "x as large; " + std::to_string(camera_px) +
                     " px cameras do not give them (render at " +
                     std::to_string(zoom * network_px) + " px or a multiple)");
  }
}

PolicyView MakeFineView(const Camera& camera, const RgbdFrame& frame,
                        const Eigen::Vector3d& center_W, int zoom, int network_px,
                        const ViewSegmenter& segmenter) {
  const std::string where = "camera '" + camera.name + "': ";
  const size_t pixels = static_cast<size_t>(frame.width) * frame.height;
  if (frame.width != camera.width || frame.height != camera.height ||
      frame.rgb.size() != pixels * 3 || frame.depth_m.size() != pixels) {
    throw InputError(where + "frame does not fit its camera (" + std::to_string(frame.width) +
                     " x " + std::to_string(frame.height) + ")");
  }
  const std::array<int, 4> window = FineWindow(camera, zoom, center_W);
  const int size = window[2] - window[0];
  if (network_px <= 0 || size % network_px != 0) {
    throw InputError(where + "the fine window of " + std::to_string(size) +
                     " px is not a multiple of the network's " + std::to_string(network_px) +
                     " px");
  }
  PolicyView view;
  view.camera = camera;
  view.camera.width = view.camera.height = size;
  view.camera.cx -= window[0];
  view.camera.cy -= window[1];
  view.frame.width = view.frame.height = size;
  view.frame.rgb = CropChannels(frame.rgb, frame.width, 3, window);
  view.frame.depth_m = CropChannels(frame.depth_m, frame.width, 1, window);
  const bool has_parts = frame.part_id.size() == pixels;
  if (has_parts) view.frame.part_id = CropChannels(frame.part_id, frame.width, 1, window);
  if (segmenter.source) {
    if (*segmenter.source != SegmentSource::kAuto && !has_parts) {
      throw InputError(where + "the fine pass's segments need the frame's part ids");
    }
    view.segments = ExtractSegments(*segmenter.source, {view.camera}, {view.frame}, segmenter.parts,
                                    segmenter.goal_part_names, segmenter.options)
                        .at(0);
  }
  DownsampleView(size / network_px, &view.camera, &view.frame, &view.segments);
  if (segmenter.relevance) {
    view.relevance = GoalRelevanceMap(view.frame, segmenter.parts, segmenter.goal_part_names);
  }
  std::vector<uint32_t>().swap(view.frame.part_id);
  return view;
}

Eigen::Vector3d FineWindowJitter(uint64_t seed, double sigma_m) {
  if (sigma_m <= 0) return Eigen::Vector3d::Zero();
  // Box-Muller over SplitMix64 draws: the same offsets on every standard library.
  const auto uniform = [&](uint64_t k) {
    return (static_cast<double>(MixSeed(seed, k) >> 11) + 0.5) * 0x1.0p-53;  // (0, 1)
  };
  Eigen::Vector3d offset;
  for (int axis = 0; axis < 3; ++axis) {
    const double normal =
        std::sqrt(-2 * std::log(uniform(2 * axis))) * std::cos(2 * M_PI * uniform(2 * axis + 1));
    offset[axis] = std::clamp(normal * sigma_m, -3 * sigma_m, 3 * sigma_m);
  }
  return offset;
}

}  // namespace gos
