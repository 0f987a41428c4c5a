// The studio's one visual language (DESIGN.md "studio/"): the token palette, the heat ramp,
// the heatmap normalisation, the markers' colours and the block letters. The debug frames
// (studio/overlay.h), the ImGui studio and the HTML snapshot's viewer all draw with these; the
// viewer gets them as JavaScript generated at build time from this module
// (VisualStyleJavaScript, studio/snapshot.cmake), so no surface holds a copy of its own.
//
// visual_style.cc depends on nothing beyond the standard library and the BlockKind enum, so
// that the build's JavaScript generator (studio/visual_style_js_main.cc) compiles it alone.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "policy/model_config.h"

namespace gos {

using StyleColour = std::array<uint8_t, 3>;  // sRGB

// ---- Tokens

// The palette's length: a colour index n takes kTokenPalette[n % kPaletteSize].
inline constexpr int kPaletteSize = 256;

// Colour n of the palette (n >= 0): 0..19 are Sasha Trubetskoy's "20 distinct colours" with
// its grey replaced by dark green (grey means pruned), then a golden-ratio walk of the hue
// circle (PaletteColours() documents it); a negative index (pruned) is kPrunedColour.
StyleColour PaletteColour(int index);
// All kPaletteSize colours, in order.
const std::array<StyleColour, kPaletteSize>& PaletteColours();

inline constexpr StyleColour kPrunedColour = {128, 128, 128};
inline constexpr int kBlendTokenPercent = 55;  // a token's colour over the image
inline constexpr int kHatchPeriodPx = 5;       // between the diagonals of a pruned segment

// ---- Heatmaps
//
// Normalisation, the same on every surface: t = (value - min) / max over the view's heatmap,
// clamped to [0, 1]. The peak is near 1 when the map is peaked (min ~ 0); a flat map (an
// untrained network's) stays near 0 instead of its noise being stretched over the ramp. A map
// whose max is not positive is drawn as t = 0.
struct HeatmapRange {
  double min_value = 0, max_value = 0;
};
HeatmapRange HeatmapRangeOf(const std::vector<double>& heatmap);
HeatmapRange HeatmapRangeOf(const std::vector<float>& heatmap);
double HeatmapLevel(double value, const HeatmapRange& range);  // t in [0, 1]
// t -> one of the 256 levels below: floor(t * 255 + 0.5), clamped.
int HeatLevelIndex(double t);

// The ramp (inferno-like: black - purple - red - orange - pale yellow) and how much of it
// covers the image, per level i = t * 255: colour = the ramp at t, alpha_256 =
// round(256 * (0.15 + 0.65 t)). Over a pixel p: (colour * alpha + p * (256 - alpha) + 128) >> 8.
struct HeatLevel {
  StyleColour colour;
  int alpha_256 = 0;
};
const std::array<HeatLevel, 256>& HeatLevels();
StyleColour HeatRampColour(double t);  // the ramp itself, t in [0, 1]
uint8_t BlendHeat(uint8_t pixel, int channel, const HeatLevel& level);

// ---- Markers and status

inline constexpr StyleColour kPredictedColour = {0, 255, 255};  // the policy's target: cyan
inline constexpr StyleColour kReferenceColour = {60, 255, 60};  // the expert's target: green
// A counterfactual pass's target (a segment dropped or forced kept: the studio): magenta.
inline constexpr StyleColour kCounterfactualColour = {255, 60, 255};
inline constexpr StyleColour kMarkerOutline = {0, 0, 0};
inline constexpr StyleColour kSuccessColour = {90, 220, 90};
inline constexpr StyleColour kFailureColour = {240, 80, 80};
inline constexpr StyleColour kWarningColour = {250, 190, 40};  // a failing step, stuck

// ---- Blocks: A plain, B merge, C prune (the GoS paper's letters).
inline char BlockLetter(BlockKind kind) {
  switch (kind) {
    case BlockKind::kPlain:
      return 'A';
    case BlockKind::kMerge:
      return 'B';
    case BlockKind::kPrune:
      return 'C';
  }
  return '?';
}

// The module as JavaScript for the snapshot's viewer: one statement,
// `const GOS_STYLE = Object.freeze({...});`, with palette, prunedColour, blendTokenPercent,
// hatchPeriodPx, heatLevels ([[r, g, b, alpha_256] x 256]), predictedColour, referenceColour,
// markerOutline, successColour, failureColour, warningColour and blockLetters
// ({plain: 'A', merge: 'B', prune: 'C'}). The viewer's heatmap levels are normalised with the
// rule above before they reach the page (studio/snapshot.cc).
std::string VisualStyleJavaScript();

}  // namespace gos
