#include "engine/image_io.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "base/error.h"
#include "engine/mesh.h"

namespace gos {
namespace {

namespace fs = std::filesystem;

fs::path TempDir() {
  const fs::path dir = fs::temp_directory_path() / ("gos_png_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

std::string ReadBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void WriteBytes(const fs::path& file, const std::string& bytes) {
  std::ofstream(file, std::ios::binary) << bytes;
}

// Every PngImage reading of `path` fails with InputError naming the file, on one line.
void ExpectReadError(const fs::path& path, const std::string& problem) {
  try {
    ReadPng(path);
    ADD_FAILURE() << "no error for " << path;
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_EQ(message.rfind(path.string() + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(problem), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(PngTest, Rgb8RoundTripIsExactAndDeterministic) {
  const fs::path dir = TempDir();
  const int width = 37, height = 23;  // odd sizes catch row-stride mistakes
  std::vector<uint8_t> rgb(width * height * 3);
  for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<uint8_t>((i * 7919) % 256);
  WritePng8Rgb(dir / "a.png", width, height, rgb.data());
  WritePng8Rgb(dir / "b.png", width, height, rgb.data());
  EXPECT_EQ(ReadBytes(dir / "a.png"), ReadBytes(dir / "b.png"));
  const PngImage image = ReadPng(dir / "a.png");
  EXPECT_EQ(image.width, width);
  EXPECT_EQ(image.height, height);
  EXPECT_EQ(image.channels, 3);
  EXPECT_EQ(image.bit_depth, 8);
  ASSERT_EQ(image.samples.size(), rgb.size());
  for (size_t i = 0; i < rgb.size(); ++i) ASSERT_EQ(image.samples[i], rgb[i]) << i;
  // Pixel (x, y) = (5, 0) is in the top row.
  EXPECT_EQ(image.at(5, 0, 1), rgb[5 * 3 + 1]);
  // No temporary file is left behind.
  for (const auto& entry : fs::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << entry.path();
  }
}

TEST(PngTest, Gray16AndRgba8RoundTrip) {
  const fs::path dir = TempDir();
  const int width = 19, height = 11;
  std::vector<uint16_t> gray(width * height);
  for (size_t i = 0; i < gray.size(); ++i) gray[i] = static_cast<uint16_t>(i * 337 + 255);
  gray[0] = 65535;
  gray[1] = 0;
  WritePng16Gray(dir / "g.png", width, height, gray.data());
  const PngImage image = ReadPng(dir / "g.png");
  EXPECT_EQ(image.channels, 1);
  EXPECT_EQ(image.bit_depth, 16);
  EXPECT_EQ(image.samples, gray);

  std::vector<uint8_t> rgba(width * height * 4);
  for (size_t i = 0; i < rgba.size(); ++i) rgba[i] = static_cast<uint8_t>(255 - i % 256);
  WritePng8Rgba(dir / "c.png", width, height, rgba.data());
  const PngImage color = ReadPng(dir / "c.png");
  EXPECT_EQ(color.channels, 4);
  EXPECT_EQ(std::vector<uint16_t>(rgba.begin(), rgba.end()), color.samples);
  // stb reads our PNGs too (textures go through it).
  const auto texture = LoadTextureFile(dir / "c.png");
  EXPECT_EQ(texture->width, width);
  EXPECT_EQ(texture->rgba, rgba);
}

TEST(PngTest, BadFilesGiveInputErrorNamingTheFile) {
  const fs::path dir = TempDir();
  ExpectReadError(dir / "missing.png", "cannot open");
  WriteBytes(dir / "empty.png", "");
  ExpectReadError(dir / "empty.png", "empty");
  WriteBytes(dir / "text.png", "this is not a png at all, just text\n");
  ExpectReadError(dir / "text.png", "not a PNG");

  std::vector<uint8_t> rgb(64 * 64 * 3);
  for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<uint8_t>(i * 31);
  WritePng8Rgb(dir / "good.png", 64, 64, rgb.data());
  const std::string good = ReadBytes(dir / "good.png");
  // Truncated at several points: in the header, in the image data, before IEND.
  for (size_t keep : {size_t(12), size_t(40), good.size() / 2, good.size() - 8}) {
    const fs::path file = dir / ("truncated_" + std::to_string(keep) + ".png");
    WriteBytes(file, good.substr(0, keep));
    ExpectReadError(file, "");
  }
  // Corrupted image data (CRC mismatch).
  std::string corrupt = good;
  for (size_t i = 60; i < 80 && i < corrupt.size(); ++i)
    corrupt[i] = static_cast<char>(~corrupt[i]);
  WriteBytes(dir / "corrupt.png", corrupt);
  ExpectReadError(dir / "corrupt.png", "corrupt");
}

TEST(PngTest, FrameConversions) {
  RgbdFrame frame;
  frame.width = 4;
  frame.height = 1;
  frame.rgb = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  frame.depth_m = {0.0f, 1.2344f, 1.2346f, 70.0f};
  frame.part_id = {0, 5, 65535, 12};
  std::vector<uint16_t> depth_mm;
  DepthToMillimetres(frame.depth_m, &depth_mm);
  EXPECT_EQ(depth_mm, (std::vector<uint16_t>{0, 1234, 1235, 65535}));
  std::vector<uint16_t> ids;
  PartIdsTo16Bit(frame.part_id, &ids);
  EXPECT_EQ(ids, (std::vector<uint16_t>{0, 5, 65535, 12}));

  const fs::path dir = TempDir();
  WriteRgbdFramePngs(frame, dir, "front");
  EXPECT_EQ(ReadPng(dir / "front_rgb.png").samples,
            std::vector<uint16_t>(frame.rgb.begin(), frame.rgb.end()));
  EXPECT_EQ(ReadPng(dir / "front_depth.png").samples, depth_mm);
  const PngImage seg = ReadPng(dir / "front_seg.png");
  EXPECT_EQ(seg.bit_depth, 16);
  EXPECT_EQ(seg.samples, ids);
}

}  // namespace
}  // namespace gos
