// Golden-image tests: compare a rendered image with tests/golden/<name>.png under explicit
// tolerances. On a mismatch the expected, actual and diff images are written to
// <GOS_TEST_OUTPUT_DIR>/golden/ and listed in report.html there. The comparison, the pictures
// and the report entries are studio/golden.h's, the same code as `gos golden`.
//
// Update goldens with one command: UPDATE_GOLDEN=1 ctest (or the test binary); the harness
// then rewrites the golden files instead of comparing, and the tests pass.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

#include "engine/image_io.h"
#include "studio/golden.h"

namespace gos::testing {

// A pixel differs when any channel differs by more than `max_channel_difference` (in the
// image's own units: 0..255 or 0..65535); the comparison fails when the fraction of differing
// pixels exceeds `max_differing_fraction` (studio/golden.h CompareImages).
using Tolerance = GoldenTolerance;
using gos::CompareImages;

struct GoldenResult {
  bool passed = false;
  bool golden_missing = false;
  bool updated = false;          // UPDATE_GOLDEN rewrote the golden
  bool format_mismatch = false;  // size, channels or bit depth differ
  int max_channel_difference = 0;
  size_t differing_pixels = 0;
  double differing_fraction = 0.0;
  std::string message;  // one line, empty when passed
};

// Where goldens are read and failure artefacts written; defaults are the build's paths.
struct GoldenPaths {
  std::filesystem::path golden_dir = GOS_GOLDEN_DIR;
  std::filesystem::path output_dir = std::filesystem::path(GOS_TEST_OUTPUT_DIR) / "golden";
};

// Compares `actual` with `<golden_dir>/<name>.png`, writes the artefacts and the report entry
// on failure, or rewrites the golden when UPDATE_GOLDEN=1. Does not touch gtest state.
GoldenResult CheckImageAgainstGolden(const std::string& name, const PngImage& actual,
                                     const Tolerance& tolerance,
                                     const GoldenPaths& paths = GoldenPaths());

// CheckImageAgainstGolden, then a non-fatal gtest failure with the numbers on a mismatch.
void ExpectImageMatchesGolden(const std::string& name, const PngImage& actual,
                              const Tolerance& tolerance, const GoldenPaths& paths = GoldenPaths());

}  // namespace gos::testing
