// studio/overlay.h: token groups replayed from a trace, the per-view overlays on small
// hand-made views with known labels, and the debug frame (deterministic, even, and a golden of
// a real open_oven step from an untrained network).
#include "studio/overlay.h"

#include <algorithm>
#include <array>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "base/error.h"
#include "engine/image_io.h"
#include "engine/renderer.h"
#include "policy/network.h"
#include "policy/observation.h"
#include "policy/trace.h"
#include "scenes/task_scene.h"
#include "studio/frame_text.h"
#include "studio/trace_review.h"
#include "tests/support/golden.h"

namespace gos {
namespace {

using Pixel = std::array<uint8_t, 3>;

Pixel At(const RgbImage& image, int x, int y) {
  const size_t offset = (static_cast<size_t>(y) * image.width + x) * 3;
  return {image.rgb[offset], image.rgb[offset + 1], image.rgb[offset + 2]};
}

PngImage ToPng(const RgbImage& image) {
  PngImage png{image.width, image.height, 3, 8, {}};
  png.samples.assign(image.rgb.begin(), image.rgb.end());
  return png;
}

// A 12 x 8 view with four segments and a uniform colour (so that a pixel's colour depends on
// its token only):
//   columns 0-2, rows 0-3: segment 0 "oven/door"     columns 3-5, rows 0-3: segment 1 "oven/handle"
//   columns 6-8, rows 0-3: segment 2 "table/top"     columns 0-5, rows 5-7: segment 3 ""
//   everything else unlabelled.
// Blocks: 1 merges segments 0 and 1 (3 tokens), 2 prunes segment 2 (2 tokens).
constexpr int kWidth = 12, kHeight = 8;
constexpr Pixel kViewColour = {90, 120, 150};

int LabelOf(int x, int y) {
  if (y <= 3 && x <= 8) return x / 3;
  if (y >= 5 && x <= 5) return 3;
  return -1;
}

TraceView MakeMergePruneView() {
  TraceView view;
  view.camera = "front";
  view.width = kWidth;
  view.height = kHeight;
  const char* names[] = {"oven/door", "oven/handle", "table/top", ""};
  for (int s = 0; s < 4; ++s) view.segments.push_back({s, names[s], 0, {kWidth, kHeight, 0, 0}});
  PngImage rgb{kWidth, kHeight, 3, 8, {}};
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const int label = LabelOf(x, y);
      view.labels.push_back(label);
      rgb.samples.insert(rgb.samples.end(), kViewColour.begin(), kViewColour.end());
      if (label < 0) continue;
      TraceSegment& segment = view.segments[label];
      ++segment.area_px;
      segment.bbox_px = {std::min(segment.bbox_px[0], x), std::min(segment.bbox_px[1], y),
                         std::max(segment.bbox_px[2], x + 1), std::max(segment.bbox_px[3], y + 1)};
    }
  }
  view.rgb_png = EncodePngBytes(rgb, "test rgb");

  TraceBlock merge;
  merge.kind = BlockKind::kMerge;
  merge.tokens = {{{0, 1}, 0.5}, {{2}, 0.2}, {{3}, 0.3}};
  merge.groups = {{0, {0, 1}, {0.5, 0.5}}, {1, {2}, {1.0}}, {2, {3}, {1.0}}};
  TraceBlock prune;
  prune.kind = BlockKind::kPrune;
  prune.tokens = {{{0, 1}, 0.6}, {{3}, 0.4}};
  prune.pruned = {{1, {2}, 0.2}};
  view.blocks = {merge, prune};
  return view;
}

// A valid one-view trace around a view (the schedule matches MakeMergePruneView's blocks).
Trace MakeTrace(const TraceView& view) {
  Trace trace;
  trace.model = "gos";
  trace.config = "small";
  trace.schedule = "B3,C2";
  trace.segment_source = "parts";
  trace.task = "open_oven";
  trace.variant = "challenging";
  trace.language = "open the oven";
  trace.views = {view};
  return trace;
}

TEST(OverlayTest, HandMadeTraceIsValid) {
  // The views below are what a real trace could hold, so the overlays are tested on real cases.
  EXPECT_NO_THROW(ValidateTrace(MakeTrace(MakeMergePruneView()), "test"));
}

TEST(OverlayTest, GroupsAfterBlockReplaysMergeThenPrune) {
  const TraceView view = MakeMergePruneView();

  const SegmentGroups before = GroupsAfterBlock(view, 0);
  EXPECT_EQ(before.block, 0);
  EXPECT_EQ(before.token_of_segment, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(before.pruned_in_block, (std::vector<int>{0, 0, 0, 0}));
  EXPECT_EQ(before.token_attention, (std::vector<double>{0, 0, 0, 0}));

  const SegmentGroups merged = GroupsAfterBlock(view, 1);
  EXPECT_EQ(merged.token_of_segment, (std::vector<int>{0, 0, 1, 2}));
  EXPECT_EQ(merged.pruned_in_block, (std::vector<int>{0, 0, 0, 0}));
  EXPECT_EQ(merged.token_attention, (std::vector<double>{0.5, 0.2, 0.3}));

  const SegmentGroups pruned = GroupsAfterBlock(view, 2);
  EXPECT_EQ(pruned.block, 2);
  EXPECT_EQ(pruned.token_of_segment, (std::vector<int>{0, 0, -1, 1}));
  EXPECT_EQ(pruned.pruned_in_block, (std::vector<int>{0, 0, 2, 0}));
  EXPECT_EQ(pruned.token_attention, (std::vector<double>{0.6, 0.4}));

  EXPECT_THROW(GroupsAfterBlock(view, 3), InputError);
  EXPECT_THROW(GroupsAfterBlock(view, -1), InputError);
  try {
    GroupsAfterBlock(view, 3);
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()), "trace: view 'front': block 3 is out of range (0..2)");
  }
}

TEST(OverlayTest, ExpertViewHasBlockZeroOnly) {
  TraceView view = MakeMergePruneView();
  view.blocks.clear();
  EXPECT_EQ(GroupsAfterBlock(view, 0).token_of_segment, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_THROW(GroupsAfterBlock(view, 1), InputError);
}

TEST(OverlayTest, TokenColoursAreStableAndDistinct) {
  EXPECT_EQ(TokenColour(0), (Pixel{230, 25, 75}));
  EXPECT_EQ(TokenColour(19), (Pixel{0, 100, 0}));
  // Beyond the table: the golden-ratio hue walk, h = 0.1 for token 20 (s 0.65, v 0.95).
  EXPECT_EQ(TokenColour(20), (Pixel{242, 179, 85}));
  EXPECT_EQ(TokenColour(-1), (Pixel{128, 128, 128}));
  std::set<Pixel> colours;
  for (int token = 0; token < 40; ++token) {
    EXPECT_EQ(TokenColour(token), TokenColour(token));
    colours.insert(TokenColour(token));
    const Pixel c = TokenColour(token);
    EXPECT_FALSE(c[0] == c[1] && c[1] == c[2]) << "token " << token << " is grey (= pruned)";
  }
  EXPECT_EQ(colours.size(), 40u);
}

TEST(OverlayTest, OverlayKindNamesRoundTrip) {
  for (const OverlayKind kind :
       {OverlayKind::kGroups, OverlayKind::kHeatmap, OverlayKind::kRgb, OverlayKind::kDepth}) {
    EXPECT_EQ(ParseOverlayKind(OverlayKindName(kind)), kind);
  }
  EXPECT_THROW(ParseOverlayKind("segments"), InputError);
}

// The output pixel in the middle of source pixel (x, y) at scale 3 (never on a border).
constexpr int kScale = 3;
Pixel Centre(const RgbImage& image, int x, int y) {
  return At(image, x * kScale + 1, y * kScale + 1);
}

Pixel Blended(const Pixel& token, const Pixel& under) {
  Pixel out;
  for (int c = 0; c < 3; ++c)
    out[c] = static_cast<uint8_t>((token[c] * 55 + under[c] * 45 + 50) / 100);
  return out;
}

TEST(OverlayTest, GroupsColourTokensBeforeAndAfterTheMerge) {
  const TraceView view = MakeMergePruneView();
  const RgbImage before = DrawView(view, OverlayKind::kGroups, 0, kScale);
  ASSERT_EQ(before.width, kWidth * kScale);
  ASSERT_EQ(before.height, kHeight * kScale);
  // Before the merge segments 0 and 1 are tokens 0 and 1: different colours.
  EXPECT_NE(Centre(before, 1, 1), Centre(before, 4, 1));
  EXPECT_EQ(Centre(before, 1, 1), Blended(TokenColour(0), kViewColour));
  EXPECT_EQ(Centre(before, 4, 1), Blended(TokenColour(1), kViewColour));
  EXPECT_EQ(Centre(before, 2, 6), Blended(TokenColour(3), kViewColour));

  // After it both are token 0, in segment 0's colour (the first of equal weights); segment 3
  // is now token 2 and keeps its colour (lineage: TokenLineage).
  const RgbImage merged = DrawView(view, OverlayKind::kGroups, 1, kScale);
  EXPECT_EQ(Centre(merged, 1, 1), Centre(merged, 4, 1));
  EXPECT_EQ(Centre(merged, 1, 1), Blended(TokenColour(0), kViewColour));
  EXPECT_EQ(Centre(merged, 2, 6), Blended(TokenColour(3), kViewColour));

  // Unlabelled pixels keep the image, in every block.
  for (const RgbImage* image : {&before, &merged}) {
    EXPECT_EQ(Centre(*image, 10, 2), kViewColour);
    EXPECT_EQ(Centre(*image, 10, 6), kViewColour);
    EXPECT_EQ(Centre(*image, 3, 4), kViewColour);
  }

  // A border on the last output column of segment 0 (before segment 1 starts): darker.
  const Pixel border = At(merged, 3 * kScale - 1, 4);
  const Pixel inside = At(merged, 3 * kScale - 2, 4);
  EXPECT_LT(border[0] + border[1] + border[2], inside[0] + inside[1] + inside[2]);
}

TEST(OverlayTest, PrunedSegmentIsGreyAndHatched) {
  const TraceView view = MakeMergePruneView();
  // Before the prune block segment 2 has a colour.
  const Pixel coloured = Centre(DrawView(view, OverlayKind::kGroups, 1, kScale), 7, 1);
  EXPECT_FALSE(coloured[0] == coloured[1] && coloured[1] == coloured[2]);

  const RgbImage pruned = DrawView(view, OverlayKind::kGroups, 2, kScale);
  std::set<int> greys;
  for (int y = 0; y < 4 * kScale; ++y) {
    for (int x = 6 * kScale; x < 9 * kScale; ++x) {
      const Pixel p = At(pruned, x, y);
      ASSERT_TRUE(p[0] == p[1] && p[1] == p[2]) << "pixel " << x << "," << y << " is not grey";
      greys.insert(p[0]);
    }
  }
  // Hatching: darker diagonals on lighter grey (and the darker border), so the segment's
  // interior (without its border row and column) holds at least two greys along a diagonal.
  EXPECT_GE(greys.size(), 2u);
  const int x0 = 6 * kScale, y0 = 0;
  std::set<int> diagonal, along_hatch;
  for (int i = 0; i < 6; ++i) diagonal.insert(At(pruned, x0 + i, y0 + 1)[0]);
  EXPECT_GE(diagonal.size(), 2u) << "no hatch pattern along a row of the pruned segment";
  // The hatch runs diagonally: the pixel one step down-left of a hatch pixel is hatch too.
  for (int x = x0 + 1; x < x0 + 7; ++x) {
    for (int y = 1; y < 6; ++y) {
      if (At(pruned, x, y)[0] < At(pruned, x + 1, y)[0]) {
        along_hatch.insert(At(pruned, x - 1, y + 1)[0] == At(pruned, x, y)[0]);
      }
    }
  }
  EXPECT_EQ(along_hatch, (std::set<int>{1}));

  // The other segments keep their colours (segment 3 is token 1 now, in its own colour).
  EXPECT_EQ(Centre(pruned, 1, 1), Blended(TokenColour(0), kViewColour));
  EXPECT_EQ(Centre(pruned, 2, 6), Blended(TokenColour(3), kViewColour));
}

TEST(OverlayTest, RgbDepthAndMissingImages) {
  TraceView view = MakeMergePruneView();
  const RgbImage rgb = DrawView(view, OverlayKind::kRgb, 0, 2);
  ASSERT_EQ(rgb.width, 24);
  for (size_t p = 0; p < rgb.rgb.size(); p += 3) {
    ASSERT_EQ((Pixel{rgb.rgb[p], rgb.rgb[p + 1], rgb.rgb[p + 2]}), kViewColour);
  }
  // Without labels the groups overlay is the plain image.
  TraceView unlabelled = view;
  unlabelled.labels.clear();
  EXPECT_EQ(DrawView(unlabelled, OverlayKind::kGroups, 2, 2).rgb, rgb.rgb);

  // Depth: near bright, far darker, no hit black.
  PngImage depth{kWidth, kHeight, 1, 16, std::vector<uint16_t>(kWidth * kHeight, 0)};
  depth.samples[0] = 500;   // (0, 0) near
  depth.samples[1] = 1500;  // (1, 0) far
  view.depth_png = EncodePngBytes(depth, "test depth");
  const RgbImage grey = DrawView(view, OverlayKind::kDepth, 0, 1);
  EXPECT_EQ(At(grey, 0, 0), (Pixel{255, 255, 255}));
  EXPECT_EQ(At(grey, 1, 0), (Pixel{55, 55, 55}));
  EXPECT_EQ(At(grey, 5, 5), (Pixel{0, 0, 0}));

  // No RGB: drawn on black, tokens blended over black.
  TraceView dark = MakeMergePruneView();
  dark.rgb_png.clear();
  const RgbImage groups = DrawView(dark, OverlayKind::kGroups, 0, kScale);
  EXPECT_EQ(Centre(groups, 10, 2), (Pixel{0, 0, 0}));
  EXPECT_EQ(Centre(groups, 1, 1), Blended(TokenColour(0), Pixel{0, 0, 0}));

  // Images or labels that do not decode: InputError naming the view.
  TraceView broken = MakeMergePruneView();
  broken.rgb_png = {1, 2, 3};
  try {
    DrawView(broken, OverlayKind::kRgb, 0, 1);
    ADD_FAILURE() << "no error for bad PNG bytes";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("front"), std::string::npos) << error.what();
  }
  broken = MakeMergePruneView();
  broken.labels.pop_back();
  EXPECT_THROW(DrawView(broken, OverlayKind::kGroups, 0, 1), InputError);
  broken = MakeMergePruneView();
  broken.labels[0] = 4;
  EXPECT_THROW(DrawView(broken, OverlayKind::kGroups, 0, 1), InputError);
}

TEST(OverlayTest, HeatmapMarksTheArgmax) {
  TraceView view = MakeMergePruneView();
  view.heatmap_size = 4;
  view.heatmap.assign(16, 0.02);
  view.heatmap[1 * 4 + 2] = 1.0 - 15 * 0.02;                           // cell (2, 1)
  view.argmax_px = {(2 + 0.5) * kWidth / 4, (1 + 0.5) * kHeight / 4};  // (7.5, 3.0)
  ASSERT_NO_THROW(ValidateTrace(MakeTrace(view), "test"));
  const int scale = 4;
  const RgbImage image = DrawView(view, OverlayKind::kHeatmap, 0, scale);
  const Pixel marker = {0, 255, 255};
  EXPECT_EQ(At(image, 30, 12), marker);      // argmax * scale
  EXPECT_EQ(At(image, 30 + 3, 12), marker);  // an arm of the cross
  EXPECT_EQ(At(image, 30, 12 - 3), marker);
  EXPECT_NE(At(image, 2, 28), marker);
  // Hot is brighter than cold (the ramp's top is pale yellow, its bottom black).
  const Pixel hot = At(image, 30 + 2, 12 + 2);  // inside the ring, off the cross
  const Pixel cold = At(image, 2, 28);
  EXPECT_GT(hot[0] + hot[1], cold[0] + cold[1]);
  // Without a heatmap: the image, unmarked.
  view.heatmap.clear();
  view.heatmap_size = 0;
  EXPECT_EQ(DrawView(view, OverlayKind::kHeatmap, 0, scale).rgb,
            DrawView(view, OverlayKind::kRgb, 0, scale).rgb);
}

TEST(OverlayTest, PrintableAsciiReplacesEverythingElse) {
  EXPECT_EQ(PrintableAscii("open the oven"), "open the oven");
  EXPECT_EQ(PrintableAscii("M\xc3\xbcller\n<b>"), "M?ller?<b>");
  EXPECT_EQ(PrintableAscii("\xe2\x82\xac 5"), "? 5");
  EXPECT_EQ(PrintableAscii(std::string("a\0b", 3)), "a?b");
  EXPECT_EQ(PrintableAscii("\xff\xbf"), "??");
  EXPECT_LE(TextWidthPx(FitText(std::string(500, 'w'), 100, TextSize::kSmall), TextSize::kSmall),
            100);
  EXPECT_EQ(FitText("short", 100, TextSize::kSmall), "short");
}

// Six 96 px views like the small config's, from the hand-made one scaled up 8x.
Trace MakeSixViewTrace() {
  Trace trace = MakeTrace(MakeMergePruneView());
  TraceView view = trace.views[0];
  view.width = 96;
  view.height = 64;
  view.labels.clear();
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 96; ++x) view.labels.push_back(LabelOf(x / 8, y / 8));
  }
  for (TraceSegment& segment : view.segments) {
    segment.area_px *= 64;
    for (int& bound : segment.bbox_px) bound *= 8;
  }
  view.rgb_png.clear();
  view.heatmap_size = 4;
  view.heatmap.assign(16, 1.0 / 16);
  view.argmax_px = {12, 8};
  trace.views.clear();
  for (const char* camera : {"front", "back", "left", "right", "overhead", "wrist"}) {
    view.camera = camera;
    if (view.camera == "wrist") view.heatmap.clear(), view.heatmap_size = 0;
    trace.views.push_back(view);
  }
  trace.views[2].height = 96;
  for (int y = 64; y < 96; ++y) {
    for (int x = 0; x < 96; ++x) trace.views[2].labels.push_back(-1);
  }
  return trace;
}

TEST(OverlayTest, DebugFrameIsDeterministicAndEven) {
  const Trace trace = MakeSixViewTrace();
  ASSERT_NO_THROW(ValidateTrace(trace, "test"));
  const FrameCaption caption{"open_oven", "open the \xc3\xb6ven", 3, "failed: timeout"};
  const RgbImage frame = ComposeDebugFrame(trace, -1, caption);
  // Six 96 px views: two cells of (192 + 4 + 192 + 8 + 232) per row, three rows, under a
  // caption of three lines (52 px).
  EXPECT_EQ(frame.width, 1284);
  EXPECT_EQ(frame.height, 702);
  EXPECT_EQ(frame.width % 2, 0);
  EXPECT_EQ(frame.height % 2, 0);
  EXPECT_EQ(frame.rgb.size(), static_cast<size_t>(frame.width) * frame.height * 3);
  EXPECT_EQ(ComposeDebugFrame(trace, -1, caption).rgb, frame.rgb);
  // -1 is the last block; another block draws something else.
  EXPECT_EQ(ComposeDebugFrame(trace, 2, caption).rgb, frame.rgb);
  EXPECT_NE(ComposeDebugFrame(trace, 0, caption).rgb, frame.rgb);
  EXPECT_THROW(ComposeDebugFrame(trace, 3, caption), InputError);
  // The status is drawn in red for a failure, green for a success.
  const auto count_colour = [](const RgbImage& image, const Pixel& colour) {
    int count = 0;
    for (int y = 0; y < 52; ++y) {
      for (int x = 0; x < image.width; ++x) count += At(image, x, y) == colour;
    }
    return count;
  };
  EXPECT_GT(count_colour(frame, {240, 80, 80}), 20);
  const RgbImage success = ComposeDebugFrame(trace, -1, {"open_oven", "x", 3, "success: open"});
  EXPECT_EQ(count_colour(success, {240, 80, 80}), 0);
  EXPECT_GT(count_colour(success, {90, 220, 90}), 20);

  // Odd sizes still give an even frame (five 193 px views: 3 rows of 207 px, 705 -> 706).
  Trace odd = trace;
  odd.views.resize(5);
  for (TraceView& view : odd.views) {
    view.width = view.height = 193;
    view.labels.clear();
    view.heatmap.clear();
    view.heatmap_size = 0;
    view.argmax_px = {0, 0};
  }
  const RgbImage odd_frame = ComposeDebugFrame(odd, -1, caption);
  EXPECT_EQ(odd_frame.width, 16 + 2 * (2 * 193 + 244) + 12);
  EXPECT_EQ(odd_frame.height, 706);
  // No views: the caption alone.
  odd.views.clear();
  const RgbImage empty = ComposeDebugFrame(odd, -1, caption);
  EXPECT_EQ(empty.width % 2, 0);
  EXPECT_EQ(empty.height % 2, 0);
}

// A real step: open_oven, challenging, seed 0, through the untrained small gos network (seed 0),
// as `gos infer` does it.
Trace InferOpenOvenStep() {
  const Policy policy(ModelVariant::kGos, ParseModelConfig("small"), 0);
  SceneOptions options;
  options.camera_size_px = policy.config().image_size_px;
  const TaskScene task_scene = MakeTaskScene("open_oven", Variant::kChallenging, 0, options);
  const std::unique_ptr<Renderer> renderer = Renderer::Create(task_scene.scene->render_model());
  SegmentOptions segment_options;
  segment_options.max_segments = policy.config().max_segments;
  const std::string source = SegmentSourceFor(ModelVariant::kGos, "parts");
  const PolicySample sample = MakePolicySample(*task_scene.scene, task_scene, ModelVariant::kGos,
                                               source, *renderer, segment_options);
  PolicyForwardOptions forward;
  forward.record_blocks = true;
  const PolicyOutput output = policy.Infer({sample}, forward);
  Trace trace;
  FillTrace(policy, sample, output.samples[0], &trace);
  trace.task = "open_oven";
  trace.variant = "challenging";
  trace.segment_source = source;
  ValidateTrace(trace, "open_oven step");
  return trace;
}

TEST(OverlayTest, DebugFrameOfOpenOvenMatchesGolden) {
  const Trace trace = InferOpenOvenStep();
  const FrameCaption caption{trace.task, trace.language, 0, "running"};
  const RgbImage frame = ComposeDebugFrame(trace, -1, caption);
  EXPECT_EQ(frame.width, 1284);
  EXPECT_EQ(frame.height, 702);
  EXPECT_EQ(ComposeDebugFrame(trace, -1, caption).rgb, frame.rgb);
  // Tolerance: the images come from llvmpipe and the tokens from float arithmetic whose order
  // may differ between machines (threads, SIMD); a changed argmax cell moves the marker, a
  // changed last digit of an attention changes a few text pixels. 40 levels absorb shading
  // noise, 2% of the pixels (about 17k) a moved marker and some relabelled legend text, while a
  // different layout, palette or overlay changes far more.
  gos::testing::ExpectImageMatchesGolden("overlay_frame_open_oven", ToPng(frame),
                                         gos::testing::Tolerance{40, 0.02});
}

// The video's frame of the rendered scene: the debug frame's size, each view's image scaled
// into its groups panel, the caption's status as given.
TEST(OverlayTest, SceneFrameHasTheDebugFrameSizeAndTheImagesInTheGroupsPanels) {
  const Trace trace = MakeSixViewTrace();
  const FrameCaption caption{"open_oven", "open the oven", 3, "success: done"};
  const DebugFrameLayout layout = DebugFrameLayoutOf(trace);
  std::vector<RgbImage> views;
  for (int v = 0; v < 6; ++v) {  // 48 x 48 images, one colour each (row v of a small table)
    const Pixel colour = {static_cast<uint8_t>(40 * v), 200, static_cast<uint8_t>(250 - 40 * v)};
    RgbImage image{48, 48, {}};
    for (int p = 0; p < 48 * 48; ++p)
      image.rgb.insert(image.rgb.end(), colour.begin(), colour.end());
    views.push_back(image);
  }
  const RgbImage frame = ComposeMotionFrame(trace, views, caption, "final state");
  const RgbImage debug = ComposeDebugFrame(trace, -1, caption);
  EXPECT_EQ(frame.width, debug.width);
  EXPECT_EQ(frame.height, debug.height);
  ASSERT_EQ(layout.views.size(), 6u);
  for (int v = 0; v < 6; ++v) {
    const FrameRect& panel = layout.views[v].groups;
    const Pixel colour = {static_cast<uint8_t>(40 * v), 200, static_cast<uint8_t>(250 - 40 * v)};
    EXPECT_EQ(At(frame, panel.x, panel.y), colour) << v;
    EXPECT_EQ(At(frame, panel.x + panel.width - 1, panel.y + panel.height - 1), colour) << v;
    // The heatmap panel stays background: nothing was rendered there.
    const FrameRect& second = layout.views[v].second;
    EXPECT_NE(At(frame, second.x + 1, second.y + 1), colour) << v;
  }
  // A success caption is green in the caption bar.
  int green = 0;
  for (int y = 0; y < layout.caption.height; ++y) {
    for (int x = 0; x < frame.width; ++x) green += At(frame, x, y) == Pixel{90, 220, 90};
  }
  EXPECT_GT(green, 20);
}

// ---------------------------------------------------------------------------------------------
// Lineage colours (ToMe's group colouring) and the step's targets.

// Four segments in a row; block 1 merges segments 0 and 1 (weights 0.3, 0.7: segment 1
// dominates) into token 0 and passes 2 and 3 on as tokens 1 and 2; block 2 prunes token 1
// (segment 2), so segment 3 is token 1; block 3 is plain. Segment 3 is never merged: its index
// goes 3, 2, 1, 1 and its colour must not change.
TraceView MakeLineageView() {
  TraceView view;
  view.camera = "front";
  view.width = 16;
  view.height = 4;
  PngImage rgb{16, 4, 3, 8, {}};
  const char* names[] = {"room/floor", "table/top", "oven/door", "oven/handle"};
  for (int s = 0; s < 4; ++s) view.segments.push_back({s, names[s], 16, {4 * s, 0, 4 * s + 4, 4}});
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 16; ++x) {
      view.labels.push_back(x / 4);
      rgb.samples.insert(rgb.samples.end(), kViewColour.begin(), kViewColour.end());
    }
  }
  view.rgb_png = EncodePngBytes(rgb, "lineage rgb");
  TraceBlock merge;
  merge.kind = BlockKind::kMerge;
  merge.tokens = {{{0, 1}, 0.5}, {{2}, 0.2}, {{3}, 0.3}};
  merge.groups = {{0, {0, 1}, {0.3, 0.7}}};
  TraceBlock prune;
  prune.kind = BlockKind::kPrune;
  prune.tokens = {{{0, 1}, 0.6}, {{3}, 0.4}};
  prune.pruned = {{1, {2}, 0.2}};
  TraceBlock plain;
  plain.kind = BlockKind::kPlain;
  plain.tokens = prune.tokens;
  view.blocks = {merge, prune, plain};
  return view;
}

TEST(LineageTest, AnUnmergedTokenKeepsItsColourAndAGroupTakesItsDominantMembers) {
  const TraceView view = MakeLineageView();
  EXPECT_EQ(TokenLineage(view, 0), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(TokenLineage(view, 1), (std::vector<int>{1, 2, 3}));  // the group: segment 1's
  EXPECT_EQ(TokenLineage(view, 2), (std::vector<int>{1, 3}));
  EXPECT_EQ(TokenLineage(view, 3), (std::vector<int>{1, 3}));
  for (int block = 0; block <= 3; ++block) {
    const SegmentGroups groups = GroupsAfterBlock(view, block);
    EXPECT_EQ(GroupColour(groups, groups.token_of_segment[3]), TokenColour(3)) << block;
    const RgbImage image = DrawView(view, OverlayKind::kGroups, block, 1);
    EXPECT_EQ(At(image, 13, 1), Blended(TokenColour(3), kViewColour)) << block;
  }
  // The golden: blocks 0..3 side by side, 8x each.
  const int scale = 8;
  PngImage strip{4 * 16 * scale + 3 * 4, 4 * scale, 3, 8, {}};
  strip.samples.assign(static_cast<size_t>(strip.width) * strip.height * 3, 255);
  for (int block = 0; block <= 3; ++block) {
    const RgbImage image = DrawView(view, OverlayKind::kGroups, block, scale);
    for (int y = 0; y < image.height; ++y) {
      for (int x = 0; x < image.width; ++x) {
        const size_t to =
            (static_cast<size_t>(y) * strip.width + block * (image.width + 4) + x) * 3;
        std::copy_n(&image.rgb[(static_cast<size_t>(y) * image.width + x) * 3], 3,
                    &strip.samples[to]);
      }
    }
  }
  gos::testing::ExpectImageMatchesGolden("lineage_colours", strip, gos::testing::Tolerance{0, 0.0});
}

TEST(OverlayTest, StepTargetsAreDrawnWhereTheRigCameraSeesThem) {
  // A front view of the rig at 96 px; the table centre projects inside it.
  TraceView view;
  view.camera = "front";
  view.width = view.height = 96;
  Trace step;
  step.model = "gos";
  step.action.target_W = Eigen::Vector3d(0.2, 0.0, 0.8);
  step.views = {view};
  const std::optional<std::array<double, 2>> predicted = ProjectToView(view, step.action.target_W);
  ASSERT_TRUE(predicted.has_value());
  RgbImage blank{96, 96, std::vector<uint8_t>(96 * 96 * 3, 0)};
  RgbImage image = blank;
  DrawStepTargets(&image, step, view, 1, true);
  const int u = static_cast<int>((*predicted)[0]), v = static_cast<int>((*predicted)[1]);
  EXPECT_EQ(At(image, u, v), (Pixel{0, 255, 255}));  // the cross's centre, cyan
  // Without a result there is no reference; with one, a green X at its projection.
  TraceStepResult result;
  TraceAction reference;
  reference.target_W = Eigen::Vector3d(0.3, 0.1, 0.8);
  result.reference = reference;
  step.result = result;
  image = blank;
  DrawStepTargets(&image, step, view, 1, false);
  const std::array<double, 2> r = *ProjectToView(view, reference.target_W);
  EXPECT_EQ(At(image, static_cast<int>(r[0]), static_cast<int>(r[1])), (Pixel{60, 255, 60}));
  int cyan = 0;  // no predicted marker was asked for
  for (int y = 0; y < 96; ++y) {
    for (int x = 0; x < 96; ++x) cyan += At(image, x, y) == Pixel{0, 255, 255};
  }
  EXPECT_EQ(cyan, 0);
  // The wrist has no rig pose: nothing is drawn.
  view.camera = "wrist";
  EXPECT_FALSE(ProjectToView(view, reference.target_W).has_value());
}

}  // namespace
}  // namespace gos
