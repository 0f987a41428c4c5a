// Golden-image comparison: one implementation for `gos golden` (a user's image sets in CI) and
// the project's own golden tests (tests/support/golden.h calls it).
//
//   1. Two images (CompareImages): a pixel differs when any channel differs by more than
//      max_channel_difference, in the image's own units (0..255 for 8-bit RGB, 0..65535 for
//      16-bit depth in millimetres or part ids); the images match while the fraction of
//      differing pixels is at most max_differing_fraction. Size, channels or bit depth that
//      differ are a format mismatch, never a match.
//   2. Pictures for people (ViewableRgb, DiffImage) and the failure artefacts of one image
//      (WriteGoldenArtefacts: NAME_expected.png, NAME_actual.png, NAME_diff.png, plus 8-bit
//      NAME_*_view.png for 16-bit images).
//   3. The HTML report: self-contained (pictures inline as data: URIs, no script), one
//      section per failed image (GoldenReportHead, GoldenReportEntryHtml).
//   4. Two image sets (CompareImageSets): every PNG under two folders (or two files), matched
//      by relative path; what is bad input (a missing image on either side, a file that is not
//      a PNG, sizes that differ) is a one-line problem, not a mismatch; WriteGoldenSetReport
//      and AcceptImageSet (`gos golden --update`).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/image_io.h"

namespace gos {

// ---- 1. Two images -----------------------------------------------------------------------------

struct GoldenTolerance {
  int max_channel_difference = 0;       // in the image's units
  double max_differing_fraction = 0.0;  // of all pixels, 0..1
};

struct ImageComparison {
  bool passed = false;
  bool format_mismatch = false;  // size, channels or bit depth differ
  int max_channel_difference = 0;
  size_t differing_pixels = 0;  // pixels with a channel beyond the tolerance
  size_t pixels = 0;
  double differing_fraction = 0.0;
  std::string message;  // one line, empty when passed
};

// Pure comparison of two images (no files).
ImageComparison CompareImages(const PngImage& expected, const PngImage& actual,
                              const GoldenTolerance& tolerance);

// "96x96 RGB 8-bit", "192x192 gray 16-bit".
std::string DescribeImageFormat(const PngImage& image);

// ---- 2. Pictures and artefacts -----------------------------------------------------------------

// An 8-bit RGB view of any image, for eyes and browsers: 16-bit images are stretched over the
// range of their non-zero values (0 stays black), gray is replicated, alpha dropped.
PngImage ViewableRgb(const PngImage& image);

// The diff picture of two images of one format: the actual image dimmed to gray, pixels over
// the tolerance in red (255, 0, 0), pixels different but within it in yellow (255, 220, 0).
PngImage DiffImage(const PngImage& expected, const PngImage& actual, int max_channel_difference);

// A picture of a report: the file written beside it and its PNG bytes (inlined in the HTML).
struct GoldenPicture {
  std::string file;     // relative to the artefact folder, e.g. "front_rgb_diff.png"
  std::string caption;  // "expected", "actual", "diff"
  std::vector<uint8_t> png;
};

// Writes the artefacts of a failed comparison of image `name` into `dir` (created): the raw
// expected (when given) and actual images with their exact values, 8-bit views of 16-bit ones,
// and the diff (when `expected` has the actual's format). Returns the pictures to show, in the
// order expected, actual, diff. Throws InputError when `dir` cannot be written.
std::vector<GoldenPicture> WriteGoldenArtefacts(const std::filesystem::path& dir,
                                                const std::string& name, const PngImage* expected,
                                                const PngImage& actual, int max_channel_difference);

// ---- 3. The HTML report ------------------------------------------------------------------------

// The start of a report page: doctype, style, the title and an introduction (both plain text,
// escaped here). Entries follow; the page needs no closing tags to display.
std::string GoldenReportHead(const std::string& title, const std::string& introduction);

// One failed image: its name, the one-line message and the pictures inline.
std::string GoldenReportEntryHtml(const std::string& name, const std::string& message,
                                  const std::vector<GoldenPicture>& pictures);

// ---- 4. Image sets -----------------------------------------------------------------------------

// The PNG files of a set: `root` itself when it is a file, else every regular file under it
// whose name ends in ".png" (any case), recursively, hidden files (atomic temporaries) left
// out; relative paths with '/' separators, sorted. Throws InputError("<root>: ...") when root
// does not exist or holds no PNG.
std::vector<std::string> ListImageSet(const std::filesystem::path& root);

struct GoldenImageResult {
  enum class Status { kPassed, kDiffers, kBadInput };
  std::string name;  // relative path, e.g. "open_oven/frames/step_003.png"
  Status status = Status::kBadInput;
  ImageComparison comparison;  // kPassed, kDiffers
  std::string problem;         // kBadInput: one line naming the file, e.g. "<file>: not a PNG ..."
  // kDiffers: the two images, for the artefacts.
  std::optional<PngImage> expected, actual;
};

struct GoldenSetResult {
  std::filesystem::path expected_root, actual_root;
  GoldenTolerance tolerance;
  std::vector<GoldenImageResult> images;  // sorted by name
  // A whole set refused (a root missing or empty): one line; `images` is then empty.
  std::string problem;

  int Count(GoldenImageResult::Status status) const;
  bool AllPassed() const;  // no problem, every image kPassed
  bool HasBadInput() const;
};

// Compares the sets image by image (both roots folders, or both files). Bad input, each one
// line naming the file: an image on one side only ("<expected root>/a.png: missing (the actual
// set has it; gos golden --update accepts it)"), a file that does not decode
// ("<file>: not a PNG (...)"), a size, channel count or bit depth that differs
// ("<actual file>: 128x96 RGB 8-bit, expected 96x96 RGB 8-bit").
GoldenSetResult CompareImageSets(const std::filesystem::path& expected_root,
                                 const std::filesystem::path& actual_root,
                                 const GoldenTolerance& tolerance);

// The artefacts of every differing image (file names: the relative path with '/' -> "__",
// without ".png", then "_expected.png", ...) and report.html in `report_dir` (created): a
// summary table of every image, then one section per differing image, then the bad input.
// Returns the report's path. Throws InputError when `report_dir` cannot be written.
std::filesystem::path WriteGoldenSetReport(const std::filesystem::path& report_dir,
                                           const GoldenSetResult& result);

// `gos golden --update`: makes the expected set the actual one -- every actual PNG copied
// byte for byte under expected_root (folders created, files written atomically) and expected
// PNGs that the actual set lacks removed. A file root copies onto a file. Returns the number of
// images written. Throws InputError naming the file when one cannot be read or written.
size_t AcceptImageSet(const std::filesystem::path& actual_root,
                      const std::filesystem::path& expected_root);

}  // namespace gos
