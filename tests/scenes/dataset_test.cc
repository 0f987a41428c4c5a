// Keyframe extraction, the episode format, recording, reading, resuming and replaying
// datasets. Runs on small test-only tasks (a cube to lift, an unreachable target) so that it
// does not depend on the five real tasks.
#include "scenes/dataset.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "scenes/expert.h"
#include "scenes/task_scene.h"
#include "tests/support/files.h"
#include "tests/support/temp_dir.h"

namespace gos {
namespace {

namespace fs = std::filesystem;

constexpr int kSizePx = 32;

// Lift a cube from the table: pre-grasp, grasp, close, lift. Success: lifted > 5 cm.
class LiftCubeTask : public TaskSpec {
 public:
  explicit LiftCubeTask(std::string name, bool unreachable = false)
      : name_(std::move(name)), unreachable_(unreachable) {}
  std::string name() const override { return name_; }
  std::vector<std::string> language_goals() const override {
    return {"lift the cube", "pick up the red cube", "raise the cube off the table"};
  }
  void AddTaskObjects(Scene& scene, std::mt19937_64& rng, TaskEpisode* episode) const override {
    std::uniform_real_distribution<double> jitter(-0.04, 0.04);
    BodyOptions options;
    options.fixed_base = false;
    options.X_WorldRoot.translation() =
        Eigen::Vector3d(0.30 + jitter(rng), jitter(rng), kTableTopHeightM + 0.025);
    episode->task_body = scene.AddObject("cube", "scenes/panda_table/cube.urdf", "goal", options);
    scene.panda().AddGraspable({episode->task_body, 0});
  }
  void OnSettled(const Scene& scene, TaskEpisode* episode) const override {
    episode->start_values.push_back(
        {"z", scene.world().GetRootPose(episode->task_body).translation().z()});
  }
  ApproachGeometry Approach(const Scene& scene, const TaskEpisode& episode) const override {
    ApproachGeometry approach;
    approach.start_W = ReadyTcpPoseInWorld().translation();
    approach.goal_W = scene.world().GetRootPose(episode.task_body).translation();
    return approach;
  }
  SuccessCheck Check(const Scene& scene, const TaskEpisode& episode) const override {
    const double lift =
        scene.world().GetRootPose(episode.task_body).translation().z() - episode.StartValue("z");
    const std::string amount = std::to_string(static_cast<int>(std::round(lift * 100))) + " cm";
    if (lift > 0.05) return {true, "cube lifted " + amount + " (needs > 5 cm)"};
    return {false, "cube lifted " + amount + ", needs > 5 cm"};
  }
  std::vector<KeyframeAction> PlanExpert(const Scene& scene, const TaskEpisode& episode,
                                         const std::vector<WorldBox>&) const override {
    const Eigen::Vector3d p = scene.world().GetRootPose(episode.task_body).translation();
    const auto at = [](const Eigen::Vector3d& p_W, bool open, bool ignore) {
      KeyframeAction action;
      action.X_WorldTcp = ReadyTcpPoseInWorld();
      action.X_WorldTcp.translation() = p_W;
      action.gripper_open = open;
      action.ignore_collisions = ignore;
      return action;
    };
    if (unreachable_) return {at(Eigen::Vector3d(3, 0, 1), true, false)};
    const Eigen::Vector3d up(0, 0, 1);
    return {at(p + 0.12 * up, true, false), at(p + 0.015 * up, true, false),
            at(p + 0.015 * up, false, true), at(p + 0.15 * up, false, true)};
  }
  std::vector<std::string> GoalPartNames() const override { return {"cube/body"}; }

 private:
  std::string name_;
  bool unreachable_;
};

constexpr const char* kLift = "test_lift_cube";
constexpr const char* kUnreachable = "test_unreachable";

void RegisterTestTasksOnce() {
  static const bool registered = [] {
    RegisterTaskForTesting(std::make_shared<LiftCubeTask>(kLift));
    RegisterTaskForTesting(std::make_shared<LiftCubeTask>(kUnreachable, /*unreachable=*/true));
    return true;
  }();
  (void)registered;
}

DemoOptions SmallOptions() {
  DemoOptions options;
  options.camera_size_px = kSizePx;
  return options;
}

using gos::testing::ExpectSameTree;
using gos::testing::ReadFile;

// In a child started by the kill test (GOS_TEST_KILL_DIR set): records seeds 0 and 1 and
// kills itself at GOS_TEST_KILL_AT ("observation": the second of seed 1; "meta": seed 1's
// meta.json written, not yet renamed). Runs before any test, in a fresh process.
class KillChildEnvironment : public ::testing::Environment {
 public:
  void SetUp() override {
    const char* dir = std::getenv("GOS_TEST_KILL_DIR");
    const char* kill_at_env = std::getenv("GOS_TEST_KILL_AT");
    if (dir == nullptr || kill_at_env == nullptr) return;
    const std::string kill_at = kill_at_env;
    RegisterTestTasksOnce();
    DemoRecorder recorder(dir, SmallOptions());
    int observations = 0;
    uint64_t seed = 0;
    recorder.hook_for_testing = [&](const std::string& event) {
      if (seed == 1 && event == kill_at && (event == "meta" || ++observations == 2)) {
        ::raise(SIGKILL);
      }
    };
    for (seed = 0; seed < 2; ++seed) recorder.Record(kLift, Variant::kCanonical, seed);
    ::_exit(3);  // not killed: the test fails
  }
};
[[maybe_unused]] ::testing::Environment* const kKillChildEnvironment =
    ::testing::AddGlobalTestEnvironment(new KillChildEnvironment);

// ------------------------------------------------------------------------------------------
// The episode format.

DemoEpisode SyntheticEpisode() {
  DemoEpisode episode;
  episode.task = "open_oven";
  episode.variant = Variant::kChallenging;
  episode.seed = 17;
  episode.language = "open the \"oven\"";
  episode.success = true;
  episode.reason = "door opened to 1.31 rad (needs > 1.20)";
  episode.steps = 1234;
  episode.camera_size_px = 64;
  episode.every = 100;
  episode.expert_actions = 6;
  episode.observations = {{"obs_0000", 0, -1, std::nullopt},
                          {"obs_0001", 100, -1, std::nullopt},
                          {"obs_0002", 150, 0, std::nullopt}};
  DemoKeyframe keyframe;
  keyframe.step = 150;
  keyframe.tcp_position = Eigen::Vector3d(0.1, -0.2, 1.0 / 3.0);
  keyframe.tcp_quaternion = Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5);
  keyframe.reached_tcp_position = Eigen::Vector3d(0.1, -0.2, 0.3);
  keyframe.reached_tcp_quaternion = Eigen::Quaterniond(0.6, 0.0, 0.8, 0.0);
  keyframe.gripper_open = false;
  keyframe.ignore_collisions = true;
  for (int i = 0; i < 9; ++i) keyframe.joint_positions[i] = 0.1 * i - 0.3 + 1e-13;
  keyframe.observation = 2;
  episode.keyframes = {keyframe};
  return episode;
}

TEST(DemoEpisodeJsonTest, RoundTripsExactlyAndHasTheDesignedFields) {
  const DemoEpisode episode = SyntheticEpisode();
  const std::string text = DemoEpisodeJson(episode);
  const DemoEpisode parsed = ParseDemoEpisodeJson(text, "meta.json");
  EXPECT_TRUE(parsed.SameContent(episode));
  EXPECT_EQ(DemoEpisodeJson(parsed), text);
  const nlohmann::json json = nlohmann::json::parse(text);
  for (const char* key : {"task", "variant", "seed", "language", "keyframes", "success", "reason",
                          "steps", "observations"}) {
    EXPECT_TRUE(json.contains(key)) << key;
  }
  const auto& k = json["keyframes"][0];
  EXPECT_EQ(k["tcp_position"].size(), 3u);
  EXPECT_EQ(k["tcp_quaternion_xyzw"], nlohmann::json::parse("[0.5, -0.5, 0.5, 0.5]"));
  EXPECT_EQ(k["joint_positions"].size(), 9u);
  EXPECT_EQ(k["reached_tcp_position"].size(), 3u);
  EXPECT_EQ(k["reached_tcp_quaternion_xyzw"], nlohmann::json::parse("[0.0, 0.8, 0.0, 0.6]"));
  EXPECT_EQ(k["gripper_open"], false);
  EXPECT_EQ(k["ignore_collisions"], true);
  EXPECT_EQ(k["observation"], 2);
}

TEST(DemoEpisodeJsonTest, TheExpertRevisionRoundTripsAndIsOneWhereAbsent) {
  DemoEpisode episode = SyntheticEpisode();
  episode.expert_revision = 3;
  nlohmann::json json = nlohmann::json::parse(DemoEpisodeJson(episode));
  EXPECT_EQ(json["expert_revision"], 3);
  EXPECT_EQ(ParseDemoEpisodeJson(json.dump(), "meta.json").expert_revision, 3);
  json.erase("expert_revision");  // demos recorded before revisions were stored
  EXPECT_EQ(ParseDemoEpisodeJson(json.dump(), "meta.json").expert_revision, 1);
}

TEST(DemoEpisodeJsonTest, LabelsAndThePerturbationRoundTrip) {
  DemoEpisode episode = SyntheticEpisode();
  episode.perturbation.probability = 0.3;
  episode.perturbation.position_m = 0.02;
  DemoLabel label;
  label.tcp_position = Eigen::Vector3d(0.3, 0.1, 1.0 / 7.0);
  label.tcp_quaternion = Eigen::Quaterniond(0.6, 0.0, 0.8, 0.0);
  label.gripper_open = false;
  label.ignore_collisions = true;
  episode.observations[0].label = label;
  episode.observations[1].label = label;
  const std::string text = DemoEpisodeJson(episode);
  const DemoEpisode parsed = ParseDemoEpisodeJson(text, "meta.json");
  EXPECT_TRUE(parsed.SameContent(episode));
  EXPECT_EQ(DemoEpisodeJson(parsed), text);
  EXPECT_FALSE(parsed.observations[2].label.has_value());
  EXPECT_TRUE(parsed.observations[0].label->ToAction().X_WorldTcp.isApprox(
      label.ToAction().X_WorldTcp, 1e-12));
  // Unperturbed episodes write neither key.
  const std::string plain = DemoEpisodeJson(SyntheticEpisode());
  EXPECT_EQ(plain.find("\"label\""), std::string::npos);
  EXPECT_EQ(plain.find("\"perturbation\""), std::string::npos);
}

TEST(DemoEpisodeJsonTest, ThePolicyAndTheLabelsPlanIndexRoundTrip) {
  DemoEpisode episode = SyntheticEpisode();
  episode.policy = "gos_small.ckpt";
  DemoLabel label;
  label.tcp_position = Eigen::Vector3d(0.3, 0.1, 0.9);
  label.plan_index = 3;
  episode.observations[0].label = label;
  label.plan_index = -1;  // replanned: not stored
  episode.observations[1].label = label;
  const std::string text = DemoEpisodeJson(episode);
  EXPECT_NE(text.find("\"policy\": \"gos_small.ckpt\""), std::string::npos);
  const DemoEpisode parsed = ParseDemoEpisodeJson(text, "meta.json");
  EXPECT_TRUE(parsed.SameContent(episode));
  EXPECT_EQ(parsed.observations[0].label->plan_index, 3);
  EXPECT_EQ(parsed.observations[1].label->plan_index, -1);
  EXPECT_EQ(DemoEpisodeJson(parsed), text);
  // An expert's episode writes no policy; a negative plan_index or an empty policy is refused.
  EXPECT_EQ(DemoEpisodeJson(SyntheticEpisode()).find("\"policy\""), std::string::npos);
  std::string bad = text;
  bad.replace(bad.find("\"plan_index\": 3"), 15, "\"plan_index\": -2");
  EXPECT_THROW(ParseDemoEpisodeJson(bad, "meta.json"), InputError);
  bad = text;
  bad.replace(bad.find("\"gos_small.ckpt\""), 16, "\"\"");
  EXPECT_THROW(ParseDemoEpisodeJson(bad, "meta.json"), InputError);
}

TEST(DemoEpisodeJsonTest, BadMetaIsAOneLineErrorNamingTheFile) {
  const auto expect_error = [](const std::string& text, const std::string& fragment) {
    try {
      ParseDemoEpisodeJson(text, "x/meta.json");
      ADD_FAILURE() << "no error for " << text;
    } catch (const InputError& error) {
      const std::string message = error.what();
      EXPECT_EQ(message.rfind("x/meta.json: ", 0), 0u) << message;
      EXPECT_NE(message.find(fragment), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
  };
  expect_error("{", "not valid JSON");
  nlohmann::json json = nlohmann::json::parse(DemoEpisodeJson(SyntheticEpisode()));
  json.erase("language");
  expect_error(json.dump(), "'language'");
  json = nlohmann::json::parse(DemoEpisodeJson(SyntheticEpisode()));
  json["keyframes"][0]["joint_positions"] = {1, 2};
  expect_error(json.dump(), "needs 9 numbers");
  json = nlohmann::json::parse(DemoEpisodeJson(SyntheticEpisode()));
  json["keyframes"][0]["observation"] = 7;
  expect_error(json.dump(), "out of range");
  json = nlohmann::json::parse(DemoEpisodeJson(SyntheticEpisode()));
  json["variant"] = "hard";
  expect_error(json.dump(), "unknown variant 'hard'");
  json = nlohmann::json::parse(DemoEpisodeJson(SyntheticEpisode()));
  json["observations"][0]["dir"] = "../../etc";
  expect_error(json.dump(), "bad observation folder");
  json = nlohmann::json::parse(DemoEpisodeJson(SyntheticEpisode()));
  json["expert_revision"] = 0;
  expect_error(json.dump(), "'expert_revision' below 1");
  json = nlohmann::json::parse(DemoEpisodeJson(SyntheticEpisode()));
  json["format"] = "gos-demo-1";  // keyframes from arm stops, which dropped waypoints
  expect_error(json.dump(), "is no longer read; record the demos again with gos demos");
}

TEST(DatasetSummaryTest, CountsEveryAttemptOnce) {
  DatasetSummary summary;
  DemoEpisode episode = SyntheticEpisode();
  summary.Set(episode);
  episode.seed = 3;
  episode.success = false;
  summary.Set(episode);
  summary.Set(episode);  // the same episode again
  episode.variant = Variant::kCanonical;
  summary.Set(episode);
  const nlohmann::json json = nlohmann::json::parse(summary.ToJson());
  EXPECT_EQ(json["attempts"], 3);
  EXPECT_EQ(json["successes"], 1);
  const auto& challenging = json["tasks"]["open_oven"]["challenging"];
  EXPECT_EQ(challenging["attempts"], 2);
  EXPECT_EQ(challenging["successes"], 1);
  EXPECT_EQ(challenging["failed_seeds"], nlohmann::json::parse("[3]"));
  EXPECT_EQ(json["tasks"]["open_oven"]["canonical"]["attempts"], 1);
}

// ------------------------------------------------------------------------------------------
// Recording, reading, replaying.

TEST(DatasetTest, RecordReadBackAndReplay) {
  RegisterTestTasksOnce();
  gos::testing::TempDir dir;
  DemoOptions options = SmallOptions();
  options.every = 200;
  DemoRecorder recorder(dir.path(), options);
  const RecordResult result = recorder.Record(kLift, Variant::kCanonical, 4);
  EXPECT_FALSE(result.skipped);
  const DemoEpisode& episode = result.episode;
  EXPECT_TRUE(episode.success) << episode.reason;
  EXPECT_EQ(episode.expert_failure, "");
  EXPECT_EQ(episode.expert_actions, 4);
  EXPECT_EQ(episode.dir, dir.path() / kLift / "canonical" / "episode_4");
  EXPECT_FALSE(fs::exists(dir.path() / kLift / "canonical" / "episode_4.partial"));

  // One keyframe per expert action (none dropped, none added), each labelled with that
  // action and observed where the executor finished it.
  ASSERT_EQ(episode.keyframes.size(), 4u);
  const std::vector<KeyframeAction> plan = [&] {
    TaskScene scene = MakeTaskScene(kLift, Variant::kCanonical, 4, options.scene);
    return PlanExpertWithDetours(scene);
  }();
  ASSERT_EQ(plan.size(), episode.keyframes.size());
  for (size_t k = 0; k < plan.size(); ++k) {
    EXPECT_LT((episode.keyframes[k].tcp_position - plan[k].X_WorldTcp.translation()).norm(), 1e-9);
    EXPECT_EQ(episode.keyframes[k].gripper_open, plan[k].gripper_open) << k;
  }
  const DemoKeyframe& pre_grasp = episode.keyframes.front();
  const DemoKeyframe& last = episode.keyframes.back();
  EXPECT_TRUE(pre_grasp.gripper_open);
  EXPECT_FALSE(pre_grasp.ignore_collisions);
  EXPECT_FALSE(last.gripper_open);
  EXPECT_TRUE(last.ignore_collisions);
  EXPECT_EQ(last.step, episode.steps);
  int closes = 0;
  for (size_t k = 1; k < episode.keyframes.size(); ++k) {
    closes += episode.keyframes[k - 1].gripper_open && !episode.keyframes[k].gripper_open;
    EXPECT_GT(episode.keyframes[k].step, episode.keyframes[k - 1].step);
  }
  EXPECT_EQ(closes, 1);
  // The pre-grasp is 12 cm above the cube, the lift 15 cm; TCP pointing down.
  EXPECT_GT(pre_grasp.tcp_position.z() - kTableTopHeightM, 0.12);
  EXPECT_GT(last.tcp_position.z() - kTableTopHeightM, 0.15);
  EXPECT_NEAR(std::abs(pre_grasp.tcp_quaternion.toRotationMatrix()(2, 2)), 1.0, 0.02);
  // Targets are the expert's; the arm stopped close to them.
  EXPECT_LT((pre_grasp.reached_tcp_position - pre_grasp.tcp_position).norm(), 0.01);
  EXPECT_LT(pre_grasp.reached_tcp_quaternion.angularDistance(pre_grasp.tcp_quaternion), 0.05);
  EXPECT_GE(pre_grasp.tcp_quaternion.w(), 0.0);
  EXPECT_NEAR(last.joint_positions[7], last.joint_positions[8], 1e-3);  // coupled fingers
  EXPECT_LT(last.joint_positions[7], 0.03);                             // closed on the cube

  // Observations: the start, each keyframe, every 200 steps; keyframes point at theirs.
  ASSERT_GE(episode.observations.size(), 1 + episode.keyframes.size());
  EXPECT_EQ(episode.observations[0].step, 0);
  EXPECT_EQ(episode.observations[0].keyframe, -1);
  int every_count = 0;
  for (size_t o = 0; o < episode.observations.size(); ++o) {
    const DemoObservationRef& ref = episode.observations[o];
    if (ref.keyframe >= 0) {
      EXPECT_EQ(episode.keyframes[ref.keyframe].observation, static_cast<int>(o));
      EXPECT_EQ(episode.keyframes[ref.keyframe].step, ref.step);
    } else if (o > 0) {
      EXPECT_EQ(ref.step % 200, 0);
      ++every_count;
    }
    EXPECT_TRUE(fs::is_directory(episode.dir / ref.dir)) << ref.dir;
  }
  EXPECT_GE(every_count, episode.steps / 200 - static_cast<int>(episode.keyframes.size()));

  // Read back: the same content, and the images in `gos render` format.
  DatasetReader reader(dir.path());
  const EpisodeListing listing = reader.ListEpisodes(/*check_images=*/true);
  ASSERT_TRUE(listing.errors.empty()) << listing.errors[0];
  ASSERT_EQ(listing.episodes.size(), 1u);
  EXPECT_TRUE(listing.episodes[0].SameContent(episode));
  const DemoObservation observation =
      DatasetReader::LoadObservation(listing.episodes[0], last.observation);
  ASSERT_EQ(observation.cameras.size(), 6u);
  ASSERT_EQ(observation.frames.size(), 6u);
  EXPECT_EQ(observation.cameras[0].name, "front");
  EXPECT_EQ(observation.cameras[5].name, "wrist");
  EXPECT_EQ(observation.frames[0].width, kSizePx);
  EXPECT_EQ(observation.frames[0].rgb.size(), static_cast<size_t>(kSizePx * kSizePx * 3));
  bool has_goal = false, has_robot = false;
  uint32_t cube_id = 0;
  for (const SegmentInfo& segment : observation.segments) {
    has_goal |= segment.role == "goal";
    has_robot |= segment.role == "robot";
    if (segment.name == "cube/body") cube_id = segment.id;
  }
  EXPECT_TRUE(has_goal && has_robot);
  ASSERT_NE(cube_id, 0u);
  int cube_pixels = 0;
  float max_depth = 0;
  for (const RgbdFrame& frame : observation.frames) {
    for (uint32_t id : frame.part_id) cube_pixels += id == cube_id;
    for (float d : frame.depth_m) max_depth = std::max(max_depth, d);
  }
  EXPECT_GT(cube_pixels, 0);
  EXPECT_GT(max_depth, 0.5f);  // metres, not millimetres
  EXPECT_LT(max_depth, 10.0f);

  // A second Record of the same seed skips it.
  const RecordResult again = recorder.Record(kLift, Variant::kCanonical, 4);
  EXPECT_TRUE(again.skipped);
  EXPECT_TRUE(again.episode.SameContent(episode));
  // Another size into the same folder is refused.
  DemoOptions other = options;
  other.camera_size_px = 48;
  try {
    DemoRecorder(dir.path(), other).Record(kLift, Variant::kCanonical, 4);
    ADD_FAILURE() << "no error for a different size";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("--size 32"), std::string::npos) << error.what();
  }

  // Replaying the recorded keyframes lifts the cube again.
  const ReplayResult replay = ReplayEpisode(listing.episodes[0]);
  EXPECT_TRUE(replay.check.success) << replay.check.reason << " " << replay.failure;
  EXPECT_EQ(replay.actions_executed, static_cast<int>(episode.keyframes.size()));
  EXPECT_GT(replay.steps, 0);
}

TEST(DatasetTest, PerturbedEpisodesLabelEveryObservationWithTheExpertsCorrection) {
  RegisterTestTasksOnce();
  gos::testing::TempDir dir;
  DemoOptions options = SmallOptions();
  options.perturbation.probability = 1.0;  // every action off its target
  options.perturbation.position_m = 0.03;
  options.perturbation.rotation_rad = 0.0;
  options.perturbation.max_actions = 12;
  DemoRecorder recorder(dir.path(), options);
  const DemoEpisode episode = recorder.Record(kLift, Variant::kCanonical, 5).episode;
  ASSERT_FALSE(episode.keyframes.empty());
  EXPECT_EQ(episode.perturbation, options.perturbation);
  // The start is labelled with the expert's first action, and every executed action was off
  // the label asked for before it.
  TaskScene scene = MakeTaskScene(kLift, Variant::kCanonical, 5, options.scene);
  const std::vector<KeyframeAction> plan = PlanExpertWithDetours(scene);
  ASSERT_TRUE(episode.observations[0].label.has_value());
  EXPECT_LT((episode.observations[0].label->tcp_position - plan[0].X_WorldTcp.translation()).norm(),
            1e-9);
  int labelled = 0;
  for (const DemoObservationRef& ref : episode.observations) labelled += ref.label.has_value();
  // All but (at most) the last, after which the task was done.
  EXPECT_GE(labelled, static_cast<int>(episode.observations.size()) - 1);
  const DemoLabel& first = *episode.observations[0].label;
  EXPECT_GT((episode.keyframes[0].tcp_position - first.tcp_position).norm(), 1e-4);
  // The labels read back, and replaying the executed keyframes ends as the recording did.
  const DemoEpisode read =
      DatasetReader::LoadEpisode(EpisodeDir(dir.path(), kLift, Variant::kCanonical, 5));
  EXPECT_TRUE(read.SameContent(episode));
  EXPECT_EQ(ReplayEpisode(read).check.success, episode.success);
  // Other --perturb settings into the same folder are refused.
  DemoOptions other = options;
  other.perturbation.probability = 0.5;
  EXPECT_THROW(DemoRecorder(dir.path(), other).Record(kLift, Variant::kCanonical, 5), InputError);
}

// A stand-in policy for `gos demos --policy`: the expert's reference, but its first action is
// moved 4 cm along +y (a near miss the reference must correct), and from action `repeat_from`
// on it repeats its previous action.
ExecutedActionChooser NearMissPolicy(int repeat_from = 1000) {
  auto previous = std::make_shared<std::optional<KeyframeAction>>();
  return [previous, repeat_from](const TaskScene&, int index,
                                 const KeyframeAction& reference) -> std::optional<KeyframeAction> {
    if (index >= repeat_from && *previous) return **previous;
    KeyframeAction action = reference;
    if (index == 0) action.X_WorldTcp.translation().y() += 0.04;
    *previous = action;
    return action;
  };
}

TEST(DatasetTest, PolicyDrivenEpisodesExecuteThePolicyAndLabelWithTheReference) {
  RegisterTestTasksOnce();
  gos::testing::TempDir dir;
  DemoOptions options = SmallOptions();
  options.policy = "near_miss.ckpt";
  options.choose_for_episode = [](const TaskScene&) { return NearMissPolicy(); };
  options.policy_run.max_actions = 12;
  options.policy_run.stop_when_repeated = true;
  options.policy_run.stop_when_knocked = true;
  DemoRecorder recorder(dir.path(), options);
  const DemoEpisode episode = recorder.Record(kLift, Variant::kCanonical, 5).episode;
  EXPECT_TRUE(episode.success) << episode.reason;
  EXPECT_EQ(episode.policy, "near_miss.ckpt");
  EXPECT_EQ(episode.perturbation.probability, 0);
  // The executed first action is the policy's (4 cm off); the start's label is the expert's
  // first action, plan index 0, and the label after the near miss asks for it again (it was not
  // reached within the 2 cm tolerance).
  TaskScene scene = MakeTaskScene(kLift, Variant::kCanonical, 5, options.scene);
  const std::vector<KeyframeAction> plan = PlanExpertWithDetours(scene);
  ASSERT_GE(episode.keyframes.size(), plan.size() + 1);
  EXPECT_NEAR((episode.keyframes[0].tcp_position - plan[0].X_WorldTcp.translation()).norm(), 0.04,
              1e-9);
  ASSERT_TRUE(episode.observations[0].label.has_value());
  EXPECT_LT((episode.observations[0].label->tcp_position - plan[0].X_WorldTcp.translation()).norm(),
            1e-9);
  EXPECT_EQ(episode.observations[0].label->plan_index, 0);
  const DemoObservationRef& after_miss = episode.observations[episode.keyframes[0].observation];
  ASSERT_TRUE(after_miss.label.has_value());
  EXPECT_EQ(after_miss.label->plan_index, 0);
  // Every later label is the plan's action, in order, and the last observation (done) has none.
  for (size_t k = 1; k < episode.keyframes.size(); ++k) {
    const DemoObservationRef& ref = episode.observations[episode.keyframes[k].observation];
    if (k + 1 == episode.keyframes.size()) {
      EXPECT_FALSE(ref.label.has_value());
    } else {
      ASSERT_TRUE(ref.label.has_value()) << k;
      EXPECT_EQ(ref.label->plan_index, static_cast<int>(k)) << k;
    }
  }
  // Replaying the executed (policy) keyframes ends as the recording did.
  const DemoEpisode read =
      DatasetReader::LoadEpisode(EpisodeDir(dir.path(), kLift, Variant::kCanonical, 5));
  EXPECT_TRUE(read.SameContent(episode));
  EXPECT_TRUE(ReplayEpisode(read).check.success);
  // Recording the same folder with another policy, or with the expert, is refused.
  DemoOptions other = options;
  other.policy = "other.ckpt";
  EXPECT_THROW(DemoRecorder(dir.path(), other).Record(kLift, Variant::kCanonical, 5), InputError);
  EXPECT_THROW(DemoRecorder(dir.path(), SmallOptions()).Record(kLift, Variant::kCanonical, 5),
               InputError);
}

TEST(DatasetTest, APolicyRepeatingItselfEndsItsEpisode) {
  RegisterTestTasksOnce();
  gos::testing::TempDir dir;
  DemoOptions options = SmallOptions();
  options.policy = "stuck.ckpt";
  options.choose_for_episode = [](const TaskScene&) { return NearMissPolicy(/*repeat_from=*/1); };
  options.policy_run.max_actions = 12;
  options.policy_run.stop_when_repeated = true;
  const DemoEpisode episode =
      DemoRecorder(dir.path(), options).Record(kLift, Variant::kCanonical, 5).episode;
  // One executed action, then its repeat was refused: the start and the state after it, both
  // labelled with the expert's first action, and a failed episode.
  EXPECT_FALSE(episode.success);
  ASSERT_EQ(episode.keyframes.size(), 1u);
  ASSERT_EQ(episode.observations.size(), 2u);
  for (const DemoObservationRef& ref : episode.observations) {
    ASSERT_TRUE(ref.label.has_value());
    EXPECT_EQ(ref.label->plan_index, 0);
  }
}

TEST(DatasetTest, AFailedExpertIsRecordedAndCounted) {
  RegisterTestTasksOnce();
  gos::testing::TempDir dir;
  DemoRecorder recorder(dir.path(), SmallOptions());
  const RecordResult result = recorder.Record(kUnreachable, Variant::kCanonical, 0);
  EXPECT_FALSE(result.episode.success);
  EXPECT_EQ(result.episode.expert_failure, "action 0: unreachable pose");
  EXPECT_NE(result.episode.reason.find("needs > 5 cm"), std::string::npos);
  // Nothing moved: the only keyframe-free episode has just the start observation.
  EXPECT_EQ(result.episode.steps, 0);
  EXPECT_TRUE(result.episode.keyframes.empty());
  ASSERT_EQ(result.episode.observations.size(), 1u);
  const EpisodeListing listing = DatasetReader(dir.path()).ListEpisodes();
  ASSERT_EQ(listing.episodes.size(), 1u);
  EXPECT_FALSE(listing.episodes[0].success);
}

TEST(DatasetTest, AnEpisodeOfAnotherExpertRevisionIsRefusedNotMixed) {
  RegisterTestTasksOnce();
  gos::testing::TempDir dir;
  DemoRecorder recorder(dir.path(), SmallOptions());
  EXPECT_EQ(recorder.Record(kLift, Variant::kCanonical, 0).episode.expert_revision, 1);
  const fs::path meta = EpisodeDir(dir.path(), kLift, Variant::kCanonical, 0) / "meta.json";
  const auto rewrite_revision = [&](std::optional<int> revision) {
    nlohmann::json json = nlohmann::json::parse(ReadFile(meta));
    if (revision) {
      json["expert_revision"] = *revision;
    } else {
      json.erase("expert_revision");
    }
    std::ofstream(meta) << json.dump();
  };
  // Demos from before revisions were stored count as revision 1: still skipped.
  rewrite_revision(std::nullopt);
  EXPECT_TRUE(recorder.Record(kLift, Variant::kCanonical, 0).skipped);
  rewrite_revision(2);
  try {
    recorder.Record(kLift, Variant::kCanonical, 0);
    ADD_FAILURE() << "no error for an episode of another expert revision";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()),
              meta.parent_path().string() + ": recorded by " + kLift +
                  "'s expert revision 2, not the current 1 (use another --out)");
  }
  EXPECT_TRUE(fs::exists(meta));  // refused, not deleted
}

TEST(DatasetTest, ExpertRevisionMismatchesNameEachTaskWhoseDemosAreOfAnotherExpert) {
  RegisterTestTasksOnce();
  const auto episode = [](const std::string& task, int revision) {
    DemoEpisode result;
    result.task = task;
    result.expert_revision = revision;
    return result;
  };
  // All of the current revision (1 for the test tasks): nothing to say.
  EXPECT_TRUE(ExpertRevisionMismatches({episode(kLift, 1), episode(kLift, 1)}).empty());
  // Mixed, and all of another revision; a task this build does not know is left out.
  EXPECT_EQ(
      ExpertRevisionMismatches({episode(kLift, 2), episode(kLift, 1), episode(kLift, 1),
                                episode(kUnreachable, 3), episode("no_such_task", 7)}),
      (std::vector<std::string>{
          std::string(kLift) + ": 2 episodes by expert revision 1, 1 episode by revision 2 "
                               "(the current is 1)",
          std::string(kUnreachable) + ": 1 episode by expert revision 3 (the current is 1)"}));
}

TEST(DatasetTest, SameSeedSameBytesAndAKilledRunResumesToTheSameDataset) {
  RegisterTestTasksOnce();
  gos::testing::TempDir a;
  gos::testing::TempDir b;

  // Kill a writer in the middle of episode 1's observations, then again between its
  // meta.json and the rename. The writer is this binary run afresh (see KillChildEnvironment):
  // a plain fork would inherit this process's EGL state, which hangs Mesa.
  for (const char* kill_at : {"observation", "meta"}) {
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      const int null_fd = ::open("/dev/null", O_WRONLY);
      ::dup2(null_fd, STDOUT_FILENO);  // the child's gtest banner
      ::setenv("GOS_TEST_KILL_DIR", b.path().c_str(), 1);
      ::setenv("GOS_TEST_KILL_AT", kill_at, 1);
      const char* argv[] = {"/proc/self/exe",
                            "--gtest_filter=DatasetSummaryTest.CountsEveryAttemptOnce", nullptr};
      ::execv("/proc/self/exe", const_cast<char* const*>(argv));
      ::_exit(4);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << kill_at << " " << status;
    const fs::path variant_dir = b.path() / kLift / "canonical";
    EXPECT_TRUE(fs::exists(variant_dir / "episode_0" / "meta.json"));
    EXPECT_FALSE(fs::exists(variant_dir / "episode_1"));
    EXPECT_TRUE(fs::is_directory(variant_dir / "episode_1.partial"));
    // The reader sees the finished episode only.
    const EpisodeListing listing = DatasetReader(b.path()).ListEpisodes();
    EXPECT_EQ(listing.episodes.size(), 1u);
    EXPECT_TRUE(listing.errors.empty());
  }
  // Junk from some other crash in a partial folder of episode 2 too.
  b.Write(std::string(kLift) + "/canonical/episode_2.partial/obs_0000/front_rgb.png", "junk");

  // Rerun: episode 0 is skipped, 1 and 2 are (re)done.
  {
    DemoRecorder recorder(b.path(), SmallOptions());
    EXPECT_TRUE(recorder.Record(kLift, Variant::kCanonical, 0).skipped);
    EXPECT_FALSE(recorder.Record(kLift, Variant::kCanonical, 1).skipped);
    EXPECT_FALSE(recorder.Record(kLift, Variant::kCanonical, 2).skipped);
  }
  // Uninterrupted, in another order and another process state.
  {
    DemoRecorder recorder(a.path(), SmallOptions());
    for (uint64_t seed : {2, 1, 0}) recorder.Record(kLift, Variant::kCanonical, seed);
  }
  ExpectSameTree(a.path(), b.path());
  // Seeds differ from each other.
  EXPECT_NE(ReadFile(a.path() / kLift / "canonical/episode_0/meta.json"),
            ReadFile(a.path() / kLift / "canonical/episode_1/meta.json"));
}

TEST(DatasetTest, ACorruptOrMissingFileNamesItsEpisodeWhileTheOthersLoad) {
  RegisterTestTasksOnce();
  gos::testing::TempDir dir;
  DemoRecorder recorder(dir.path(), SmallOptions());
  for (uint64_t seed = 0; seed < 4; ++seed) recorder.Record(kLift, Variant::kCanonical, seed);
  const fs::path variant_dir = dir.path() / kLift / "canonical";
  // 1: a truncated image; 2: a missing cameras.json; 3: meta.json that is not JSON.
  const fs::path png = variant_dir / "episode_1" / "obs_0001" / "front_rgb.png";
  const std::string bytes = ReadFile(png);
  std::ofstream(png, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() / 2);
  fs::remove(variant_dir / "episode_2" / "obs_0000" / "cameras.json");
  std::ofstream(variant_dir / "episode_3" / "meta.json", std::ios::trunc) << "{\"format\": ";
  // And a folder that never got its meta.json.
  fs::create_directories(variant_dir / "episode_9");

  DatasetReader reader(dir.path());
  const auto expect_errors = [&](const EpisodeListing& listing,
                                 const std::vector<std::string>& expected) {
    ASSERT_EQ(listing.errors.size(), expected.size());
    for (size_t i = 0; i < expected.size(); ++i) {
      EXPECT_EQ(listing.errors[i].rfind(expected[i], 0), 0u) << listing.errors[i];
      EXPECT_EQ(listing.errors[i].find('\n'), std::string::npos);
    }
  };
  // Shallow listing: files are there, images are not decoded.
  EpisodeListing listing = reader.ListEpisodes();
  ASSERT_EQ(listing.episodes.size(), 2u);
  EXPECT_EQ(listing.episodes[0].seed, 0u);
  EXPECT_EQ(listing.episodes[1].seed, 1u);
  expect_errors(listing, {(variant_dir / "episode_2").string() + ": obs_0000/cameras.json: missing",
                          (variant_dir / "episode_3").string() + ": meta.json: not valid JSON",
                          (variant_dir / "episode_9").string() + ": meta.json: missing"});
  // Loading the broken image names the episode and the file.
  try {
    DatasetReader::LoadObservation(listing.episodes[1], 1);
    ADD_FAILURE() << "no error for a truncated PNG";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_EQ(message.rfind((variant_dir / "episode_1").string() + ": obs_0001/front_rgb.png: ", 0),
              0u)
        << message;
  }
  EXPECT_EQ(DatasetReader::LoadObservation(listing.episodes[1], 0).frames.size(), 6u);
  // Deep listing finds the image too; episode 0 still loads.
  listing = reader.ListEpisodes(/*check_images=*/true);
  ASSERT_EQ(listing.episodes.size(), 1u);
  EXPECT_EQ(listing.episodes[0].seed, 0u);
  EXPECT_EQ(listing.errors.size(), 4u);
  EXPECT_EQ(listing.errors[0].rfind((variant_dir / "episode_1").string() + ": ", 0), 0u);

  // A rerun redoes the broken ones it can detect without decoding (2, 3) and keeps the rest.
  EXPECT_TRUE(recorder.Record(kLift, Variant::kCanonical, 0).skipped);
  EXPECT_FALSE(recorder.Record(kLift, Variant::kCanonical, 2).skipped);
  EXPECT_FALSE(recorder.Record(kLift, Variant::kCanonical, 3).skipped);
  EXPECT_EQ(reader.ListEpisodes().episodes.size(), 4u);

  EXPECT_THROW(DatasetReader(dir.path() / "nope"), InputError);
}

TEST(DatasetTest, SummaryFileIsWrittenAtomically) {
  gos::testing::TempDir dir;
  DatasetSummary summary;
  DemoEpisode episode = SyntheticEpisode();
  summary.Set(episode);
  WriteDatasetSummary(dir.path(), summary);
  EXPECT_EQ(ReadFile(dir.path() / "summary.json"), summary.ToJson());
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().filename(), "summary.json");
  }
}

}  // namespace
}  // namespace gos
