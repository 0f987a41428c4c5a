// PNG I/O with libpng. libpng reports errors by longjmp; the functions that call setjmp keep
// only trivially destructible locals so that the jump never skips a destructor.
#include "engine/image_io.h"

#include <png.h>
#include <unistd.h>

#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <system_error>

#include "base/error.h"
#include "base/file_io.h"

namespace gos {
namespace {

constexpr int kCompressionLevel = 6;

struct ErrorState {
  jmp_buf jump;
  char message[256];
};

[[noreturn]] void OnPngError(png_structp png, png_const_charp message) {
  auto* state = static_cast<ErrorState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof(state->message), "%s", message ? message : "error");
  std::longjmp(state->jump, 1);
}

void OnPngWarning(png_structp, png_const_charp) {}  // warnings are not the user's problem

// ----- writing

struct WriteBuffer {
  std::vector<uint8_t>* bytes;
};

void WriteToBuffer(png_structp png, png_bytep data, png_size_t length) {
  auto* buffer = static_cast<WriteBuffer*>(png_get_io_ptr(png));
  buffer->bytes->insert(buffer->bytes->end(), data, data + length);
}

void FlushNothing(png_structp) {}

// Encodes `image` into `out`; returns false with `state->message` set on failure.
bool EncodePng(const PngImage& image, const std::vector<uint8_t>& packed_rows,
               std::vector<uint8_t>* out, ErrorState* state) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, state, OnPngError, OnPngWarning);
  if (png == nullptr) {
    std::snprintf(state->message, sizeof(state->message), "out of memory");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (setjmp(state->jump)) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  if (info == nullptr) png_error(png, "out of memory");
  WriteBuffer buffer{out};
  png_set_write_fn(png, &buffer, WriteToBuffer, FlushNothing);
  png_set_compression_level(png, kCompressionLevel);
  static constexpr int kColorType[5] = {0, PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA,
                                        PNG_COLOR_TYPE_RGB, PNG_COLOR_TYPE_RGB_ALPHA};
  png_set_IHDR(png, info, image.width, image.height, image.bit_depth, kColorType[image.channels],
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const size_t row_bytes =
      static_cast<size_t>(image.width) * image.channels * (image.bit_depth / 8);
  for (int y = 0; y < image.height; ++y) {
    png_write_row(png, const_cast<png_bytep>(packed_rows.data() + y * row_bytes));
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

// ----- reading

struct ReadBuffer {
  const uint8_t* data;
  size_t size;
  size_t offset;
};

void ReadFromBuffer(png_structp png, png_bytep out, png_size_t length) {
  auto* buffer = static_cast<ReadBuffer*>(png_get_io_ptr(png));
  if (buffer->size - buffer->offset < length) png_error(png, "file is truncated");
  std::memcpy(out, buffer->data + buffer->offset, length);
  buffer->offset += length;
}

// Decodes into `image` (its samples vector lives in the caller's frame, so a longjmp out of
// libpng skips no destructor). Returns false with `state->message` set on failure.
bool DecodePng(const std::vector<uint8_t>& bytes, PngImage* image, std::vector<uint8_t>* rows,
               ErrorState* state) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, state, OnPngError, OnPngWarning);
  if (png == nullptr) {
    std::snprintf(state->message, sizeof(state->message), "out of memory");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (setjmp(state->jump)) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  if (info == nullptr) png_error(png, "out of memory");
  ReadBuffer buffer{bytes.data(), bytes.size(), 0};
  png_set_read_fn(png, &buffer, ReadFromBuffer);
  // Refuse absurd sizes before allocating (a corrupt header must not exhaust memory).
  png_set_user_limits(png, 1 << 15, 1 << 15);
  png_read_info(png, info);
  const int color_type = png_get_color_type(png, info);
  const int bit_depth = png_get_bit_depth(png, info);
  if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color_type == PNG_COLOR_TYPE_GRAY && bit_depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
  const int passes = png_set_interlace_handling(png);
  png_read_update_info(png, info);

  image->width = static_cast<int>(png_get_image_width(png, info));
  image->height = static_cast<int>(png_get_image_height(png, info));
  image->channels = png_get_channels(png, info);
  image->bit_depth = png_get_bit_depth(png, info);
  if (image->bit_depth != 8 && image->bit_depth != 16) png_error(png, "unsupported bit depth");
  if (image->channels < 1 || image->channels > 4) png_error(png, "unsupported channel count");
  const size_t row_bytes = png_get_rowbytes(png, info);
  rows->resize(row_bytes * image->height);
  // png_read_image wants row pointers; reading row by row avoids another allocation.
  for (int pass = 0; pass < passes; ++pass) {
    for (int y = 0; y < image->height; ++y)
      png_read_row(png, rows->data() + y * row_bytes, nullptr);
  }
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

}  // namespace

std::vector<uint8_t> EncodePngBytes(const PngImage& image, const std::string& name) {
  GOS_CHECK(image.width > 0 && image.height > 0);
  GOS_CHECK(image.channels >= 1 && image.channels <= 4);
  GOS_CHECK(image.bit_depth == 8 || image.bit_depth == 16);
  GOS_CHECK(image.samples.size() == image.num_samples());
  std::vector<uint8_t> packed(image.num_samples() * (image.bit_depth / 8));
  if (image.bit_depth == 8) {
    for (size_t i = 0; i < image.samples.size(); ++i) {
      GOS_CHECK(image.samples[i] <= 255);
      packed[i] = static_cast<uint8_t>(image.samples[i]);
    }
  } else {
    for (size_t i = 0; i < image.samples.size(); ++i) {  // PNG is big-endian
      packed[2 * i] = static_cast<uint8_t>(image.samples[i] >> 8);
      packed[2 * i + 1] = static_cast<uint8_t>(image.samples[i] & 0xff);
    }
  }
  std::vector<uint8_t> bytes;
  ErrorState state{};
  if (!EncodePng(image, packed, &bytes, &state)) {
    throw InputError(name + ": cannot encode PNG (" + state.message + ")");
  }
  return bytes;
}

void WritePng(const std::filesystem::path& path, const PngImage& image) {
  const std::vector<uint8_t> bytes = EncodePngBytes(image, path.string());
  WriteBytesAtomically(path, bytes.data(), bytes.size());
}

namespace {
PngImage MakeImage8(int width, int height, int channels, const uint8_t* data) {
  PngImage image{width, height, channels, 8, {}};
  image.samples.assign(data, data + image.num_samples());
  return image;
}
}  // namespace

void WritePng8Rgb(const std::filesystem::path& path, int width, int height, const uint8_t* rgb) {
  WritePng(path, MakeImage8(width, height, 3, rgb));
}

void WritePng8Rgba(const std::filesystem::path& path, int width, int height, const uint8_t* rgba) {
  WritePng(path, MakeImage8(width, height, 4, rgba));
}

void WritePng8Gray(const std::filesystem::path& path, int width, int height, const uint8_t* gray) {
  WritePng(path, MakeImage8(width, height, 1, gray));
}

void WritePng16Gray(const std::filesystem::path& path, int width, int height,
                    const uint16_t* gray) {
  PngImage image{width, height, 1, 16, {}};
  image.samples.assign(gray, gray + image.num_samples());
  WritePng(path, image);
}

PngImage DecodePngBytes(const std::vector<uint8_t>& bytes, const std::string& name) {
  if (bytes.empty()) throw InputError(name + ": file is empty");
  if (bytes.size() < 8 || png_sig_cmp(bytes.data(), 0, 8) != 0) {
    throw InputError(name + ": not a PNG file");
  }
  PngImage image;
  std::vector<uint8_t> rows;
  ErrorState state{};
  if (!DecodePng(bytes, &image, &rows, &state)) {
    throw InputError(name + ": corrupt PNG (" + state.message + ")");
  }
  image.samples.resize(image.num_samples());
  if (image.bit_depth == 8) {
    for (size_t i = 0; i < image.samples.size(); ++i) image.samples[i] = rows[i];
  } else {
    for (size_t i = 0; i < image.samples.size(); ++i) {
      image.samples[i] = static_cast<uint16_t>((rows[2 * i] << 8) | rows[2 * i + 1]);
    }
  }
  return image;
}

PngImage ReadPng(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open file");
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
  return DecodePngBytes(bytes, path.string());
}

namespace {
constexpr char kBase64Alphabet[] =
    "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
}  // namespace

std::string EncodeBase64(const std::vector<uint8_t>& bytes) {
  std::string text;
  text.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const uint32_t b0 = bytes[i];
    const uint32_t b1 = i + 1 < bytes.size() ? bytes[i + 1] : 0;
    const uint32_t b2 = i + 2 < bytes.size() ? bytes[i + 2] : 0;
    const uint32_t triple = (b0 << 16) | (b1 << 8) | b2;
    text.push_back(kBase64Alphabet[(triple >> 18) & 63]);
    text.push_back(kBase64Alphabet[(triple >> 12) & 63]);
    text.push_back(i + 1 < bytes.size() ? kBase64Alphabet[(triple >> 6) & 63] : '=');
    text.push_back(i + 2 < bytes.size() ? kBase64Alphabet[triple & 63] : '=');
  }
  return text;
}

std::vector<uint8_t> DecodeBase64(const std::string& text, const std::string& name) {
  if (text.size() % 4 != 0) {
    throw InputError(name + ": base64 text length " + std::to_string(text.size()) +
                     " is not a multiple of 4");
  }
  std::vector<uint8_t> bytes;
  bytes.reserve(text.size() / 4 * 3);
  for (size_t i = 0; i < text.size(); i += 4) {
    uint32_t triple = 0;
    int padding = 0;
    for (size_t k = 0; k < 4; ++k) {
      const char c = text[i + k];
      uint32_t value = 0;
      if (c == '=' && i + 4 == text.size() && k >= 2) {
        ++padding;
      } else {
        const char* found = padding == 0 ? std::strchr(kBase64Alphabet, c) : nullptr;
        if (c == '\0' || found == nullptr) {
          throw InputError(name + ": invalid base64 character at offset " + std::to_string(i + k));
        }
        value = static_cast<uint32_t>(found - kBase64Alphabet);
      }
      triple = (triple << 6) | value;
    }
    bytes.push_back(static_cast<uint8_t>(triple >> 16));
    if (padding < 2) bytes.push_back(static_cast<uint8_t>((triple >> 8) & 0xff));
    if (padding < 1) bytes.push_back(static_cast<uint8_t>(triple & 0xff));
  }
  return bytes;
}

void DepthToMillimetres(const std::vector<float>& depth_m, std::vector<uint16_t>* depth_mm) {
  depth_mm->resize(depth_m.size());
  for (size_t i = 0; i < depth_m.size(); ++i) {
    const float d = depth_m[i];
    if (!(d > 0) || !std::isfinite(d)) {
      (*depth_mm)[i] = 0;
      continue;
    }
    const double mm = std::round(static_cast<double>(d) * 1000.0);
    (*depth_mm)[i] = static_cast<uint16_t>(mm > 65535.0 ? 65535.0 : mm);
  }
}

void PartIdsTo16Bit(const std::vector<uint32_t>& part_id, std::vector<uint16_t>* part_id16) {
  part_id16->resize(part_id.size());
  for (size_t i = 0; i < part_id.size(); ++i) {
    GOS_CHECK(part_id[i] < 65536);
    (*part_id16)[i] = static_cast<uint16_t>(part_id[i]);
  }
}

PngImage MakeRgbPngImage(const RgbdFrame& frame) {
  return MakeImage8(frame.width, frame.height, 3, frame.rgb.data());
}

PngImage MakeDepthPngImage(const RgbdFrame& frame) {
  PngImage image{frame.width, frame.height, 1, 16, {}};
  DepthToMillimetres(frame.depth_m, &image.samples);
  return image;
}

PngImage MakePartIdPngImage(const RgbdFrame& frame) {
  PngImage image{frame.width, frame.height, 1, 16, {}};
  PartIdsTo16Bit(frame.part_id, &image.samples);
  return image;
}

void WriteRgbdFramePngs(const RgbdFrame& frame, const std::filesystem::path& dir,
                        const std::string& name) {
  WritePng8Rgb(dir / (name + "_rgb.png"), frame.width, frame.height, frame.rgb.data());
  std::vector<uint16_t> channel;
  DepthToMillimetres(frame.depth_m, &channel);
  WritePng16Gray(dir / (name + "_depth.png"), frame.width, frame.height, channel.data());
  PartIdsTo16Bit(frame.part_id, &channel);
  WritePng16Gray(dir / (name + "_seg.png"), frame.width, frame.height, channel.data());
}

}  // namespace gos
