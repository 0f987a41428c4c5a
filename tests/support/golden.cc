// The golden-image harness: comparison, failure artefacts, the HTML report, UPDATE_GOLDEN.
#include "tests/support/golden.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <system_error>

#include <gtest/gtest.h>

#include "base/error.h"
#include "base/html_escape.h"

namespace gos::testing {
namespace {

bool UpdateRequested() {
  const char* value = std::getenv("UPDATE_GOLDEN");
  return value != nullptr && value[0] != '\0' && std::strcmp(value, "0") != 0;
}

// An 8-bit RGB view of any image, for eyes and browsers: 16-bit images are stretched over the
// range of their non-zero values (0 stays black), gray is replicated.
PngImage ViewableRgb(const PngImage& image) {
  PngImage view{image.width, image.height, 3, 8, {}};
  view.samples.resize(view.num_samples());
  uint16_t low = 65535, high = 0;
  if (image.bit_depth == 16) {
    for (uint16_t s : image.samples) {
      if (s != 0) low = std::min(low, s), high = std::max(high, s);
    }
  }
  const size_t pixels = static_cast<size_t>(image.width) * image.height;
  for (size_t p = 0; p < pixels; ++p) {
    for (int c = 0; c < 3; ++c) {
      const int source = image.channels >= 3 ? c : 0;
      int value = image.samples[p * image.channels + source];
      if (image.bit_depth == 16) {
        value = value == 0 ? 0 : (high > low ? 40 + (value - low) * 215 / (high - low) : 255);
      }
      view.samples[p * 3 + c] = static_cast<uint16_t>(value);
    }
  }
  return view;
}

// The diff picture: the actual image dimmed to gray, pixels over tolerance in red, pixels
// different but within tolerance in yellow.
PngImage DiffImage(const PngImage& expected, const PngImage& actual, int max_channel_difference) {
  const PngImage base = ViewableRgb(actual);
  PngImage diff = base;
  const size_t pixels = static_cast<size_t>(actual.width) * actual.height;
  for (size_t p = 0; p < pixels; ++p) {
    int worst = 0;
    for (int c = 0; c < actual.channels; ++c) {
      const size_t i = p * actual.channels + c;
      worst = std::max(worst, std::abs(int(expected.samples[i]) - int(actual.samples[i])));
    }
    const int gray = (base.samples[p * 3] + base.samples[p * 3 + 1] + base.samples[p * 3 + 2]) / 9;
    uint16_t rgb[3] = {uint16_t(gray), uint16_t(gray), uint16_t(gray)};
    if (worst > max_channel_difference) {
      rgb[0] = 255, rgb[1] = 0, rgb[2] = 0;
    } else if (worst > 0) {
      rgb[0] = 255, rgb[1] = 220, rgb[2] = 0;
    }
    for (int c = 0; c < 3; ++c) diff.samples[p * 3 + c] = rgb[c];
  }
  return diff;
}

void AppendToReport(const std::filesystem::path& output_dir, const std::string& name,
                    const std::string& message, const std::vector<std::string>& pictures) {
  const std::filesystem::path report = output_dir / "report.html";
  std::ostringstream entry;
  entry << "<section><h2>" << EscapeHtml(name) << "</h2><p>" << EscapeHtml(message) << "</p>";
  for (const std::string& picture : pictures) {
    entry << "<figure><img src=\"" << EscapeHtml(picture) << "\"><figcaption>"
          << EscapeHtml(picture) << "</figcaption></figure>";
  }
  entry << "</section>\n";
  // O_APPEND and one write per entry, so parallel test processes do not interleave entries.
  const int fd = ::open(report.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd < 0) return;
  std::string text;
  if (::lseek(fd, 0, SEEK_END) == 0) {
    text =
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>Golden image failures"
        "</title><style>body{font-family:sans-serif;background:#222;color:#eee}"
        "figure{display:inline-block;margin:4px}img{image-rendering:pixelated;width:256px}"
        "</style></head><body><h1>Golden image failures</h1>\n"
        "<p>Expected | actual | diff (red: over tolerance, yellow: within). Rerun with "
        "UPDATE_GOLDEN=1 to accept the actual images.</p>\n";
  }
  text += entry.str();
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
  std::vector<std::string> pictures;
  try {
    const auto write = [&](const std::string& suffix, const PngImage& image) {
      const std::string file = name + suffix + ".png";
      WritePng(paths.output_dir / file, image);
      return file;
    };
    // Raw images keep their exact values; 16-bit ones also get an 8-bit view for the report.
    const bool raw_viewable = actual.bit_depth == 8;
    if (expected != nullptr) {
      write("_expected", *expected);
      pictures.push_back(raw_viewable ? name + "_expected.png"
                                      : write("_expected_view", ViewableRgb(*expected)));
    }
    write("_actual", actual);
    pictures.push_back(raw_viewable ? name + "_actual.png"
                                    : write("_actual_view", ViewableRgb(actual)));
    if (expected != nullptr) {
      pictures.push_back(
          write("_diff", DiffImage(*expected, actual, tolerance.max_channel_difference)));
    }
  } catch (const InputError&) {
    // Artefacts are a convenience; the failure itself is reported either way.
  }
  AppendToReport(paths.output_dir, name, message, pictures);
}

std::string Describe(const PngImage& image) {
  return std::to_string(image.width) + "x" + std::to_string(image.height) + "x" +
         std::to_string(image.channels) + " " + std::to_string(image.bit_depth) + "-bit";
}

}  // namespace

GoldenResult CompareImages(const PngImage& expected, const PngImage& actual,
                           const Tolerance& tolerance) {
  GoldenResult result;
  if (expected.width != actual.width || expected.height != actual.height ||
      expected.channels != actual.channels || expected.bit_depth != actual.bit_depth ||
      expected.samples.size() != actual.samples.size()) {
    result.format_mismatch = true;
    result.message =
        "format differs: expected " + Describe(expected) + ", actual " + Describe(actual);
    return result;
  }
  const size_t pixels = static_cast<size_t>(actual.width) * actual.height;
  for (size_t p = 0; p < pixels; ++p) {
    int worst = 0;
    for (int c = 0; c < actual.channels; ++c) {
      const size_t i = p * actual.channels + c;
      worst = std::max(worst, std::abs(int(expected.samples[i]) - int(actual.samples[i])));
    }
    result.max_channel_difference = std::max(result.max_channel_difference, worst);
    if (worst > tolerance.max_channel_difference) ++result.differing_pixels;
  }
  result.differing_fraction = pixels ? double(result.differing_pixels) / pixels : 0.0;
  result.passed = result.differing_fraction <= tolerance.max_differing_fraction;
  if (!result.passed) {
    std::ostringstream message;
    message << result.differing_pixels << " of " << pixels << " pixels ("
            << 100.0 * result.differing_fraction << "%) differ by more than "
            << tolerance.max_channel_difference << " (allowed "
            << 100.0 * tolerance.max_differing_fraction << "%); max channel difference "
            << result.max_channel_difference;
    result.message = message.str();
  }
  return result;
}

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
  result = CompareImages(expected, actual, tolerance);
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
