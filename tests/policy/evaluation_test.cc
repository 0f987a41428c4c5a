// Closed-loop evaluation: the loop is sound (a recorded expert demo replayed through it
// succeeds), its end reasons, the policy source, shards, the Wilson interval, results.json and
// the merge of shards.
#include "policy/evaluation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "policy/model_config.h"
#include "tests/support/temp_dir.h"

namespace gos {
namespace {

constexpr int kSizePx = 32;  // small cameras: the loop, not the images, is under test

EvalOptions SmallOptions() {
  EvalOptions options;
  options.scene.camera_size_px = kSizePx;
  return options;
}

// ---- The loop ---------------------------------------------------------------------------------

TEST(EvaluationTest, APolicyRendersAtItsDemosSizeUnlessAskedOtherwise) {
  EXPECT_EQ(TrainedCameraSizePx(R"({"epoch":3,"camera_size_px":96})"), 96);
  // Not recorded (older checkpoints), not a size, out of gos demos' range, not JSON: unknown.
  for (const char* record :
       {R"({"epoch":3})", R"({"camera_size_px":"96"})", R"({"camera_size_px":96.5})",
        R"({"camera_size_px":4})", R"({"camera_size_px":100000})", "{}", "not json", "[96]"}) {
    EXPECT_EQ(TrainedCameraSizePx(record), 0) << record;
  }
  EXPECT_EQ(PolicyCameraSizePx(0, 96), 96);     // the demos' size
  EXPECT_EQ(PolicyCameraSizePx(128, 96), 128);  // --size wins
  EXPECT_EQ(PolicyCameraSizePx(0, 0), kPolicyRenderSizePx);
  EXPECT_EQ(PolicyCameraSizePx(64, 0), 64);
}

TEST(EvaluationTest, RecordedExpertDemoSucceedsThroughTheLoop) {
  gos::testing::TempDir dir;
  DemoOptions demo_options;
  demo_options.camera_size_px = kSizePx;
  DemoRecorder recorder(dir.path(), demo_options);
  const RecordResult recorded = recorder.Record("open_oven", Variant::kCanonical, 0);
  ASSERT_TRUE(recorded.episode.success) << recorded.episode.reason;
  const DemoEpisode episode =
      DatasetReader::LoadMeta(EpisodeDir(dir.path(), "open_oven", Variant::kCanonical, 0));
  ASSERT_FALSE(episode.keyframes.empty());

  RecordedActionSource source = RecordedActionSource::FromDemo(episode);
  int calls = 0;
  EvalOptions options = SmallOptions();
  options.on_step = [&](const TaskScene&, const EvalStep& step) {
    EXPECT_EQ(step.step, calls);
    EXPECT_EQ(step.proposed.sample, nullptr);  // not a policy
    ++calls;
  };
  const EvalEpisodeResult result =
      RunEvalEpisode({"open_oven", Variant::kCanonical, 0}, source, options);
  EXPECT_TRUE(result.success) << result.reason;
  EXPECT_EQ(result.task, "open_oven");
  EXPECT_EQ(result.seed, 0u);
  EXPECT_GE(result.steps, 1);
  EXPECT_LE(result.steps, static_cast<int>(episode.keyframes.size()));
  EXPECT_EQ(calls, result.steps);
  EXPECT_GT(result.physics_steps, 0);
  EXPECT_GT(result.wall_s, 0);
  EXPECT_NE(result.reason.find("door opened"), std::string::npos) << result.reason;
}

TEST(EvaluationTest, ExpertPlanSucceedsOnEveryTaskAndVariant) {
  ExpertActionSource source;
  for (const auto& task : AllTasks()) {
    for (const Variant variant : {Variant::kCanonical, Variant::kChallenging}) {
      const EvalEpisodeResult result =
          RunEvalEpisode({task->name(), variant, 0}, source, SmallOptions());
      EXPECT_TRUE(result.success) << task->name() << " " << VariantName(variant) << ": "
                                  << result.reason;
      EXPECT_LE(result.steps, 25);
    }
  }
}

TEST(EvaluationTest, TheExpertThroughTheLoopHasZeroErrorAgainstItsOwnReference) {
  ExpertActionSource source;
  for (const auto& task : AllTasks()) {
    EvalOptions options = SmallOptions();
    options.reference = true;
    int steps = 0;
    options.on_step = [&](const TaskScene&, const EvalStep& step) {
      const StepDiagnosis& d = step.diagnosis;
      ASSERT_TRUE(d.has_reference) << task->name() << " step " << step.step;
      EXPECT_EQ(d.reference_phase, "plan");
      EXPECT_EQ(d.translation_error_m, 0.0) << task->name() << " step " << step.step;
      EXPECT_EQ(d.rotation_error_rad, 0.0);
      EXPECT_TRUE(d.gripper_agrees && d.collision_agrees);
      EXPECT_EQ(d.executor, "reached") << task->name() << " step " << step.step;
      EXPECT_FALSE(d.stuck);
      ++steps;
    };
    const EvalEpisodeResult result =
        RunEvalEpisode({task->name(), Variant::kCanonical, 2}, source, options);
    EXPECT_TRUE(result.success) << task->name() << ": " << result.reason;
    EXPECT_EQ(steps, result.steps);
  }
}

TEST(EvaluationTest, RepeatingAnActionThatChangesNothingIsStuck) {
  const KeyframeAction stay{ReadyTcpPoseInWorld(), true, false};
  RecordedActionSource staying({stay, stay, stay, stay});
  EvalOptions options = SmallOptions();
  options.reference = true;
  options.max_steps = 4;
  std::vector<StepDiagnosis> steps;
  options.on_step = [&](const TaskScene&, const EvalStep& step) {
    steps.push_back(step.diagnosis);
  };
  RunEvalEpisode({"open_oven", Variant::kCanonical, 0}, staying, options);
  ASSERT_EQ(steps.size(), 4u);
  EXPECT_FALSE(steps[0].stuck);  // nothing to repeat yet
  for (size_t i = 1; i < steps.size(); ++i) EXPECT_TRUE(steps[i].stuck) << i;
  // The expert would go to its first waypoint, well away from the ready pose.
  EXPECT_GT(steps[0].translation_error_m, 0.05);
  EXPECT_EQ(steps[0].reference_plan_index, 0);
}

TEST(EvaluationTest, UnreachablePoseEndsTheEpisodeAtOnce) {
  KeyframeAction far;
  far.X_WorldTcp.translation() = Eigen::Vector3d(5, 5, 5);
  RecordedActionSource source({far, far, far});
  const EvalEpisodeResult result =
      RunEvalEpisode({"open_grill", Variant::kCanonical, 1}, source, SmallOptions());
  EXPECT_FALSE(result.success);
  EXPECT_EQ(result.steps, 1);
  EXPECT_EQ(result.physics_steps, 0);  // nothing moved
  EXPECT_EQ(result.reason.rfind("step 0: unreachable pose (target 5.000, 5.000, 5.000 m)", 0), 0u)
      << result.reason;
}

TEST(EvaluationTest, AKnockedConstraintObjectEndsTheEpisodeAtOnce) {
  // The fridge expert's plan without its detour carries the cup straight into the constraint
  // object on the carry (the first challenging seed that has one).
  EvalOptions options = SmallOptions();
  for (uint64_t seed = 0; seed < 20; ++seed) {
    const TaskScene scene =
        MakeTaskScene("get_ice_from_fridge", Variant::kChallenging, seed, options.scene);
    const auto& blocks = scene.episode.constraint_blocks_approach;
    if (std::find(blocks.begin(), blocks.end(), true) == blocks.end()) continue;
    const std::vector<KeyframeAction> straight =
        scene.task->PlanExpert(*scene.scene, scene.episode, {});
    RecordedActionSource source(straight);
    const EvalEpisodeResult result =
        RunEvalEpisode({"get_ice_from_fridge", Variant::kChallenging, seed}, source, options);
    EXPECT_FALSE(result.success);
    EXPECT_LT(result.steps, static_cast<int>(straight.size()));  // it stopped there
    const std::string prefix =
        "step " + std::to_string(result.steps - 1) + ": knocked constraint object '";
    EXPECT_EQ(result.reason.rfind(prefix, 0), 0u) << result.reason;
    return;
  }
  FAIL() << "no challenging fridge scene with an object on the carry in seeds 0-19";
}

TEST(EvaluationTest, StepLimitAndExhaustedActionsAreReasons) {
  // Staying at the start pose never opens anything.
  const KeyframeAction stay{ReadyTcpPoseInWorld(), true, false};
  EvalOptions options = SmallOptions();
  options.max_steps = 3;
  RecordedActionSource staying({stay, stay, stay, stay, stay});
  const EvalEpisodeResult limited =
      RunEvalEpisode({"open_oven", Variant::kCanonical, 0}, staying, options);
  EXPECT_FALSE(limited.success);
  EXPECT_EQ(limited.steps, 3);
  EXPECT_EQ(limited.reason.rfind("no success after 3 steps: ", 0), 0u) << limited.reason;

  RecordedActionSource one({stay});
  const EvalEpisodeResult ran_out =
      RunEvalEpisode({"open_oven", Variant::kCanonical, 0}, one, options);
  EXPECT_EQ(ran_out.steps, 1);
  EXPECT_EQ(ran_out.reason.rfind("actions ran out after 1 steps: ", 0), 0u) << ran_out.reason;

  EXPECT_THROW(RunEvalEpisode({"no_such_task", Variant::kCanonical, 0}, one, options), InputError);
}

TEST(EvaluationTest, PolicyActionMapsToTheExecutorsAction) {
  PolicyAction action;
  action.target_W = Eigen::Vector3d(0.4, -0.1, 1.0);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  action.quaternion_xyzw = Eigen::Vector4d(q.x(), q.y(), q.z(), q.w()) * 2.0;  // not unit
  action.gripper_open = false;
  action.ignore_collisions = true;
  const KeyframeAction keyframe = KeyframeActionFromPolicy(action);
  EXPECT_TRUE(keyframe.X_WorldTcp.translation().isApprox(action.target_W));
  EXPECT_TRUE(keyframe.X_WorldTcp.linear().isApprox(q.toRotationMatrix(), 1e-12));
  EXPECT_FALSE(keyframe.gripper_open);
  EXPECT_TRUE(keyframe.ignore_collisions);
}

// An untrained small GoS network through the same loop: each step renders, segments, infers
// and executes. Prints the time per step (render + policy, execution).
TEST(EvaluationTest, PolicySourceRunsTheClosedLoop) {
  const Policy policy(ModelVariant::kGos, SmallConfig(), 0);
  PolicySourceOptions source_options;
  source_options.record_blocks = true;
  PolicyActionSource source(policy, source_options);
  EXPECT_EQ(source.name(), "gos");
  EvalOptions options = SmallOptions();
  options.max_steps = 3;
  int steps = 0;
  options.on_step = [&](const TaskScene& task_scene, const EvalStep& step) {
    ASSERT_NE(step.proposed.sample, nullptr);
    ASSERT_NE(step.proposed.output, nullptr);
    EXPECT_EQ(step.proposed.sample->views.size(), 6u);
    EXPECT_EQ(step.proposed.sample->views[0].frame.width, kSizePx);
    EXPECT_EQ(step.proposed.sample->language, task_scene.episode.language_goal);
    EXPECT_EQ(step.proposed.output->blocks.size(), 6u);  // record_blocks: per view
    EXPECT_TRUE(step.proposed.action.X_WorldTcp.translation().isApprox(
        step.proposed.output->action.target_W));
    ++steps;
  };
  const EvalEpisodeResult result =
      RunEvalEpisode({"open_oven", Variant::kCanonical, 0}, source, options);
  EXPECT_EQ(steps, result.steps);
  EXPECT_GE(result.steps, 1);
  EXPECT_LE(result.steps, 3);
  EXPECT_FALSE(result.reason.empty());
  EXPECT_GT(result.action_s, 0);
  std::printf(
      "untrained small gos, %d px cameras: %d steps, %.3f s (action %.3f s/step, "
      "execute %.3f s/step): %s\n",
      kSizePx, result.steps, result.wall_s, result.action_s / result.steps,
      result.execute_s / result.steps, result.reason.c_str());
}

// A coarse-to-fine config: each step runs the second pass on windows of the full-resolution
// render around the first pass's target, and that pass is the step's sample, output and action.
TEST(EvaluationTest, AFinePassConfigActsOnWindowsAroundItsFirstTarget) {
  ModelConfig config = SmallFineConfig();
  config.image_size_px = kSizePx / 2;  // whole views shrunk 2x; windows of 16 px native
  const Policy policy(ModelVariant::kGos, config, 0);
  PolicyActionSource source(policy);
  EvalOptions options = SmallOptions();
  options.max_steps = 2;
  int steps = 0;
  options.on_step = [&](const TaskScene& task_scene, const EvalStep& step) {
    ASSERT_NE(step.proposed.sample, nullptr);
    const PolicySample& sample = *step.proposed.sample;
    EXPECT_TRUE(sample.fine_pass);
    const std::vector<Camera> cameras = task_scene.scene->Cameras();
    ASSERT_EQ(sample.views.size(), cameras.size());
    for (int v = 0; v < config.translation_views; ++v) {
      EXPECT_EQ(sample.views[v].frame.width, kSizePx / 2);
      EXPECT_EQ(sample.views[v].camera.fx, cameras[v].fx);  // a window, not a shrunk view
    }
    // The wrist has no window: shrunk as in the first pass.
    EXPECT_EQ(sample.views.back().camera.fx, cameras.back().fx / 2);
    EXPECT_TRUE(step.proposed.action.X_WorldTcp.translation().isApprox(
        step.proposed.output->action.target_W));
    ++steps;
  };
  const EvalEpisodeResult result =
      RunEvalEpisode({"open_oven", Variant::kCanonical, 0}, source, options);
  EXPECT_EQ(steps, result.steps);
  EXPECT_GE(result.steps, 1);
}

// ---- Shards -----------------------------------------------------------------------------------

TEST(EvaluationTest, ShardsParseAndPartitionThePlan) {
  const Shard shard = ParseShard("1/3");
  EXPECT_EQ(shard.index, 1);
  EXPECT_EQ(shard.count, 3);
  for (const char* bad : {"2/2", "a/b", "0/0", "1", "/2", "1/", "-1/2", "1/2/3", ""}) {
    EXPECT_THROW(ParseShard(bad), InputError) << bad;
  }
  const std::vector<EvalEpisodeSpec> plan =
      PlanEvalEpisodes({"open_oven", "open_grill"}, Variant::kCanonical, 4, 10);
  ASSERT_EQ(plan.size(), 8u);
  EXPECT_EQ(plan[0], (EvalEpisodeSpec{"open_oven", Variant::kCanonical, 10}));
  EXPECT_EQ(plan[7], (EvalEpisodeSpec{"open_grill", Variant::kCanonical, 13}));
  std::vector<EvalEpisodeSpec> joined;
  for (int i = 0; i < 3; ++i) {
    const std::vector<EvalEpisodeSpec> part = SelectShard(plan, {i, 3});
    EXPECT_EQ(part.front(), plan[i]);
    joined.insert(joined.end(), part.begin(), part.end());
  }
  ASSERT_EQ(joined.size(), plan.size());
  for (const EvalEpisodeSpec& spec : plan) {
    EXPECT_EQ(std::count(joined.begin(), joined.end(), spec), 1);
  }
  EXPECT_TRUE(SelectShard(plan, {7, 9}).size() == 1);
  EXPECT_TRUE(SelectShard(plan, {8, 9}).empty());
}

// ---- Aggregates -------------------------------------------------------------------------------

TEST(EvaluationTest, WilsonIntervalMatchesKnownValues) {
  // Reference values: the Wilson score interval at z = 1.96 (e.g. statsmodels'
  // proportion_confint(method="wilson")).
  auto [low, high] = WilsonInterval(5, 10);
  EXPECT_NEAR(low, 0.236593, 1e-5);
  EXPECT_NEAR(high, 0.763407, 1e-5);
  std::tie(low, high) = WilsonInterval(0, 10);
  EXPECT_EQ(low, 0);
  EXPECT_NEAR(high, 0.277540, 1e-5);
  std::tie(low, high) = WilsonInterval(10, 10);
  EXPECT_NEAR(low, 0.722460, 1e-5);
  EXPECT_NEAR(high, 1.0, 1e-12);
  std::tie(low, high) = WilsonInterval(0, 0);
  EXPECT_EQ(low, 0);
  EXPECT_EQ(high, 1);
}

std::vector<EvalEpisodeResult> SyntheticEpisodes() {
  std::vector<EvalEpisodeResult> episodes;
  int i = 0;
  for (const char* task : {"open_oven", "close_grill", "get_ice_from_fridge"}) {
    for (const Variant variant : {Variant::kCanonical, Variant::kChallenging}) {
      for (uint64_t seed = 0; seed < 5; ++seed, ++i) {
        EvalEpisodeResult episode;
        episode.task = task;
        episode.variant = variant;
        episode.seed = 100 + seed;
        episode.success = (i * 7) % 3 == 0;
        episode.reason = episode.success ? "done" : "step 2: unreachable pose";
        episode.steps = 1 + i % 25;
        episode.physics_steps = 97 * i;
        episode.wall_s = 0.1 + 0.0137 * i;
        episode.action_s = 0.01 * i;
        episode.execute_s = 0.02 * i;
        episodes.push_back(episode);
      }
    }
  }
  return episodes;
}

TEST(EvaluationTest, AggregatesCountAndAverage) {
  const std::vector<EvalEpisodeResult> episodes = SyntheticEpisodes();
  const SuccessStats stats = Aggregate(episodes);
  EXPECT_EQ(stats.episodes, 30);
  int successes = 0;
  double wall_s = 0;
  for (const auto& episode : episodes) {
    successes += episode.success;
    wall_s += episode.wall_s;
  }
  EXPECT_EQ(stats.successes, successes);
  EXPECT_DOUBLE_EQ(stats.success_rate, successes / 30.0);
  EXPECT_NEAR(stats.mean_wall_s, wall_s / 30, 1e-12);
  const auto [low, high] = WilsonInterval(successes, 30);
  EXPECT_EQ(stats.ci95_low, low);
  EXPECT_EQ(stats.ci95_high, high);
  EXPECT_LT(low, stats.success_rate);
  EXPECT_GT(high, stats.success_rate);
}

// ---- results.json and merging -----------------------------------------------------------------

EvalResults ResultsOf(std::vector<EvalEpisodeResult> episodes, const std::string& shard) {
  EvalResults results;
  results.model = "gos";
  results.config = "small";
  results.checkpoint = "policy.ckpt";
  results.shard = shard;
  results.episodes = std::move(episodes);
  return results;
}

TEST(EvaluationTest, ResultsJsonRoundTripsAndHoldsTheAggregates) {
  const EvalResults results = ResultsOf(SyntheticEpisodes(), "0/1");
  const std::string text = EvalResultsJson(results);
  const EvalResults parsed = ParseEvalResultsJson(text, "results.json");
  EXPECT_EQ(parsed.model, "gos");
  EXPECT_EQ(parsed.shard, "0/1");
  std::vector<EvalEpisodeResult> sorted = results.episodes;
  SortEpisodes(&sorted);
  EXPECT_EQ(parsed.episodes, sorted);
  EXPECT_EQ(EvalResultsJson(parsed), text);

  const nlohmann::json json = nlohmann::json::parse(text);
  const auto& aggregates = json.at("aggregates");
  EXPECT_EQ(aggregates.at("overall").at("episodes"), 30);
  EXPECT_EQ(aggregates.at("tasks").size(), 3u);
  EXPECT_EQ(aggregates.at("tasks").at("close_grill").at("episodes"), 10);
  EXPECT_EQ(aggregates.at("variants").at("challenging").at("tasks").at("open_oven").at("episodes"),
            5);
  EXPECT_EQ(aggregates.at("overall").at("ci95").size(), 2u);
  // Tasks in the paper's order: open_oven before close_grill before get_ice_from_fridge.
  EXPECT_EQ(json.at("episodes").front().at("task"), "open_oven");
  EXPECT_EQ(json.at("episodes").back().at("task"), "get_ice_from_fridge");
}

TEST(EvaluationTest, MergedShardsGiveTheSameResultsAsOneRun) {
  const std::vector<EvalEpisodeResult> all = SyntheticEpisodes();
  // Three shards by position, as SelectShard takes them, each through its own file text.
  std::vector<EvalResults> parts;
  std::vector<std::string> names;
  for (int i = 0; i < 3; ++i) {
    std::vector<EvalEpisodeResult> shard;
    for (size_t j = i; j < all.size(); j += 3) shard.push_back(all[j]);
    const std::string name = "shard_" + std::to_string(i) + ".json";
    parts.push_back(
        ParseEvalResultsJson(EvalResultsJson(ResultsOf(shard, std::to_string(i) + "/3")), name));
    names.push_back(name);
  }
  const EvalResults merged = MergeEvalResults(parts, names);
  EXPECT_EQ(merged.shard, "merged");
  const nlohmann::json one_run = nlohmann::json::parse(EvalResultsJson(ResultsOf(all, "0/1")));
  const nlohmann::json joined = nlohmann::json::parse(EvalResultsJson(merged));
  EXPECT_EQ(joined.at("episodes"), one_run.at("episodes"));
  EXPECT_EQ(joined.at("aggregates"), one_run.at("aggregates"));
  EXPECT_EQ(joined.at("model"), "gos");

  // The same episode in two shards is refused, naming both files.
  try {
    MergeEvalResults({parts[0], parts[1], parts[0]}, {"a.json", "b.json", "c.json"});
    ADD_FAILURE() << "duplicate accepted";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("c.json"), std::string::npos) << message;
    EXPECT_NE(message.find("also in a.json"), std::string::npos) << message;
  }
  // Results of another model are refused.
  EvalResults other = parts[1];
  other.model = "sam";
  EXPECT_THROW(MergeEvalResults({parts[0], other}, {"a.json", "b.json"}), InputError);
}

// eval-merge used to join shards of different checkpoints, a half set (only 0/2), mixed shard
// counts, steps beyond max_steps and unknown tasks. Now only all N shards of one recorded
// sweep merge.
TEST(EvaluationTest, MergeRefusesIncompleteMixedOrForeignShardSets) {
  const EvalSweep sweep{{"open_oven", "close_grill"}, Variant::kCanonical, 4, 10};
  const std::vector<EvalEpisodeSpec> plan =
      PlanEvalEpisodes(sweep.tasks, sweep.variant, sweep.episodes_per_task, sweep.seed);
  const auto shard_of = [&](int index, int count) {
    std::vector<EvalEpisodeResult> episodes;
    for (const EvalEpisodeSpec& spec : SelectShard(plan, Shard{index, count})) {
      EvalEpisodeResult episode;
      episode.task = spec.task;
      episode.variant = spec.variant;
      episode.seed = spec.seed;
      episode.reason = "done";
      episode.steps = 3;
      episodes.push_back(episode);
    }
    EvalResults results = ResultsOf(episodes, std::to_string(index) + "/" + std::to_string(count));
    results.sweep = sweep;
    // Through the file text, so the sweep is what a file records.
    return ParseEvalResultsJson(EvalResultsJson(results), "shard.json");
  };
  const auto message_of = [](const std::vector<EvalResults>& parts) {
    std::vector<std::string> names;
    for (size_t i = 0; i < parts.size(); ++i) names.push_back(std::string(1, 'a' + i) + ".json");
    try {
      MergeEvalResults(parts, names);
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  const EvalResults first = shard_of(0, 2), second = shard_of(1, 2);
  ASSERT_TRUE(first.sweep.has_value());
  EXPECT_EQ(*first.sweep, sweep);
  const EvalResults merged = MergeEvalResults({second, first}, {"b.json", "a.json"});
  EXPECT_EQ(merged.episodes.size(), 8u);
  EXPECT_EQ(merged.sweep, sweep);
  EXPECT_EQ(merged.checkpoint, "policy.ckpt");

  const std::string sweep_text = "--task open_oven,close_grill --variant canonical --episodes 4";
  EXPECT_EQ(message_of({first}), "eval-merge: incomplete shard set: 1/2 missing (1 of 2 given)");
  EXPECT_EQ(message_of({first, shard_of(1, 3)}),
            "b.json: shard 1/3 is not one of a.json's 2 shards");
  EXPECT_EQ(message_of({first, second, first}), "c.json: shard 0/2 is also in a.json");
  EvalResults other = second;
  other.checkpoint = "other.ckpt";
  EXPECT_EQ(message_of({first, other}),
            "b.json: checkpoint 'other.ckpt' differs from a.json's 'policy.ckpt'");
  other = second;
  other.sweep->seed = 11;
  EXPECT_EQ(message_of({first, other}), "b.json: sweep '" + sweep_text +
                                            " --seed 11' differs from a.json's '" + sweep_text +
                                            " --seed 10'");
  other = second;
  other.sweep.reset();
  EXPECT_EQ(message_of({first, other}),
            "b.json: sweep 'not recorded' differs from a.json's '" + sweep_text + " --seed 10'");
  other = second;
  other.episodes.pop_back();
  EXPECT_EQ(message_of({first, other}),
            "eval-merge: episode close_grill canonical seed 13 of the sweep (" + sweep_text +
                " --seed 10) is in none of the shards");
  other = second;
  other.episodes.push_back(other.episodes.back());
  other.episodes.back().seed = 99;
  EXPECT_EQ(message_of({first, other}),
            "b.json: episode close_grill canonical seed 99 is not in "
            "the sweep (" +
                sweep_text + " --seed 10)");
  other = second;
  other.episodes[0].task = "fly";
  EXPECT_EQ(message_of({first, other}).rfind("b.json: unknown task 'fly' (known: ", 0), 0u)
      << message_of({first, other});
  other = second;
  other.episodes[0].steps = 30;
  EXPECT_EQ(message_of({first, other}), "b.json: episode " + other.episodes[0].task + " seed " +
                                            std::to_string(other.episodes[0].seed) +
                                            " took 30 steps, more than max_steps 25");
  EXPECT_EQ(message_of({merged, first}),
            "a.json: already a merge (eval-merge joins the shards of one sweep)");
  // Files from before the sweep was recorded still merge when the shard set is complete.
  EvalResults old_first = first, old_second = second;
  old_first.sweep.reset();
  old_second.sweep.reset();
  EXPECT_EQ(message_of({old_first, old_second}), "accepted");
  EXPECT_EQ(message_of({old_first}),
            "eval-merge: incomplete shard set: 1/2 missing (1 of 2 given)");
}

TEST(EvaluationTest, MalformedResultsAreRefusedNamingTheFile) {
  const std::string good = EvalResultsJson(ResultsOf(SyntheticEpisodes(), "0/1"));
  const auto message_of = [](const std::string& text) {
    try {
      ParseEvalResultsJson(text, "bad.json");
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message_of("{"), "bad.json: not valid JSON");
  EXPECT_EQ(message_of("[]"), "bad.json: not a JSON object");
  EXPECT_EQ(message_of(R"({"format": "other"})"),
            "bad.json: format 'other', expected 'gos-eval-1'");
  nlohmann::json json = nlohmann::json::parse(good);
  json["episodes"][3].erase("success");
  EXPECT_EQ(message_of(json.dump()), "bad.json: episodes[3]: missing field 'success'");
  json = nlohmann::json::parse(good);
  json["episodes"][0]["variant"] = "hard";
  EXPECT_NE(message_of(json.dump()).find("bad.json: episodes[0]: unknown variant 'hard'"),
            std::string::npos);
  json = nlohmann::json::parse(good);
  json["episodes"][1]["seed"] = -3;
  EXPECT_EQ(message_of(json.dump()), "bad.json: episodes[1]: 'seed' is not a non-negative integer");
  json = nlohmann::json::parse(good);
  json["episodes"][2]["steps"] = 26;
  EXPECT_EQ(message_of(json.dump()), "bad.json: episodes[2]: 26 steps, more than max_steps 25");
  json = nlohmann::json::parse(good);
  json["sweep"] = {
      {"tasks", {"open_oven"}}, {"variant", "hard"}, {"episodes_per_task", 1}, {"seed", 0}};
  EXPECT_EQ(message_of(json.dump()).rfind("bad.json: sweep: unknown variant 'hard'", 0), 0u)
      << message_of(json.dump());

  gos::testing::TempDir dir;
  EXPECT_THROW(ReadEvalResults(dir.path() / "missing.json"), InputError);
  EXPECT_THROW(WriteEvalResults(dir.path() / "no_folder" / "out.json", ResultsOf({}, "0/1")),
               InputError);
}

}  // namespace
}  // namespace gos
