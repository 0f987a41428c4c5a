// The dataset's JSON files (meta.json, cameras.json, segments.json) refuse text nested deeper
// than kMaxJsonDepth and numbers beyond a double with one line naming the file
// (base/json_limits.h), before nlohmann recurses.
#include <string>

#include <gtest/gtest.h>

#include "base/error.h"
#include "scenes/dataset.h"
#include "tests/support/temp_dir.h"

namespace gos {
namespace {

template <typename Parse>
std::string ErrorOf(const Parse& parse) {
  try {
    parse();
  } catch (const InputError& error) {
    return error.what();
  }
  return "accepted";
}

std::string Deep(const std::string& prefix) { return prefix + std::string(100000, '['); }

TEST(DatasetJsonLimitsTest, MetaJsonRefusesDeepNestingAndHugeNumbers) {
  EXPECT_EQ(ErrorOf([] { ParseDemoEpisodeJson(Deep(R"({"keyframes": )"), "meta.json"); }),
            "meta.json: JSON nested deeper than 64 levels (line 1)");
  EXPECT_EQ(ErrorOf([] { ParseDemoEpisodeJson(R"({"seed": 1e400})", "meta.json"); }),
            "meta.json: line 1: number 1e400 is out of range (beyond +-1.8e308)");
}

// A float where an integer belongs: nlohmann's conversion of 1.8e19 to uint64 was undefined
// behaviour (found by the dataset_meta fuzzer).
TEST(DatasetJsonLimitsTest, IntegerFieldsOutOfRangeAreRefused) {
  EXPECT_EQ(ErrorOf([] {
              ParseDemoEpisodeJson(R"({"format": "gos-demo-2", "task": "open_oven", )"
                                   R"("variant": "canonical", "seed": 1.8446744073709552e19})",
                                   "meta.json");
            }),
            "meta.json: field 'seed' is not an integer in range");
}

TEST(DatasetJsonLimitsTest, CamerasAndSegmentsJsonRefuseDeepNesting) {
  gos::testing::TempDir dir;
  dir.Write("obs/cameras.json", Deep(R"({"front": {"K": )"));
  dir.Write("obs/segments.json", "{}");
  EXPECT_EQ(
      ErrorOf([&] { ReadObservation(dir.path() / "obs"); }),
      (dir.path() / "obs/cameras.json").string() + ": JSON nested deeper than 64 levels (line 1)");
  dir.Write("obs/cameras.json",
            R"({"front": {"width": 8, "height": 8, "K": [[1,0,4],[0,1,4],[0,0,1]],)"
            R"( "world_from_camera": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}})");
  dir.Write("obs/segments.json", Deep(R"({"1": )"));
  EXPECT_EQ(
      ErrorOf([&] { ReadObservation(dir.path() / "obs"); }),
      (dir.path() / "obs/segments.json").string() + ": JSON nested deeper than 64 levels (line 1)");
  dir.Write("obs/segments.json", R"({"1": {"name": -1e999}})");
  EXPECT_EQ(ErrorOf([&] { ReadObservation(dir.path() / "obs"); }),
            (dir.path() / "obs/segments.json").string() +
                ": line 1: number -1e999 is out of range (beyond +-1.8e308)");
}

}  // namespace
}  // namespace gos
