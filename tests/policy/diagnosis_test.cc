// The diagnosis library: causes of failure from per-step results, the JSON round trip, shard
// merges that refuse mixed runs, and a report whose text is escaped.
#include "policy/diagnosis.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "base/error.h"

namespace gos {
namespace {

DiagnosedStep Step(int step, double error_m, bool gripper_agrees = true,
                   const std::string& executor = "reached", bool stuck = false) {
  DiagnosedStep s;
  s.step = step;
  s.proposed.X_WorldTcp.translation() = Eigen::Vector3d(0.1 * step, 0, 1);
  s.diagnosis.has_reference = true;
  s.diagnosis.reference = s.proposed;
  s.diagnosis.reference.X_WorldTcp.translation().x() += error_m;
  s.diagnosis.reference_phase = "plan";
  s.diagnosis.translation_error_m = error_m;
  s.diagnosis.gripper_agrees = gripper_agrees;
  s.diagnosis.executor = executor;
  s.diagnosis.stuck = stuck;
  s.check_reason = "door at 0.00 rad, needs >= 1.00";
  return s;
}

DiagnosedEpisode Episode(std::vector<DiagnosedStep> steps, bool success, std::string reason) {
  DiagnosedEpisode episode;
  episode.result.task = "open_oven";
  episode.result.seed = 3;
  episode.result.success = success;
  episode.result.reason = std::move(reason);
  episode.result.steps = static_cast<int>(steps.size());
  episode.steps = std::move(steps);
  ClassifyFailure(&episode);
  return episode;
}

TEST(DiagnosisTest, TheCauseIsTheFirstFailingStepsProblemOrHowTheEpisodeEnded) {
  EXPECT_EQ(Episode({Step(0, 0.001), Step(1, 0.002)}, true, "door opened").cause, "success");
  const DiagnosedEpisode far = Episode({Step(0, 0.01), Step(1, 0.12), Step(2, 0.01)}, false,
                                       "no success after 3 steps: door at 0.00 rad");
  EXPECT_EQ(far.first_failing_step, 1);
  EXPECT_EQ(far.cause, "far target");
  EXPECT_EQ(Episode({Step(0, 0.04)}, false, "no success after 1 steps").cause, "imprecise target");
  EXPECT_EQ(Episode({Step(0, 0.01, false)}, false, "no success after 1 steps").cause, "gripper");
  EXPECT_EQ(Episode({Step(0, 0.01, true, "unreachable")}, false,
                    "step 0: unreachable pose (target 1, 2, 3 m)")
                .cause,
            "unreachable");
  EXPECT_EQ(Episode({Step(0, 0.01, true, "knocked constraint object 'shelf' (moved 3 cm)")}, false,
                    "step 0: knocked constraint object 'shelf' (moved 3 cm)")
                .cause,
            "knocked");
  EXPECT_EQ(Episode({Step(0, 0.2), Step(1, 0.2, true, "reached", true),
                     Step(2, 0.2, true, "reached", true), Step(3, 0.2, true, "reached", true)},
                    false, "no success after 4 steps")
                .cause,
            "stuck");
  // Every step matched the reference but the task was not done: the step limit.
  const DiagnosedEpisode limit = Episode({Step(0, 0.01)}, false, "no success after 1 steps");
  EXPECT_EQ(limit.first_failing_step, -1);
  EXPECT_EQ(limit.cause, "step limit");
}

DiagnosisResults Results(std::vector<DiagnosedEpisode> episodes) {
  DiagnosisResults results;
  results.model = "gos";
  results.checkpoint = "a.ckpt";
  results.episodes = std::move(episodes);
  return results;
}

TEST(DiagnosisTest, JsonRoundTripsAndSummarisesPerTask) {
  const DiagnosisResults results =
      Results({Episode({Step(0, 0.01), Step(1, 0.12)}, false, "no success after 2 steps <b>")});
  const std::string json = DiagnosisJson(results);
  const DiagnosisResults read = ParseDiagnosisJson(json, "d.json");
  ASSERT_EQ(read.episodes.size(), 1u);
  EXPECT_EQ(read.episodes[0].steps, results.episodes[0].steps);
  EXPECT_EQ(read.episodes[0].cause, "far target");
  EXPECT_EQ(DiagnosisJson(read), json);
  EXPECT_NE(json.find("\"median_step0_translation_error_mm\": 10"), std::string::npos) << json;
  EXPECT_THROW(ParseDiagnosisJson("{\"format\": \"other\"}", "d.json"), InputError);
  EXPECT_THROW(ParseDiagnosisJson("not json", "d.json"), InputError);
}

TEST(DiagnosisTest, AnAnchoredStepRoundTripsAndOldFilesReadWithout) {
  DiagnosedStep anchored = Step(1, 0.04);
  anchored.anchor = DiagnosedAnchor{"front", "grill/handle <i>", 0.25, true};
  const DiagnosisResults results =
      Results({Episode({Step(0, 0.01), anchored}, false, "no success after 2 steps")});
  const std::string json = DiagnosisJson(results);
  const DiagnosisResults read = ParseDiagnosisJson(json, "d.json");
  ASSERT_EQ(read.episodes.size(), 1u);
  EXPECT_EQ(read.episodes[0].steps, results.episodes[0].steps);
  EXPECT_FALSE(read.episodes[0].steps[0].anchor.has_value());
  ASSERT_TRUE(read.episodes[0].steps[1].anchor.has_value());
  EXPECT_EQ(read.episodes[0].steps[1].anchor->segment, "grill/handle <i>");
  // A file written before the field existed: its steps have no "anchor" key.
  nlohmann::ordered_json old = nlohmann::ordered_json::parse(json);
  for (auto& step : old["episodes"][0]["trace"]) step.erase("anchor");
  EXPECT_FALSE(ParseDiagnosisJson(old.dump(), "old.json").episodes[0].steps[1].anchor);
  // The report names the segment, escaped.
  const std::string html = DiagnosisReportHtml(results);
  EXPECT_NE(html.find("front: grill/handle &lt;i&gt; (p 0.25) gated"), std::string::npos);
}

TEST(DiagnosisTest, AnchorOfStepNamesTheModesSegment) {
  PolicySample sample;
  sample.views.resize(2);
  Segment handle;
  handle.id = 7;
  handle.name = "oven/handle";
  sample.views[1].segments = {handle};
  PolicySampleOutput output;
  ProposedAction proposed;
  proposed.sample = &sample;
  proposed.output = &output;
  EXPECT_FALSE(AnchorOfStep(proposed).has_value());  // no mode: not an anchor-head policy
  AnchorCandidate candidate;
  candidate.view = 1;
  candidate.segment_id = 7;
  candidate.probability = 0.5;
  output.anchors = {candidate};
  output.anchor_best = 0;
  const std::optional<DiagnosedAnchor> anchor = AnchorOfStep(proposed);
  ASSERT_TRUE(anchor.has_value());
  EXPECT_EQ(*anchor, (DiagnosedAnchor{"back", "oven/handle", 0.5, false}));
  output.anchors[0].segment_id = 3;  // a segment the sample does not name
  EXPECT_EQ(AnchorOfStep(proposed)->segment, "segment 3");
  EXPECT_FALSE(AnchorOfStep(ProposedAction{}).has_value());  // a scripted source
}

TEST(DiagnosisTest, MergeRefusesAnotherRunAndATwiceSeenEpisode) {
  DiagnosisResults a = Results({Episode({Step(0, 0.01)}, true, "door opened")});
  DiagnosisResults b = a;
  EXPECT_THROW(MergeDiagnosis({a, b}, {"a.json", "b.json"}), InputError);  // seed 3 twice
  b.episodes[0].result.seed = 4;
  EXPECT_EQ(MergeDiagnosis({a, b}, {"a.json", "b.json"}).episodes.size(), 2u);
  b.checkpoint = "other.ckpt";
  try {
    MergeDiagnosis({a, b}, {"a.json", "b.json"});
    ADD_FAILURE() << "merged two checkpoints";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("b.json"), std::string::npos);
  }
}

TEST(DiagnosisTest, TheReportEscapesTextAndDrawsAPlotPerTask) {
  const std::string html = DiagnosisReportHtml(
      Results({Episode({Step(0, 0.01), Step(1, 0.12)}, false, "no success <script>x</script>")}));
  EXPECT_EQ(html.find("<script>"), std::string::npos);
  EXPECT_NE(html.find("&lt;script&gt;"), std::string::npos);
  EXPECT_NE(html.find("<polyline"), std::string::npos);
  EXPECT_NE(html.find("far target"), std::string::npos);
}

}  // namespace
}  // namespace gos
