// The on-disk observation format of `gos render` (and of demonstration keyframes):
// per camera NAME_rgb.png (8-bit RGB), NAME_depth.png (16-bit z-depth, mm, 0 = no hit),
// NAME_seg.png (16-bit part id, 0 = none); cameras.json; segments.json. See DESIGN.md.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "engine/render_model.h"

namespace gos {

// {"NAME": {"width", "height", "K": 3x3 rows, "world_from_camera": 4x4 rows (OpenCV axes,
// metres)}, ...} in camera order.
std::string CamerasJson(const std::vector<Camera>& cameras);

// {"ID": {"name", "object", "role"}, ...} for every part of the model.
std::string SegmentsJson(const RenderModel& model);

// Writes every file of one observation into `dir` (created if needed), each atomically.
void WriteObservation(const std::filesystem::path& dir, const std::vector<Camera>& cameras,
                      const std::vector<RgbdFrame>& frames, const RenderModel& model);

}  // namespace gos
