// The HTML snapshot (studio/snapshot.h): escaping, size, and the page itself in headless
// Chromium (Debian's `chromium`; scripts/install-deps.sh installs it). `gos snapshot` as a user
// runs it is tested in tests/cli/snapshot_cli_test.cc.
//
// The page tests use a frozen real trace, tests/studio/testdata/snapshot_open_oven.trace.json
// (gos infer, open_oven challenging seed 0, gos small untrained, 96 px; depth images dropped),
// so that the viewer's golden changes only when the viewer or Chromium does. After a trace
// schema change, regenerate it with UPDATE_SNAPSHOT_TRACE=1 (SnapshotTest.FrozenTraceIsCurrent
// infers it as `gos infer` does and drops the depth images), then the screenshot with
// UPDATE_GOLDEN=1.
#include "studio/snapshot.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/image_io.h"
#include "policy/model_config.h"
#include "policy/network.h"
#include "policy/scene_inference.h"
#include "policy/trace.h"
#include "scenes/task.h"
#include "studio/overlay.h"
#include "studio/studio_script.h"
#include "studio/studio_session.h"
#include "studio/trace_review.h"
#include "studio/visual_style.h"
#include "tests/support/files.h"
#include "tests/support/golden.h"
#include "tests/support/subprocess.h"
#include "tests/support/temp_dir.h"

namespace gos {
namespace {

namespace fs = std::filesystem;
using gos::testing::ReadFile;
using gos::testing::RunCommand;
using gos::testing::RunResult;
using gos::testing::TempDir;

const fs::path kFrozenTrace =
    fs::path(GOS_SOURCE_DIR) / "tests/studio/testdata/snapshot_open_oven.trace.json";

const std::string kHostileName = "</script><img src=x onerror=alert(1)>";
const std::string kHostileGoal = "open the <b>oven</b> & \"quote\" 'it'\u2028now";

EpisodeTrace FrozenTrace() { return ReadTrace(kFrozenTrace); }

// One real step replicated as steps 0..count-1 of a finished episode.
EpisodeTrace ReplicatedTrace(const Trace& step, int count) {
  EpisodeTrace episode;
  for (int i = 0; i < count; ++i) {
    episode.steps.push_back(step);
    episode.steps.back().step = i;
  }
  episode.outcome = TraceOutcome{false, "max steps reached", count};
  return episode;
}

// A step result whose reference lies `error_mm` from the frozen trace's target (along x).
TraceStepResult FailingResult(double error_mm) {
  const EpisodeTrace frozen = ReadTrace(kFrozenTrace);
  TraceStepResult result;
  TraceAction reference = frozen.steps[0].action;
  reference.target_W.x() += error_mm / 1000;
  result.reference = reference;
  result.reference_phase = "plan";
  result.translation_error_mm = error_mm;
  result.rotation_error_deg = 4;
  result.gripper_agrees = error_mm < 100;
  result.executor = "reached";
  result.check = "door at 2 deg (needs 60)";
  return result;
}

// The frozen trace with attacker-chosen text wherever the trace holds free text.
EpisodeTrace HostileTrace() {
  EpisodeTrace episode = FrozenTrace();
  for (Trace& step : episode.steps) {
    step.language = kHostileGoal;
    for (TraceSegment& segment : step.views[0].segments) segment.name = kHostileName;
  }
  episode.outcome = TraceOutcome{false, kHostileName, 1};
  return episode;
}

// The text of <script type="application/json" id="trace">, or "" when missing.
std::string TraceJsonBlock(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"trace\">";
  const size_t begin = html.find(open);
  if (begin == std::string::npos) return "";
  const size_t end = html.find("</script>", begin + open.size());
  if (end == std::string::npos) return "";
  return html.substr(begin + open.size(), end - begin - open.size());
}

// The page without the trace's JSON: the markup, the style sheet and the viewer script.
std::string Markup(const std::string& html) {
  std::string json = TraceJsonBlock(html);
  std::string markup = html;
  const size_t at = markup.find(json);
  if (!json.empty() && at != std::string::npos) markup.erase(at, json.size());
  return markup;
}

// ---------------------------------------------------------------------------------------------
// The library.

TEST(SnapshotTest, TraceTextNeverReachesTheMarkupUnescaped) {
  const EpisodeTrace trace = HostileTrace();
  const std::string html = BuildSnapshotHtml(trace, "title " + kHostileName);
  const std::string json = TraceJsonBlock(html);
  ASSERT_FALSE(json.empty());
  // Nothing in the JSON can end its element or start a tag or comment; U+2028 is escaped.
  for (const std::string forbidden : {"</", "<script", "<!--", "<img", "<b>", "&", "\u2028"}) {
    EXPECT_EQ(json.find(forbidden), std::string::npos) << forbidden;
  }
  // The markup holds the title escaped, and no trace text in any form.
  const std::string markup = Markup(html);
  EXPECT_EQ(markup.find("<img"), std::string::npos);
  EXPECT_NE(markup.find("<title>title &lt;/script&gt;&lt;img src=x onerror=alert(1)&gt;</title>"),
            std::string::npos);
  EXPECT_EQ(markup.find("<b>oven"), std::string::npos);
  // Exactly the template's two script elements end: the trace's and the viewer's.
  size_t script_ends = 0;
  for (size_t at = html.find("</script"); at != std::string::npos;
       at = html.find("</script", at + 1)) {
    ++script_ends;
  }
  EXPECT_EQ(script_ends, 2u);
}

TEST(SnapshotTest, EmbeddedJsonReadsBackAsTheTraceText) {
  const EpisodeTrace trace = HostileTrace();
  const nlohmann::json json = nlohmann::json::parse(TraceJsonBlock(BuildSnapshotHtml(trace, "t")));
  const nlohmann::json& step = json.at("steps").at(0);
  EXPECT_EQ(step.at("language"), kHostileGoal);
  EXPECT_EQ(step.at("views").at(0).at("segments").at(0).at("name"), kHostileName);
  EXPECT_EQ(json.at("outcome").at("reason"), kHostileName);
  // Labels as run-length pairs that expand to the trace's label map; the heatmap as bytes
  // scaled to its maximum; the RGB image byte for byte; no depth image.
  const TraceView& view = trace.steps[0].views[0];
  const nlohmann::json& view_json = step.at("views").at(0);
  std::vector<int> labels;
  const nlohmann::json& runs = view_json.at("labels");
  for (size_t i = 0; i + 1 < runs.size(); i += 2) {
    labels.insert(labels.end(), runs[i + 1].get<size_t>(), runs[i].get<int>());
  }
  EXPECT_EQ(labels, view.labels);
  EXPECT_EQ(DecodeBase64(view_json.at("rgb_png"), "rgb"), view.rgb_png);
  EXPECT_FALSE(view_json.contains("depth_png"));
  // The heatmap as the visual style's levels (studio/visual_style.h), 8 bits.
  const std::vector<uint8_t> heatmap = DecodeBase64(view_json.at("heatmap_u8"), "heatmap");
  ASSERT_EQ(heatmap.size(), view.heatmap.size());
  const HeatmapRange range = HeatmapRangeOf(view.heatmap);
  EXPECT_EQ(view_json.at("heatmap_max").get<double>(), range.max_value);
  EXPECT_EQ(view_json.at("heatmap_min").get<double>(), range.min_value);
  EXPECT_GT(range.max_value, 0);
  for (size_t i = 0; i < heatmap.size(); ++i) {
    EXPECT_NEAR(heatmap[i] / 255.0, HeatmapLevel(view.heatmap[i], range), 0.5 / 255 + 1e-12) << i;
  }
  ASSERT_EQ(view_json.at("blocks").size(), view.blocks.size());
  EXPECT_EQ(view_json.at("blocks").back().at("tokens").size(), view.blocks.back().tokens.size());
}

TEST(SnapshotTest, PageFetchesNothing) {
  std::string html = BuildSnapshotHtml(FrozenTrace(), "t");
  // The SVG namespace is a name that createElementNS needs, never fetched: the one URL allowed.
  const std::string svg_namespace = "'http://www.w3.org/2000/svg'";
  for (size_t at = html.find(svg_namespace); at != std::string::npos;
       at = html.find(svg_namespace)) {
    html.erase(at, svg_namespace.size());
  }
  for (const std::string reference : {"http://", "https://", "url(", "@import", "<link"}) {
    EXPECT_EQ(html.find(reference), std::string::npos) << reference;
  }
  // And forbids it: the page's policy allows inline script and style and data: images only.
  EXPECT_NE(html.find("default-src 'none'"), std::string::npos);
}

TEST(SnapshotTest, TenStepsOfSixViewsStayUnderThreeMegabytes) {
  const EpisodeTrace frozen = FrozenTrace();
  ASSERT_EQ(frozen.steps[0].views.size(), 6u);
  ASSERT_EQ(frozen.steps[0].views[0].width, 96);
  // Each step with a result (reference, errors), as gos record writes them.
  EpisodeTrace ten = ReplicatedTrace(frozen.steps[0], 10);
  for (Trace& step : ten.steps) step.result = FailingResult(step.step * 40.0);
  const std::string html = BuildSnapshotHtml(ten, "ten steps");
  std::printf("snapshot of 10 steps x 6 views at 96 px: %zu bytes (%.2f MB)\n", html.size(),
              html.size() / 1e6);
  EXPECT_LE(html.size(), 3'000'000u);
}

// Rewrites the frozen trace from a fresh inference (what `gos infer` writes) when
// UPDATE_SNAPSHOT_TRACE=1; otherwise checks that it still reads (the schema is current) and holds
// what the page tests need.
TEST(SnapshotTest, FrozenTraceIsCurrent) {
  if (std::getenv("UPDATE_SNAPSHOT_TRACE") != nullptr) {
    // What `gos infer --task open_oven --variant challenging --seed 0 --model gos --config
    // small` writes.
    SceneInferenceOptions options;
    options.task = "open_oven";
    options.variant = Variant::kChallenging;
    options.seed = 0;
    EpisodeTrace trace =
        InferFirstObservationTrace(Policy(ModelVariant::kGos, SmallConfig(), 0), options);
    for (Trace& step : trace.steps) {
      for (TraceView& view : step.views) view.depth_png.clear();
    }
    WriteTrace(kFrozenTrace, trace);
  }
  const EpisodeTrace trace = FrozenTrace();
  ASSERT_EQ(trace.steps.size(), 1u);
  EXPECT_EQ(trace.steps[0].task, "open_oven");
  for (const TraceView& view : trace.steps[0].views) {
    EXPECT_FALSE(view.labels.empty()) << view.camera;
    EXPECT_FALSE(view.rgb_png.empty()) << view.camera;
    EXPECT_FALSE(view.blocks.empty()) << view.camera;
  }
}

// ---------------------------------------------------------------------------------------------
// The page in headless Chromium.

// Whether Debian's chromium is on the PATH; a missing browser is a failure, not a skip.
bool HaveChromium() {
  const RunResult which = RunCommand("command -v chromium");
  if (which.exit_code == 0) return true;
  ADD_FAILURE() << "chromium not found on PATH: the HTML snapshot tests need Debian's chromium; "
                   "run scripts/install-deps.sh";
  return false;
}

// The value of attribute `name` of the page's <output id="gos-status">, or "<missing>".
std::string StatusAttribute(const std::string& dom, const std::string& name) {
  const size_t begin = dom.find("<output id=\"gos-status\"");
  if (begin == std::string::npos) return "<missing>";
  const std::string tag = dom.substr(begin, dom.find('>', begin) - begin);
  // Plain finds: libstdc++'s std::regex recurses once per character of `[^"]*`, and a long
  // attribute (a heatmap's values) overflowed the stack under AddressSanitizer.
  const std::string key = " " + name + "=\"";
  const size_t value = tag.find(key);
  if (value == std::string::npos) return "<missing>";
  const size_t start = value + key.size(), end = tag.find('"', start);
  if (end == std::string::npos) return "<missing>";
  return tag.substr(start, end - start);
}

// Headless Chromium on file://PAGE#FRAGMENT with `mode` (--dump-dom or --screenshot=...): a
// fresh profile per run, no GPU, `budget_ms` of virtual time for the page's work, 60 s at most.
RunResult RunChromiumOnce(const fs::path& page, const std::string& fragment,
                          const std::string& mode, const std::string& extra, int budget_ms) {
  TempDir profile;
  const std::string command =
      "timeout 60 chromium --headless --disable-gpu --no-sandbox --no-first-run "
      "--allow-file-access-from-files --enable-logging=stderr --v=0 "
      "--virtual-time-budget=" +
      std::to_string(budget_ms) + " --user-data-dir='" + profile.path().string() + "' " + extra +
      " " + mode + " 'file://" + page.string() + "#" + fragment + "'";
  return RunCommand(command);
}

// RunChromiumOnce with 5 s of virtual time; a DOM dump whose page still says "loading" (its
// image decoding is real work, which virtual time does not wait for: a CI run sharing the
// cores with a training job once dumped it half-way) is taken again with 30 s.
RunResult RunChromium(const fs::path& page, const std::string& fragment, const std::string& mode,
                      const std::string& extra = "") {
  RunResult run = RunChromiumOnce(page, fragment, mode, extra, 5000);
  if (mode == "--dump-dom" && StatusAttribute(run.stdout_text, "data-state") == "loading")
    run = RunChromiumOnce(page, fragment, mode, extra, 30000);
  return run;
}

// The page reported ready, wrote no error, and the browser logged no script error, console
// message or refused load.
void ExpectCleanLoad(const RunResult& run) {
  EXPECT_EQ(run.exit_code, 0) << run.stderr_text;
  EXPECT_EQ(StatusAttribute(run.stdout_text, "data-state"), "ready") << run.stdout_text;
  EXPECT_NE(run.stdout_text.find("<pre id=\"gos-errors\" hidden=\"\"></pre>"), std::string::npos)
      << run.stdout_text;
  for (const std::string sign : {"Uncaught", ":CONSOLE", "Refused to"}) {
    EXPECT_EQ(run.stderr_text.find(sign), std::string::npos) << sign << "\n" << run.stderr_text;
  }
}

// The parts joined by `separator` (appends: GCC 12 warns falsely on chains of string '+').
std::string Join(const std::vector<std::string>& parts, const std::string& separator) {
  std::string text;
  for (size_t i = 0; i < parts.size(); ++i) {
    if (i > 0) text.append(separator);
    text.append(parts[i]);
  }
  return text;
}

// FNV-1a over bytes as 8 hex digits, as the page's fnv1a computes it over RGB.
std::string Fnv1aHex(const std::vector<uint8_t>& bytes) {
  uint32_t hash = 0x811c9dc5u;
  for (const uint8_t byte : bytes) {
    hash ^= byte;
    hash *= 0x01000193u;
  }
  char text[9];
  std::snprintf(text, sizeof(text), "%08x", hash);
  return text;
}

// A view's groups as the page writes them: token index per segment, "," between segments.
std::string GroupsText(const TraceView& view, int block) {
  std::vector<std::string> tokens;
  for (const int token : GroupsAfterBlock(view, block).token_of_segment) {
    tokens.push_back(std::to_string(token));
  }
  return Join(tokens, ",");
}

TEST(SnapshotBrowserTest, LoadsWithoutErrorsAndABlockStepChangesTheDrawing) {
  if (!HaveChromium()) return;
  TempDir dir;
  const EpisodeTrace trace = FrozenTrace();
  const fs::path page = dir.path() / "snapshot.html";
  WriteSnapshot(page, trace);
  // A step from block k to k + 1 where block k + 1 merges or prunes, so the drawing changes.
  const std::vector<TraceBlock>& blocks = trace.steps[0].views[0].blocks;
  int from = 0;
  while (from + 1 < static_cast<int>(blocks.size()) && blocks[from].kind == BlockKind::kPlain) {
    ++from;
  }
  ASSERT_NE(blocks[from].kind, BlockKind::kPlain);
  const int to = from + 1;
  // #selftest: the page presses Right once and hovers view 0's first labelled pixel.
  const auto start = std::chrono::steady_clock::now();
  const RunResult run =
      RunChromium(page, "step=0&block=" + std::to_string(from) + "&selftest", "--dump-dom");
  std::printf("chromium --dump-dom: %.1f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  ExpectCleanLoad(run);
  const std::string& dom = run.stdout_text;
  EXPECT_EQ(StatusAttribute(dom, "data-block-before"), std::to_string(from));
  EXPECT_EQ(StatusAttribute(dom, "data-block-after"), std::to_string(to));
  const std::string before = StatusAttribute(dom, "data-checksum-before");
  const std::string after = StatusAttribute(dom, "data-checksum-after");
  EXPECT_EQ(before.size(), 6 * 9 - 1u) << before;  // six views' 8 hex digits, ','
  EXPECT_NE(before, after);
  // The page's groups are GroupsAfterBlock's, its palette TokenColour's, and each canvas shows
  // DrawView's groups overlay pixel for pixel (3 x 96 px).
  std::vector<std::string> groups, checksums, palette;
  for (const TraceView& view : trace.steps[0].views) {
    groups.push_back(GroupsText(view, to));
    checksums.push_back(Fnv1aHex(DrawView(view, OverlayKind::kGroups, to, 3).rgb));
  }
  for (int token = 0; token < 40; ++token) {
    const std::array<uint8_t, 3> colour = TokenColour(token);
    palette.push_back(Join(
        {std::to_string(colour[0]), std::to_string(colour[1]), std::to_string(colour[2])}, ","));
  }
  EXPECT_EQ(StatusAttribute(dom, "data-groups"), Join(groups, ";"));
  // Lineage colours as TokenLineage gives them.
  std::vector<std::string> lineages;
  for (const TraceView& view : trace.steps[0].views) {
    std::vector<std::string> values;
    for (const int segment : TokenLineage(view, to)) values.push_back(std::to_string(segment));
    lineages.push_back(Join(values, ","));
  }
  EXPECT_EQ(StatusAttribute(dom, "data-lineage"), Join(lineages, ";"));
  // Right was pressed with the block slider focused, and the address followed the state.
  EXPECT_EQ(StatusAttribute(dom, "data-fragment-after"),
            "#step=0&amp;block=" + std::to_string(to) + "&amp;overlay=groups&amp;selftest");
  EXPECT_EQ(StatusAttribute(dom, "data-palette"), Join(palette, ";"));
  EXPECT_EQ(after, Join(checksums, ","));
  // The tooltip names the hovered segment and its token after the step.
  const TraceView& front = trace.steps[0].views[0];
  const int segment = std::stoi(StatusAttribute(dom, "data-hover-segment"));
  ASSERT_GE(segment, 0);
  ASSERT_LT(segment, static_cast<int>(front.segments.size()));
  const size_t tooltip = dom.find("<div id=\"tooltip\"");
  ASSERT_NE(tooltip, std::string::npos);
  const std::string tooltip_text = dom.substr(tooltip, dom.find("</div>", tooltip) - tooltip);
  EXPECT_EQ(tooltip_text.find("hidden"), std::string::npos) << tooltip_text;
  const std::string name = front.segments[segment].name;
  EXPECT_NE(tooltip_text.find(name.empty() ? "segment " + std::to_string(segment) : name),
            std::string::npos)
      << tooltip_text;
  const int token = GroupsAfterBlock(front, to).token_of_segment[segment];
  EXPECT_NE(tooltip_text.find(token >= 0 ? "token " + std::to_string(token) : "pruned in block"),
            std::string::npos)
      << tooltip_text;
}

TEST(SnapshotBrowserTest, HostileTraceTextStaysText) {
  if (!HaveChromium()) return;
  TempDir dir;
  const fs::path page = dir.path() / "snapshot.html";
  WriteSnapshot(page, HostileTrace(), "title " + kHostileName);
  const RunResult run = RunChromium(page, "step=0&block=0&selftest", "--dump-dom");
  ExpectCleanLoad(run);
  // No element came from the text; the text shows escaped (in the header, legend, tooltip).
  const std::string& dom = run.stdout_text;
  EXPECT_EQ(dom.find("<img"), std::string::npos);
  EXPECT_EQ(dom.find("<b>oven"), std::string::npos);
  EXPECT_NE(dom.find("&lt;/script&gt;&lt;img src=x onerror=alert(1)&gt;"), std::string::npos);
  EXPECT_NE(dom.find("open the &lt;b&gt;oven&lt;/b&gt; &amp; \"quote\" 'it'"), std::string::npos);
}

TEST(SnapshotBrowserTest, ScreenshotMatchesGolden) {
  if (!HaveChromium()) return;
  // The page asks for DejaVu Sans first; without it the text is another font altogether.
  const RunResult font = RunCommand("fc-match 'DejaVu Sans'");
  ASSERT_NE(font.stdout_text.find("DejaVuSans"), std::string::npos)
      << "DejaVu Sans is missing (" << font.stdout_text
      << "): run scripts/install-deps.sh (fonts-dejavu-core)";
  TempDir dir;
  const fs::path page = dir.path() / "snapshot.html";
  WriteSnapshot(page, FrozenTrace());
  const fs::path screenshot = dir.path() / "screenshot.png";
  // Fixed window, scale, font hinting and scroll bars, so that only antialiasing may differ.
  const auto start = std::chrono::steady_clock::now();
  const RunResult run =
      RunChromium(page, "step=0&block=3", "--screenshot='" + screenshot.string() + "'",
                  "--window-size=1000,780 --force-device-scale-factor=1 --hide-scrollbars "
                  "--font-render-hinting=none --disable-lcd-text --force-color-profile=srgb");
  std::printf("chromium --screenshot: %.1f s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  ASSERT_TRUE(fs::exists(screenshot)) << run.stderr_text;
  PngImage image = ReadPng(screenshot);
  // Chromium writes RGBA (opaque); the golden is RGB.
  if (image.channels == 4) {
    PngImage rgb{image.width, image.height, 3, 8, {}};
    rgb.samples.reserve(rgb.num_samples());
    for (size_t i = 0; i < image.samples.size(); i += 4) {
      rgb.samples.insert(rgb.samples.end(), image.samples.begin() + i,
                         image.samples.begin() + i + 3);
    }
    image = std::move(rgb);
  }
  // Tolerance. On one machine the screenshot is bit-identical run after run (and with or
  // without the GPU process, font hinting or LCD text flags). What may differ elsewhere is
  // glyph rasterisation: the page's layout is in whole pixels whatever the font's advances
  // (studio/snapshot_viewer.css), so a different rasteriser changes text pixels only. Measured
  // with the harshest such change at hand, --disable-font-subpixel-positioning: 2.0% of the
  // pixels differ by more than 32 (2.8% by any amount), all of them text. Hence 32 and 3%:
  // enough for text, while a moved panel, a lost view or a changed style of the page shifts
  // far more (a 1 px vertical shift of the views alone: 13%). The views' pixels themselves are
  // checked exactly by LoadsWithoutErrorsAndABlockStepChangesTheDrawing.
  gos::testing::ExpectImageMatchesGolden("snapshot_open_oven", image, {32, 0.03});
}

void ExpectImagesClose(const PngImage& expected, const PngImage& actual,
                       const gos::testing::Tolerance& tolerance, const std::string& what) {
  const ImageComparison result = CompareImages(expected, actual, tolerance);
  EXPECT_TRUE(result.passed) << what << ": " << result.message;
}

// A failing three-step episode made from the frozen step: step 0 within the reference, step 1
// 262 mm off with the gripper disagreeing (the first failing step), step 2 the same again and
// stuck. The front view's oven body is renamed to the task's goal part "oven/handle", so the
// goal-part tracking has a part to follow.
EpisodeTrace FailingEpisode() {
  const Trace frozen = FrozenTrace().steps[0];
  EpisodeTrace episode = ReplicatedTrace(frozen, 3);
  for (Trace& step : episode.steps) {
    for (TraceSegment& segment : step.views[0].segments) {
      if (segment.name == "oven/body") segment.name = "oven/handle";
    }
  }
  episode.steps[0].result = FailingResult(12);
  episode.steps[1].result = FailingResult(262);
  episode.steps[2].result = FailingResult(262);
  episode.steps[2].result->stuck = true;
  episode.outcome = TraceOutcome{false, "no success after 3 steps: door at 2 deg (needs 60)", 3};
  return episode;
}

// The text of the element with `id` in a dumped DOM (tags removed), or "<missing>".
std::string ElementText(const std::string& dom, const std::string& id) {
  const size_t at = dom.find("id=\"" + id + "\"");
  if (at == std::string::npos) return "<missing>";
  const size_t begin = dom.find('>', at) + 1;
  std::string text;
  int depth = 0;
  for (size_t i = begin; i < dom.size(); ++i) {
    if (dom.compare(i, 2, "</") == 0) {
      if (depth == 0) break;
      --depth;
      i = dom.find('>', i);
    } else if (dom[i] == '<') {
      if (dom.compare(i, 4, "<br>") != 0 && dom.compare(i, 5, "<img ") != 0) ++depth;
      i = dom.find('>', i);
    } else {
      text += dom[i];
    }
  }
  return text;
}

std::string Format3(const Eigen::Vector3d& p) {
  char text[64];
  std::snprintf(text, sizeof(text), "(%.3f, %.3f, %.3f) m", p.x(), p.y(), p.z());
  return text;
}

// The issue's goal: from the page alone, the first failing step, where the policy aimed
// against the reference, and which goal part was merged away or pruned; plus the error plot
// and the comparison view (a second trace side by side).
TEST(SnapshotBrowserTest, FailingEpisodeShowsTheFirstFailingStepTheReferenceAndTheGoalParts) {
  if (!HaveChromium()) return;
  TempDir dir;
  const EpisodeTrace episode = FailingEpisode();
  const EpisodeTrace other = ReplicatedTrace(FrozenTrace().steps[0], 2);
  SnapshotExtras extras;
  extras.name = "policy";
  extras.compare = &other;
  extras.compare_name = "other variant";
  const fs::path page = dir.path() / "failing.html";
  WriteSnapshot(page, episode, "", extras);
  // No fragment: the page opens at step 0, the last block; go to the first failing step.
  const RunResult run = RunChromium(page, "step=1", "--dump-dom");
  ExpectCleanLoad(run);
  const std::string& dom = run.stdout_text;
  // The first failing step, in the summary and marked in the steps table.
  EXPECT_EQ(FirstFailingStep(episode), 1);
  const std::string first = ElementText(dom, "first-failing");
  EXPECT_NE(first.find("step 1: ref 262 mm / 4.0 deg off, gripper disagrees"), std::string::npos)
      << first;
  EXPECT_NE(dom.find("1 (first failing)"), std::string::npos);
  // Where it aimed and where the expert would have, with the numbers.
  const Trace& step = episode.steps[1];
  const std::string predicted = ElementText(dom, "predicted-line");
  const std::string reference = ElementText(dom, "reference-line");
  EXPECT_NE(predicted.find("predicted target " + Format3(step.action.target_W)), std::string::npos)
      << predicted;
  EXPECT_NE(reference.find(Format3(step.result->reference->target_W)), std::string::npos)
      << reference;
  // ... and in the views: the reference marker over the front view (an SVG layer).
  EXPECT_NE(dom.find("class=\"reference\""), std::string::npos);
  // The goal part's fate, as TrackGoalParts tells it.
  const std::vector<GoalPartTrack> tracks = TrackGoalParts(step, GoalPartsOfTask("open_oven"));
  ASSERT_FALSE(tracks.empty());
  const GoalPartTrack& handle = *std::find_if(tracks.begin(), tracks.end(), [](const auto& t) {
    return t.part == "oven/handle" && t.camera == "front";
  });
  ASSERT_FALSE(handle.segments.empty());
  const std::string goal_parts = ElementText(dom, "goal-parts");
  EXPECT_NE(goal_parts.find("oven/handle"), std::string::npos);
  EXPECT_NE(goal_parts.find(GoalPartSummary(handle)), std::string::npos)
      << GoalPartSummary(handle) << "\n"
      << goal_parts;
  EXPECT_TRUE(handle.first_background_block > 0 || handle.pruned_block > 0)
      << "the frozen step no longer merges or prunes the part: " << GoalPartSummary(handle);
  // The error plot and the comparison pane.
  EXPECT_NE(dom.find("id=\"plot-error\""), std::string::npos);
  EXPECT_NE(dom.find("data-pane=\"B\""), std::string::npos);
  EXPECT_NE(dom.find("B: other variant"), std::string::npos);
  // The stuck step is marked.
  EXPECT_NE(dom.find("STUCK"), std::string::npos);
  // Without a block in the fragment the page is at the last block.
  EXPECT_EQ(StatusAttribute(dom, "data-block"),
            std::to_string(episode.steps[1].views[0].blocks.size()));
}

// The issue's agreement test: the same heatmap drawn by the frames (ComposeDebugFrame), the
// ImGui studio (headless, its big view) and the snapshot (its canvas in Chromium) agree within
// a tolerance: the frames and ImGui draw DrawView's pixels; the page draws the same levels
// quantised to 8 bits (one level off changes a channel by a few units).
TEST(SnapshotBrowserTest, FramesImGuiAndTheSnapshotDrawTheSameHeatmap) {
  if (!HaveChromium()) return;
  const EpisodeTrace trace = FrozenTrace();
  const Trace& step = trace.steps[0];
  const TraceView& front = step.views[0];
  ASSERT_GT(front.heatmap_size, 0);
  const int last = static_cast<int>(front.blocks.size());
  const auto crop = [](const auto* rgb, int stride_width, int x0, int y0, int width, int height) {
    PngImage image{width, height, 3, 8, {}};
    for (int y = 0; y < height; ++y) {
      const auto* row = rgb + (static_cast<size_t>(y0 + y) * stride_width + x0) * 3;
      image.samples.insert(image.samples.end(), row, row + width * 3);
    }
    return image;
  };
  const auto to_png = [](const RgbImage& image) {
    PngImage png{image.width, image.height, 3, 8, {}};
    png.samples.assign(image.rgb.begin(), image.rgb.end());
    return png;
  };
  // The reference: DrawView at the page's scale (3 x 96 px).
  const PngImage expected = to_png(DrawView(front, OverlayKind::kHeatmap, last, 3));
  const gos::testing::Tolerance tolerance{12, 0.01};

  // 1. The frame: its heatmap panel (scale 2) against DrawView at 2.
  const RgbImage frame = ComposeDebugFrame(step, -1, {step.task, step.language, 0, "running"});
  const DebugFrameLayout layout = DebugFrameLayoutOf(step);
  const FrameRect& panel = layout.views[0].second;
  const PngImage frame_heatmap =
      crop(frame.rgb.data(), frame.width, panel.x, panel.y, panel.width, panel.height);
  ExpectImagesClose(to_png(DrawView(front, OverlayKind::kHeatmap, last, layout.scale)),
                    frame_heatmap, tolerance, "frame heatmap");

  // 2. The ImGui studio's big view with the heatmap overlay.
  TempDir dir;
  const fs::path trace_path = dir.path() / "trace.json";
  WriteTrace(trace_path, trace);
  StudioScript script = ParseStudioScript(
      "load " + trace_path.string() + "\nview front\noverlay heatmap\ncapture heat\n", "script");
  CheckStudioScript(
      {}, [](const fs::path& p) { return std::make_shared<const EpisodeTrace>(ReadTrace(p)); },
      &script);
  const HeadlessStudioRun run = RunStudioHeadless(script, {}, 1600, 900, dir.path() / "studio");
  ASSERT_EQ(run.big_view_rects.size(), 1u);
  const StudioImageRect rect = run.big_view_rects[0];
  ASSERT_GT(rect.width, 0);
  ASSERT_EQ(rect.width % front.width, 0);
  const PngImage capture = ReadPng(dir.path() / "studio" / "heat.png");
  const PngImage imgui_heatmap =
      crop(capture.samples.data(), capture.width, rect.x, rect.y, rect.width, rect.height);
  ExpectImagesClose(to_png(DrawView(front, OverlayKind::kHeatmap, last, rect.width / front.width)),
                    imgui_heatmap, gos::testing::Tolerance{12, 0.03},
                    "ImGui heatmap");  // its target markers lie on top

  // 3. The snapshot's canvas, read back as a PNG.
  const fs::path page = dir.path() / "snapshot.html";
  WriteSnapshot(page, trace);
  const RunResult browser = RunChromium(page, "overlay=heatmap&dumpcanvas=0", "--dump-dom");
  ExpectCleanLoad(browser);
  const std::string url = StatusAttribute(browser.stdout_text, "data-canvas");
  const std::string prefix = "data:image/png;base64,";
  ASSERT_EQ(url.compare(0, prefix.size(), prefix), 0) << url.substr(0, 80);
  PngImage page_heatmap =
      DecodePngBytes(DecodeBase64(url.substr(prefix.size()), "canvas"), "canvas");
  if (page_heatmap.channels == 4) {
    PngImage rgb{page_heatmap.width, page_heatmap.height, 3, 8, {}};
    for (size_t i = 0; i < page_heatmap.samples.size(); i += 4) {
      rgb.samples.insert(rgb.samples.end(), page_heatmap.samples.begin() + i,
                         page_heatmap.samples.begin() + i + 3);
    }
    page_heatmap = std::move(rgb);
  }
  ExpectImagesClose(expected, page_heatmap, tolerance, "snapshot heatmap");
}

}  // namespace
}  // namespace gos
