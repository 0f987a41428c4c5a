#include "policy/relevance.h"

#include <algorithm>
#include <cmath>
#include <unordered_set>

#include "base/error.h"
#include "engine/image_io.h"

namespace gos {

namespace {

constexpr int kGrid = kClipPatchGrid;

// [1 2 1] / 4 along one axis of a kGrid x kGrid map, the weights renormalised at the border.
std::vector<float> BlurAxis(const std::vector<float>& map, bool along_rows) {
  std::vector<float> out(map.size(), 0.0f);
  for (int row = 0; row < kGrid; ++row) {
    for (int col = 0; col < kGrid; ++col) {
      double sum = 0, weight = 0;
      for (int d = -1; d <= 1; ++d) {
        const int r = along_rows ? row : row + d, c = along_rows ? col + d : col;
        if (r < 0 || r >= kGrid || c < 0 || c >= kGrid) continue;
        const double w = d == 0 ? 2.0 : 1.0;
        sum += w * map[r * kGrid + c];
        weight += w;
      }
      out[row * kGrid + col] = static_cast<float>(sum / weight);
    }
  }
  return out;
}

}  // namespace

std::vector<float> CoarseGoalRelevance(const RgbdFrame& frame,
                                       const std::vector<SegmentInfo>& parts,
                                       const std::vector<std::string>& goal_part_names) {
  const int width = frame.width, height = frame.height;
  if (width <= 0 || height <= 0 ||
      frame.part_id.size() != static_cast<size_t>(width) * static_cast<size_t>(height)) {
    return {};
  }
  std::unordered_set<uint32_t> goal_ids;
  for (const SegmentInfo& part : parts) {
    if (std::find(goal_part_names.begin(), goal_part_names.end(), part.name) !=
        goal_part_names.end()) {
      goal_ids.insert(part.id);
    }
  }
  std::vector<float> cells(kGrid * kGrid, 0.0f);
  for (int row = 0; row < kGrid; ++row) {
    const int y0 = row * height / kGrid, y1 = std::max(y0 + 1, (row + 1) * height / kGrid);
    for (int col = 0; col < kGrid; ++col) {
      const int x0 = col * width / kGrid, x1 = std::max(x0 + 1, (col + 1) * width / kGrid);
      int on_goal = 0, pixels = 0;
      for (int y = y0; y < std::min(y1, height); ++y) {
        for (int x = x0; x < std::min(x1, width); ++x) {
          ++pixels;
          on_goal += goal_ids.count(frame.part_id[static_cast<size_t>(y) * width + x]) ? 1 : 0;
        }
      }
      const double fraction = pixels > 0 ? static_cast<double>(on_goal) / pixels : 0.0;
      cells[row * kGrid + col] =
          static_cast<float>(std::min(1.0, kRelevanceCellSaturation * fraction));
    }
  }
  cells = BlurAxis(BlurAxis(cells, true), false);
  const float peak = *std::max_element(cells.begin(), cells.end());
  if (peak > 0) {
    for (float& cell : cells) cell /= peak;
  }
  return cells;
}

std::vector<float> UpsampleRelevance(const std::vector<float>& coarse, int grid, int width,
                                     int height) {
  std::vector<float> map(static_cast<size_t>(width) * height, 0.0f);
  if (grid <= 0 || coarse.size() != static_cast<size_t>(grid) * grid) return map;
  for (int y = 0; y < height; ++y) {
    // The pixel centre in cell units, cell centres at integer + 0.5.
    const double fy = std::clamp((y + 0.5) * grid / height - 0.5, 0.0, grid - 1.0);
    const int r0 = static_cast<int>(fy), r1 = std::min(r0 + 1, grid - 1);
    const double ay = fy - r0;
    for (int x = 0; x < width; ++x) {
      const double fx = std::clamp((x + 0.5) * grid / width - 0.5, 0.0, grid - 1.0);
      const int c0 = static_cast<int>(fx), c1 = std::min(c0 + 1, grid - 1);
      const double ax = fx - c0;
      const double value =
          (1 - ay) * ((1 - ax) * coarse[r0 * grid + c0] + ax * coarse[r0 * grid + c1]) +
          ay * ((1 - ax) * coarse[r1 * grid + c0] + ax * coarse[r1 * grid + c1]);
      map[static_cast<size_t>(y) * width + x] = static_cast<float>(std::clamp(value, 0.0, 1.0));
    }
  }
  return map;
}

std::vector<float> GoalRelevanceMap(const RgbdFrame& frame, const std::vector<SegmentInfo>& parts,
                                    const std::vector<std::string>& goal_part_names) {
  const std::vector<float> coarse = CoarseGoalRelevance(frame, parts, goal_part_names);
  if (coarse.empty()) return {};
  return UpsampleRelevance(coarse, kGrid, frame.width, frame.height);
}

std::vector<float> ReadRelevanceMap(const std::filesystem::path& png, int width, int height) {
  GOS_CHECK(width > 0 && height > 0);
  if (!std::filesystem::is_regular_file(png)) {
    throw InputError(png.string() + ": no relevance map (one grayscale PNG per camera)");
  }
  const PngImage image = ReadPng(png);
  if (image.channels != 1) {
    throw InputError(png.string() + ": a relevance map is one channel (grayscale), not " +
                     std::to_string(image.channels));
  }
  if (image.width % width != 0 || image.height % height != 0 ||
      image.width / width != image.height / height) {
    throw InputError(png.string() + ": " + std::to_string(image.width) + "x" +
                     std::to_string(image.height) + " px is not the view's " +
                     std::to_string(width) + "x" + std::to_string(height) +
                     " or a whole multiple of it");
  }
  const int k = image.width / width;
  const double scale = 1.0 / ((image.bit_depth == 16 ? 65535.0 : 255.0) * k * k);
  std::vector<float> map(static_cast<size_t>(width) * height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      double sum = 0;
      for (int dy = 0; dy < k; ++dy) {
        for (int dx = 0; dx < k; ++dx) sum += image.at(x * k + dx, y * k + dy, 0);
      }
      map[static_cast<size_t>(y) * width + x] = static_cast<float>(sum * scale);
    }
  }
  return map;
}

}  // namespace gos
