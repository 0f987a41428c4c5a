// The studio's visual language (studio/visual_style.h) and its JavaScript form.
#include "studio/visual_style.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace gos {

namespace {

uint8_t UnitToByte(double x) { return static_cast<uint8_t>(std::floor(x * 255 + 0.5)); }

// Colours 0..19 (sRGB):
//    0 (230, 25, 75) red        1 (60, 180, 75) green      2 (255, 225, 25) yellow
//    3 (67, 99, 216) blue       4 (245, 130, 49) orange    5 (145, 30, 180) purple
//    6 (66, 212, 244) cyan      7 (240, 50, 230) magenta   8 (191, 239, 69) lime
//    9 (250, 190, 212) pink    10 (70, 153, 144) teal     11 (220, 190, 255) lavender
//   12 (154, 99, 36) brown     13 (255, 250, 200) beige   14 (128, 0, 0) maroon
//   15 (170, 255, 195) mint    16 (128, 128, 0) olive     17 (255, 216, 177) apricot
//   18 (0, 0, 117) navy        19 (0, 100, 0) dark green
// Colour n in 20..255 walks the hue circle by the golden ratio:
//   h = (0.1 + (n - 20) * 0.6180339887498949) % 1.0,  s = 0.65,  v = 0.95, HSV -> RGB, each
//   channel floor(x * 255 + 0.5).
constexpr std::array<StyleColour, 20> kDistinctColours = {{
    {230, 25, 75},   {60, 180, 75},   {255, 225, 25},  {67, 99, 216},   {245, 130, 49},
    {145, 30, 180},  {66, 212, 244},  {240, 50, 230},  {191, 239, 69},  {250, 190, 212},
    {70, 153, 144},  {220, 190, 255}, {154, 99, 36},   {255, 250, 200}, {128, 0, 0},
    {170, 255, 195}, {128, 128, 0},   {255, 216, 177}, {0, 0, 117},     {0, 100, 0},
}};

StyleColour HueWalkColour(int n) {
  const double h = std::fmod(0.1 + (n - 20) * 0.6180339887498949, 1.0);
  const double s = 0.65, v = 0.95;
  const double i = std::floor(h * 6);
  const double f = h * 6 - i;
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  const double rgb[6][3] = {{v, t, p}, {q, v, p}, {p, v, t}, {p, q, v}, {t, p, v}, {v, p, q}};
  const double* chosen = rgb[static_cast<int>(i) % 6];
  return {UnitToByte(chosen[0]), UnitToByte(chosen[1]), UnitToByte(chosen[2])};
}

template <typename T>
HeatmapRange RangeOf(const std::vector<T>& heatmap) {
  HeatmapRange range;
  if (heatmap.empty()) return range;
  const auto [low, high] = std::minmax_element(heatmap.begin(), heatmap.end());
  range.min_value = *low;
  range.max_value = *high;
  return range;
}

std::string ColourJs(const StyleColour& c) {
  char text[32];
  std::snprintf(text, sizeof(text), "[%d,%d,%d]", c[0], c[1], c[2]);
  return text;
}

}  // namespace

const std::array<StyleColour, kPaletteSize>& PaletteColours() {
  static const std::array<StyleColour, kPaletteSize> palette = [] {
    std::array<StyleColour, kPaletteSize> table;
    for (int n = 0; n < kPaletteSize; ++n) {
      table[n] =
          n < static_cast<int>(kDistinctColours.size()) ? kDistinctColours[n] : HueWalkColour(n);
    }
    return table;
  }();
  return palette;
}

StyleColour PaletteColour(int index) {
  if (index < 0) return kPrunedColour;
  return PaletteColours()[index % kPaletteSize];
}

HeatmapRange HeatmapRangeOf(const std::vector<double>& heatmap) { return RangeOf(heatmap); }
HeatmapRange HeatmapRangeOf(const std::vector<float>& heatmap) { return RangeOf(heatmap); }

double HeatmapLevel(double value, const HeatmapRange& range) {
  if (!(range.max_value > 0)) return 0;
  return std::clamp((value - range.min_value) / range.max_value, 0.0, 1.0);
}

int HeatLevelIndex(double t) { return std::clamp(static_cast<int>(t * 255 + 0.5), 0, 255); }

StyleColour HeatRampColour(double t) {
  constexpr StyleColour kStops[] = {
      {0, 0, 4}, {87, 16, 110}, {188, 55, 84}, {249, 142, 9}, {252, 255, 164}};
  const double position = std::clamp(t, 0.0, 1.0) * 4;
  const int low = std::min(static_cast<int>(position), 3);
  const double f = position - low;
  StyleColour colour;
  for (int c = 0; c < 3; ++c) {
    colour[c] = static_cast<uint8_t>(
        std::lround(kStops[low][c] + f * (kStops[low + 1][c] - kStops[low][c])));
  }
  return colour;
}

const std::array<HeatLevel, 256>& HeatLevels() {
  static const std::array<HeatLevel, 256> levels = [] {
    std::array<HeatLevel, 256> table;
    for (int i = 0; i < 256; ++i) {
      const double t = i / 255.0;
      table[i] = {HeatRampColour(t), static_cast<int>(std::lround(256 * (0.15 + 0.65 * t)))};
    }
    return table;
  }();
  return levels;
}

uint8_t BlendHeat(uint8_t pixel, int channel, const HeatLevel& level) {
  return static_cast<uint8_t>(
      (level.colour[channel] * level.alpha_256 + pixel * (256 - level.alpha_256) + 128) >> 8);
}

std::string VisualStyleJavaScript() {
  std::string js =
      "// Generated from studio/visual_style.{h,cc} (VisualStyleJavaScript); do not edit.\n";
  js += "const GOS_STYLE = Object.freeze({\n  palette: [";
  for (int n = 0; n < kPaletteSize; ++n) {
    if (n) js += ',';
    js += ColourJs(PaletteColours()[n]);
  }
  js += "],\n  prunedColour: " + ColourJs(kPrunedColour) + ",\n";
  js += "  blendTokenPercent: " + std::to_string(kBlendTokenPercent) + ",\n";
  js += "  hatchPeriodPx: " + std::to_string(kHatchPeriodPx) + ",\n  heatLevels: [";
  for (int i = 0; i < 256; ++i) {
    const HeatLevel& level = HeatLevels()[i];
    char text[40];
    std::snprintf(text, sizeof(text), "%s[%d,%d,%d,%d]", i ? "," : "", level.colour[0],
                  level.colour[1], level.colour[2], level.alpha_256);
    js += text;
  }
  js += "],\n";
  js += "  predictedColour: " + ColourJs(kPredictedColour) + ",\n";
  js += "  referenceColour: " + ColourJs(kReferenceColour) + ",\n";
  js += "  markerOutline: " + ColourJs(kMarkerOutline) + ",\n";
  js += "  successColour: " + ColourJs(kSuccessColour) + ",\n";
  js += "  failureColour: " + ColourJs(kFailureColour) + ",\n";
  js += "  warningColour: " + ColourJs(kWarningColour) + ",\n";
  js += std::string("  blockLetters: {plain: '") + BlockLetter(BlockKind::kPlain) + "', merge: '" +
        BlockLetter(BlockKind::kMerge) + "', prune: '" + BlockLetter(BlockKind::kPrune) + "'},\n";
  js += "});\n";
  return js;
}

}  // namespace gos
