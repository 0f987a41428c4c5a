// `gos infer` and `gos flops` run as a user would: outputs, messages and exit codes.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/image_io.h"
#include "policy/trace.h"
#include "tests/cli/run_gos.h"
#include "tests/support/files.h"
#include "tests/support/subprocess.h"
#include "tests/support/temp_dir.h"

namespace gos {
namespace {

using gos::testing::ExpectOneLineError;
using gos::testing::RunGos;
using gos::testing::RunResult;

TEST(PolicyCliTest, FlopsJsonHasEveryModuleAndTheTotal) {
  const RunResult result = RunGos("flops --model gos --config small --json");
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const nlohmann::json json = nlohmann::json::parse(result.stdout_text);
  EXPECT_EQ(json.at("model"), "gos");
  EXPECT_EQ(json.at("config"), "small");
  double sum = 0;
  for (const auto& [name, gflops] : json.at("modules_gflops").items()) sum += gflops.get<double>();
  EXPECT_NEAR(sum, json.at("total_gflops").get<double>(), 1e-9 + 1e-9 * sum);
  EXPECT_GT(json.at("total_gflops").get<double>(), 0);
  // sam runs every block on 20 tokens per view: it costs more than gos.
  const RunResult sam = RunGos("flops --model sam --config small --json");
  ASSERT_EQ(sam.exit_code, 0) << sam.stderr_text;
  EXPECT_GT(nlohmann::json::parse(sam.stdout_text).at("total_gflops").get<double>(),
            json.at("total_gflops").get<double>());
}

// clip with the user's relevance maps (--relevance DIR, <camera>.png per view) instead of the
// CLIP stand-in: the maps reach the network (all-ones and all-zeros maps give other outputs);
// a missing map or another model is one line naming the file.
TEST(PolicyCliTest, InferReadsTheUsersRelevanceMaps) {
  gos::testing::TempDir dir;
  const auto write_maps = [&](const std::string& folder, uint16_t level, int size) {
    for (const char* camera : {"front", "back", "left", "right", "overhead", "wrist"}) {
      PngImage map{size, size, 1, 8,
                   std::vector<uint16_t>(static_cast<size_t>(size) * size, level)};
      std::filesystem::create_directories(dir.path() / folder);
      WritePng(dir.path() / folder / (std::string(camera) + ".png"), map);
    }
    return (dir.path() / folder).string();
  };
  const std::string ones = write_maps("ones", 255, 96);
  const std::string zeros = write_maps("zeros", 0, 192);  // twice the camera size: averaged
  const auto infer = [&](const std::string& maps, const std::string& name) {
    const std::filesystem::path trace = dir.path() / name;
    const RunResult result = RunGos("infer --task open_oven --model clip --relevance " + maps +
                                    " --trace " + trace.string());
    EXPECT_EQ(result.exit_code, 0) << result.stderr_text;
    EXPECT_EQ(result.stderr_text.find("warning"), std::string::npos) << result.stderr_text;
    return ReadTrace(trace).steps.at(0);
  };
  const Trace with_ones = infer(ones, "ones.json");
  const Trace with_zeros = infer(zeros, "zeros.json");
  EXPECT_NE(with_ones.views.at(0).heatmap, with_zeros.views.at(0).heatmap);

  const std::string trace = " --trace " + (dir.path() / "t.json").string();
  std::filesystem::remove(dir.path() / "ones" / "wrist.png");
  ExpectOneLineError(RunGos("infer --task open_oven --model clip --relevance " + ones + trace),
                     ones + "/wrist.png: no relevance map");
  ExpectOneLineError(RunGos("infer --task open_oven --model gos --relevance " + zeros + trace),
                     zeros + ": relevance maps are read by the clip model only, not gos");
}

TEST(PolicyCliTest, InferWritesATraceThatFollowsTheSchedule) {
  gos::testing::TempDir dir;
  const std::filesystem::path trace_path = dir.path() / "trace.json";
  const RunResult result = RunGos(
      "infer --task open_oven --variant canonical --seed 0 --model gos "
      "--config small --trace " +
      trace_path.string());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const EpisodeTrace episode = ReadTrace(trace_path);
  ASSERT_EQ(episode.steps.size(), 1u);
  EXPECT_FALSE(episode.outcome.has_value());
  const Trace& trace = episode.steps[0];
  EXPECT_EQ(trace.model, "gos");
  EXPECT_EQ(trace.task, "open_oven");
  EXPECT_EQ(trace.segment_source, "parts");
  ASSERT_EQ(trace.views.size(), 6u);
  for (const TraceView& view : trace.views) {
    ASSERT_EQ(view.blocks.size(), 7u) << view.camera;
    const int segments = static_cast<int>(view.segments.size());
    ASSERT_GE(segments, 1) << view.camera;
    ASSERT_LE(segments, 20) << view.camera;
    // 20 -> 10 -> 8 -> 6 -> 5 -> 5 -> 4 -> 4, or fewer when the view has fewer segments.
    const int targets[] = {10, 8, 6, 5, 5, 4, 4};
    int count = segments;
    for (int b = 0; b < 7; ++b) {
      count = std::max(1, std::min(count, targets[b]));
      EXPECT_EQ(static_cast<int>(view.blocks[b].tokens.size()), count)
          << view.camera << " block " << b;
    }
    // Schema 2: the label map holds every segment, the images are the view's.
    ASSERT_EQ(view.labels.size(), static_cast<size_t>(view.width * view.height)) << view.camera;
    std::vector<int> labelled(segments, 0);
    for (const int label : view.labels) {
      if (label >= 0) ++labelled[label];
    }
    for (int s = 0; s < segments; ++s) {
      EXPECT_EQ(labelled[s], view.segments[s].area_px) << view.camera << " segment " << s;
    }
    const PngImage rgb = DecodePngBytes(view.rgb_png, view.camera);
    EXPECT_EQ(rgb.width, view.width);
    EXPECT_EQ(rgb.channels, 3);
    EXPECT_EQ(DecodePngBytes(view.depth_png, view.camera).bit_depth, 16);
  }
  // The oven's handle is a named segment of the overhead view (the door faces the robot; the
  // front camera looks at the oven's back).
  bool handle = false;
  for (const TraceSegment& segment : trace.views[4].segments)
    handle |= segment.name == "oven/handle";
  EXPECT_TRUE(handle);
}

// A two-pass config renders at twice its image size and traces its second pass: the
// translation views are 96 px windows of the 192 px renders, the wrist is shrunk to 96 px.
TEST(PolicyCliTest, InferOfATwoPassConfigTracesTheSecondPass) {
  gos::testing::TempDir dir;
  const std::filesystem::path trace_path = dir.path() / "trace.json";
  const RunResult result =
      RunGos("infer --task open_oven --seed 0 --model gos --config small_fine --trace " +
             trace_path.string());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const Trace& trace = ReadTrace(trace_path).steps.at(0);
  EXPECT_EQ(trace.config, "small_fine");
  ASSERT_EQ(trace.views.size(), 6u);
  for (const TraceView& view : trace.views) {
    EXPECT_EQ(view.width, 96) << view.camera;
    EXPECT_EQ(view.blocks.size(), 7u) << view.camera;
  }
  const gos::testing::TempDir other;
  ExpectOneLineError(RunGos("infer --task open_oven --model gos --config small_fine --size 96 "
                            "--trace " +
                            (other.path() / "t.json").string()),
                     "render at 192 px");
}

TEST(PolicyCliTest, BadInputIsAOneLineError) {
  gos::testing::TempDir dir;
  const std::string trace = " --trace " + (dir.path() / "t.json").string();
  ExpectOneLineError(RunGos("infer --task open_oven --model tome" + trace), "unknown model 'tome'");
  ExpectOneLineError(RunGos("infer --task open_oven --config huge" + trace),
                     "unknown config 'huge'");
  ExpectOneLineError(RunGos("infer --task bake_cake" + trace), "unknown task 'bake_cake'");
  ExpectOneLineError(RunGos("infer --task open_oven --segments sam" + trace), "--segments");
  ExpectOneLineError(RunGos("infer --task open_oven"), "--trace");
  ExpectOneLineError(RunGos("flops --model tome"), "unknown model 'tome'");
  ExpectOneLineError(RunGos("flops --segments 0"), "--segments");
  ExpectOneLineError(RunGos("infer --task open_oven --trace /proc/no/such/dir/t.json"), "t.json");
  for (const char* verb : {"infer", "flops"}) {
    const RunResult help = RunGos(std::string(verb) + " --help");
    EXPECT_EQ(help.exit_code, 0);
    EXPECT_NE(help.stdout_text.find("Usage"), std::string::npos);
  }
}

}  // namespace
}  // namespace gos
