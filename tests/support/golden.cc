// The golden-image harness: comparison, failure artefacts, the HTML report, UPDATE_GOLDEN.
#include "tests/support/golden.h"

#include <fcntl.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <system_error>

#include <gtest/gtest.h>

#include "base/error.h"

namespace gos::testing {
namespace {

bool UpdateRequested() {
  const char* value = std::getenv("UPDATE_GOLDEN");
  return value != nullptr && value[0] != '\0' && std::strcmp(value, "0") != 0;
}

void AppendToReport(const std::filesystem::path& output_dir, const std::string& name,
                    const std::string& message, const std::vector<GoldenPicture>& pictures) {
  const std::filesystem::path report = output_dir / "report.html";
  // O_APPEND and one write per entry, so parallel test processes do not interleave entries.
  const int fd = ::open(report.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd < 0) return;
  std::string text;
  if (::lseek(fd, 0, SEEK_END) == 0) {
    text = GoldenReportHead("Golden image failures",
                            "Expected | actual | diff (red: over tolerance, yellow: within). "
                            "Rerun with UPDATE_GOLDEN=1 to accept the actual images.");
  }
  text += GoldenReportEntryHtml(name, message, pictures);
  const ssize_t written = ::write(fd, text.data(), text.size());
  (void)written;
  ::close(fd);
}

// Writes the artefacts of a failed comparison and the report entry.
void WriteFailureArtefacts(const GoldenPaths& paths, const std::string& name,
                           const PngImage* expected, const PngImage& actual,
                           const Tolerance& tolerance, const std::string& message) {
  std::error_code ec;
  std::filesystem::create_directories(paths.output_dir, ec);
  std::vector<GoldenPicture> pictures;
  try {
    pictures = WriteGoldenArtefacts(paths.output_dir, name, expected, actual,
                                    tolerance.max_channel_difference);
  } catch (const InputError&) {
    // Artefacts are a convenience; the failure itself is reported either way.
  }
  AppendToReport(paths.output_dir, name, message, pictures);
}

// The harness's result of a comparison (studio/golden.h CompareImages).
GoldenResult FromComparison(const ImageComparison& comparison) {
  GoldenResult result;
  result.passed = comparison.passed;
  result.format_mismatch = comparison.format_mismatch;
  result.max_channel_difference = comparison.max_channel_difference;
  result.differing_pixels = comparison.differing_pixels;
  result.differing_fraction = comparison.differing_fraction;
  result.message = comparison.message;
  return result;
}

}  // namespace

GoldenResult CheckImageAgainstGolden(const std::string& name, const PngImage& actual,
                                     const Tolerance& tolerance, const GoldenPaths& paths) {
  const std::filesystem::path golden = paths.golden_dir / (name + ".png");
  if (UpdateRequested()) {
    std::error_code ec;
    std::filesystem::create_directories(golden.parent_path(), ec);
    WritePng(golden, actual);
    GoldenResult result;
    result.passed = true;
    result.updated = true;
    return result;
  }
  GoldenResult result;
  if (!std::filesystem::exists(golden)) {
    result.golden_missing = true;
    result.message = "golden image " + golden.string() +
                     " is missing; run the test with UPDATE_GOLDEN=1 to create it";
    WriteFailureArtefacts(paths, name, nullptr, actual, tolerance, result.message);
    return result;
  }
  PngImage expected;
  try {
    expected = ReadPng(golden);
  } catch (const InputError& error) {
    result.message = std::string("cannot read golden: ") + error.what();
    WriteFailureArtefacts(paths, name, nullptr, actual, tolerance, result.message);
    return result;
  }
  result = FromComparison(CompareImages(expected, actual, tolerance));
  if (!result.passed) {
    result.message =
        name + ": " + result.message + " (artefacts in " + paths.output_dir.string() + ")";
    WriteFailureArtefacts(paths, name, result.format_mismatch ? nullptr : &expected, actual,
                          tolerance, result.message);
  }
  return result;
}

void ExpectImageMatchesGolden(const std::string& name, const PngImage& actual,
                              const Tolerance& tolerance, const GoldenPaths& paths) {
  const GoldenResult result = CheckImageAgainstGolden(name, actual, tolerance, paths);
  if (!result.passed) ADD_FAILURE() << "golden '" << name << "': " << result.message;
}

}  // namespace gos::testing
