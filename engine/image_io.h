// PNG reading and writing (libpng), and the conversions from RgbdFrame to the `gos render`
// image formats (8-bit RGB, 16-bit depth in millimetres, 16-bit part ids).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/render_model.h"

namespace gos {

// A decoded PNG, or an image to write. Samples are interleaved, row 0 at the top, and hold
// the file's values: 0..255 for bit_depth 8, 0..65535 for bit_depth 16.
struct PngImage {
  int width = 0;
  int height = 0;
  int channels = 0;               // 1 gray, 2 gray+alpha, 3 RGB, 4 RGBA
  int bit_depth = 0;              // 8 or 16
  std::vector<uint16_t> samples;  // [height * width * channels]

  size_t num_samples() const { return static_cast<size_t>(width) * height * channels; }
  uint16_t at(int x, int y, int channel) const {
    return samples[(static_cast<size_t>(y) * width + x) * channels + channel];
  }
};

// Writers. Output bytes are deterministic (fixed compression, no time chunk) and the file
// appears atomically (written to "<path>.tmp-<pid>", then renamed). Throw InputError naming the
// file when it cannot be written.
void WritePng8Rgb(const std::filesystem::path& path, int width, int height,
                  const uint8_t* rgb);  // [height * width * 3]
void WritePng8Rgba(const std::filesystem::path& path, int width, int height,
                   const uint8_t* rgba);  // [height * width * 4]
void WritePng8Gray(const std::filesystem::path& path, int width, int height,
                   const uint8_t* gray);  // [height * width]
void WritePng16Gray(const std::filesystem::path& path, int width, int height,
                    const uint16_t* gray);  // [height * width]
// Writes any PngImage (1-4 channels, 8 or 16 bit; 8-bit samples must be <= 255).
void WritePng(const std::filesystem::path& path, const PngImage& image);

// Reads an 8- or 16-bit PNG; palette and low-bit-depth gray images are expanded to 8 bit, a
// tRNS chunk to an alpha channel. Throws InputError("<file>: <problem>") for a missing,
// non-PNG, truncated or corrupt file; never crashes on bad bytes.
PngImage ReadPng(const std::filesystem::path& path);

// The same in memory (traces embed their images): `name` goes into the error messages.
std::vector<uint8_t> EncodePngBytes(const PngImage& image, const std::string& name);
PngImage DecodePngBytes(const std::vector<uint8_t>& bytes, const std::string& name);

// RFC 4648 base64 with padding. Decode throws InputError("<name>: ...") on a bad length, a
// character outside the alphabet or misplaced padding.
std::string EncodeBase64(const std::vector<uint8_t>& bytes);
std::vector<uint8_t> DecodeBase64(const std::string& text, const std::string& name);

// Depth in metres -> millimetres, rounded to nearest; 0 (no hit), negative or non-finite -> 0;
// clamped to 65535. `depth_mm` is resized to depth_m.size().
void DepthToMillimetres(const std::vector<float>& depth_m, std::vector<uint16_t>* depth_mm);
// Part ids -> 16 bit (ids are < 65536 by RenderPart's contract; larger ids abort).
void PartIdsTo16Bit(const std::vector<uint32_t>& part_id, std::vector<uint16_t>* part_id16);

// The three `gos render` images of a frame as PngImages (for goldens and tools).
PngImage MakeRgbPngImage(const RgbdFrame& frame);     // 8-bit RGB
PngImage MakeDepthPngImage(const RgbdFrame& frame);   // 16-bit gray, millimetres
PngImage MakePartIdPngImage(const RgbdFrame& frame);  // 16-bit gray, part ids

// Writes `<dir>/<name>_rgb.png`, `<name>_depth.png` and `<name>_seg.png` in the formats of
// `gos render`.
void WriteRgbdFramePngs(const RgbdFrame& frame, const std::filesystem::path& dir,
                        const std::string& name);

}  // namespace gos
