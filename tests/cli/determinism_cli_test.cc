// Determinism (issue 15): the same seed gives byte-identical outputs, twice in a row and at one
// and two LibTorch threads, policy forward passes included.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "tests/cli/run_gos.h"
#include "tests/support/files.h"
#include "tests/support/subprocess.h"
#include "tests/support/temp_dir.h"

namespace gos {
namespace {

namespace fs = std::filesystem;
using gos::testing::ReadFile;
using gos::testing::RunGos;
using gos::testing::RunResult;

const fs::path kShipped = fs::path(GOS_SOURCE_DIR) / "assets" / "policy" / "gos_small.ckpt";

// Two policy steps of one scene into `out`, with LibTorch at `threads` threads.
void Record(const fs::path& out, int threads, int seed) {
  const RunResult result = RunGos(
      "record --checkpoint " + kShipped.string() + " --task open_oven --variant canonical --seed " +
          std::to_string(seed) + " --max-steps 2 --frames-only --out " + out.string(),
      "OMP_NUM_THREADS=" + std::to_string(threads));
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
}

TEST(DeterminismCliTest, RecordIsByteIdenticalTwiceAndAtOneAndTwoThreads) {
  testing::TempDir dir;
  Record(dir.path() / "one", 1, 0);
  Record(dir.path() / "two", 2, 0);
  Record(dir.path() / "two_again", 2, 0);
  Record(dir.path() / "other_seed", 2, 1);
  for (const char* file :
       {"trace.json", "inputs.json", "frames/step_000.png", "frames/step_001.png"}) {
    const std::string one = ReadFile(dir.path() / "one" / file);
    ASSERT_FALSE(one.empty()) << file;
    EXPECT_TRUE(one == ReadFile(dir.path() / "two" / file)) << file << ": 1 vs 2 threads";
    EXPECT_TRUE(one == ReadFile(dir.path() / "two_again" / file)) << file << ": two runs";
  }
  // The comparison can tell: another scene gives another trace.
  EXPECT_FALSE(ReadFile(dir.path() / "one" / "trace.json") ==
               ReadFile(dir.path() / "other_seed" / "trace.json"));
}

}  // namespace
}  // namespace gos
