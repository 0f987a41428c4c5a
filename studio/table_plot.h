// table1.png of `gos table` (policy/table.h): success against GFLOPs, the paper's efficiency
// plot. One marker per row and variant: canonical a filled disc, challenging a hollow square,
// both in the row's colour and joined by a thin line; the row's label beside the canonical
// marker. x is log-scaled GFLOPs, y success in %. Rows without results are left out.
#pragma once

#include <filesystem>
#include <vector>

#include "policy/table.h"
#include "studio/overlay.h"

namespace gos {

RgbImage DrawTable1Plot(const std::vector<TableRowResult>& rows, int width_px = 720,
                        int height_px = 480);

// DrawTable1Plot written as an 8-bit RGB PNG, atomically.
void WriteTable1Plot(const std::filesystem::path& path, const std::vector<TableRowResult>& rows);

}  // namespace gos
