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

// CLI11 read "-1" and 2^64 as the seed 2^64 - 1, and "010" as octal 8; a seed range past
// 2^64 - 1 wrapped to 0. All are refused before any work, exit 2, naming the flag.
TEST(CliTest, IntegerFlagsAreDecimalNumbersWithinTheirType) {
  const std::string unsigned_range = "is not a whole number from 0 to 18446744073709551615";
  for (const char* seed : {"-1", "18446744073709551616", "99999999999999999999999", "010x", "0x10",
                           "1e3", "1.5", "' '"}) {
    const RunResult result = RunGos(std::string("render --out /tmp/gos_never --seed ") + seed);
    EXPECT_EQ(result.exit_code, 2) << seed;
    ExpectOneLineError(result, "--seed: ");
    EXPECT_NE(result.stderr_text.find(unsigned_range), std::string::npos) << result.stderr_text;
  }
  ExpectOneLineError(RunGos("render --out /tmp/gos_never --seed -1"),
                     "--seed: '-1' " + unsigned_range);
  // Leading zeros are decimal, not octal: 010 is seed 10 (it was 8).
  gos::testing::TempDir render_dir;
  const RunResult zeros =
      RunGos("render --size 8 --seed 010 --out " + (render_dir.path() / "r").string());
  EXPECT_EQ(zeros.exit_code, 0) << zeros.stderr_text;
  EXPECT_NE(zeros.stdout_text.find("panda_table seed 10,"), std::string::npos) << zeros.stdout_text;
  // Signed flags take a sign, but neither hex nor a value beyond their type.
  ExpectOneLineError(RunGos("render --out /tmp/gos_never --size 0x100"), "--size: ");
  ExpectOneLineError(RunGos("train --data /nowhere --out /tmp/gos_never.ckpt --warmup "
                            "9223372036854775808"),
                     "--warmup");
  ExpectOneLineError(RunGos("eval --expert --task all --episodes 99999999999 --out /tmp/x.json"),
                     "--episodes");
  // The largest seed itself is fine; a sweep from it may not wrap.
  gos::testing::TempDir dir;
  const std::string out = (dir.path() / "demos").string();
  const RunResult wraps =
      RunGos("demos --task all --episodes 2 --seed 18446744073709551615 --out " + out);
  EXPECT_EQ(wraps.exit_code, 2);
  ExpectOneLineError(wraps,
                     "--seed 18446744073709551615 with --episodes 2 runs past the last seed, "
                     "18446744073709551615");
  EXPECT_FALSE(std::filesystem::exists(out));
  const RunResult eval_wraps = RunGos(
      "eval --expert --task all --episodes 3 --seed 18446744073709551614 --out " + out + ".json");
  ExpectOneLineError(eval_wraps, "runs past the last seed");
  const RunResult largest = RunGos(
      "eval --checkpoint /nowhere/p.ckpt --task all --episodes 1 "
      "--seed 18446744073709551615 --out " +
      out + ".json");
  EXPECT_NE(largest.exit_code, 0);
  EXPECT_EQ(largest.stderr_text.find("seed"), std::string::npos) << largest.stderr_text;
  EXPECT_NE(largest.stderr_text.find("/nowhere/p.ckpt"), std::string::npos) << largest.stderr_text;
}

TEST(CliTest, HelpWorksOnEveryVerb) {
  for (const char* verb : {"", "render", "robot", "robot fk", "bench"}) {
    const RunResult result = RunGos(std::string(verb) + " --help");
    EXPECT_EQ(result.exit_code, 0) << verb;
    EXPECT_NE(result.stdout_text.find("Usage"), std::string::npos) << verb << result.stdout_text;
  }
}

TEST(CliTest, IdleWorkersSleepUnlessTheUserChoseOtherwise) {
  // gos sets what is unset and runs itself again (main.cc); gos bench prints what it ran with.
  const auto environment = [](const std::string& env) {
    const RunResult result = RunGos("bench --observations 30 --physics-steps 240 --size 64", env);
    EXPECT_EQ(result.exit_code, 0) << result.stderr_text;
    return nlohmann::json::parse(result.stdout_text).at("environment");
  };
  const nlohmann::json defaults = environment("env -u OMP_WAIT_POLICY -u OPENBLAS_THREAD_TIMEOUT");
  EXPECT_EQ(defaults.at("OMP_WAIT_POLICY"), "PASSIVE");
  EXPECT_EQ(defaults.at("OPENBLAS_THREAD_TIMEOUT"), "4");
  const nlohmann::json chosen = environment("OMP_WAIT_POLICY=ACTIVE OPENBLAS_THREAD_TIMEOUT=20");
  EXPECT_EQ(chosen.at("OMP_WAIT_POLICY"), "ACTIVE");
  EXPECT_EQ(chosen.at("OPENBLAS_THREAD_TIMEOUT"), "20");
  const nlohmann::json one = environment("env -u OPENBLAS_THREAD_TIMEOUT OMP_WAIT_POLICY=ACTIVE");
  EXPECT_EQ(one.at("OMP_WAIT_POLICY"), "ACTIVE");
  EXPECT_EQ(one.at("OPENBLAS_THREAD_TIMEOUT"), "4");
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
