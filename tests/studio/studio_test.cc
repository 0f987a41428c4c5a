// The ImGui studio: its script (parsed and checked without GL), the 3D panel's geometry, and
// `gos studio --headless` run as a user would, with a golden of one frame.
#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "base/error.h"
#include "engine/image_io.h"
#include "policy/checkpoint.h"
#include "policy/model_config.h"
#include "policy/network.h"
#include "policy/trace.h"
#include "studio/studio_scene.h"
#include "studio/studio_script.h"
#include "tests/studio/run_gos.h"
#include "tests/support/golden.h"
#include "tests/support/subprocess.h"
#include "tests/support/temp_dir.h"

namespace gos {
namespace {

namespace fs = std::filesystem;
using gos::testing::ExpectOneLineError;
using gos::testing::RunGos;
using gos::testing::RunResult;
using gos::testing::TempDir;

// The InputError message of `body`, or "" when it does not throw one.
template <typename Body>
std::string InputErrorOf(Body body) {
  try {
    body();
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

// A small episode: `steps` steps of one "front" view with two segments and one merge block.
std::shared_ptr<const EpisodeTrace> MakeEpisode(int steps) {
  auto episode = std::make_shared<EpisodeTrace>();
  for (int s = 0; s < steps; ++s) {
    Trace step;
    step.step = s;
    TraceView view;
    view.camera = "front";
    view.width = view.height = 8;
    view.segments = {{0, "oven/door", 10, {0, 0, 4, 4}}, {1, "oven/handle", 4, {4, 4, 6, 6}}};
    TraceBlock block;
    block.kind = BlockKind::kMerge;
    block.tokens = {{{0, 1}, 1.0}};
    view.blocks = {block};
    step.views = {view};
    episode->steps.push_back(step);
  }
  return episode;
}

// ---------------------------------------------------------------------------------------------
// The script, without GL

TEST(StudioScriptTest, GoodScriptParsesWithLineNumbers) {
  const StudioScript script = ParseStudioScript(
      "# a comment\n"
      "load traces/t.json\n"
      "\n"
      "  step 0\r\n"
      "block 3\n"
      "view overhead\n"
      "overlay heatmap\n"
      "\t capture frame_01 \n",
      "s.txt");
  ASSERT_EQ(script.commands.size(), 6u);
  EXPECT_EQ(script.source_name, "s.txt");
  const StudioCommand& load = script.commands[0];
  EXPECT_EQ(load.kind, StudioCommandKind::kLoad);
  EXPECT_EQ(load.line, 2);
  EXPECT_EQ(load.argument, "traces/t.json");
  EXPECT_EQ(script.commands[1].kind, StudioCommandKind::kStep);
  EXPECT_EQ(script.commands[1].line, 4);
  EXPECT_EQ(script.commands[1].index, 0);
  EXPECT_EQ(script.commands[2].index, 3);
  EXPECT_EQ(script.commands[3].argument, "overhead");
  EXPECT_EQ(script.commands[4].overlay, OverlayKind::kHeatmap);
  EXPECT_EQ(script.commands[5].kind, StudioCommandKind::kCapture);
  EXPECT_EQ(script.commands[5].argument, "frame_01");
  EXPECT_EQ(script.commands[5].line, 8);
}

TEST(StudioScriptTest, UnknownCommandNamesItsLine) {
  const std::string message = InputErrorOf(
      [] { ParseStudioScript("load t.json\n\n# zoom in\nzoom 3\ncapture a\n", "s.txt"); });
  EXPECT_EQ(message,
            "s.txt:4: unknown command 'zoom' (commands: load, step, block, view, "
            "overlay, capture)");
}

TEST(StudioScriptTest, BadArgumentsNameTheirLine) {
  const std::pair<const char*, const char*> cases[] = {
      {"step -1", "'step' needs a non-negative integer, got '-1'"},
      {"step two", "'step' needs a non-negative integer, got 'two'"},
      {"block 1.5", "'block' needs a non-negative integer, got '1.5'"},
      {"block 99999999999", "'block' needs a non-negative integer"},
      {"block", "'block' takes one argument, a block number (got 0)"},
      {"view front back", "'view' takes one argument, a camera name (got 2)"},
      {"overlay tokens", "unknown overlay 'tokens' (overlays: groups, heatmap, rgb, depth)"},
      {"capture ../escape", "capture name '../escape' must be a plain file name"},
      {"capture sub/frame", "capture name 'sub/frame' must be a plain file name"},
      {"capture .", "capture name '.' must be a plain file name"},
  };
  for (const auto& [line, problem] : cases) {
    const std::string message = InputErrorOf(
        [&] { ParseStudioScript(std::string("load t.json\n") + line + "\n", "s.txt"); });
    EXPECT_EQ(message.rfind("s.txt:2: ", 0), 0u) << line << " -> " << message;
    EXPECT_NE(message.find(problem), std::string::npos) << line << " -> " << message;
  }
}

TEST(StudioScriptTest, CheckLoadsEachTraceAndRefusesWhatItDoesNotHold) {
  int loads = 0;
  const StudioTraceLoader load = [&](const fs::path& path) {
    ++loads;
    if (path == "missing.json") throw InputError("missing.json: cannot open");
    return MakeEpisode(2);
  };
  const auto check = [&](const std::string& text) {
    StudioScript script = ParseStudioScript(text, "s.txt");
    CheckStudioScript(StudioSelection(), load, &script);
    return script;
  };
  // A good script: every load carries its trace afterwards.
  const StudioScript good = check("load t.json\nstep 1\nblock 1\nview front\ncapture a\n");
  EXPECT_EQ(loads, 1);
  ASSERT_NE(good.commands[0].trace, nullptr);
  EXPECT_EQ(good.commands[0].trace->steps.size(), 2u);

  const std::pair<const char*, const char*> cases[] = {
      {"block 0\n", "s.txt:1: no trace loaded yet ('load TRACE' first, or --trace)"},
      {"load missing.json\n", "s.txt:1: missing.json: cannot open"},
      {"load t.json\nstep 2\n", "s.txt:2: step 2 is out of range: t.json has 2 steps (0..1)"},
      {"load t.json\nblock 2\n", "s.txt:2: block 2 is out of range: the step has 1 block (0..1)"},
      {"load t.json\n\nview wrist\n", "s.txt:3: no view 'wrist' in t.json (views: front)"},
      {"load t.json\ncapture a\nblock 0\ncapture a\n",
       "s.txt:4: capture 'a' was already written at line 2"},
  };
  for (const auto& [text, message] : cases) {
    EXPECT_EQ(InputErrorOf([&] { check(text); }), message) << text;
  }
}

TEST(StudioScriptTest, CommandsMoveTheSelection) {
  StudioScript script =
      ParseStudioScript("load t.json\nblock 0\noverlay depth\nstep 1\nload u.json\n", "s.txt");
  CheckStudioScript(
      StudioSelection(), [](const fs::path&) { return MakeEpisode(3); }, &script);
  StudioSelection selection;
  ApplyStudioCommand(script.commands[0], &selection);
  EXPECT_EQ(selection.trace_name, "t.json");
  EXPECT_EQ(selection.block, 1);  // a load shows the last block
  ApplyStudioCommand(script.commands[1], &selection);
  EXPECT_EQ(selection.block, 0);
  ApplyStudioCommand(script.commands[2], &selection);
  EXPECT_EQ(selection.overlay, OverlayKind::kDepth);
  ApplyStudioCommand(script.commands[3], &selection);
  EXPECT_EQ(selection.step, 1);
  ApplyStudioCommand(script.commands[4], &selection);
  EXPECT_EQ(selection.trace_name, "u.json");
  EXPECT_EQ(selection.step, 0);
  EXPECT_EQ(selection.block, 1);
  EXPECT_EQ(selection.overlay, OverlayKind::kDepth);  // not the trace's: it stays
}

TEST(StudioScriptTest, UnreadableScriptNamesTheFile) {
  TempDir dir;
  const std::string message = InputErrorOf([&] { ReadStudioScript(dir.path() / "none.txt"); });
  EXPECT_EQ(message, (dir.path() / "none.txt").string() + ": cannot read the studio script");
}

// ---------------------------------------------------------------------------------------------
// The 3D panel's geometry

TEST(StudioSceneTest, DepthBackProjectsThroughTheRigCamera) {
  TraceView view;
  view.camera = "front";
  view.width = view.height = 4;
  PngImage depth{4, 4, 1, 16, std::vector<uint16_t>(16, 1500)};
  depth.samples[5] = 0;  // (u 1, v 1): no hit
  view.depth_png = EncodePngBytes(depth, "depth");
  const std::optional<Camera> camera = RigCameraForView(view);
  ASSERT_TRUE(camera.has_value());
  EXPECT_EQ(camera->width, 4);
  const std::vector<ScenePoint> points = BackProjectViewDepth(view, *camera, 1);
  ASSERT_EQ(points.size(), 15u);
  for (const ScenePoint& point : points) {
    EXPECT_FALSE(point.u == 1 && point.v == 1);
    // Back in the camera's frame: 1.5 m along its axis, through the pixel's centre.
    const Eigen::Vector3d p_C = camera->X_WorldCamera.inverse() * point.p_W;
    EXPECT_NEAR(p_C.z(), 1.5, 1e-9);
    EXPECT_NEAR(camera->fx * p_C.x() / p_C.z() + camera->cx, point.u + 0.5, 1e-9);
    EXPECT_NEAR(camera->fy * p_C.y() / p_C.z() + camera->cy, point.v + 0.5, 1e-9);
  }
  EXPECT_EQ(BackProjectViewDepth(view, *camera, 2).size(), 3u);  // (1,1) is the no-hit pixel
  // The wrist's pose is not in a trace.
  view.camera = "wrist";
  EXPECT_FALSE(RigCameraForView(view).has_value());
}

TEST(StudioSceneTest, OrbitLooksAtItsTarget) {
  const OrbitCamera orbit;
  Eigen::Vector2d pixel;
  double depth = 0;
  ASSERT_TRUE(ProjectOrbit(orbit, orbit.target_W, 400, 300, &pixel, &depth));
  EXPECT_NEAR(pixel.x(), 200, 1e-9);
  EXPECT_NEAR(pixel.y(), 150, 1e-9);
  EXPECT_NEAR(depth, orbit.distance_m, 1e-9);
  // Up in the world is up on the screen (y down); behind the eye does not project.
  ASSERT_TRUE(
      ProjectOrbit(orbit, orbit.target_W + Eigen::Vector3d(0, 0, 0.1), 400, 300, &pixel, &depth));
  EXPECT_LT(pixel.y(), 150);
  const double yaw = orbit.yaw_deg * M_PI / 180, pitch = orbit.pitch_deg * M_PI / 180;
  const Eigen::Vector3d behind =
      orbit.target_W + 2 * orbit.distance_m *
                           Eigen::Vector3d(std::cos(pitch) * std::cos(yaw),
                                           std::cos(pitch) * std::sin(yaw), std::sin(pitch));
  EXPECT_FALSE(ProjectOrbit(orbit, behind, 400, 300, &pixel, &depth));
}

// ---------------------------------------------------------------------------------------------
// gos studio --headless, as a user runs it

// One open_oven trace for all the tests here, written by the gos under test (gos infer, a few
// seconds) into the build's test output folder and reused until that gos is rebuilt: ctest
// runs each test in its own process, and they need not each pay for it.
const fs::path& OpenOvenTrace() {
  static const fs::path path = [] {
    const fs::path trace =
        fs::path(GOS_TEST_OUTPUT_DIR) / "studio" / "open_oven_challenging_0.json";
    std::error_code error;
    if (fs::exists(trace, error) &&
        fs::last_write_time(trace, error) >= fs::last_write_time(GOS_BINARY, error)) {
      return trace;
    }
    fs::create_directories(trace.parent_path());
    const RunResult result = RunGos(
        "infer --task open_oven --variant challenging --seed 0 --model gos --config small "
        "--trace " +
        trace.string());
    EXPECT_EQ(result.exit_code, 0) << result.stderr_text;
    return trace;
  }();
  return path;
}

constexpr int kWidth = 1280, kHeight = 800;  // gos studio's default size

// Runs `script` from `working_dir` when given (the toolbar shows the trace's path as the script
// names it: a golden must not show a machine's folders).
RunResult RunStudioScript(const TempDir& dir, const std::string& script, const fs::path& out,
                          const fs::path& working_dir = "") {
  const fs::path script_path = dir.Write("script.txt", script);
  return RunGos("studio --headless --script " + script_path.string() + " --out " + out.string() +
                    " --width " + std::to_string(kWidth) + " --height " + std::to_string(kHeight),
                working_dir.empty() ? "" : "cd " + working_dir.string() + " &&");
}

size_t DifferingPixels(const PngImage& a, const PngImage& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_EQ(a.channels, b.channels);
  if (a.samples.size() != b.samples.size()) return a.samples.size();
  size_t differing = 0;
  for (size_t i = 0; i < a.samples.size(); i += a.channels) {
    bool same = true;
    for (int c = 0; c < a.channels; ++c) same &= a.samples[i + c] == b.samples[i + c];
    differing += !same;
  }
  return differing;
}

TEST(StudioCliTest, HeadlessCapturesFollowTheBlocksAndRepeatExactly) {
  const EpisodeTrace trace = ReadTrace(OpenOvenTrace());
  const int last = static_cast<int>(trace.steps[0].views[0].blocks.size());
  ASSERT_GT(last, 0);
  TempDir dir;
  const fs::path out = dir.path() / "captures";
  const RunResult result =
      RunStudioScript(dir,
                      "load " + OpenOvenTrace().string() +
                          "\nblock 0\ncapture first\n"
                          "block " +
                          std::to_string(last) + "\ncapture last\nblock 0\ncapture again\n",
                      out);
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  EXPECT_NE(result.stdout_text.find("3 captures of 1280x800 px"), std::string::npos)
      << result.stdout_text;
  const PngImage first = ReadPng(out / "first.png");
  const PngImage last_block = ReadPng(out / "last.png");
  const PngImage again = ReadPng(out / "again.png");
  EXPECT_EQ(first.width, kWidth);
  EXPECT_EQ(first.height, kHeight);
  EXPECT_EQ(first.channels, 3);
  EXPECT_EQ(first.bit_depth, 8);
  // 20 tokens against 4: the views, the 3D points and the token table all change.
  EXPECT_GT(DifferingPixels(first, last_block), static_cast<size_t>(kWidth * kHeight / 20));
  // The UI is a function of the selection: the same selection draws the same pixels, whatever
  // was shown before.
  EXPECT_EQ(DifferingPixels(first, again), 0u);
}

// --checkpoint runs the policy once (gos infer) and opens the result: the same frame as
// loading the trace that `gos infer` writes for that checkpoint and scene.
TEST(StudioCliTest, CheckpointRunsThePolicyOnceAndShowsItsTrace) {
  TempDir dir;
  const fs::path checkpoint = dir.path() / "untrained.ckpt";
  SaveCheckpoint(checkpoint, Policy(ModelVariant::kGos, SmallConfig(), 0));
  const fs::path trace = dir.path() / "infer.json";
  ASSERT_EQ(RunGos("infer --checkpoint " + checkpoint.string() +
                   " --task open_oven --variant challenging --seed 0 --trace " + trace.string())
                .exit_code,
            0);
  const fs::path script = dir.Write("s.txt", "block 2\nview left\ncapture c\n");
  const std::string size = " --width 640 --height 480";
  const RunResult from_checkpoint =
      RunGos("studio --headless --checkpoint " + checkpoint.string() +
             " --task open_oven --variant challenging --seed 0 --script " + script.string() +
             " --out " + (dir.path() / "a").string() + size);
  ASSERT_EQ(from_checkpoint.exit_code, 0) << from_checkpoint.stderr_text;
  const fs::path script_b =
      dir.Write("t.txt", "load " + trace.string() + "\nblock 2\nview left\ncapture c\n");
  const RunResult from_trace = RunGos("studio --headless --script " + script_b.string() +
                                      " --out " + (dir.path() / "b").string() + size);
  ASSERT_EQ(from_trace.exit_code, 0) << from_trace.stderr_text;
  // The toolbar names the source (checkpoint vs trace path); the rest of the frame is equal.
  const PngImage a = ReadPng(dir.path() / "a" / "c.png");
  const PngImage b = ReadPng(dir.path() / "b" / "c.png");
  EXPECT_LT(DifferingPixels(a, b), static_cast<size_t>(640 * 40)) << "more than the toolbar";
  ExpectOneLineError(RunGos("studio --headless --checkpoint " + checkpoint.string() + " --script " +
                            script.string() + " --out " + (dir.path() / "c").string()),
                     "--task");
}

TEST(StudioCliTest, FrameOfOpenOvenMatchesGolden) {
  TempDir dir;
  const fs::path out = dir.path() / "captures";
  const RunResult result = RunStudioScript(
      dir, "load " + OpenOvenTrace().filename().string() + "\nblock 3\nview front\ncapture frame\n",
      out, OpenOvenTrace().parent_path());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  // Tolerance. ImGui builds its triangles on the CPU (ProggyClean, the built-in font, rasterised
  // by stb_truetype into the atlas; a fixed layout; no clock, no mouse), so on one Mesa the frame
  // is bit-identical run to run (measured, and the test above). Another machine may differ in
  // llvmpipe's rounding with another SIMD width (a level or two on antialiased edges and blended
  // text), in the views' own pixels (rendered by llvmpipe in gos infer) and in the network's
  // floats (threads, SIMD), which can change the last digit of an attention in the token table
  // or shift a 3D point. 40 levels absorb the shading noise, 1% of the pixels (10k) a few
  // relabelled numbers and moved points. Measured on this frame: the next block (one token
  // pruned) changes 2.9% of the pixels by more than 40 levels, another selected view 7.2%, the
  // rgb overlay 16%; a moved panel far more.
  gos::testing::ExpectImageMatchesGolden("studio_frame_open_oven", ReadPng(out / "frame.png"),
                                         gos::testing::Tolerance{40, 0.01});
}

TEST(StudioCliTest, ABadScriptLineFailsBeforeAnythingIsWritten) {
  TempDir dir;
  const fs::path out = dir.path() / "captures";
  // A capture comes before the bad line: the script is checked whole first.
  RunResult result =
      RunStudioScript(dir, "load " + OpenOvenTrace().string() + "\ncapture early\n\nzoom 2\n", out);
  ExpectOneLineError(result, "script.txt:4: unknown command 'zoom'");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_FALSE(fs::exists(out));

  result =
      RunStudioScript(dir, "load " + OpenOvenTrace().string() + "\ncapture early\nblock 8\n", out);
  ExpectOneLineError(result, "script.txt:3: block 8 is out of range: the step has 7 blocks");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_FALSE(fs::exists(out));

  result = RunStudioScript(dir, "view front\n", out);
  ExpectOneLineError(result, "script.txt:1: no trace loaded yet");
  EXPECT_FALSE(fs::exists(out));
}

TEST(StudioCliTest, BadInputIsAOneLineError) {
  TempDir dir;
  const fs::path out = dir.path() / "captures";
  const fs::path missing = dir.path() / "missing.json";
  // A trace that is not there, from the script and from --trace: the message names the file.
  RunResult result = RunStudioScript(dir, "\nload " + missing.string() + "\ncapture a\n", out);
  ExpectOneLineError(result, "script.txt:2: " + missing.string());
  EXPECT_EQ(result.exit_code, 2);
  const fs::path script = dir.Write("ok.txt", "capture a\n");
  result = RunGos("studio --headless --trace " + missing.string() + " --script " + script.string() +
                  " --out " + out.string());
  ExpectOneLineError(result, missing.string());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_FALSE(fs::exists(out));

  // An output folder that cannot be made (under a regular file: root cannot either).
  const fs::path file = dir.Write("plain_file", "x");
  result = RunGos("studio --headless --trace " + OpenOvenTrace().string() + " --script " +
                  script.string() + " --out " + (file / "captures").string());
  ExpectOneLineError(result, (file / "captures").string());
  EXPECT_EQ(result.exit_code, 2);

  // --headless without a script; no display without --headless.
  ExpectOneLineError(RunGos("studio --headless --out " + out.string()),
                     "--headless needs --script FILE and --out DIR");
  ExpectOneLineError(
      RunGos("studio --trace " + OpenOvenTrace().string(), "DISPLAY= WAYLAND_DISPLAY="),
      "use --headless --script FILE --out DIR");
}

}  // namespace
}  // namespace gos
