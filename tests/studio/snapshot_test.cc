// The HTML snapshot (studio/snapshot.h, `gos snapshot`): escaping, size, bad input, and the
// page itself in headless Chromium (Debian's `chromium`; scripts/install-deps.sh installs it).
//
// The page tests use a frozen real trace, tests/studio/testdata/snapshot_open_oven.trace.json
// (gos infer, open_oven challenging seed 0, gos small untrained, 96 px; depth images dropped),
// so that the viewer's golden changes only when the viewer or Chromium does. After a trace
// schema change, regenerate it with UPDATE_SNAPSHOT_TRACE=1 (SnapshotTest.FrozenTraceIsCurrent
// runs `gos infer` and drops the depth images), then the screenshot with UPDATE_GOLDEN=1.
#include "studio/snapshot.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/image_io.h"
#include "policy/trace.h"
#include "studio/overlay.h"
#include "tests/studio/run_gos.h"
#include "tests/support/files.h"
#include "tests/support/golden.h"
#include "tests/support/subprocess.h"
#include "tests/support/temp_dir.h"

namespace gos {
namespace {

namespace fs = std::filesystem;
using gos::testing::ExpectOneLineError;
using gos::testing::ReadFile;
using gos::testing::RunCommand;
using gos::testing::RunGos;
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
  const std::vector<uint8_t> heatmap = DecodeBase64(view_json.at("heatmap_u8"), "heatmap");
  ASSERT_EQ(heatmap.size(), view.heatmap.size());
  const double max_value = view_json.at("heatmap_max");
  EXPECT_GT(max_value, 0);
  for (size_t i = 0; i < heatmap.size(); ++i) {
    EXPECT_NEAR(heatmap[i] / 255.0 * max_value, view.heatmap[i], 0.5 / 255 * max_value + 1e-12)
        << i;
  }
  ASSERT_EQ(view_json.at("blocks").size(), view.blocks.size());
  EXPECT_EQ(view_json.at("blocks").back().at("tokens").size(), view.blocks.back().tokens.size());
}

TEST(SnapshotTest, PageFetchesNothing) {
  const std::string html = BuildSnapshotHtml(FrozenTrace(), "t");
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
  const std::string html = BuildSnapshotHtml(ReplicatedTrace(frozen.steps[0], 10), "ten steps");
  std::printf("snapshot of 10 steps x 6 views at 96 px: %zu bytes (%.2f MB)\n", html.size(),
              html.size() / 1e6);
  EXPECT_LE(html.size(), 3'000'000u);
}

// Rewrites the frozen trace from a fresh `gos infer` when UPDATE_SNAPSHOT_TRACE=1; otherwise
// checks that it still reads (the schema is current) and holds what the page tests need.
TEST(SnapshotTest, FrozenTraceIsCurrent) {
  if (std::getenv("UPDATE_SNAPSHOT_TRACE") != nullptr) {
    TempDir dir;
    const fs::path fresh = dir.path() / "t.json";
    const RunResult result = RunGos(
        "infer --task open_oven --variant challenging --seed 0 --model gos --config small "
        "--trace " +
        fresh.string());
    ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
    EpisodeTrace trace = ReadTrace(fresh);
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
// The command line.

TEST(SnapshotCliTest, WritesAPageFromAnInferTrace) {
  TempDir dir;
  const fs::path trace = dir.path() / "trace.json";
  const RunResult infer = RunGos(
      "infer --task open_oven --variant challenging --seed 0 --model gos --config small --trace " +
      trace.string());
  ASSERT_EQ(infer.exit_code, 0) << infer.stderr_text;
  const fs::path out = dir.path() / "snapshot.html";
  const RunResult result = RunGos("snapshot --trace " + trace.string() + " --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  EXPECT_NE(result.stdout_text.find("gos snapshot: 1 steps, 6 views -> " + out.string()),
            std::string::npos)
      << result.stdout_text;
  const std::string html = ReadFile(out);
  EXPECT_EQ(html,
            BuildSnapshotHtml(ReadTrace(trace), "GoS snapshot: open_oven (challenging, seed 0)"));
  // Written atomically: nothing else is left in the folder.
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir.path())) files += entry.is_regular_file();
  EXPECT_EQ(files, 2);
}

void ExpectBadInput(const std::string& args, const std::string& fragment) {
  const RunResult result = RunGos("snapshot " + args);
  EXPECT_EQ(result.exit_code, 2) << result.stderr_text;
  ExpectOneLineError(result, fragment);
}

TEST(SnapshotCliTest, MissingTraceIsAOneLineError) {
  TempDir dir;
  const std::string missing = (dir.path() / "no_such_trace.json").string();
  ExpectBadInput("--trace " + missing + " --out " + (dir.path() / "o.html").string(), missing);
  EXPECT_FALSE(fs::exists(dir.path() / "o.html"));
}

TEST(SnapshotCliTest, MalformedTraceIsAOneLineError) {
  TempDir dir;
  const fs::path bad = dir.Write("bad.json", "{\"schema\": 2, \"steps\": [");
  ExpectBadInput("--trace " + bad.string() + " --out " + (dir.path() / "o.html").string(),
                 bad.string());
  EXPECT_FALSE(fs::exists(dir.path() / "o.html"));
}

TEST(SnapshotCliTest, SchemaOneTraceIsAOneLineError) {
  TempDir dir;
  nlohmann::json json = nlohmann::json::parse(ReadFile(kFrozenTrace));
  json["schema"] = 1;
  const fs::path old = dir.Write("old.json", json.dump());
  const RunResult result =
      RunGos("snapshot --trace " + old.string() + " --out " + (dir.path() / "o.html").string());
  EXPECT_EQ(result.exit_code, 2);
  ExpectOneLineError(result, "trace schema 1 is not supported");
  EXPECT_NE(result.stderr_text.find(old.string()), std::string::npos) << result.stderr_text;
}

TEST(SnapshotCliTest, UnwritableOutputIsAOneLineError) {
  TempDir dir;
  const std::string trace = kFrozenTrace.string();
  // A folder that does not exist, a file where the folder should be, --out naming a folder.
  const fs::path missing_folder = dir.path() / "no_such_folder" / "o.html";
  ExpectBadInput("--trace " + trace + " --out " + missing_folder.string(), missing_folder.string());
  const fs::path file = dir.Write("plain_file", "x");
  ExpectBadInput("--trace " + trace + " --out " + (file / "o.html").string(), file.string());
  ExpectBadInput("--trace " + trace + " --out " + dir.path().string(), dir.path().string());
  // The trace itself, by its name or through a link: refused, the trace left as it was.
  const fs::path own = dir.path() / "own.json";
  fs::copy_file(kFrozenTrace, own);
  ExpectBadInput("--trace " + own.string() + " --out " + own.string(),
                 "--out " + own.string() + ": is the trace " + own.string() +
                     " itself (it would be overwritten)");
  const fs::path link = dir.path() / "link.json";
  fs::create_symlink(own, link);
  ExpectBadInput("--trace " + own.string() + " --out " + link.string(), "is the trace");
  EXPECT_EQ(fs::file_size(own), fs::file_size(kFrozenTrace));
  // A read-only folder (root may write anywhere, so only checked for other users).
  if (::geteuid() != 0) {
    const fs::path locked = dir.path() / "locked";
    fs::create_directories(locked);
    fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
    ExpectBadInput("--trace " + trace + " --out " + (locked / "o.html").string(), "not writable");
    fs::permissions(locked, fs::perms::owner_all);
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

// Headless Chromium on file://PAGE#FRAGMENT with `mode` (--dump-dom or --screenshot=...): a
// fresh profile per run, no GPU, 5 s of virtual time for the page's work, 60 s at most.
RunResult RunChromium(const fs::path& page, const std::string& fragment, const std::string& mode,
                      const std::string& extra = "") {
  TempDir profile;
  const std::string command =
      "timeout 60 chromium --headless --disable-gpu --no-sandbox --no-first-run "
      "--allow-file-access-from-files --enable-logging=stderr --v=0 "
      "--virtual-time-budget=5000 --user-data-dir='" +
      profile.path().string() + "' " + extra + " " + mode + " 'file://" + page.string() + "#" +
      fragment + "'";
  return RunCommand(command);
}

// The value of attribute `name` of the page's <output id="gos-status">, or "<missing>".
std::string StatusAttribute(const std::string& dom, const std::string& name) {
  const size_t begin = dom.find("<output id=\"gos-status\"");
  if (begin == std::string::npos) return "<missing>";
  const std::string tag = dom.substr(begin, dom.find('>', begin) - begin);
  const std::regex pattern(" " + name + "=\"([^\"]*)\"");
  std::smatch match;
  if (!std::regex_search(tag, match, pattern)) return "<missing>";
  return match[1];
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

}  // namespace
}  // namespace gos
