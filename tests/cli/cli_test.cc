// Runs the `gos` binary as a user would and checks outputs, messages and exit codes.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/image_io.h"
#include "tests/cli/run_gos.h"
#include "tests/support/subprocess.h"
#include "tests/support/temp_dir.h"

namespace gos {
namespace {

using gos::testing::ExpectOneLineError;
using gos::testing::RunGos;
using gos::testing::RunResult;

TEST(CliTest, UnknownVerbsAndFlagsAreOneLineErrors) {
  ExpectOneLineError(RunGos("fly"), "unknown command 'fly'");
  ExpectOneLineError(RunGos("render --out /tmp/x --bogus 3"), "--bogus");
  ExpectOneLineError(RunGos("render --scene kitchen --out /tmp/x"), "kitchen");
  ExpectOneLineError(RunGos("render --seed 1"), "--out");
  ExpectOneLineError(RunGos("render --out /tmp/x --size 0"), "--size");
  ExpectOneLineError(RunGos("robot"), "");
  ExpectOneLineError(RunGos(""), "");
}

TEST(CliTest, HelpWorksOnEveryVerb) {
  for (const char* verb : {"", "render", "robot", "robot fk", "bench"}) {
    const RunResult result = RunGos(std::string(verb) + " --help");
    EXPECT_EQ(result.exit_code, 0) << verb;
    EXPECT_NE(result.stdout_text.find("Usage"), std::string::npos) << verb << result.stdout_text;
  }
}

TEST(CliTest, RobotFkPrintsTcpPoseJson) {
  const RunResult result = RunGos("robot fk --q 0,-0.785398,0,-2.356194,0,1.570796,0.785398");
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const nlohmann::json json = nlohmann::json::parse(result.stdout_text);
  const auto& base_from_tcp = json.at("base_from_tcp");
  ASSERT_EQ(base_from_tcp.size(), 4u);
  // The ready pose puts the flange at (0.307, 0, 0.590) from the base and the TCP 0.1034 m
  // below it, pointing down.
  EXPECT_NEAR(base_from_tcp[0][3].get<double>(), 0.30689, 1e-4);
  EXPECT_NEAR(base_from_tcp[1][3].get<double>(), 0.0, 1e-5);
  EXPECT_NEAR(base_from_tcp[2][3].get<double>(), 0.48688, 1e-4);
  EXPECT_NEAR(base_from_tcp[2][2].get<double>(), -1.0, 1e-6);
  EXPECT_EQ(base_from_tcp[3], nlohmann::json::parse("[0.0, 0.0, 0.0, 1.0]"));
  // World = base on the table at (-0.3, 0, 0.75).
  const auto& world_from_tcp = json.at("world_from_tcp");
  EXPECT_NEAR(world_from_tcp[0][3].get<double>(), base_from_tcp[0][3].get<double>() - 0.3, 1e-9);
  EXPECT_NEAR(world_from_tcp[2][3].get<double>(), base_from_tcp[2][3].get<double>() + 0.75, 1e-9);
  EXPECT_TRUE(json.at("within_limits").get<bool>());
}

TEST(CliTest, RobotFkRejectsBadJointLists) {
  ExpectOneLineError(RunGos("robot fk --q 1,2,3"), "expected 7");
  ExpectOneLineError(RunGos("robot fk --q 0,0,0,nan,0,0,0"), "not finite");
  ExpectOneLineError(RunGos("robot fk --q 0,0,0,abc,0,0,0"), "'abc' is not a number");
  ExpectOneLineError(RunGos("robot fk --q 0,0,0,0,0,0,0 --robot-urdf /nonexistent.urdf"),
                     "/nonexistent.urdf: URDF file not found");
}

TEST(CliTest, RenderWritesTheDesignedFiles) {
  gos::testing::TempDir dir;
  const auto out = dir.path() / "obs";
  const RunResult result =
      RunGos("render --scene panda_table --seed 2 --size 64 --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  EXPECT_NE(result.stdout_text.find(out.string()), std::string::npos);
  const nlohmann::json cameras = nlohmann::json::parse(std::ifstream(out / "cameras.json"));
  const nlohmann::json segments = nlohmann::json::parse(std::ifstream(out / "segments.json"));
  ASSERT_EQ(cameras.size(), 6u);
  for (const char* name : {"front", "back", "left", "right", "overhead", "wrist"}) {
    ASSERT_TRUE(cameras.contains(name)) << name;
    EXPECT_EQ(cameras[name]["width"], 64);
    EXPECT_EQ(cameras[name]["K"].size(), 3u);
    EXPECT_EQ(cameras[name]["world_from_camera"].size(), 4u);
    const PngImage rgb = ReadPng(out / (std::string(name) + "_rgb.png"));
    EXPECT_EQ(rgb.channels, 3);
    EXPECT_EQ(rgb.bit_depth, 8);
    EXPECT_EQ(rgb.width, 64);
    const PngImage depth = ReadPng(out / (std::string(name) + "_depth.png"));
    EXPECT_EQ(depth.channels, 1);
    EXPECT_EQ(depth.bit_depth, 16);
    const PngImage seg = ReadPng(out / (std::string(name) + "_seg.png"));
    EXPECT_EQ(seg.bit_depth, 16);
  }
  for (const auto& [id, segment] : segments.items()) {
    EXPECT_GT(std::stoi(id), 0);
    EXPECT_FALSE(segment.at("name").get<std::string>().empty());
    const std::string role = segment.at("role");
    EXPECT_TRUE(role == "goal" || role == "constraint" || role == "distractor" || role == "robot" ||
                role == "scene")
        << role;
  }
  // No temporary files are left behind.
  for (const auto& entry : std::filesystem::directory_iterator(out)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  }
}

TEST(CliTest, RenderIntoAnUnwritableFolderFails) {
  ExpectOneLineError(RunGos("render --out /proc/gos_cannot_write_here"),
                     "/proc/gos_cannot_write_here");
}

TEST(CliTest, MissingEglIsAClearError) {
  gos::testing::TempDir dir;
  const RunResult result = RunGos("render --size 32 --out " + (dir.path() / "o").string(),
                                  "__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent.json");
  ExpectOneLineError(result, "EGL");
  EXPECT_EQ(result.exit_code, 1);
}

}  // namespace
}  // namespace gos
