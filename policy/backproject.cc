#include "policy/backproject.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "base/error.h"

namespace gos {

Eigen::Vector3d WorkspaceGridPoint(const WorkspaceBox& box, int grid, int ix, int iy, int iz) {
  const Eigen::Vector3d step = (box.max_W - box.min_W) / grid;
  return box.min_W + Eigen::Vector3d(ix + 0.5, iy + 0.5, iz + 0.5).cwiseProduct(step);
}

bool ProjectToHeatmap(const Camera& camera, int heatmap_size, const Eigen::Vector3d& p_W, double* x,
                      double* y) {
  const Eigen::Vector3d p_C = camera.X_WorldCamera.inverse() * p_W;
  if (p_C.z() <= 1e-6) return false;
  const double u = camera.fx * p_C.x() / p_C.z() + camera.cx;
  const double v = camera.fy * p_C.y() / p_C.z() + camera.cy;
  *x = u * heatmap_size / camera.width;
  *y = v * heatmap_size / camera.height;
  return true;
}

double SampleHeatmap(const std::vector<float>& heatmap, int size, double x, double y) {
  const double fx = x - 0.5, fy = y - 0.5;  // in cell-centre units
  if (!(fx >= 0 && fy >= 0 && fx <= size - 1 && fy <= size - 1)) return 0;
  const int x0 = std::min(static_cast<int>(fx), size - 1);
  const int y0 = std::min(static_cast<int>(fy), size - 1);
  const int x1 = std::min(x0 + 1, size - 1), y1 = std::min(y0 + 1, size - 1);
  const double ax = fx - x0, ay = fy - y0;
  const auto at = [&](int row, int col) { return static_cast<double>(heatmap[row * size + col]); };
  return (1 - ay) * ((1 - ax) * at(y0, x0) + ax * at(y0, x1)) +
         ay * ((1 - ax) * at(y1, x0) + ax * at(y1, x1));
}

std::array<double, 2> HeatmapArgmaxPixel(const std::vector<float>& heatmap, int size,
                                         const Camera& camera) {
  GOS_CHECK(static_cast<int>(heatmap.size()) == size * size);
  int best = 0;
  for (int i = 1; i < size * size; ++i) {
    if (heatmap[i] > heatmap[best]) best = i;
  }
  return {(best % size + 0.5) * camera.width / size, (best / size + 0.5) * camera.height / size};
}

BackProjection BackProjectHeatmaps(const std::vector<Camera>& cameras,
                                   const std::vector<std::vector<float>>& heatmaps, int size,
                                   const WorkspaceBox& box, int grid) {
  return BackProjectHeatmapsSlab(cameras, heatmaps, size, box, grid, 0, grid);
}

BackProjection BackProjectHeatmapsSlab(const std::vector<Camera>& cameras,
                                       const std::vector<std::vector<float>>& heatmaps, int size,
                                       const WorkspaceBox& box, int grid, int ix_begin,
                                       int ix_end) {
  GOS_CHECK(cameras.size() == heatmaps.size() && grid > 0 && size > 0);
  GOS_CHECK(0 <= ix_begin && ix_begin < ix_end && ix_end <= grid);
  for (const std::vector<float>& heatmap : heatmaps) {
    GOS_CHECK(static_cast<int>(heatmap.size()) == size * size);
  }
  // Per view: homogeneous heatmap coordinates are affine in the grid indices.
  struct Affine {
    Eigen::Vector3d origin, per_x, per_y, per_z;  // (x*z, y*z, z) at index 0 and per step
  };
  const Eigen::Vector3d step = (box.max_W - box.min_W) / grid;
  std::vector<Affine> affines;
  for (const Camera& camera : cameras) {
    Eigen::Matrix3d scale = Eigen::Matrix3d::Identity();
    scale(0, 0) = static_cast<double>(size) / camera.width;
    scale(1, 1) = static_cast<double>(size) / camera.height;
    const Eigen::Isometry3d X_CameraWorld = camera.X_WorldCamera.inverse();
    const Eigen::Matrix3d P = scale * camera.K() * X_CameraWorld.linear();
    const Eigen::Vector3d t = scale * camera.K() * X_CameraWorld.translation();
    const Eigen::Vector3d p0_W = box.min_W + 0.5 * step;
    affines.push_back(
        {P * p0_W + t, P.col(0) * step.x(), P.col(1) * step.y(), P.col(2) * step.z()});
  }
  BackProjection best;
  best.score = -1;
  std::vector<double> line(grid);  // the summed score along z of one (ix, iy) column
  for (int ix = ix_begin; ix < ix_end; ++ix) {
    for (int iy = 0; iy < grid; ++iy) {
      std::fill(line.begin(), line.end(), 0.0);
      for (size_t view = 0; view < cameras.size(); ++view) {
        const Affine& a = affines[view];
        Eigen::Vector3d h = a.origin + ix * a.per_x + iy * a.per_y;
        for (int iz = 0; iz < grid; ++iz, h += a.per_z) {
          if (h.z() <= 1e-6) continue;
          const double inverse_z = 1.0 / h.z();
          line[iz] += SampleHeatmap(heatmaps[view], size, h.x() * inverse_z, h.y() * inverse_z);
        }
      }
      for (int iz = 0; iz < grid; ++iz) {
        if (line[iz] > best.score) {
          best.score = line[iz];
          best.cell = {ix, iy, iz};
        }
      }
    }
  }
  best.target_W = WorkspaceGridPoint(box, grid, best.cell[0], best.cell[1], best.cell[2]);
  return best;
}

double SampleHeatmapBicubic(const std::vector<float>& heatmap, int size, double x, double y) {
  const double fx = x - 0.5, fy = y - 0.5;  // in cell-centre units
  if (!(fx >= 0 && fy >= 0 && fx <= size - 1 && fy <= size - 1)) return 0;
  const int x0 = std::min(static_cast<int>(fx), size - 1);
  const int y0 = std::min(static_cast<int>(fy), size - 1);
  const double tx = fx - x0, ty = fy - y0;
  // Catmull-Rom weights of the taps at -1, 0, 1, 2.
  const auto weights = [](double t, double w[4]) {
    const double t2 = t * t, t3 = t2 * t;
    w[0] = 0.5 * (-t3 + 2 * t2 - t);
    w[1] = 0.5 * (3 * t3 - 5 * t2 + 2);
    w[2] = 0.5 * (-3 * t3 + 4 * t2 + t);
    w[3] = 0.5 * (t3 - t2);
  };
  double wx[4], wy[4];
  weights(tx, wx);
  weights(ty, wy);
  const auto clamp = [size](int i) { return std::clamp(i, 0, size - 1); };
  double value = 0;
  for (int j = 0; j < 4; ++j) {
    const int row = clamp(y0 - 1 + j);
    double along = 0;
    for (int i = 0; i < 4; ++i) along += wx[i] * heatmap[row * size + clamp(x0 - 1 + i)];
    value += wy[j] * along;
  }
  return value;
}

double HeatmapScoreAt(const std::vector<Camera>& cameras,
                      const std::vector<std::vector<float>>& heatmaps, int size,
                      const Eigen::Vector3d& p_W) {
  GOS_CHECK(cameras.size() == heatmaps.size());
  double score = 0;
  for (size_t view = 0; view < cameras.size(); ++view) {
    double x = 0, y = 0;
    if (ProjectToHeatmap(cameras[view], size, p_W, &x, &y)) {
      score += SampleHeatmapBicubic(heatmaps[view], size, x, y);
    }
  }
  return score;
}

BackProjection RefineBackProjection(const std::vector<Camera>& cameras,
                                    const std::vector<std::vector<float>>& heatmaps, int size,
                                    const WorkspaceBox& box, int grid,
                                    const BackProjection& coarse) {
  GOS_CHECK(cameras.size() == heatmaps.size() && grid > 0 && size > 0);
  const Eigen::Vector3d cell = (box.max_W - box.min_W) / grid;
  BackProjection best = coarse;
  best.score = HeatmapScoreAt(cameras, heatmaps, size, coarse.target_W);
  Eigen::Vector3d spacing = cell / 4;  // 9 points span +-1 cell
  for (int level = 0; level < 2; ++level, spacing /= 4) {
    const Eigen::Vector3d centre = best.target_W;
    for (int i = -4; i <= 4; ++i) {
      for (int j = -4; j <= 4; ++j) {
        for (int k = -4; k <= 4; ++k) {
          const Eigen::Vector3d p_W = (centre + Eigen::Vector3d(i, j, k).cwiseProduct(spacing))
                                          .cwiseMax(box.min_W)
                                          .cwiseMin(box.max_W);
          const double score = HeatmapScoreAt(cameras, heatmaps, size, p_W);
          if (score > best.score) {
            best.score = score;
            best.target_W = p_W;
          }
        }
      }
    }
  }
  return best;
}

}  // namespace gos
