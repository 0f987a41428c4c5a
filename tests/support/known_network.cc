#include "tests/support/known_network.h"

#include <algorithm>
#include <array>

#include "engine/image_io.h"

namespace gos::testing {

Trace MakeKnownStep() {
  TraceView view;
  view.camera = "front";
  view.width = view.height = kKnownViewSide;
  PngImage rgb{kKnownViewSide, kKnownViewSide, 3, 8, {}};
  PngImage depth{kKnownViewSide, kKnownViewSide, 1, 16, {}};
  const char* names[] = {"oven/handle", "room/floor", "room/wall"};
  const int areas[] = {4 * kKnownViewSide, 8 * kKnownViewSide, 4 * kKnownViewSide};
  const std::array<int, 4> boxes[] = {
      {0, 0, 4, kKnownViewSide}, {8, 0, kKnownViewSide, kKnownViewSide}, {4, 0, 8, kKnownViewSide}};
  for (int s = 0; s < 3; ++s) view.segments.push_back({s, names[s], areas[s], boxes[s]});
  for (int y = 0; y < kKnownViewSide; ++y) {
    for (int x = 0; x < kKnownViewSide; ++x) {
      const int label = x < 4 ? 0 : x < 8 ? 2 : 1;
      view.labels.push_back(label);
      const uint8_t red = label == 0 ? 250 : label == 1 ? 60 : 0;
      rgb.samples.insert(rgb.samples.end(), {red, 10, 10});
      depth.samples.push_back(static_cast<uint16_t>(1000 + x));
    }
  }
  view.rgb_png = EncodePngBytes(rgb, "rgb");
  view.depth_png = EncodePngBytes(depth, "depth");
  TraceBlock prune;
  prune.kind = BlockKind::kPrune;
  prune.tokens = {{{1}, 0.6}, {{2}, 0.4}};
  prune.pruned = {{0, {0}, 0.1}};
  view.blocks = {prune};
  Trace step;
  step.model = "prune";
  step.step = 4;
  step.language = "open the oven";
  step.views = {view};
  return step;
}

StepInput MakeKnownInput() {
  StepInput input;
  input.step = 4;
  input.proprio = {0, -0.78, 0, -2.35, 0, 1.57, 0.78, 0.04, 0.04};
  input.cameras = {{"front", 20, 20, 8, 8, Eigen::Matrix4d::Identity()}};
  return input;
}

PolicySampleOutput KnownNetwork(const PolicySample& sample) {
  const PolicyView& view = sample.views.at(0);
  int best = -1;
  double best_red = -1, best_u = 0, best_v = 0;
  for (size_t s = 0; s < view.segments.size(); ++s) {
    double red = 0, u = 0, v = 0;
    int count = 0;
    for (int p = 0; p < view.frame.width * view.frame.height; ++p) {
      if (!view.segments[s].mask[p]) continue;
      red += view.frame.rgb[p * 3];
      u += p % view.frame.width + 0.5;
      v += p / view.frame.width + 0.5;
      ++count;
    }
    if (count > 0 && red / count > best_red) {
      best = static_cast<int>(s), best_red = red / count, best_u = u / count, best_v = v / count;
    }
  }
  PolicySampleOutput out;
  out.heatmap_size = kKnownHeatmapSide;
  out.heatmaps = {std::vector<float>(kKnownHeatmapSide * kKnownHeatmapSide, 0.0f)};
  if (best >= 0) {
    out.action.target_W = Eigen::Vector3d(best_u / 100, best_v / 100, 0);
    out.heatmaps[0][static_cast<int>(best_v / 4) * kKnownHeatmapSide +
                    static_cast<int>(best_u / 4)] = 1;
  }
  return out;
}

PolicySampleOutput PruningNetwork(const PolicySample& sample) {
  PolicySample pruned = sample;
  std::vector<Segment>& segments = pruned.views.at(0).segments;
  const std::vector<int>& forced = sample.views.at(0).forced_kept_segment_ids;
  for (size_t s = 0; s < segments.size(); ++s) {
    if (segments[s].name == "oven/handle" &&
        std::find(forced.begin(), forced.end(), segments[s].id) == forced.end()) {
      segments.erase(segments.begin() + static_cast<std::ptrdiff_t>(s));
      break;
    }
  }
  return KnownNetwork(pruned);
}

}  // namespace gos::testing
