// Every JSON reader of policy/ refuses text nested deeper than kMaxJsonDepth and numbers beyond
// a double with one line naming the file (base/json_limits.h), before nlohmann recurses.
#include <string>

#include <gtest/gtest.h>

#include "base/error.h"
#include "policy/checkpoint.h"
#include "policy/evaluation.h"
#include "policy/trace.h"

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

// A field nested 100000 deep: a segmentation fault before the limit.
std::string Deep(const std::string& prefix) { return prefix + std::string(100000, '['); }

TEST(PolicyJsonLimitsTest, TracesRefuseDeepNestingAndHugeNumbers) {
  EXPECT_EQ(ErrorOf([] { ParseTraceJson(Deep(R"({"schema": 1, "views": )"), "trace.json"); }),
            "trace.json: JSON nested deeper than 64 levels (line 1)");
  EXPECT_EQ(ErrorOf([] { ParseEpisodeTraceJson(Deep("{\"steps\": "), "episode.json"); }),
            "episode.json: JSON nested deeper than 64 levels (line 1)");
  EXPECT_EQ(ErrorOf([] { ParseTraceJson(R"({"schema": 1e999})", "trace.json"); }),
            "trace.json: line 1: number 1e999 is out of range (beyond +-1.8e308)");
}

TEST(PolicyJsonLimitsTest, EvalResultsRefuseDeepNestingAndHugeNumbers) {
  EXPECT_EQ(ErrorOf([] { ParseEvalResultsJson(Deep(R"({"episodes": )"), "results.json"); }),
            "results.json: JSON nested deeper than 64 levels (line 1)");
  EXPECT_EQ(ErrorOf([] { ParseEvalResultsJson("{\"max_steps\":\n 1e400}", "results.json"); }),
            "results.json: line 2: number 1e400 is out of range (beyond +-1.8e308)");
}

TEST(PolicyJsonLimitsTest, CheckpointMetadataAndConfigsRefuseDeepNesting) {
  EXPECT_EQ(ErrorOf([] { ParseCheckpointMetadataJson(Deep("{\"training\": "), "p.ckpt"); }),
            "p.ckpt: checkpoint metadata: JSON nested deeper than 64 levels (line 1)");
  EXPECT_EQ(ErrorOf([] { ModelConfigFromJson(Deep("{\"dim\": "), "c.json"); }),
            "c.json: JSON nested deeper than 64 levels (line 1)");
}

}  // namespace
}  // namespace gos
