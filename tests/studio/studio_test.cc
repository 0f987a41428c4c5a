// The ImGui studio: its script (parsed and checked without GL) and the 3D panel's geometry.
// `gos studio --headless` as a user runs it, with a golden of one frame, is tested in
// tests/cli/studio_cli_test.cc.
#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "base/error.h"
#include "engine/image_io.h"
#include "policy/trace.h"
#include "studio/studio_scene.h"
#include "studio/studio_script.h"
#include "tests/support/temp_dir.h"

namespace gos {
namespace {

namespace fs = std::filesystem;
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
            "overlay, capture, drop, keep)");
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

TEST(StudioScriptTest, QuotedArgumentsMayHoldSpaces) {
  const StudioScript script =
      ParseStudioScript("load \"runs/my trace.json\"\n\tcapture  \"frame 1\"  \n", "s.txt");
  ASSERT_EQ(script.commands.size(), 2u);
  EXPECT_EQ(script.commands[0].argument, "runs/my trace.json");
  EXPECT_EQ(script.commands[1].argument, "frame 1");
  EXPECT_EQ(script.commands[1].line, 2);
}

TEST(StudioScriptTest, ControlCharactersQuotesAndLongArgumentsAreOneLineErrors) {
  const std::pair<std::string, std::string> cases[] = {
      {std::string("capture a\0b", 11), "s.txt:2: a control character (byte 0x00) in the line"},
      {"view \x1b[31mred", "s.txt:2: a control character (byte 0x1b) in the line"},
      {"load \"open.json", "s.txt:2: a quote that is not closed"},
      {"load \"a\"b", "s.txt:2: text right after a closing quote"},
      {"load \"\"", "s.txt:2: an empty quoted argument"},
  };
  for (const auto& [line, message] : cases) {
    EXPECT_EQ(InputErrorOf([&] { ParseStudioScript("load t.json\n" + line + "\n", "s.txt"); }),
              message)
        << line;
  }
  const std::string long_name(5000, 'x');
  const std::string message =
      InputErrorOf([&] { ParseStudioScript("overlay " + long_name + "\n", "s.txt"); });
  EXPECT_LT(message.size(), 200u) << "an argument in an error is cut";
  EXPECT_NE(message.find("unknown overlay 'xxxx"), std::string::npos) << message;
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
  // Each path is read once and its lines share the copy (a long script going back and forth
  // between traces does not grow with its load lines).
  const StudioScript back_and_forth = check("load t.json\nload u.json\nload t.json\nload t.json\n");
  EXPECT_EQ(loads, 1 + 2);
  EXPECT_EQ(back_and_forth.commands[0].trace, back_and_forth.commands[2].trace);
  EXPECT_EQ(back_and_forth.commands[0].trace, back_and_forth.commands[3].trace);
  EXPECT_NE(back_and_forth.commands[0].trace, back_and_forth.commands[1].trace);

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

}  // namespace
}  // namespace gos
