// Training samples from demonstration datasets: rotation bins against the network's decoding,
// pairing, proprio, segments, broken episodes, augmentation and the LRU cache. The dataset is
// recorded once per process by the real recorder: open_oven (the fastest task), canonical,
// seeds 0 and 1, 64 px, --every 240 (so it has start, keyframe and intermediate observations).
#include "policy/training_data.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <set>

#include "base/error.h"
#include "engine/kinematics.h"
#include "engine/panda.h"
#include "engine/robot_model.h"
#include "policy/rotation_decode.h"
#include "scenes/camera_rig.h"
#include "scenes/scene.h"
#include "tests/support/temp_dir.h"

namespace gos {
namespace {

namespace fs = std::filesystem;

constexpr const char* kTask = "open_oven";
constexpr int kSizePx = 64;
constexpr int kEvery = 240;

// The shared dataset: recorded on first use, removed at exit.
const fs::path& DatasetRoot() {
  static testing::TempDir* dir = [] {
    auto* temp = new testing::TempDir();
    DemoOptions options;
    options.camera_size_px = kSizePx;
    options.every = kEvery;
    DemoRecorder recorder(temp->path(), options);
    for (uint64_t seed : {0, 1}) {
      const RecordResult result = recorder.Record(kTask, Variant::kCanonical, seed);
      EXPECT_TRUE(result.episode.success) << result.episode.reason;
    }
    return temp;
  }();
  static const struct Cleanup {
    ~Cleanup() { delete dir; }
  } cleanup;
  return dir->path();
}

const std::vector<DemoEpisode>& Episodes() {
  static const std::vector<DemoEpisode> episodes = [] {
    EpisodeListing listing = DatasetReader(DatasetRoot()).ListEpisodes();
    EXPECT_TRUE(listing.errors.empty());
    return listing.episodes;
  }();
  return episodes;
}

// A copy of the dataset that a test may break.
void CopyDataset(const fs::path& to) {
  fs::copy(DatasetRoot(), to, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
}

double AngleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b) * 180.0 / M_PI;
}

// R = Rz(c) Ry(b) Rx(a) written out, independent of Eigen's AngleAxis.
Eigen::Matrix3d ExtrinsicXyz(double a_deg, double b_deg, double c_deg) {
  const double a = a_deg * M_PI / 180, b = b_deg * M_PI / 180, c = c_deg * M_PI / 180;
  Eigen::Matrix3d Rx, Ry, Rz;
  Rx << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
  Ry << std::cos(b), 0, std::sin(b), 0, 1, 0, -std::sin(b), 0, std::cos(b);
  Rz << std::cos(c), -std::sin(c), 0, std::sin(c), std::cos(c), 0, 0, 0, 1;
  return Rz * Ry * Rx;
}

// Pixel (u, v) and z-depth of p_W in `camera`.
Eigen::Vector3d Project(const Camera& camera, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d p_C = camera.X_WorldCamera.inverse() * p_W;
  return Eigen::Vector3d(camera.fx * p_C.x() / p_C.z() + camera.cx,
                         camera.fy * p_C.y() / p_C.z() + camera.cy, p_C.z());
}

// ---- Rotation bins ------------------------------------------------------------------------------

TEST(TrainingDataTest, RotationBinsRoundTripAndMatchTheExtrinsicXyzFormula) {
  constexpr int kBins = 72;
  int checked = 0;
  for (int a = 0; a < kBins; a += 1) {
    for (int b = 19; b < 54; b += 2) {  // away from gimbal lock (b = +-90 deg: bins 18, 54)
      for (int c = 0; c < kBins; c += 5) {
        const std::array<int, 3> bins{a, b, c};
        const Eigen::Quaterniond q = QuaternionFromRotationBins(bins, kBins);
        EXPECT_GE(q.w(), 0);
        const Eigen::Matrix3d expected = ExtrinsicXyz(a * 5.0 - 180, b * 5.0 - 180, c * 5.0 - 180);
        ASSERT_TRUE(q.toRotationMatrix().isApprox(expected, 1e-9)) << a << " " << b << " " << c;
        ASSERT_EQ(RotationBinsFromQuaternion(q, kBins), bins);
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 10000);
  // Any rotation: each decoded angle is within half a bin, so the rotation within three half
  // bins (errors of the three angles add at worst, near gimbal lock).
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Quaterniond q =
        Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng)).normalized();
    const Eigen::Quaterniond decoded = QuaternionFromRotationBins(RotationBinsFromQuaternion(q));
    ASSERT_LE(AngleBetween(q, decoded), 3 * 2.5 + 1e-6);
  }
  // The TCP pointing straight down (x about 180 deg): a = +-180 is bin 0, b = c = 0 bin 36.
  const Eigen::Quaterniond down(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  EXPECT_EQ(RotationBinsFromQuaternion(down), (std::array<int, 3>{0, 36, 36}));
  // Gimbal lock still decodes to the same rotation (c is set to 0).
  const Eigen::Quaterniond locked(ExtrinsicXyz(30, 90, 0));
  EXPECT_LE(AngleBetween(locked, QuaternionFromRotationBins(RotationBinsFromQuaternion(locked))),
            5.0);
}

TEST(TrainingDataTest, RotationBinsRoundTripThroughThePolicysDecoding) {
  // Policy::Infer decodes its argmax bins into euler_xyz_deg and quaternion_xyzw; our encoder
  // must give those bins back and our decoder the same rotation.
  ModelConfig config = SmallConfig();  // made tiny: only the decoding matters here
  config.image_size_px = 32;
  config.grid_patch_px = 16;
  config.dim = 16;
  config.heads = 2;
  config.heatmap_size_px = 16;
  config.decoder_stages = 1;
  config.decoder_channels = 8;
  config.head_hidden = 16;
  config.workspace_grid = 4;
  config.text_dim = 16;
  const Policy policy(ModelVariant::kDefault, config, /*seed=*/5);
  std::vector<PolicySample> samples;
  for (uint64_t seed = 0; seed < 3; ++seed) {
    samples.push_back(MakeSyntheticSample(config, 0, 32, seed));
  }
  const PolicyOutput output = policy.Infer(samples);
  ASSERT_EQ(output.samples.size(), samples.size());
  for (const PolicySampleOutput& sample : output.samples) {
    const PolicyAction& action = sample.action;
    const Eigen::Quaterniond q(action.quaternion_xyzw[3], action.quaternion_xyzw[0],
                               action.quaternion_xyzw[1], action.quaternion_xyzw[2]);
    EXPECT_LE(
        AngleBetween(q, QuaternionFromRotationBins(action.rotation_bins, config.rotation_bins)),
        1e-6);
    const int b = action.rotation_bins[1];
    if (b == config.rotation_bins / 4 || b == 3 * config.rotation_bins / 4) continue;  // lock
    // b outside [-90, 90] has the equivalent (a + 180, 180 - b, c + 180); compare rotations.
    const std::array<int, 3> bins = RotationBinsFromQuaternion(q, config.rotation_bins);
    EXPECT_LE(AngleBetween(QuaternionFromRotationBins(bins, config.rotation_bins), q), 1e-6);
    const bool b_in_range = b > config.rotation_bins / 4 && b < 3 * config.rotation_bins / 4;
    if (b_in_range) {
      EXPECT_EQ(bins, action.rotation_bins);
    }
  }
}

// ---- Pairing ------------------------------------------------------------------------------------

TEST(TrainingDataTest, PairsEachObservationWithTheNextKeyframe) {
  DemoEpisode episode;
  // Start, an --every frame, keyframe 0, keyframe 1, an --every frame, keyframe 2 (the last).
  episode.observations = {{"obs_0000", 0, -1, std::nullopt},   {"obs_0001", 100, -1, std::nullopt},
                          {"obs_0002", 150, 0, std::nullopt},  {"obs_0003", 200, 1, std::nullopt},
                          {"obs_0004", 300, -1, std::nullopt}, {"obs_0005", 380, 2, std::nullopt}};
  episode.keyframes.resize(3);
  episode.keyframes[0].step = 150;
  episode.keyframes[0].observation = 2;
  episode.keyframes[1].step = 200;
  episode.keyframes[1].observation = 3;
  episode.keyframes[2].step = 380;
  episode.keyframes[2].observation = 5;
  const std::vector<ObservationPair> expected = {
      {0, 0, false}, {1, 0, false}, {2, 1, false}, {3, 2, false}, {4, 2, false}};
  EXPECT_EQ(PairObservationsWithKeyframes(episode), expected);

  // Proprio: exact at keyframes, the ready pose at the start, linear in between.
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i < 9; ++i) episode.keyframes[k].joint_positions[i] = k + 1 + 0.1 * i;
  }
  ProprioSource source = ProprioSource::kKeyframe;
  std::vector<double> q = ObservationProprio(episode, 0, nullptr, &source);
  EXPECT_EQ(source, ProprioSource::kStart);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(q[i], kPandaReadyPose[i]);
  EXPECT_EQ(q[7], kPandaFingerTravelM);
  EXPECT_EQ(q[8], kPandaFingerTravelM);
  q = ObservationProprio(episode, 3, nullptr, &source);
  EXPECT_EQ(source, ProprioSource::kKeyframe);
  EXPECT_EQ(q[4], 2.4);
  q = ObservationProprio(episode, 4, nullptr, &source);  // step 300: 100/180 of 200 -> 380
  EXPECT_EQ(source, ProprioSource::kInterpolated);
  EXPECT_NEAR(q[0], 2 + 100.0 / 180.0, 1e-12);
  q = ObservationProprio(episode, 1, nullptr, &source);  // step 100: 2/3 of start -> 150
  EXPECT_EQ(source, ProprioSource::kInterpolated);
  EXPECT_NEAR(q[0], kPandaReadyPose[0] + (1.0 - kPandaReadyPose[0]) * 100.0 / 150.0, 1e-12);

  // No keyframes (the expert failed at once): no samples.
  episode.keyframes.clear();
  EXPECT_TRUE(PairObservationsWithKeyframes(episode).empty());
}

TEST(TrainingDataTest, RecordedLabelsAreTheTargetsOfTheirObservations) {
  DemoEpisode episode;
  episode.observations = {{"obs_0000", 0, -1, std::nullopt},
                          {"obs_0001", 150, 0, std::nullopt},
                          {"obs_0002", 200, 1, std::nullopt}};
  episode.keyframes.resize(2);
  episode.keyframes[0].step = 150;
  episode.keyframes[0].observation = 1;
  episode.keyframes[0].tcp_position = Eigen::Vector3d(0.5, 0, 1);
  episode.keyframes[1].step = 200;
  episode.keyframes[1].observation = 2;
  DemoLabel correction;
  correction.tcp_position = Eigen::Vector3d(0.2, 0.1, 0.9);
  correction.tcp_quaternion = Eigen::Quaterniond(0, 1, 0, 0);
  correction.gripper_open = false;
  episode.observations[0].label = correction;
  episode.observations[1].label = correction;
  // The last observation has no label (the task was done): it is no sample; keyframe 1's
  // observation labelled with its correction pairs with no later keyframe (-1).
  const std::vector<ObservationPair> expected = {{0, 0, true}, {1, 1, true}};
  EXPECT_EQ(PairObservationsWithKeyframes(episode), expected);
  const PolicyTarget target = TargetFromLabel(correction, -1);
  EXPECT_EQ(target.target_W, correction.tcp_position);
  EXPECT_FALSE(target.gripper_open);
  EXPECT_EQ(target.rotation_bins,
            RotationBinsFromQuaternion(CanonicalGripperRotation(correction.tcp_quaternion)));
}

// Keyframes 0..3 10 cm apart along x, the TCP pointing down, the gripper open; keyframe 2
// closes the gripper and keyframe 3 (the last) moves with contact (ignore_collisions).
DemoEpisode EpisodeWithEveryFrames() {
  DemoEpisode episode;
  const Eigen::Quaterniond down(0, 1, 0, 0);  // TCP z pointing down
  episode.keyframes.resize(4);
  for (int k = 0; k < 4; ++k) {
    episode.keyframes[k].step = 100 * (k + 1);
    episode.keyframes[k].tcp_position = Eigen::Vector3d(0.1 * k, 0, 1);
    episode.keyframes[k].tcp_quaternion = down;
  }
  episode.keyframes[2].gripper_open = false;
  episode.keyframes[3].gripper_open = false;  // holds on
  episode.keyframes[3].ignore_collisions = true;
  // The start, then per keyframe k an --every frame 10 steps before it and k's own observation.
  episode.observations.push_back({"obs_0000", 0, -1, std::nullopt});
  for (int k = 0; k < 4; ++k) {
    episode.observations.push_back({"every", 100 * (k + 1) - 10, -1, std::nullopt});
    episode.observations.push_back({"keyframe", 100 * (k + 1), k, std::nullopt});
    episode.keyframes[k].observation = static_cast<int>(episode.observations.size()) - 1;
  }
  return episode;
}

TEST(TrainingDataTest, EveryFramesThatAlreadyAchievedTheirKeyframePairWithTheNextOne) {
  const Eigen::Quaterniond down(0, 1, 0, 0);
  const auto at = [&](const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = p;
    X.linear() = q.toRotationMatrix();
    return std::optional<Eigen::Isometry3d>(X);
  };
  const DemoEpisode episode = EpisodeWithEveryFrames();
  // Observations: 0 start, 1/2 before/at keyframe 0, 3/4 keyframe 1, 5/6 keyframe 2, 7/8
  // keyframe 3.
  std::vector<std::optional<Eigen::Isometry3d>> poses(episode.observations.size());
  // 1 cm from keyframe 0, turned half a turn about the TCP's z (the same grasp): achieved.
  poses[1] = at(Eigen::Vector3d(0.01, 0, 1), down * Eigen::Quaterniond(0, 0, 0, 1));
  // 5 cm short of keyframe 1: not yet.
  poses[3] = at(Eigen::Vector3d(0.05, 0, 1), down);
  // At keyframe 2's pose, but keyframe 2 still has to close the gripper.
  poses[5] = at(Eigen::Vector3d(0.2, 0, 1), down);
  // At keyframe 3's pose, a contact move: ends where the contact stops it, never "achieved".
  poses[7] = at(Eigen::Vector3d(0.3, 0, 1), down);
  const std::vector<ObservationPair> before = PairObservationsWithKeyframes(episode);
  const std::vector<ObservationPair> expected_before = {{0, 0, false}, {1, 0, false}, {2, 1, false},
                                                        {3, 1, false}, {4, 2, false}, {5, 2, false},
                                                        {6, 3, false}, {7, 3, false}};
  EXPECT_EQ(before, expected_before);
  std::vector<ObservationPair> expected = expected_before;
  expected[1].keyframe = 1;
  int advanced = 0;
  EXPECT_EQ(PairObservationsWithKeyframes(episode, &poses, &advanced), expected);
  EXPECT_EQ(advanced, 1);

  // 2.5 cm off (beyond kAchievedPositionM) or 0.3 rad off: not achieved.
  poses[1] = at(Eigen::Vector3d(0.025, 0, 1), down);
  EXPECT_EQ(PairObservationsWithKeyframes(episode, &poses), expected_before);
  poses[1] = at(Eigen::Vector3d(0, 0, 1),
                down * Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX())));
  EXPECT_EQ(PairObservationsWithKeyframes(episode, &poses), expected_before);

  // A hand that achieved keyframes 0 and 1 both moves on to 2 (a via pose it passed).
  DemoEpisode via = episode;
  via.keyframes[1].tcp_position = via.keyframes[0].tcp_position;
  poses[1] = at(Eigen::Vector3d(0, 0, 1), down);
  expected[1].keyframe = 2;
  EXPECT_EQ(PairObservationsWithKeyframes(via, &poses), expected);

  // An --every frame at the last keyframe's pose after it was achieved has nothing left to
  // learn: left out, as the last keyframe's own observation is.
  DemoEpisode last = episode;
  last.keyframes[3].ignore_collisions = false;
  poses[1].reset();
  std::vector<ObservationPair> expected_last = expected_before;
  expected_last.erase(expected_last.begin() + 7);
  advanced = 0;
  EXPECT_EQ(PairObservationsWithKeyframes(last, &poses, &advanced), expected_last);
  EXPECT_EQ(advanced, 0);  // left out, not moved

  EXPECT_TRUE(KeyframeAchievedAt(episode, 0, *at(Eigen::Vector3d(0.019, 0, 1), down)));
  EXPECT_FALSE(KeyframeAchievedAt(episode, 2, *at(Eigen::Vector3d(0.2, 0, 1), down)));
}

TEST(TrainingDataTest, TcpPosesOfEveryFramesAreTheRecordedHands) {
  TrainingSetOptions options;
  options.sample.variant = ModelVariant::kDefault;
  TrainingSet set(DatasetRoot(), options);
  static const SerialChain chain = MakePandaArmChain(LoadUrdfFile(DefaultPandaUrdfPath()));
  int every_frames = 0;
  for (const DemoEpisode& episode : set.episodes()) {
    const std::vector<std::optional<Eigen::Isometry3d>> poses = ObservationTcpPoses(episode);
    ASSERT_EQ(poses.size(), episode.observations.size());
    for (size_t o = 0; o < poses.size(); ++o) {
      const DemoObservationRef& ref = episode.observations[o];
      const bool every = ref.keyframe < 0 && ref.step > 0;
      ASSERT_EQ(poses[o].has_value(), every) << o;
      if (!every) continue;
      // The arm that ObservationProprio's IK found for the same hand puts its TCP there.
      const std::vector<Camera> cameras = ReadObservationCameras(episode.dir / ref.dir);
      const auto wrist = std::find_if(cameras.begin(), cameras.end(),
                                      [](const Camera& c) { return c.name == "wrist"; });
      ASSERT_NE(wrist, cameras.end());
      ProprioSource source = ProprioSource::kStart;
      const std::vector<double> q =
          ObservationProprio(episode, static_cast<int>(o), &*wrist, &source);
      if (source != ProprioSource::kWristCamera) continue;  // the IK lost track (interpolated)
      ++every_frames;
      Eigen::VectorXd arm(7);
      for (int j = 0; j < 7; ++j) arm[j] = q[j];
      const Eigen::Isometry3d X_WorldTcp = PandaBasePoseInWorld() * chain.CalcToolPose(arm);
      EXPECT_LT((X_WorldTcp.translation() - poses[o]->translation()).norm(), 1e-3);
    }
  }
  EXPECT_GT(every_frames, 0);
  // The set pairs with them: each --every frame with the first keyframe after it that its hand
  // has not achieved (this small dataset's frames all fall outside a settle, so none skips one;
  // the synthetic episode above covers skipping).
  ASSERT_TRUE(set.options().advance_achieved);
  int advanced = 0, checked = 0;
  for (size_t i = 0; i < set.size(); ++i) {
    const TrainingSet::Entry& entry = set.entry(i);
    const DemoEpisode& episode = set.episodes()[entry.episode];
    const DemoObservationRef& ref = episode.observations[entry.pair.observation];
    if (ref.keyframe >= 0 || ref.step == 0) continue;
    int k = 0;
    while (k < static_cast<int>(episode.keyframes.size()) && episode.keyframes[k].step <= ref.step)
      ++k;
    const std::optional<Eigen::Isometry3d> pose =
        ObservationTcpPoses(episode)[entry.pair.observation];
    ASSERT_TRUE(pose.has_value());
    for (int skipped = k; skipped < entry.pair.keyframe; ++skipped) {
      EXPECT_TRUE(KeyframeAchievedAt(episode, skipped, *pose));
    }
    EXPECT_FALSE(KeyframeAchievedAt(episode, entry.pair.keyframe, *pose));
    advanced += entry.pair.keyframe > k;
    ++checked;
  }
  EXPECT_GT(checked, 0);
  EXPECT_EQ(advanced, set.advanced_pairs());
}

TEST(TrainingDataTest, SamplesOfARecordedDatasetAreLabelledWithTheNextKeyframe) {
  int progress_calls = 0;
  TrainingSetOptions options;
  options.advance_achieved = false;  // the rule this test spells out (the one above aside)
  options.progress = [&](const TrainingSetProgress& progress) {
    ++progress_calls;
    EXPECT_EQ(progress.episodes_total, 2);
    EXPECT_EQ(progress.episodes_done, progress_calls);
  };
  TrainingSet set(DatasetRoot(), options);
  EXPECT_EQ(progress_calls, 2);
  EXPECT_TRUE(set.errors().empty());
  ASSERT_EQ(set.episodes().size(), 2u);
  size_t expected_size = 0;
  for (const DemoEpisode& episode : set.episodes()) {
    ASSERT_GE(episode.keyframes.size(), 2u);
    // The last observation is the last keyframe's (the last step); it alone has no label.
    EXPECT_EQ(episode.observations.back().keyframe, static_cast<int>(episode.keyframes.size()) - 1);
    EXPECT_GT(episode.observations.size(), episode.keyframes.size() + 1);  // --every frames
    expected_size += episode.observations.size() - 1;
  }
  ASSERT_EQ(set.size(), expected_size);

  std::set<int> kinds_seen;  // 0 start, 1 keyframe, 2 --every
  for (size_t i = 0; i < set.size(); ++i) {
    const TrainingSet::Entry& entry = set.entry(i);
    const DemoEpisode& episode = set.episodes()[entry.episode];
    const DemoObservationRef& ref = episode.observations[entry.pair.observation];
    const DemoKeyframe& next = episode.keyframes[entry.pair.keyframe];
    EXPECT_GT(next.step, ref.step);
    if (entry.pair.keyframe > 0) {
      EXPECT_LE(episode.keyframes[entry.pair.keyframe - 1].step, ref.step);
    }
    if (ref.keyframe >= 0) {
      EXPECT_EQ(entry.pair.keyframe, ref.keyframe + 1);
    }
    kinds_seen.insert(ref.step == 0 ? 0 : ref.keyframe >= 0 ? 1 : 2);

    const std::shared_ptr<const TrainingSample> sample = set.Get(i);
    EXPECT_EQ(sample->task, kTask);
    EXPECT_EQ(sample->seed, episode.seed);
    EXPECT_EQ(sample->observation, entry.pair.observation);
    const PolicyTarget& target = sample->target;
    EXPECT_EQ(target.keyframe, entry.pair.keyframe);
    EXPECT_EQ(target.target_W, next.tcp_position);
    EXPECT_LE(AngleBetween(target.rotation_W, next.tcp_quaternion), 1e-9);
    EXPECT_EQ(target.rotation_bins, RotationBinsFromQuaternion(next.tcp_quaternion));
    EXPECT_EQ(target.gripper_open, next.gripper_open);
    EXPECT_EQ(target.ignore_collisions, next.ignore_collisions);
    EXPECT_EQ(sample->input.language, episode.language);
    EXPECT_FALSE(sample->input.language.empty());
    ASSERT_EQ(sample->input.proprio.size(), 9u);
    ASSERT_EQ(sample->input.views.size(), kCameraNames.size());
    for (size_t v = 0; v < kCameraNames.size(); ++v) {
      const PolicyView& view = sample->input.views[v];
      EXPECT_EQ(view.camera.name, kCameraNames[v]);
      EXPECT_EQ(view.frame.width, kSizePx);
      EXPECT_EQ(view.frame.rgb.size(), static_cast<size_t>(kSizePx * kSizePx * 3));
      EXPECT_EQ(view.frame.depth_m.size(), static_cast<size_t>(kSizePx * kSizePx));
      EXPECT_TRUE(view.frame.part_id.empty());  // dropped after segmentation
    }
  }
  EXPECT_EQ(kinds_seen, (std::set<int>{0, 1, 2}));
  // The gripper labels include both states (the oven's handle is grasped and released).
  std::set<bool> gripper;
  for (size_t i = 0; i < set.size(); ++i) gripper.insert(set.Get(i)->target.gripper_open);
  EXPECT_EQ(gripper.size(), 2u);
}

// ---- Proprio ------------------------------------------------------------------------------------

// Where the wrist camera would be for proprio q (the rig: X_WorldHand * WristCameraInHand()).
Eigen::Isometry3d WristCameraFromProprio(const std::vector<double>& proprio) {
  static const SerialChain chain = MakePandaArmChain(LoadUrdfFile(DefaultPandaUrdfPath()));
  Eigen::VectorXd q(7);
  for (int j = 0; j < 7; ++j) q[j] = proprio[j];
  return PandaBasePoseInWorld() * chain.CalcToolPose(q) * PandaX_HandTcp().inverse() *
         WristCameraInHand();
}

TEST(TrainingDataTest, ProprioAgreesWithTheRecordedWristCamera) {
  // The wrist camera is rendered from the measured hand pose, so forward kinematics of the
  // proprio must put it where cameras.json says, for every kind of observation.
  TrainingSetOptions options;
  options.sample.variant = ModelVariant::kDefault;  // no segments: faster
  TrainingSet set(DatasetRoot(), options);
  std::map<ProprioSource, double> worst_m;
  for (size_t i = 0; i < set.size(); ++i) {
    const std::shared_ptr<const TrainingSample> sample = set.Get(i);
    const DemoEpisode& episode = set.episodes()[set.entry(i).episode];
    const DemoObservationRef& ref = episode.observations[sample->observation];
    const double error_m = (WristCameraFromProprio(sample->input.proprio).translation() -
                            sample->input.views.back().camera.X_WorldCamera.translation())
                               .norm();
    const ProprioSource expected = ref.keyframe >= 0 ? ProprioSource::kKeyframe
                                   : ref.step == 0   ? ProprioSource::kStart
                                                     : ProprioSource::kWristCamera;
    EXPECT_EQ(sample->proprio_source, expected) << ProprioSourceName(sample->proprio_source);
    worst_m[sample->proprio_source] = std::max(worst_m[sample->proprio_source], error_m);
    if (ref.keyframe >= 0) {
      for (int j = 0; j < 9; ++j) {
        EXPECT_EQ(sample->input.proprio[j], episode.keyframes[ref.keyframe].joint_positions[j]);
      }
    }
  }
  EXPECT_EQ(worst_m.size(), 3u);
  for (const auto& [source, error_m] : worst_m) {
    EXPECT_LT(error_m, 0.001) << ProprioSourceName(source);
    std::printf("wrist camera from %s proprio: <= %.3f mm\n", ProprioSourceName(source),
                error_m * 1000);
  }

  // The IK finds the arm's own joints, not just some joints that reach the hand pose: hide a
  // recorded keyframe (its observation becomes an --every one) and compare with what it
  // recorded; the interpolation alone is much worse.
  double worst_ik_rad = 0, worst_interpolated_rad = 0;
  for (const DemoEpisode& episode : set.episodes()) {
    for (size_t k = 0; k + 1 < episode.keyframes.size(); ++k) {
      DemoEpisode hidden = episode;
      const int observation = episode.keyframes[k].observation;
      hidden.observations[observation].keyframe = -1;
      hidden.keyframes.erase(hidden.keyframes.begin() + k);
      const DemoObservation seen = DatasetReader::LoadObservation(episode, observation);
      const Camera& wrist = seen.cameras.back();
      ASSERT_EQ(wrist.name, "wrist");
      ProprioSource source = ProprioSource::kKeyframe;
      const std::vector<double> ik = ObservationProprio(hidden, observation, &wrist, &source);
      EXPECT_EQ(source, ProprioSource::kWristCamera);
      const std::vector<double> interpolated = ObservationProprio(hidden, observation);
      for (int j = 0; j < 7; ++j) {
        const double truth = episode.keyframes[k].joint_positions[j];
        worst_ik_rad = std::max(worst_ik_rad, std::abs(ik[j] - truth));
        worst_interpolated_rad =
            std::max(worst_interpolated_rad, std::abs(interpolated[j] - truth));
      }
    }
  }
  std::printf("hidden keyframes' arm joints: IK <= %.4f rad, interpolation <= %.4f rad\n",
              worst_ik_rad, worst_interpolated_rad);
  EXPECT_LT(worst_ik_rad, 0.07);  // measured 0.055 (the arm lags its commands)
  EXPECT_LT(worst_ik_rad, worst_interpolated_rad);
}

// ---- Segments -----------------------------------------------------------------------------------

TEST(TrainingDataTest, SegmentsFollowTheVariant) {
  const DemoEpisode& episode = Episodes().front();
  const DemoObservation observation = DatasetReader::LoadObservation(episode, 0);
  const ObservationPair pair{0, 0};
  const ModelConfig config = SmallConfig();

  const TrainingSample gos =
      MakeTrainingSample(episode, observation, pair, SampleOptionsFor(ModelVariant::kGos, config));
  size_t total = 0;
  for (const PolicyView& view : gos.input.views) {
    EXPECT_LE(view.segments.size(), static_cast<size_t>(config.max_segments));
    for (size_t s = 0; s < view.segments.size(); ++s) {
      const Segment& segment = view.segments[s];
      EXPECT_EQ(segment.id, static_cast<int>(s));
      EXPECT_EQ(segment.mask.size(), static_cast<size_t>(kSizePx * kSizePx));
      EXPECT_GT(segment.area_px, 0);
      EXPECT_FALSE(segment.name.empty());
    }
    total += view.segments.size();
  }
  EXPECT_GT(total, 20u);
  EXPECT_FALSE(gos.input.views[0].segments.empty());

  const std::vector<std::string> goal = FindTask(kTask)->GoalPartNames();
  const TrainingSample vlm =
      MakeTrainingSample(episode, observation, pair, SampleOptionsFor(ModelVariant::kVlm, config));
  size_t goal_segments = 0;
  for (const PolicyView& view : vlm.input.views) {
    for (const Segment& segment : view.segments) {
      EXPECT_NE(std::find(goal.begin(), goal.end(), segment.name), goal.end()) << segment.name;
      ++goal_segments;
    }
  }
  EXPECT_GT(goal_segments, 0u);
  EXPECT_LT(goal_segments, total);

  for (const ModelVariant variant : {ModelVariant::kDefault, ModelVariant::kClip}) {
    const TrainingSample grid =
        MakeTrainingSample(episode, observation, pair, SampleOptionsFor(variant, config));
    for (const PolicyView& view : grid.input.views) {
      EXPECT_TRUE(view.segments.empty());
      // clip: the CLIP stand-in's map (policy/relevance.h), at the view's size.
      EXPECT_EQ(view.relevance.size(),
                variant == ModelVariant::kClip
                    ? static_cast<size_t>(view.frame.width) * view.frame.height
                    : 0u);
    }
  }

  SampleOptions keep = SampleOptionsFor(ModelVariant::kSam, config);
  keep.keep_part_ids = true;
  const TrainingSample sam = MakeTrainingSample(episode, observation, pair, keep);
  EXPECT_EQ(sam.input.views[0].frame.part_id.size(), static_cast<size_t>(kSizePx * kSizePx));
  EXPECT_GT(TrainingSampleBytes(sam), TrainingSampleBytes(gos));
}

// ---- Broken episodes and filters ----------------------------------------------------------------

TEST(TrainingDataTest, ABrokenEpisodeIsReportedAndSkipped) {
  testing::TempDir dir;
  CopyDataset(dir.path());
  const fs::path broken = EpisodeDir(dir.path(), kTask, Variant::kCanonical, 1);
  fs::remove(broken / "obs_0002" / "left_depth.png");
  TrainingSet set(dir.path());
  ASSERT_EQ(set.errors().size(), 1u);
  EXPECT_NE(set.errors()[0].find("episode_1: obs_0002/left_depth.png: missing"), std::string::npos)
      << set.errors()[0];
  ASSERT_EQ(set.episodes().size(), 1u);
  EXPECT_EQ(set.episodes()[0].seed, 0u);
  EXPECT_EQ(set.size(), Episodes()[0].observations.size() - 1);

  // A PNG that exists but does not decode passes the scan and fails on first use: Get throws,
  // the error is listed once, a batch leaves the sample out.
  const fs::path good = EpisodeDir(dir.path(), kTask, Variant::kCanonical, 0);
  std::ofstream(good / "obs_0001" / "front_rgb.png", std::ios::trunc) << "not a png";
  TrainingSet lazy(dir.path());
  ASSERT_EQ(lazy.size(), set.size());
  EXPECT_THROW(lazy.Get(1), InputError);
  EXPECT_THROW(lazy.Get(1), InputError);
  ASSERT_EQ(lazy.errors().size(), 2u);
  EXPECT_NE(lazy.errors()[1].find("obs_0001/front_rgb.png"), std::string::npos) << lazy.errors()[1];
  const TrainingSet::Batch batch = lazy.GetBatch({0, 1, 2});
  EXPECT_EQ(batch.indices, (std::vector<size_t>{0, 2}));
  EXPECT_EQ(batch.samples.size(), 2u);
  EXPECT_EQ(lazy.errors().size(), 2u);

  // check_images finds it during the scan instead.
  TrainingSetOptions checked;
  checked.check_images = true;
  TrainingSet strict(dir.path(), checked);
  EXPECT_EQ(strict.errors().size(), 2u);
  EXPECT_EQ(strict.size(), 0u);

  EXPECT_THROW(TrainingSet(dir.path() / "nothing_here"), InputError);
}

TEST(TrainingDataTest, FiltersOnTaskVariantAndSuccess) {
  testing::TempDir dir;
  CopyDataset(dir.path());
  // Mark seed 1 as a failed attempt.
  const fs::path failed = EpisodeDir(dir.path(), kTask, Variant::kCanonical, 1);
  DemoEpisode meta = DatasetReader::LoadMeta(failed);
  meta.success = false;
  std::ofstream(failed / "meta.json", std::ios::trunc) << DemoEpisodeJson(meta);

  TrainingSet successful(dir.path());
  EXPECT_EQ(successful.episodes().size(), 1u);
  EXPECT_EQ(successful.filtered_out(), 1);
  TrainingSetOptions all;
  all.only_successful = false;
  EXPECT_EQ(TrainingSet(dir.path(), all).episodes().size(), 2u);
  TrainingSetOptions other_task;
  other_task.tasks = {"open_grill"};
  EXPECT_EQ(TrainingSet(dir.path(), other_task).size(), 0u);
  TrainingSetOptions challenging;
  challenging.variants = {Variant::kChallenging};
  EXPECT_EQ(TrainingSet(dir.path(), challenging).size(), 0u);
  TrainingSetOptions this_task;
  this_task.tasks = {kTask};
  this_task.variants = {Variant::kCanonical};
  EXPECT_EQ(TrainingSet(dir.path(), this_task).size(), successful.size());
  EXPECT_TRUE(successful.errors().empty());
}

TEST(TrainingDataTest, PolicyDrivenEpisodesAreKeptAndKeyedByTheirLabelsPlanIndex) {
  testing::TempDir dir;
  CopyDataset(dir.path());
  // Seed 1 as `gos demos --policy` would leave a failed episode: every observation but the last
  // labelled, the first with the plan's action 2, the others replanned (no plan index).
  const fs::path driven = EpisodeDir(dir.path(), kTask, Variant::kCanonical, 1);
  DemoEpisode meta = DatasetReader::LoadMeta(driven);
  meta.success = false;
  meta.policy = "policy.ckpt";
  ASSERT_GE(meta.observations.size(), 3u);
  for (size_t o = 0; o + 1 < meta.observations.size(); ++o) {
    DemoLabel label;
    label.tcp_position = meta.keyframes[0].tcp_position;
    label.tcp_quaternion = meta.keyframes[0].tcp_quaternion;
    label.plan_index = o == 0 ? 2 : -1;
    meta.observations[o].label = label;
  }
  std::ofstream(driven / "meta.json", std::ios::trunc) << DemoEpisodeJson(meta);

  TrainingSet set(dir.path());  // only_successful, the default
  ASSERT_EQ(set.episodes().size(), 2u);
  EXPECT_EQ(set.filtered_out(), 0);
  int driven_samples = 0;
  for (size_t i = 0; i < set.size(); ++i) {
    const std::shared_ptr<const TrainingSample> sample = set.Get(i);
    if (sample->seed != 1) continue;
    ++driven_samples;
    EXPECT_EQ(sample->keyframe, sample->observation == 0 ? 2 : -1) << sample->observation;
    EXPECT_LT((sample->target.target_W - meta.keyframes[0].tcp_position).norm(), 1e-9);
  }
  EXPECT_EQ(driven_samples, static_cast<int>(meta.observations.size()) - 1);
}

// ---- Augmentation -------------------------------------------------------------------------------

TEST(TrainingDataTest, RigidAugmentationKeepsTheTargetOnTheSamePixelInEveryView) {
  TrainingSet set(DatasetRoot());
  AugmentationOptions rigid;
  rigid.max_translation_m = 0.125;  // exercised here although off by default
  rigid.max_yaw_deg = 45;
  rigid.max_shift_px = 0;
  rigid.brightness = rigid.contrast = rigid.saturation = 0;
  rigid.depth_noise_m = 0;
  int moved = 0;
  for (size_t i = 0; i < set.size(); ++i) {
    const std::shared_ptr<const TrainingSample> held = set.Get(i);
    const TrainingSample& original = *held;
    TrainingSample augmented = original;
    const AugmentationDraw draw = Augment(rigid, 100 + i, &augmented);
    const Eigen::Isometry3d& T = draw.X_NewOld;
    EXPECT_TRUE(augmented.target.target_W.isApprox(T * original.target.target_W, 1e-12));
    const WorkspaceBox box;
    if (!T.isApprox(Eigen::Isometry3d::Identity())) {
      ++moved;
      EXPECT_GT((augmented.target.target_W - original.target.target_W).norm(), 1e-6);
    }
    EXPECT_TRUE((augmented.target.target_W.array() >= box.min_W.array()).all() &&
                (augmented.target.target_W.array() <= box.max_W.array()).all());
    // The rotation label turned with the world (canonical again: the turned grasp or its
    // half-turned twin) and its bins follow.
    const Eigen::Quaterniond turned = Eigen::Quaterniond(T.linear()) * original.target.rotation_W;
    const Eigen::Quaterniond twin =
        turned * Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()));
    EXPECT_LE(std::min(AngleBetween(augmented.target.rotation_W, turned),
                       AngleBetween(augmented.target.rotation_W, twin)),
              1e-9);
    EXPECT_EQ(augmented.target.rotation_bins,
              RotationBinsFromQuaternion(augmented.target.rotation_W));
    for (size_t v = 0; v < original.input.views.size(); ++v) {
      const Eigen::Vector3d before =
          Project(original.input.views[v].camera, original.target.target_W);
      const Eigen::Vector3d after =
          Project(augmented.input.views[v].camera, augmented.target.target_W);
      EXPECT_LT((after - before).norm(), 1e-9) << "view " << v;
      EXPECT_EQ(augmented.input.views[v].frame.rgb, original.input.views[v].frame.rgb);
      EXPECT_EQ(augmented.input.views[v].frame.depth_m, original.input.views[v].frame.depth_m);
    }
    EXPECT_EQ(augmented.input.proprio, original.input.proprio);
  }
  EXPECT_GT(moved, static_cast<int>(set.size()) / 2);
}

TEST(TrainingDataTest, ImageShiftMovesThePrincipalPointWithTheImage) {
  TrainingSet set(DatasetRoot());
  const std::shared_ptr<const TrainingSample> held = set.Get(0);
  const TrainingSample& original = *held;
  AugmentationOptions shift;
  shift.max_translation_m = 0;
  shift.max_shift_px = 6;
  shift.brightness = shift.contrast = shift.saturation = 0;
  shift.depth_noise_m = 0;
  int checked = 0;
  for (uint64_t seed = 0; seed < 8; ++seed) {
    TrainingSample augmented = original;
    const AugmentationDraw draw = Augment(shift, seed, &augmented);
    ASSERT_EQ(draw.shift_px.size(), original.input.views.size());
    for (size_t v = 0; v < original.input.views.size(); ++v) {
      const PolicyView& a = augmented.input.views[v];
      const PolicyView& o = original.input.views[v];
      const auto [du, dv] = draw.shift_px[v];
      EXPECT_LE(std::abs(du), 6);
      EXPECT_LE(std::abs(dv), 6);
      const Eigen::Vector3d before = Project(o.camera, original.target.target_W);
      const Eigen::Vector3d after = Project(a.camera, augmented.target.target_W);
      EXPECT_NEAR(after.x() - before.x(), du, 1e-9);
      EXPECT_NEAR(after.y() - before.y(), dv, 1e-9);
      // The label's pixel shows the same content as before (where it is inside both images).
      const int u0 = static_cast<int>(std::floor(before.x()));
      const int v0 = static_cast<int>(std::floor(before.y()));
      if (u0 >= 0 && v0 >= 0 && u0 < kSizePx && v0 < kSizePx && u0 + du >= 0 && v0 + dv >= 0 &&
          u0 + du < kSizePx && v0 + dv < kSizePx) {
        const size_t from = static_cast<size_t>(v0) * kSizePx + u0;
        const size_t to = static_cast<size_t>(v0 + dv) * kSizePx + (u0 + du);
        for (int c = 0; c < 3; ++c) EXPECT_EQ(a.frame.rgb[to * 3 + c], o.frame.rgb[from * 3 + c]);
        EXPECT_EQ(a.frame.depth_m[to], o.frame.depth_m[from]);
        ++checked;
      }
      // Segments moved with the image: boxes and areas recomputed, ranked, renumbered.
      for (size_t s = 0; s < a.segments.size(); ++s) {
        const Segment& segment = a.segments[s];
        EXPECT_EQ(segment.id, static_cast<int>(s));
        EXPECT_EQ(segment.area_px, std::count(segment.mask.begin(), segment.mask.end(), 1));
        if (s > 0) {
          EXPECT_LE(segment.area_px, a.segments[s - 1].area_px);
        }
      }
    }
  }
  EXPECT_GT(checked, 10);
}

TEST(TrainingDataTest, AugmentationIsDeterministicInItsSeed) {
  TrainingSet set(DatasetRoot());
  const AugmentationOptions options;  // the defaults: everything on but yaw
  const auto augmented = [&](size_t i, uint64_t seed) {
    TrainingSample sample = *set.Get(i);
    Augment(options, seed, &sample);
    return sample;
  };
  const auto same = [](const TrainingSample& a, const TrainingSample& b) {
    if (a.target.target_W != b.target.target_W) return false;
    for (size_t v = 0; v < a.input.views.size(); ++v) {
      const PolicyView& x = a.input.views[v];
      const PolicyView& y = b.input.views[v];
      if (x.frame.rgb != y.frame.rgb || x.frame.depth_m != y.frame.depth_m ||
          !x.camera.X_WorldCamera.isApprox(y.camera.X_WorldCamera, 0) ||
          x.camera.cx != y.camera.cx || x.segments.size() != y.segments.size()) {
        return false;
      }
    }
    return true;
  };
  const TrainingSample a = augmented(3, 42);
  EXPECT_TRUE(same(a, augmented(3, 42)));
  EXPECT_FALSE(same(a, augmented(3, 43)));
  EXPECT_FALSE(same(a, *set.Get(3)));
  // Depth noise leaves "no hit" pixels alone and moves the others by about its sigma.
  AugmentationOptions depth_only;
  depth_only.max_translation_m = depth_only.max_shift_px = 0;
  depth_only.brightness = depth_only.contrast = depth_only.saturation = 0;
  const std::shared_ptr<const TrainingSample> held = set.Get(3);
  const TrainingSample& original = *held;
  TrainingSample noisy = original;
  Augment(depth_only, 1, &noisy);
  double sum_squares = 0;
  size_t with_depth = 0;
  for (size_t v = 0; v < original.input.views.size(); ++v) {
    const std::vector<float>& before = original.input.views[v].frame.depth_m;
    const std::vector<float>& after = noisy.input.views[v].frame.depth_m;
    for (size_t p = 0; p < before.size(); ++p) {
      ASSERT_EQ(before[p] == 0, after[p] == 0);
      if (before[p] == 0) continue;
      sum_squares += (after[p] - before[p]) * (after[p] - before[p]);
      ++with_depth;
    }
    EXPECT_EQ(noisy.input.views[v].frame.rgb, original.input.views[v].frame.rgb);
  }
  ASSERT_GT(with_depth, 1000u);
  EXPECT_NEAR(std::sqrt(sum_squares / with_depth), depth_only.depth_noise_m, 2e-4);

  // A batch augments sample i with MixSeed(seed, i): independent of its neighbours.
  const TrainingSet::Batch pair = set.GetBatch({2, 5}, &options, 7);
  const TrainingSet::Batch single = set.GetBatch({5}, &options, 7);
  ASSERT_EQ(pair.samples.size(), 2u);
  EXPECT_TRUE(same(pair.samples[1], single.samples[0]));
  EXPECT_TRUE(same(single.samples[0], augmented(5, MixSeed(7, 5))));

  // Shuffled orders: permutations, deterministic in the seed.
  const std::vector<size_t> order = ShuffledIndices(set.size(), 1);
  EXPECT_EQ(order, ShuffledIndices(set.size(), 1));
  EXPECT_NE(order, ShuffledIndices(set.size(), 2));
  std::vector<size_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (size_t i = 0; i < sorted.size(); ++i) EXPECT_EQ(sorted[i], i);
}

// ---- Cache --------------------------------------------------------------------------------------

TEST(TrainingDataTest, TheCacheStaysWithinItsByteBound) {
  TrainingSetOptions options;
  options.sample.variant = ModelVariant::kDefault;
  size_t sample_bytes = 0;
  {
    TrainingSet probe(DatasetRoot(), options);
    sample_bytes = TrainingSampleBytes(*probe.Get(0));
  }
  options.cache_bytes = sample_bytes * 5 / 2;  // room for two samples
  TrainingSet set(DatasetRoot(), options);
  ASSERT_GE(set.size(), 4u);
  for (size_t i = 0; i < set.size(); ++i) {
    set.Get(i);
    const TrainingSetCacheStats stats = set.cache_stats();
    EXPECT_LE(stats.bytes, options.cache_bytes);
    EXPECT_LE(stats.entries, 2u);
  }
  TrainingSetCacheStats stats = set.cache_stats();
  EXPECT_EQ(stats.misses, set.size());
  EXPECT_EQ(stats.hits, 0u);
  EXPECT_EQ(stats.entries, 2u);
  // The two most recent are held; the first was evicted.
  set.Get(set.size() - 1);
  set.Get(set.size() - 2);
  EXPECT_EQ(set.cache_stats().hits, 2u);
  const std::shared_ptr<const TrainingSample> first = set.Get(0);
  EXPECT_EQ(set.cache_stats().misses, set.size() + 1);
  // A handed-out sample outlives its eviction.
  for (size_t i = 1; i < set.size(); ++i) set.Get(i);
  EXPECT_EQ(first->observation, set.entry(0).pair.observation);
  EXPECT_EQ(first->input.views.size(), kCameraNames.size());

  // A bound smaller than one sample caches nothing but still serves.
  options.cache_bytes = sample_bytes / 2;
  TrainingSet none(DatasetRoot(), options);
  none.Get(0);
  none.Get(0);
  EXPECT_EQ(none.cache_stats().entries, 0u);
  EXPECT_EQ(none.cache_stats().misses, 2u);
}

TEST(TrainingDataTest, TheCacheStopsGrowingWhenTheMachineRunsLowAndKeepsWhatItHolds) {
  TrainingSetOptions options;
  options.sample.variant = ModelVariant::kDefault;
  size_t sample_bytes = 0;  // as the cache counts it
  {
    TrainingSet probe(DatasetRoot(), options);
    probe.Get(0);
    sample_bytes = probe.cache_stats().bytes;
  }
  ASSERT_GT(sample_bytes, 0u);
  int64_t free_mib = 100000;
  int checks = 0;
  options.keep_free_mib = 1024;
  options.memory_check_step_bytes = sample_bytes * 3 / 2;  // checked at samples 0, 2, 4, ...
  options.available_memory_mib = [&]() -> std::optional<int64_t> {
    ++checks;
    return free_mib;
  };
  TrainingSet set(DatasetRoot(), options);
  ASSERT_GE(set.size(), 4u);
  set.Get(0);
  set.Get(1);
  EXPECT_EQ(checks, 1);
  EXPECT_EQ(set.cache_stats().entries, 2u);
  const size_t held_bytes = set.cache_stats().bytes;
  free_mib = 900;  // another process took the memory
  set.Get(2);      // grows past the step: checked, refused
  EXPECT_EQ(checks, 2);
  TrainingSetCacheStats stats = set.cache_stats();
  EXPECT_TRUE(stats.stopped_growing);
  EXPECT_EQ(stats.stopped_at_bytes, held_bytes);
  EXPECT_EQ(stats.free_mib_when_stopped, 900);
  EXPECT_EQ(stats.entries, 2u);
  EXPECT_LE(stats.bytes, held_bytes);
  // Stopped for good: no more checks, samples are still served (evicting within the two).
  free_mib = 100000;
  for (size_t i = 0; i < set.size(); ++i) EXPECT_NE(set.Get(i), nullptr);
  EXPECT_EQ(checks, 2);
  EXPECT_LE(set.cache_stats().entries, 2u);

  // Low from the start: nothing cached; unknown memory or keep_free_mib 0: the cache grows.
  free_mib = 10;
  checks = 0;
  TrainingSet low(DatasetRoot(), options);
  low.Get(0);
  low.Get(0);
  EXPECT_EQ(low.cache_stats().entries, 0u);
  EXPECT_EQ(low.cache_stats().misses, 2u);
  EXPECT_TRUE(low.cache_stats().stopped_growing);
  options.available_memory_mib = [] { return std::optional<int64_t>(); };
  TrainingSet unknown(DatasetRoot(), options);
  for (size_t i = 0; i < 4; ++i) unknown.Get(i);
  EXPECT_EQ(unknown.cache_stats().entries, 4u);
  EXPECT_FALSE(unknown.cache_stats().stopped_growing);
  options.keep_free_mib = 0;
  options.available_memory_mib = [&]() -> std::optional<int64_t> {
    ++checks;
    return 10;
  };
  checks = 0;
  TrainingSet unchecked(DatasetRoot(), options);
  for (size_t i = 0; i < 4; ++i) unchecked.Get(i);
  EXPECT_EQ(checks, 0);
  EXPECT_EQ(unchecked.cache_stats().entries, 4u);
}

// ---- The coarse-to-fine second pass's samples ---------------------------------------------------

TEST(TrainingDataTest, FineViewsAreWindowsAroundTheLabelAndHalfTheBatchesUseThem) {
  TrainingSetOptions options;
  options.sample.network_image_px = kSizePx / 2;  // whole views shrunk 2x; windows of 32 px native
  options.sample.fine_zoom = 2;
  options.sample.fine_views = 5;
  options.sample.fine_jitter_m = 0;  // windows centred on the label itself
  TrainingSet set(DatasetRoot(), options);
  ASSERT_GE(set.size(), 8u);
  int centred_views = 0;
  for (size_t i = 0; i < set.size(); ++i) {
    const std::shared_ptr<const TrainingSample> sample = set.Get(i);
    ASSERT_EQ(sample->fine_views.size(), 5u);
    EXPECT_FALSE(sample->input.fine_pass);
    for (size_t v = 0; v < 5; ++v) {
      const PolicyView& fine = sample->fine_views[v];
      const PolicyView& whole = sample->input.views[v];
      EXPECT_EQ(fine.camera.name, kCameraNames[v]);
      EXPECT_EQ(fine.frame.width, kSizePx / 2);
      EXPECT_EQ(fine.camera.fx, 2 * whole.camera.fx);  // the same pixels, twice as many per metre
      EXPECT_TRUE(fine.frame.part_id.empty());
      const Eigen::Vector3d whole_px = Project(whole.camera, sample->target.target_W);
      const Eigen::Vector3d fine_px = Project(fine.camera, sample->target.target_W);
      // A label a quarter of the view inside the border is at the window's centre; nearer the
      // border the window stays inside the image, and the label still projects into it.
      const double inner = kSizePx / 8.0;
      if (whole_px.x() > inner && whole_px.x() < kSizePx / 2 - inner && whole_px.y() > inner &&
          whole_px.y() < kSizePx / 2 - inner) {
        EXPECT_NEAR(fine_px.x(), kSizePx / 4.0, 0.6) << v;
        EXPECT_NEAR(fine_px.y(), kSizePx / 4.0, 0.6) << v;
        ++centred_views;
      }
      for (const Segment& segment : fine.segments) {
        EXPECT_EQ(segment.mask.size(), static_cast<size_t>(kSizePx * kSizePx / 4));
      }
    }
    // The cache gives the fine views back as they were made (masks bit-packed in between).
    const std::shared_ptr<const TrainingSample> again = set.Get(i);
    for (size_t v = 0; v < 5; ++v) {
      ASSERT_EQ(again->fine_views[v].segments.size(), sample->fine_views[v].segments.size());
      for (size_t k = 0; k < sample->fine_views[v].segments.size(); ++k) {
        EXPECT_EQ(again->fine_views[v].segments[k].mask, sample->fine_views[v].segments[k].mask);
      }
      EXPECT_EQ(again->fine_views[v].frame.rgb, sample->fine_views[v].frame.rgb);
    }
  }
  EXPECT_GT(centred_views, 0);

  std::vector<size_t> all(set.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  int fine_samples = 0;
  const TrainingSet::Batch batch = set.GetBatch(all, nullptr, /*augmentation_seed=*/7);
  for (size_t k = 0; k < batch.samples.size(); ++k) {
    const TrainingSample& sample = batch.samples[k];
    EXPECT_TRUE(sample.fine_views.empty());  // never handed to the network twice
    const PolicyView& whole = set.Get(batch.indices[k])->input.views[0];
    if (sample.input.fine_pass) {
      ++fine_samples;
      EXPECT_NE(sample.input.views[0].camera.cx, whole.camera.cx);
    } else {
      EXPECT_EQ(sample.input.views[0].camera.cx, whole.camera.cx);
    }
    // The wrist (the sixth view) has no heatmap and no window.
    EXPECT_EQ(sample.input.views[5].camera.cx, set.Get(batch.indices[k])->input.views[5].camera.cx);
  }
  // A fair coin per sample and seed: over five seeds' batches, between a fifth and four fifths.
  int draws = static_cast<int>(batch.samples.size());
  for (uint64_t seed = 8; seed < 12; ++seed) {
    for (const TrainingSample& sample : set.GetBatch(all, nullptr, seed).samples) {
      fine_samples += sample.input.fine_pass ? 1 : 0;
      ++draws;
    }
  }
  EXPECT_GT(fine_samples, draws / 5);
  EXPECT_LT(fine_samples, draws * 4 / 5);
  const TrainingSet::Batch same = set.GetBatch(all, nullptr, 7);
  for (size_t k = 0; k < same.samples.size(); ++k) {
    EXPECT_EQ(same.samples[k].input.fine_pass, batch.samples[k].input.fine_pass);
  }
}

TEST(TrainingDataTest, UseFineViewsIsACoinOnTheSeed) {
  TrainingSample sample;
  sample.input.views.resize(6);
  int used = 0;
  for (uint64_t seed = 0; seed < 200; ++seed) {
    TrainingSample copy = sample;
    copy.fine_views.resize(5);
    copy.fine_views[0].camera.name = "window";
    const bool fine = UseFineViews(seed, &copy);
    EXPECT_EQ(fine, copy.input.fine_pass);
    EXPECT_EQ(copy.input.views[0].camera.name, fine ? "window" : "");
    EXPECT_TRUE(copy.fine_views.empty());
    used += fine;
  }
  EXPECT_GT(used, 70);
  EXPECT_LT(used, 130);
  // Without fine views nothing changes.
  EXPECT_FALSE(UseFineViews(1, &sample));
  EXPECT_FALSE(sample.input.fine_pass);
}

}  // namespace
}  // namespace gos
