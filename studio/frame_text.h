// Text in debug frames (studio/overlay.h): printable ASCII only, drawn with OpenCV's Hershey
// "plain" font without antialiasing, so the same string gives the same pixels everywhere.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "studio/overlay.h"

namespace gos {

// `text` with everything outside printable ASCII (0x20..0x7e) replaced by '?': control
// characters one each, a UTF-8 sequence one per code point ("M\xc3\xbcller" -> "M?ller").
std::string PrintableAscii(const std::string& text);

// kSmall: legends and titles, about 6 px per character, capitals 7 px tall; kLarge: the
// caption line, about 8 px per character, capitals 9 px tall.
enum class TextSize { kSmall, kLarge };

// Width in pixels of PrintableAscii(text).
int TextWidthPx(const std::string& text, TextSize size);

// PrintableAscii(text) if it fits in `max_width_px`, else its longest prefix that fits with
// ".." appended ("" when not even that fits).
std::string FitText(const std::string& text, int max_width_px, TextSize size);

// Draws PrintableAscii(text) with its left edge at x and its baseline at baseline_y (pixels,
// y down); whatever falls outside the image is clipped.
void DrawText(RgbImage* image, int x, int baseline_y, const std::string& text,
              const std::array<uint8_t, 3>& colour, TextSize size);

}  // namespace gos
