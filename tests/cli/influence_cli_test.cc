// `gos influence` as a user runs it: a recorded policy episode re-run with one segment removed
// at a time, the report drawn in the snapshot; one-line errors naming the file for bad input.
// (The bookkeeping with a network of known behaviour: tests/policy/influence_test.cc.)
#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "policy/checkpoint.h"
#include "policy/influence.h"
#include "policy/model_config.h"
#include "policy/network.h"
#include "policy/trace.h"
#include "tests/cli/run_gos.h"
#include "tests/support/files.h"
#include "tests/support/subprocess.h"
#include "tests/support/temp_dir.h"

namespace gos {
namespace {

namespace fs = std::filesystem;
using gos::testing::ExpectOneLineError;
using gos::testing::ReadFile;
using gos::testing::RunGos;
using gos::testing::RunResult;
using gos::testing::TempDir;

// One recorded step of an untrained GoS network (frames only: no video, no page).
struct Recorded {
  fs::path checkpoint, trace, inputs;
};
Recorded RecordOneStep(const TempDir& dir) {
  Recorded recorded;
  recorded.checkpoint = dir.path() / "untrained.ckpt";
  SaveCheckpoint(recorded.checkpoint, Policy(ModelVariant::kGos, SmallConfig(), 0));
  const fs::path out = dir.path() / "rec";
  const RunResult result =
      RunGos("record --checkpoint " + recorded.checkpoint.string() +
             " --task open_oven --variant canonical --seed 0 --max-steps 1 --frames-only --out " +
             out.string());
  EXPECT_EQ(result.exit_code, 0) << result.stderr_text;
  recorded.trace = out / "trace.json";
  recorded.inputs = out / "inputs.json";
  return recorded;
}

TEST(InfluenceCliTest, ReportsEverySegmentOfARecordedStepAndTheSnapshotDrawsIt) {
  TempDir dir;
  const Recorded recorded = RecordOneStep(dir);
  ASSERT_TRUE(fs::exists(recorded.inputs));
  const EpisodeTrace trace = ReadTrace(recorded.trace);
  const EpisodeInputs inputs = ReadEpisodeInputs(recorded.inputs);
  ASSERT_EQ(inputs.steps.size(), trace.steps.size());
  ASSERT_EQ(inputs.steps[0].cameras.size(), trace.steps[0].views.size());

  const fs::path report_path = dir.path() / "influence.json";
  const RunResult result =
      RunGos("influence --trace " + recorded.trace.string() + " --checkpoint " +
             recorded.checkpoint.string() + " --max-steps 1 --out " + report_path.string());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  const InfluenceReport report = ReadInfluenceReport(report_path);
  ASSERT_EQ(report.steps.size(), 1u);
  EXPECT_EQ(report.steps[0].step, trace.steps[0].step);
  size_t segments = 0;
  for (const TraceView& view : trace.steps[0].views) segments += view.segments.size();
  ASSERT_EQ(report.steps[0].segments.size(), segments);
  int forced_back = 0;
  for (const SegmentInfluence& s : report.steps[0].segments) {
    // Each pruned segment is also re-run forced back in; a kept one is not.
    EXPECT_EQ(s.kept_computed, s.pruned_in_block > 0) << s.camera << " " << s.name;
    forced_back += s.kept_computed;
    EXPECT_GE(s.kept_target_shift_mm, 0) << s.camera << " " << s.name;
    EXPECT_LE(s.kept_heatmap_change, 1 + 1e-9) << s.camera << " " << s.name;
    EXPECT_GE(s.target_shift_mm, 0) << s.camera << " " << s.name;
    EXPECT_GE(s.heatmap_change, 0) << s.camera << " " << s.name;
    EXPECT_LE(s.heatmap_change, 1 + 1e-9) << s.camera << " " << s.name;
  }
  EXPECT_GT(forced_back, 0) << "GoS prunes in blocks 2 and 4: some segment was pruned";

  // The snapshot with the report and the trace twice (side by side).
  const fs::path page = dir.path() / "page.html";
  const RunResult snapshot =
      RunGos("snapshot --trace " + recorded.trace.string() + " --trace " + recorded.trace.string() +
             " --influence " + report_path.string() + " --out " + page.string());
  ASSERT_EQ(snapshot.exit_code, 0) << snapshot.stderr_text;
  const std::string html = ReadFile(page);
  EXPECT_NE(html.find("\"influence\":{\"segments\":["), std::string::npos);
  EXPECT_EQ(html.find("\"compare\":null"), std::string::npos);
}

// The studio's counterfactuals (gos studio --trace T --checkpoint C, the script's drop N /
// keep N) re-run the same passes as gos influence: the same target shifts.
TEST(InfluenceCliTest, TheStudioReRunsASegmentAsGosInfluenceDoes) {
  TempDir dir;
  const Recorded recorded = RecordOneStep(dir);
  const fs::path report_path = dir.path() / "influence.json";
  ASSERT_EQ(RunGos("influence --trace " + recorded.trace.string() + " --checkpoint " +
                   recorded.checkpoint.string() + " --out " + report_path.string())
                .exit_code,
            0);
  const InfluenceReport report = ReadInfluenceReport(report_path);
  ASSERT_EQ(report.steps.size(), 1u);
  // A pruned segment and a kept one of the first view that has both.
  const SegmentInfluence* pruned = nullptr;
  const SegmentInfluence* kept = nullptr;
  for (const SegmentInfluence& s : report.steps[0].segments) {
    if (pruned && s.camera != pruned->camera) continue;
    if (!pruned && s.kept_computed) pruned = &s;
    if (!kept && !s.kept_computed && (!pruned || s.camera == pruned->camera)) kept = &s;
  }
  ASSERT_NE(pruned, nullptr);
  ASSERT_NE(kept, nullptr);
  ASSERT_EQ(kept->camera, pruned->camera);
  const auto label = [](const SegmentInfluence& s) {
    return (s.name.empty() ? std::string("unnamed") : s.name) + " (segment " +
           std::to_string(s.segment) + ")";
  };
  const auto millimetres = [](double value) {
    char text[32];
    std::snprintf(text, sizeof(text), "%.0f mm", value);
    return std::string(text);
  };
  fs::path script =
      dir.Write("script.txt", "view " + pruned->camera + "\nkeep " +
                                  std::to_string(pruned->segment) + "\ncapture kept\ndrop " +
                                  std::to_string(kept->segment) + "\ncapture dropped\n");
  const fs::path out = dir.path() / "studio";
  const RunResult studio =
      RunGos("studio --headless --trace " + recorded.trace.string() + " --checkpoint " +
             recorded.checkpoint.string() + " --script " + script.string() + " --out " +
             out.string() + " --width 1280 --height 720");
  ASSERT_EQ(studio.exit_code, 0) << studio.stderr_text;
  EXPECT_TRUE(fs::exists(out / "kept.png"));
  EXPECT_TRUE(fs::exists(out / "dropped.png"));
  EXPECT_NE(studio.stderr_text.find("(keep " + label(*pruned) + ": target moves " +
                                    millimetres(pruned->kept_target_shift_mm)),
            std::string::npos)
      << studio.stderr_text;
  EXPECT_NE(studio.stderr_text.find("(drop " + label(*kept) + ": target moves " +
                                    millimetres(kept->target_shift_mm)),
            std::string::npos)
      << studio.stderr_text;

  // keep of a segment the pass did not prune, and --inputs that is not there: one line each,
  // before anything is drawn.
  script = dir.Write("script2.txt",
                     "view " + kept->camera + "\nkeep " + std::to_string(kept->segment) + "\n");
  const fs::path out2 = dir.path() / "studio2";
  ExpectOneLineError(RunGos("studio --headless --trace " + recorded.trace.string() +
                            " --checkpoint " + recorded.checkpoint.string() + " --script " +
                            script.string() + " --out " + out2.string()),
                     script.string() + ":2: segment " + std::to_string(kept->segment));
  EXPECT_FALSE(fs::exists(out2));
  const std::string no_inputs = (dir.path() / "none.json").string();
  ExpectOneLineError(RunGos("studio --headless --trace " + recorded.trace.string() +
                            " --checkpoint " + recorded.checkpoint.string() + " --inputs " +
                            no_inputs + " --script " + script.string() + " --out " + out2.string()),
                     no_inputs);
}

TEST(InfluenceCliTest, BadInputIsOneLineNamingTheFile) {
  TempDir dir;
  const Recorded recorded = RecordOneStep(dir);
  const std::string out = " --out " + (dir.path() / "influence.json").string();
  const std::string checkpoint = " --checkpoint " + recorded.checkpoint.string();
  // A missing trace, a missing inputs file, a checkpoint of another variant.
  const std::string missing = (dir.path() / "no_such_trace.json").string();
  ExpectOneLineError(RunGos("influence --trace " + missing + checkpoint + out), missing);
  const std::string no_inputs = (dir.path() / "no_inputs.json").string();
  ExpectOneLineError(RunGos("influence --trace " + recorded.trace.string() + " --inputs " +
                            no_inputs + checkpoint + out),
                     no_inputs);
  const fs::path merge = dir.path() / "merge.ckpt";
  SaveCheckpoint(merge, Policy(ModelVariant::kMerge, SmallConfig(), 0));
  ExpectOneLineError(RunGos("influence --trace " + recorded.trace.string() + " --checkpoint " +
                            merge.string() + out),
                     merge.string());
  // A trace without images (gos infer's) names the trace.
  const fs::path bare = dir.path() / "bare.json";
  EpisodeTrace trace = ReadTrace(recorded.trace);
  for (TraceView& view : trace.steps[0].views) view.rgb_png.clear();
  WriteTrace(bare, trace);
  ExpectOneLineError(RunGos("influence --trace " + bare.string() + " --inputs " +
                            recorded.inputs.string() + checkpoint + out),
                     bare.string());
  // An expert's trace has no network to re-run.
  const fs::path expert_out = dir.path() / "expert";
  ASSERT_EQ(RunGos("record --expert --task open_oven --seed 0 --max-steps 1 --frames-only --out " +
                   expert_out.string())
                .exit_code,
            0);
  const std::string expert = (expert_out / "trace.json").string();
  ExpectOneLineError(RunGos("influence --trace " + expert + checkpoint + out), expert);
  EXPECT_FALSE(fs::exists(dir.path() / "influence.json"));
}

}  // namespace
}  // namespace gos
