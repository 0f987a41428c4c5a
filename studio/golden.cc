// Golden-image comparison: images, pictures, the report, image sets (studio/golden.h).
#include "studio/golden.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <system_error>

#include "base/error.h"
#include "base/file_io.h"
#include "base/html_escape.h"

namespace gos {
namespace {

namespace fs = std::filesystem;

// The largest channel difference of pixel p; the images have one format.
int WorstChannelDifference(const PngImage& expected, const PngImage& actual, size_t p) {
  int worst = 0;
  for (int c = 0; c < actual.channels; ++c) {
    const size_t i = p * actual.channels + c;
    worst = std::max(worst, std::abs(int(expected.samples[i]) - int(actual.samples[i])));
  }
  return worst;
}

bool SameFormat(const PngImage& a, const PngImage& b) {
  return a.width == b.width && a.height == b.height && a.channels == b.channels &&
         a.bit_depth == b.bit_depth && a.samples.size() == b.samples.size();
}

std::string Percent(double fraction) {
  std::ostringstream text;
  text << std::setprecision(4) << 100.0 * fraction << "%";
  return text.str();
}

// "open_oven/frames/step_003.png" -> "open_oven__frames__step_003".
std::string ArtefactStem(const std::string& name) {
  std::string stem = name;
  if (stem.size() > 4) {
    std::string suffix = stem.substr(stem.size() - 4);
    std::transform(suffix.begin(), suffix.end(), suffix.begin(), ::tolower);
    if (suffix == ".png") stem.resize(stem.size() - 4);
  }
  std::string out;
  for (char c : stem) {
    if (c == '/') {
      out += "__";
    } else {
      out += c;
    }
  }
  return out;
}

bool HasPngExtension(const fs::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), ::tolower);
  return extension == ".png";
}

std::string ReadBytes(const fs::path& path) {
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw InputError(path.string() + ": cannot read");
  return std::string((std::istreambuf_iterator<char>(stream)), {});
}

// A set's file for a name: the root itself for a file root.
fs::path FileOf(const fs::path& root, const std::string& name) {
  return fs::is_directory(root) ? root / name : root;
}

// Reads a PNG of a set; the problem ("<file>: not a PNG (...)") when it does not decode.
std::optional<PngImage> ReadSetImage(const fs::path& file, std::string* problem) {
  try {
    return ReadPng(file);
  } catch (const InputError& error) {
    // ReadPng says "<file>: <problem>"; keep it one line and name the file once.
    std::string what = error.what();
    const std::string prefix = file.string() + ": ";
    if (what.rfind(prefix, 0) == 0) what = what.substr(prefix.size());
    *problem = file.string() + ": not a PNG (" + what + ")";
    return std::nullopt;
  }
}

const char* StatusWord(GoldenImageResult::Status status) {
  switch (status) {
    case GoldenImageResult::Status::kPassed:
      return "match";
    case GoldenImageResult::Status::kDiffers:
      return "differs";
    case GoldenImageResult::Status::kBadInput:
      return "bad input";
  }
  return "";
}

}  // namespace

// ---- 1. Two images -----------------------------------------------------------------------------

std::string DescribeImageFormat(const PngImage& image) {
  static const char* const kChannels[] = {"?", "gray", "gray+alpha", "RGB", "RGBA"};
  const char* channels =
      image.channels >= 1 && image.channels <= 4 ? kChannels[image.channels] : kChannels[0];
  return std::to_string(image.width) + "x" + std::to_string(image.height) + " " + channels + " " +
         std::to_string(image.bit_depth) + "-bit";
}

ImageComparison CompareImages(const PngImage& expected, const PngImage& actual,
                              const GoldenTolerance& tolerance) {
  ImageComparison result;
  if (!SameFormat(expected, actual)) {
    result.format_mismatch = true;
    result.message = "format differs: expected " + DescribeImageFormat(expected) + ", actual " +
                     DescribeImageFormat(actual);
    return result;
  }
  result.pixels = static_cast<size_t>(actual.width) * actual.height;
  for (size_t p = 0; p < result.pixels; ++p) {
    const int worst = WorstChannelDifference(expected, actual, p);
    result.max_channel_difference = std::max(result.max_channel_difference, worst);
    if (worst > tolerance.max_channel_difference) ++result.differing_pixels;
  }
  result.differing_fraction =
      result.pixels ? double(result.differing_pixels) / double(result.pixels) : 0.0;
  result.passed = result.differing_fraction <= tolerance.max_differing_fraction;
  if (!result.passed) {
    std::ostringstream message;
    message << result.differing_pixels << " of " << result.pixels << " pixels ("
            << Percent(result.differing_fraction) << ") differ by more than "
            << tolerance.max_channel_difference << " (allowed "
            << Percent(tolerance.max_differing_fraction) << "); max channel difference "
            << result.max_channel_difference;
    result.message = message.str();
  }
  return result;
}

// ---- 2. Pictures and artefacts -----------------------------------------------------------------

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

PngImage DiffImage(const PngImage& expected, const PngImage& actual, int max_channel_difference) {
  GOS_CHECK(SameFormat(expected, actual));
  const PngImage base = ViewableRgb(actual);
  PngImage diff = base;
  const size_t pixels = static_cast<size_t>(actual.width) * actual.height;
  for (size_t p = 0; p < pixels; ++p) {
    const int worst = WorstChannelDifference(expected, actual, p);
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

std::vector<GoldenPicture> WriteGoldenArtefacts(const fs::path& dir, const std::string& name,
                                                const PngImage* expected, const PngImage& actual,
                                                int max_channel_difference) {
  CreateOutputDirectory(dir);
  std::vector<GoldenPicture> pictures;
  const auto write = [&](const std::string& suffix, const PngImage& image) {
    const std::string file = name + suffix + ".png";
    std::vector<uint8_t> png = EncodePngBytes(image, file);
    WriteBytesAtomically(dir / file, png.data(), png.size());
    return GoldenPicture{file, "", std::move(png)};
  };
  // Raw images keep their exact values; 16-bit ones also get an 8-bit view to show.
  const auto add = [&](const std::string& suffix, const PngImage& image, const char* caption) {
    GoldenPicture raw = write(suffix, image);
    GoldenPicture shown = image.bit_depth == 8 && image.channels == 3
                              ? std::move(raw)
                              : write(suffix + "_view", ViewableRgb(image));
    shown.caption = caption;
    pictures.push_back(std::move(shown));
  };
  if (expected != nullptr) add("_expected", *expected, "expected");
  add("_actual", actual, "actual");
  if (expected != nullptr && SameFormat(*expected, actual)) {
    GoldenPicture diff = write("_diff", DiffImage(*expected, actual, max_channel_difference));
    diff.caption = "diff";
    pictures.push_back(std::move(diff));
  }
  return pictures;
}

// ---- 3. The HTML report ------------------------------------------------------------------------

std::string GoldenReportHead(const std::string& title, const std::string& introduction) {
  return "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
         "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; "
         "style-src 'unsafe-inline'; img-src data:\"><title>" +
         EscapeHtml(title) +
         "</title><style>body{font-family:sans-serif;background:#222;color:#eee;margin:16px}"
         "figure{display:inline-block;margin:4px;vertical-align:top;width:31%}"
         "img{image-rendering:pixelated;width:100%;border:1px solid #555}figcaption{word-break:break-all}"
         "table{border-collapse:collapse}td,th{padding:2px 8px;border-bottom:1px solid #444;"
         "text-align:left}.differs,.bad{color:#ff6b6b;font-weight:bold}.match{color:#7bd88f}"
         "section{border-top:1px solid #555;margin-top:12px}code{color:#ffd866}</style></head>"
         "<body><h1>" +
         EscapeHtml(title) + "</h1>\n<p>" + EscapeHtml(introduction) + "</p>\n";
}

std::string GoldenReportEntryHtml(const std::string& name, const std::string& message,
                                  const std::vector<GoldenPicture>& pictures) {
  std::ostringstream entry;
  entry << "<section><h2>" << EscapeHtml(name) << "</h2><p>" << EscapeHtml(message) << "</p>";
  for (const GoldenPicture& picture : pictures) {
    entry << "<figure><img alt=\"" << EscapeHtml(picture.caption)
          << "\" src=\"data:image/png;base64," << EncodeBase64(picture.png) << "\"><figcaption>"
          << EscapeHtml(picture.caption) << ": " << EscapeHtml(picture.file)
          << "</figcaption></figure>";
  }
  entry << "</section>\n";
  return entry.str();
}

// ---- 4. Image sets -----------------------------------------------------------------------------

std::vector<std::string> ListImageSet(const fs::path& root) {
  std::error_code error;
  const fs::file_status status = fs::status(root, error);
  if (error || !fs::exists(status)) throw InputError(root.string() + ": no such file or folder");
  if (fs::is_regular_file(status)) return {root.filename().string()};
  if (!fs::is_directory(status)) throw InputError(root.string() + ": not a file or a folder");
  std::vector<std::string> names;
  fs::recursive_directory_iterator it(root, fs::directory_options::skip_permission_denied, error);
  if (error) throw InputError(root.string() + ": cannot list (" + error.message() + ")");
  for (; it != fs::recursive_directory_iterator(); it.increment(error)) {
    if (error) throw InputError(root.string() + ": cannot list (" + error.message() + ")");
    const fs::path& path = it->path();
    if (path.filename().string().rfind('.', 0) == 0) {
      if (it->is_directory()) it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file() && HasPngExtension(path)) {
      names.push_back(fs::relative(path, root).generic_string());
    }
  }
  if (names.empty()) throw InputError(root.string() + ": holds no PNG images");
  std::sort(names.begin(), names.end());
  return names;
}

int GoldenSetResult::Count(GoldenImageResult::Status status) const {
  return static_cast<int>(std::count_if(images.begin(), images.end(),
                                        [&](const auto& image) { return image.status == status; }));
}

bool GoldenSetResult::AllPassed() const {
  return problem.empty() && Count(GoldenImageResult::Status::kPassed) == int(images.size());
}

bool GoldenSetResult::HasBadInput() const {
  return !problem.empty() || Count(GoldenImageResult::Status::kBadInput) > 0;
}

GoldenSetResult CompareImageSets(const fs::path& expected_root, const fs::path& actual_root,
                                 const GoldenTolerance& tolerance) {
  GoldenSetResult result;
  result.expected_root = expected_root;
  result.actual_root = actual_root;
  result.tolerance = tolerance;
  std::vector<std::string> expected_names, actual_names;
  try {
    expected_names = ListImageSet(expected_root);
    actual_names = ListImageSet(actual_root);
  } catch (const InputError& error) {
    result.problem = error.what();
    return result;
  }
  const bool file_roots = !fs::is_directory(expected_root) || !fs::is_directory(actual_root);
  if (file_roots && fs::is_directory(expected_root) != fs::is_directory(actual_root)) {
    result.problem = (fs::is_directory(expected_root) ? actual_root : expected_root).string() +
                     ": a file, but the other set is a folder (give two folders or two files)";
    return result;
  }
  if (file_roots) {
    // Two files: one image, named by the actual file.
    expected_names = actual_names = {actual_root.filename().string()};
  }
  std::set<std::string> names(expected_names.begin(), expected_names.end());
  names.insert(actual_names.begin(), actual_names.end());
  const std::set<std::string> in_expected(expected_names.begin(), expected_names.end());
  const std::set<std::string> in_actual(actual_names.begin(), actual_names.end());

  for (const std::string& name : names) {
    GoldenImageResult image;
    image.name = name;
    const fs::path expected_file = FileOf(expected_root, name);
    const fs::path actual_file = FileOf(actual_root, name);
    if (!in_actual.count(name)) {
      image.problem =
          actual_file.string() + ": missing (the expected set has " + expected_file.string() + ")";
    } else if (!in_expected.count(name)) {
      image.problem = expected_file.string() + ": missing (the actual set has " +
                      actual_file.string() + "; gos golden --update accepts it)";
    } else {
      std::optional<PngImage> expected = ReadSetImage(expected_file, &image.problem);
      std::optional<PngImage> actual =
          expected ? ReadSetImage(actual_file, &image.problem) : std::nullopt;
      if (expected && actual) {
        if (!SameFormat(*expected, *actual)) {
          image.problem = actual_file.string() + ": " + DescribeImageFormat(*actual) +
                          ", expected " + DescribeImageFormat(*expected) + " (" +
                          expected_file.string() + ")";
        } else {
          image.comparison = CompareImages(*expected, *actual, tolerance);
          if (image.comparison.passed) {
            image.status = GoldenImageResult::Status::kPassed;
          } else {
            image.status = GoldenImageResult::Status::kDiffers;
            image.expected = std::move(expected);
            image.actual = std::move(actual);
          }
        }
      }
    }
    result.images.push_back(std::move(image));
  }
  return result;
}

fs::path WriteGoldenSetReport(const fs::path& report_dir, const GoldenSetResult& result) {
  CreateOutputDirectory(report_dir);
  std::ostringstream introduction;
  introduction << "Expected " << result.expected_root.string() << ", actual "
               << result.actual_root.string() << ". A pixel differs when a channel differs by "
               << "more than " << result.tolerance.max_channel_difference
               << " (the image's units); an image fails when more than "
               << Percent(result.tolerance.max_differing_fraction)
               << " of its pixels differ. Diff: red over tolerance, yellow within. "
               << "gos golden --update accepts the actual set.";
  std::string html = GoldenReportHead(
      "Golden images: " + std::to_string(result.Count(GoldenImageResult::Status::kDiffers)) +
          " differ, " + std::to_string(result.Count(GoldenImageResult::Status::kBadInput)) +
          " bad input, " + std::to_string(result.Count(GoldenImageResult::Status::kPassed)) +
          " match",
      introduction.str());
  if (!result.problem.empty()) {
    html += "<p class=\"bad\">" + EscapeHtml(result.problem) + "</p>\n";
  }
  html +=
      "<table><tr><th>image</th><th>result</th><th>differing pixels</th>"
      "<th>max channel difference</th></tr>\n";
  for (const GoldenImageResult& image : result.images) {
    const bool compared = image.status != GoldenImageResult::Status::kBadInput;
    const char* css = image.status == GoldenImageResult::Status::kPassed    ? "match"
                      : image.status == GoldenImageResult::Status::kDiffers ? "differs"
                                                                            : "bad";
    html += "<tr><td>" + EscapeHtml(image.name) + "</td><td class=\"" + css + "\">" +
            StatusWord(image.status) + "</td><td>" +
            (compared ? std::to_string(image.comparison.differing_pixels) + " (" +
                            Percent(image.comparison.differing_fraction) + ")"
                      : EscapeHtml(image.problem)) +
            "</td><td>" +
            (compared ? std::to_string(image.comparison.max_channel_difference) : "") +
            "</td></tr>\n";
  }
  html += "</table>\n";
  for (const GoldenImageResult& image : result.images) {
    if (image.status != GoldenImageResult::Status::kDiffers) continue;
    const std::vector<GoldenPicture> pictures =
        WriteGoldenArtefacts(report_dir, ArtefactStem(image.name), &*image.expected, *image.actual,
                             result.tolerance.max_channel_difference);
    html += GoldenReportEntryHtml(image.name, image.comparison.message, pictures);
  }
  html += "</body></html>\n";
  const fs::path report = report_dir / "report.html";
  WriteTextFileAtomically(report, html);
  return report;
}

size_t AcceptImageSet(const fs::path& actual_root, const fs::path& expected_root) {
  const std::vector<std::string> actual_names = ListImageSet(actual_root);
  const bool file_root = !fs::is_directory(actual_root);
  // Everything is read (and refused) before anything is written.
  std::map<std::string, std::string> bytes;
  for (const std::string& name : actual_names) {
    const fs::path file = FileOf(actual_root, name);
    ReadPng(file);  // InputError "<file>: ..." for a file that is not a PNG
    bytes[name] = ReadBytes(file);
  }
  if (file_root) {
    if (expected_root.has_parent_path()) CreateOutputDirectory(expected_root.parent_path());
    const std::string& data = bytes.begin()->second;
    WriteBytesAtomically(expected_root, data.data(), data.size());
    return 1;
  }
  if (fs::exists(expected_root) && !fs::is_directory(expected_root)) {
    throw InputError(expected_root.string() + ": a file, but the actual set is a folder");
  }
  if (fs::exists(expected_root)) {
    std::vector<std::string> stale;
    try {
      for (const std::string& name : ListImageSet(expected_root)) {
        if (!bytes.count(name)) stale.push_back(name);
      }
    } catch (const InputError&) {
      // An expected folder without PNGs has nothing stale.
    }
    for (const std::string& name : stale) {
      std::error_code error;
      fs::remove(expected_root / name, error);
      if (error) {
        throw InputError((expected_root / name).string() + ": cannot remove (" + error.message() +
                         ")");
      }
    }
  }
  for (const auto& [name, data] : bytes) {
    const fs::path target = expected_root / name;
    CreateOutputDirectory(target.parent_path());
    WriteBytesAtomically(target, data.data(), data.size());
  }
  return bytes.size();
}

}  // namespace gos
