// Translation from per-view heatmaps (after RVT): every point of a regular 3D grid over the
// workspace is projected into each view, the view's heatmap (probabilities) is sampled there
// bilinearly (0 outside the image or behind the camera), the samples are summed over the
// views, and the best point is the translation. Torch-free.
//
// Heatmap convention: a view's heatmap is size x size cells over its whole image, row-major,
// row 0 at the top; cell (row, col) covers image pixels [col, col+1) x [row, row+1) scaled by
// width / size and height / size, its centre at ((col + 0.5) * width / size, ...).
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "engine/render_model.h"

namespace gos {

// The translation workspace, world frame (m): the table top is z = 0.75, the robot base at
// (-0.3, 0, 0.75); the box spans the reachable space above the table in front of the robot.
struct WorkspaceBox {
  Eigen::Vector3d min_W{-0.15, -0.55, 0.75};
  Eigen::Vector3d max_W{0.75, 0.55, 1.55};
};

// Centre of grid cell (ix, iy, iz) of a grid with `grid` cells per axis.
Eigen::Vector3d WorkspaceGridPoint(const WorkspaceBox& box, int grid, int ix, int iy, int iz);

// The continuous heatmap coordinates (x right, y down, in cells; a cell's centre is at +0.5) of
// world point p_W in `camera`; false when the point is not in front of the camera.
bool ProjectToHeatmap(const Camera& camera, int heatmap_size, const Eigen::Vector3d& p_W, double* x,
                      double* y);

// Bilinear sample of a heatmap [size * size] at continuous coordinates (x, y) as above; 0 when
// the point lies outside the cell centres' span (as RVT does).
double SampleHeatmap(const std::vector<float>& heatmap, int size, double x, double y);

// The image pixel (u right, v down) of the centre of a heatmap's highest cell.
std::array<double, 2> HeatmapArgmaxPixel(const std::vector<float>& heatmap, int size,
                                         const Camera& camera);

struct BackProjection {
  Eigen::Vector3d target_W = Eigen::Vector3d::Zero();
  double score = 0;                  // summed heatmap probability at the point
  std::array<int, 3> cell{0, 0, 0};  // ix, iy, iz
};

// The grid point with the highest summed heatmap value; ties go to the lowest (ix, iy, iz) in
// x-major order. cameras[v] and heatmaps[v] ([size * size]) pair up.
BackProjection BackProjectHeatmaps(const std::vector<Camera>& cameras,
                                   const std::vector<std::vector<float>>& heatmaps, int size,
                                   const WorkspaceBox& box, int grid);

// The same over the slab ix in [ix_begin, ix_end) of the grid, so that slabs can run in
// parallel; the best of the slabs (the lowest slab on a tie) is the whole grid's answer.
BackProjection BackProjectHeatmapsSlab(const std::vector<Camera>& cameras,
                                       const std::vector<std::vector<float>>& heatmaps, int size,
                                       const WorkspaceBox& box, int grid, int ix_begin, int ix_end);

// Sub-cell refinement of a grid answer (coarse-to-fine, after RVT-2): around `coarse`, a
// 9 x 9 x 9 lattice spanning +-1 coarse cell is scored with the views' heatmaps interpolated
// bicubically (Catmull-Rom: unlike bilinear sampling its maximum is not tied to the cell
// centres, so a Gaussian-shaped peak is found between them), then a second lattice at a
// quarter of that spacing around the best point: 1/16 cell at the end (1.8 mm of the
// default 32-cell grid). The result stays inside `box`.
BackProjection RefineBackProjection(const std::vector<Camera>& cameras,
                                    const std::vector<std::vector<float>>& heatmaps, int size,
                                    const WorkspaceBox& box, int grid,
                                    const BackProjection& coarse);

// The views' heatmaps summed at world point p_W, each sampled bicubically (as the refinement
// scores its lattice; a view the point is behind adds 0).
double HeatmapScoreAt(const std::vector<Camera>& cameras,
                      const std::vector<std::vector<float>>& heatmaps, int size,
                      const Eigen::Vector3d& p_W);

// Catmull-Rom sample of a heatmap at continuous coordinates (x, y) (cell centres at +0.5),
// clamped at the border; 0 when the point lies outside the cell centres' span.
double SampleHeatmapBicubic(const std::vector<float>& heatmap, int size, double x, double y);

}  // namespace gos
