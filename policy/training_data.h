// Training samples from demonstration datasets (docs/DATASET.md), torch-free.
//
//   1. Labels: the next keyframe action as a PolicyTarget (translation, rotation bins in the
//      network's own Euler convention, gripper, collision flag).
//   2. Pairing (RVT's scheme): each observation of an episode is paired with the first keyframe
//      whose step is after the observation's step; the last keyframe's own observation has no
//      next action and is not a sample.
//   3. Inputs: an observation folder turned into a PolicySample (views in kCameraNames order,
//      segments from the variant's source, proprio, language).
//   4. TrainingSet: every episode of a dataset folder, filtered, indexed without reading any
//      image, loaded lazily through an LRU cache bounded in bytes.
//   5. Augmentation: label-preserving perturbations, deterministic in a seed.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "base/machine_memory.h"
#include "policy/backproject.h"
#include "policy/fine_pass.h"
#include "policy/model_config.h"
#include "policy/network.h"
#include "policy/segments.h"
#include "scenes/dataset.h"

namespace gos {

// ---- Rotation bins ----------------------------------------------------------------------------
//
// The network's rotation encoding (Policy::Infer in policy/network.cc, after RVT): three Euler
// angles (a, b, c) about x, y, z, extrinsic ("xyz" in scipy: R = Rz(c) Ry(b) Rx(a)), each in
// `num_bins` bins with angle_deg = bin * 360 / num_bins - 180. The inverse (RVT's
// quaternion_to_discrete_euler): a, c in [-180, 180], b in [-90, 90];
// bin = round((angle_deg + 180) * num_bins / 360) mod num_bins (+180 falls in bin 0 = -180).

// Euler angles (a, b, c) in degrees of a rotation, extrinsic xyz, b in [-90, 90]. At gimbal
// lock (|b| = 90, where only a - c or a + c is defined) c is set to 0.
Eigen::Vector3d EulerXyzDegFromQuaternion(const Eigen::Quaterniond& q);
// The bin of each Euler angle of `q` (quantisation error <= 180 / num_bins deg per angle).
std::array<int, 3> RotationBinsFromQuaternion(const Eigen::Quaterniond& q, int num_bins = 72);
// The network's decoding of three bins (the same formula as Policy::Infer, whose
// quaternion_xyzw may be the negative of this one: the same rotation); w >= 0.
Eigen::Quaterniond QuaternionFromRotationBins(const std::array<int, 3>& bins, int num_bins = 72);

// ---- Labels and samples -----------------------------------------------------------------------

// The supervision of one sample: the next keyframe's expert action (DemoKeyframe's commanded
// TCP target, not the reached pose: replaying the reached poses undershoots every pull).
struct PolicyTarget {
  Eigen::Vector3d target_W = Eigen::Vector3d::Zero();              // TCP translation, world, m
  Eigen::Quaterniond rotation_W = Eigen::Quaterniond::Identity();  // TCP orientation, w >= 0
  std::array<int, 3> rotation_bins{0, 0, 0};  // RotationBinsFromQuaternion(rotation_W, num_bins)
  int num_bins = 72;                          // bins per Euler angle (the config's)
  bool gripper_open = true;                   // the commanded gripper state from then on
  bool ignore_collisions = false;
  int keyframe = 0;  // index into DemoEpisode::keyframes
};

PolicyTarget TargetFromKeyframe(const DemoKeyframe& keyframe, int keyframe_index,
                                int num_bins = 72);

// Where a sample's proprio came from (ObservationProprio).
enum class ProprioSource {
  kKeyframe,     // the keyframe's measured joint_positions (exact)
  kStart,        // observation 0: the ready pose with the gripper open
  kWristCamera,  // arm by IK to the hand pose the wrist camera was rendered from
  kInterpolated  // linear in the step between the recorded states around it
};
const char* ProprioSourceName(ProprioSource source);  // "keyframe", "start", ...

struct TrainingSample {
  PolicySample input;
  PolicyTarget target;
  // SampleOptions::fine_zoom > 0: the translation views' fine-pass windows (policy/fine_pass.h)
  // around the label moved by FineWindowJitter; UseFineViews puts them in `input`.
  std::vector<PolicyView> fine_views;
  std::string task;
  Variant variant = Variant::kCanonical;
  uint64_t seed = 0;    // the episode's
  int observation = 0;  // index into DemoEpisode::observations
  // The keyframe the sample is paired with (ObservationPair::keyframe; for a labelled sample
  // the next one, -1 after the last, or the label's plan_index when it has one, and -1 in a
  // policy-driven episode when it has none): AnchorPartTable's key.
  int keyframe = -1;
  ProprioSource proprio_source = ProprioSource::kKeyframe;
};

// One sample of an episode: observation `observation` labelled with keyframe `keyframe`, or,
// when `labelled`, with the observation's own recorded label (DemoObservationRef::label;
// keyframe is then the next one, -1 after the last, for reference).
struct ObservationPair {
  int observation = 0;
  int keyframe = 0;
  bool labelled = false;
  bool operator==(const ObservationPair&) const = default;
};

// Every observation paired with the first keyframe whose step is greater than its own (the
// start pairs with keyframe 0, keyframe k's observation with keyframe k + 1, an `--every`
// observation with the keyframe after it); observations with no later keyframe (the last
// keyframe's own) are left out. In an episode with recorded labels (perturbed demos) every
// labelled observation is a sample with its own label instead. In observation order.
//
// With `tcp_poses` (ObservationTcpPoses; nullopt where unknown), an `--every` observation (of an
// episode without recorded labels: those keep their own, docs/TRAINING.md) whose
// hand has already achieved the keyframe it would pair with is paired with the one after it
// instead, as ExpertReference answers from that state (scenes/expert_reference.h): a move
// without contact that leaves the gripper as it is, with the TCP within the expert's own
// tolerance (kAchievedPositionM, kAchievedRotationRad, the gripper's half turn counted). The
// executor settles for up to 0.5 s at every target, so 30-50% of the `--every` frames of
// demos192 are such states (the hand within 2 cm of its label), and each was labelled "go where
// you are": the label of the state a policy reaches one step short of the keyframe it meant.
// `advanced` (optional) counts the pairs so moved past a keyframe.
std::vector<ObservationPair> PairObservationsWithKeyframes(
    const DemoEpisode& episode,
    const std::vector<std::optional<Eigen::Isometry3d>>* tcp_poses = nullptr,
    int* advanced = nullptr);

// The training samples of an episode as `gos train` pairs them: with `advance_achieved`,
// PairObservationsWithKeyframes with the episode's ObservationTcpPoses (reads their
// cameras.json), else without. `advanced` as above.
std::vector<ObservationPair> PairTrainingObservations(const DemoEpisode& episode,
                                                      bool advance_achieved,
                                                      int* advanced = nullptr);

// The TCP pose (world, m) at each `--every` observation, from its wrist camera's recorded pose
// (X_WorldCamera * WristCameraInHand()^-1 * PandaX_HandTcp(): the measured hand); nullopt for
// the start, keyframe observations and an observation without a wrist camera. Reads each such
// observation's cameras.json (no image); throws InputError naming the file.
std::vector<std::optional<Eigen::Isometry3d>> ObservationTcpPoses(const DemoEpisode& episode);

// True when the hand at X_WorldTcp has achieved keyframe `k` of `episode` in the sense above
// (the gripper commanded as keyframe k - 1 left it, open before keyframe 0).
bool KeyframeAchievedAt(const DemoEpisode& episode, int k, const Eigen::Isometry3d& X_WorldTcp);

// The supervision of a recorded label (perturbed demos): as TargetFromKeyframe.
PolicyTarget TargetFromLabel(const DemoLabel& label, int keyframe_index, int num_bins = 72);

// The proprio of observation `observation` (9 values: 7 arm joints in rad, 2 finger joints in
// m, 0 = closed). The dataset records joints only at keyframes, so:
//   - a keyframe's observation: that keyframe's measured joint_positions;
//   - observation 0 (step 0): the state every episode starts from, the ready pose with the
//     gripper open (kPandaReadyPose, kPandaFingerTravelM; the 0.25 s settle holds it there);
//   - an `--every` observation: the arm joints by IK to the hand pose that the wrist camera
//     was rendered from (X_WorldCamera = X_WorldHand * WristCameraInHand(): the measured hand),
//     followed as MotionExecutor does (IK along a straight TCP line from the recorded state
//     before, each solution seeding the next, no restarts) so that the redundant arm ends on
//     the branch it actually took; the fingers linear in the step between the recorded states
//     before and after. Without a wrist camera, or when the IK loses track, the joints linear
//     in the step (kInterpolated; up to ~6 cm off at the hand at --every 240, since the arm
//     does not move at constant speed).
// The shipped Panda's kinematics are loaded once (InputError if its URDF cannot be read).
std::vector<double> ObservationProprio(const DemoEpisode& episode, int observation,
                                       const Camera* wrist_camera = nullptr,
                                       ProprioSource* source = nullptr);

// How observations become PolicySamples.
struct SampleOptions {
  ModelVariant variant = ModelVariant::kGos;
  // The segment source; nullopt: SegmentSourceForVariant(variant). Ignored for default/clip.
  std::optional<SegmentSource> segment_source;
  SegmentOptions segments;  // max_segments should be the config's
  int rotation_bins = 72;   // the config's
  // RgbdFrame::part_id is not a network input; dropped after segment extraction unless kept
  // (a third of a frame's bytes).
  bool keep_part_ids = false;
  // Views larger than this (by an integer factor) are shrunk to it after their segments were
  // found at full size (DownsampleView); 0: kept as recorded. The config's image_size_px.
  int network_image_px = 0;
  // The coarse-to-fine second pass (ModelConfig::fine_zoom; 0: none): the first fine_views
  // views also get their fine window, centred on the label moved by FineWindowJitter(seed of
  // the episode and observation, fine_jitter_m) -- the coarse pass's misses are of that size.
  int fine_zoom = 0;
  int fine_views = 0;
  double fine_jitter_m = 0.04;
};

// The segments a variant reads: none (nullopt) for default and clip (grid tokens), vlm for vlm,
// parts (the fine-grained oracle) for sam, merge, prune and gos.
std::optional<SegmentSource> SegmentSourceForVariant(ModelVariant variant);
// SampleOptions for a network: its variant, max_segments, rotation_bins and image size.
SampleOptions SampleOptionsFor(ModelVariant variant, const ModelConfig& config);

// How MakeTrainingSample finds an observation's segments, for its whole views and its fine
// windows: the options' source (SegmentSourceForVariant unless set; none for default and clip),
// the observation's `parts` (segments.json), the task's goal parts where vlm's filter or clip's
// relevance map needs them (InputError for an unknown task then).
ViewSegmenter TrainingSegmenter(const SampleOptions& options, const std::string& task,
                                const std::vector<SegmentInfo>& parts);

// Builds the sample of `pair` from its already read observation: views in kCameraNames order,
// the segments of the source (vlm: the task's GoalPartNames()), proprio (ObservationProprio),
// the episode's language, and the label; clip's relevance maps from the CLIP stand-in
// (policy/relevance.h, from the goal parts' ids). Throws InputError
// "<episode folder>: <observation>: <problem>" for a missing camera, an unknown task (vlm) or
// frames that do not fit their cameras.
TrainingSample MakeTrainingSample(const DemoEpisode& episode, const DemoObservation& observation,
                                  const ObservationPair& pair, const SampleOptions& options);

// With a coin drawn from `seed` (half the draws): the sample's fine views replace its first
// views and input.fine_pass is set; fine_views is emptied either way. Returns whether it did.
bool UseFineViews(uint64_t seed, TrainingSample* sample);

// Bytes held by a sample's buffers (images, masks, relevance, proprio): what the cache counts.
size_t TrainingSampleBytes(const TrainingSample& sample);

// ---- Augmentation -----------------------------------------------------------------------------
//
// What "the scene moved" means for image inputs. PerAct/RVT perturb the point cloud and the
// target together (translation up to +-0.125 m per axis, yaw up to +-45 deg; RVT then re-renders
// its virtual views). We feed the recorded camera images, so the perturbation is applied to the
// world instead: one rigid transform T moves target, cameras and segment centroids
// (X_WorldCamera' = T * X_WorldCamera, target_W' = T * target_W, rotation_W' = R_T * rotation_W).
// Every pixel keeps its meaning (each camera moved with the scene), so the images stay valid
// and the target projects to the same pixel and depth in every view. The robot moved too, so
// the joint angles (proprio) are unchanged. As in PerAct, a T that would take the target out of
// the workspace box is redrawn (up to 10 tries, then no motion).
//
// What that buys this network: it reads neither extrinsics nor world coordinates (only pixels,
// boxes, proprio and language; extrinsics enter only RVT's back-projection), so the translation
// part leaves everything it sees, and every heatmap label, unchanged: it is consistent but
// inert. A yaw would change the rotation label while the images, proprio and language stay the
// same, i.e. label noise. Both are therefore 0 by default (set them for a network that reads
// the camera poses or a point cloud); the perturbations below are what this network sees.
//
// The perturbations that do change the inputs, each label-preserving:
//   - a random shift of each view's image by up to max_shift_px pixels (DrQ's random shift,
//     edges replicated) with the principal point moved by the same amount (cx' = cx + du), so
//     the target projects onto the same image content; segment masks shift with the image
//     (area and box recomputed, emptied segments dropped, re-ranked and renumbered);
//   - colour jitter per view: brightness, contrast (about the view's mean) and saturation
//     (about each pixel's grey), each a factor in [1 - x, 1 + x];
//   - Gaussian depth noise (depth_noise_m) on pixels that have depth (0 stays "no hit").
struct AugmentationOptions {
  double max_translation_m = 0;  // per world axis, uniform (PerAct/RVT: 0.125)
  double max_yaw_deg = 0;        // about the vertical axis through the workspace centre
  WorkspaceBox workspace;        // where the moved target must stay
  int max_shift_px = 4;          // per view, per image axis, uniform integer
  double brightness = 0.1;
  double contrast = 0.1;
  double saturation = 0.1;
  double depth_noise_m = 0.002;  // standard deviation, m
};

// What one Augment call drew (for tests and debugging).
struct AugmentationDraw {
  Eigen::Isometry3d X_NewOld = Eigen::Isometry3d::Identity();  // the rigid world motion T
  std::vector<std::array<int, 2>> shift_px;                    // per view: du (right), dv (down)
};

// Augments `sample` in place; the same (options, seed, sample) give the same result.
AugmentationDraw Augment(const AugmentationOptions& options, uint64_t seed, TrainingSample* sample);

// A permutation of 0..count-1, deterministic in `seed` on every platform (SplitMix64 and
// Fisher-Yates; std::shuffle's result differs between standard libraries).
std::vector<size_t> ShuffledIndices(size_t count, uint64_t seed);

// An epoch's visit order of groups.size() samples where every group (a task) gets the same
// share: N / G visits each (the remainder to the first groups), drawn from the group's samples
// as shuffled cycles (each sample once before any twice), the whole order shuffled again.
// Deterministic in `seed`. groups[i] is sample i's group, 0 .. G - 1.
std::vector<size_t> BalancedIndices(const std::vector<int>& groups, uint64_t seed);

// ---- Training set -----------------------------------------------------------------------------

struct TrainingSetProgress {
  int episodes_done = 0;
  int episodes_total = 0;  // episodes found in the folder
  size_t samples = 0;      // indexed so far
  std::string episode;     // the folder just scanned
};

struct TrainingSetOptions {
  SampleOptions sample;
  std::vector<std::string> tasks;  // only these tasks; empty: all
  std::vector<Variant> variants;   // only these variants; empty: all
  // Failed expert attempts are recorded too (DATASET.md); policy-driven episodes (`gos demos
  // --policy`) are kept whatever their outcome: their labels are the expert's corrections.
  bool only_successful = true;
  // Decode every PNG during the scan (slow; a corrupt image is then reported up front instead
  // of on first use).
  bool check_images = false;
  // Pair `--every` observations whose hand already achieved their next keyframe with the one
  // after it (PairObservationsWithKeyframes with ObservationTcpPoses). false: the rule before
  // 2026-12-23, every such observation paired with the keyframe it is at.
  bool advance_achieved = true;
  // LRU bound on the cached samples: their bytes with the masks bit-packed (8 pixels a byte;
  // a 96 px sample of 6 x 20 masks is then about 0.55 MB instead of 1.5 MB).
  size_t cache_bytes = size_t{1} << 30;
  // The cache stops growing when the machine has less than this free (MemAvailable, checked
  // every memory_check_step_bytes of growth): a second run started beside this one sees the
  // memory free at its start too, and two full caches would not fit. 0: never checked.
  int64_t keep_free_mib = 1024;
  size_t memory_check_step_bytes = size_t{64} << 20;
  // MemAvailable in MiB (nullopt: unknown, the cache grows); tests stand in for the machine.
  std::function<std::optional<int64_t>()> available_memory_mib = AvailableMemoryMiB;
  std::function<void(const TrainingSetProgress&)> progress;  // after each episode of the scan
  // Threads that load a batch's samples (GetBatch): a miss decodes 18 PNGs and segments six
  // views, several times the training step's work for that sample in the first epoch.
  int loader_threads = 2;
};

struct TrainingSetCacheStats {
  size_t bytes = 0;    // held now, <= TrainingSetOptions::cache_bytes
  size_t entries = 0;  // samples held now
  size_t hits = 0;
  size_t misses = 0;  // loads from disk
  // Whether the cache stopped growing because the machine ran low (keep_free_mib), at what
  // size and with how much free.
  bool stopped_growing = false;
  size_t stopped_at_bytes = 0;
  int64_t free_mib_when_stopped = 0;
};

// The samples of a dataset folder. The index (episode, observation, keyframe) is built from
// meta.json files alone, in a fixed order (episodes sorted by task, variant, seed, then
// observations in step order); images are read on first use and cached. A broken episode is
// reported in errors() and left out; the others still load. Get and Batch may be called from
// several threads.
class TrainingSet {
 public:
  struct Entry {
    int episode = 0;  // index into episodes()
    ObservationPair pair;
  };

  // Throws InputError when `root` is not a folder (DatasetReader).
  explicit TrainingSet(const std::filesystem::path& root, TrainingSetOptions options = {});

  size_t size() const { return entries_.size(); }
  const Entry& entry(size_t i) const { return entries_.at(i); }
  const std::vector<DemoEpisode>& episodes() const { return episodes_; }
  const TrainingSetOptions& options() const { return options_; }
  // Episodes left out by the filters (tasks, variants, only_successful), not errors.
  int filtered_out() const { return filtered_out_; }
  // Samples paired past a keyframe their hand had achieved (TrainingSetOptions::advance_achieved).
  int advanced_pairs() const { return advanced_pairs_; }
  // "<episode folder>: <file>: <problem>": one per broken episode found by the scan, plus one
  // per observation that failed to load later.
  std::vector<std::string> errors() const;

  // Sample i (i < size()), from the cache or loaded. Throws InputError naming the episode and
  // file when the observation cannot be read (also added to errors(), once).
  std::shared_ptr<const TrainingSample> Get(size_t i);

  struct Batch {
    std::vector<TrainingSample> samples;
    std::vector<size_t> indices;  // the index of each sample (a sample that failed is left out)
  };
  // Copies of samples `indices`, in that order; one that cannot be loaded is left out (its
  // error in errors()). With `augmentation`, sample i is augmented with seed
  // MixSeed(augmentation_seed, i), so a batch does not depend on its neighbours. Samples with
  // fine views (SampleOptions::fine_zoom) go through UseFineViews with that seed first.
  Batch GetBatch(const std::vector<size_t>& indices,
                 const AugmentationOptions* augmentation = nullptr, uint64_t augmentation_seed = 0);

  TrainingSetCacheStats cache_stats() const;

 private:
  struct PackedSample;  // a sample with its masks bit-packed, as the cache keeps it
  struct CacheItem {
    size_t index = 0;
    size_t bytes = 0;
    std::shared_ptr<const PackedSample> sample;
  };

  TrainingSample Load(size_t i) const;
  void Insert(size_t i, std::shared_ptr<const PackedSample> sample, size_t bytes);

  TrainingSetOptions options_;
  std::vector<DemoEpisode> episodes_;
  std::vector<Entry> entries_;
  int filtered_out_ = 0;
  int advanced_pairs_ = 0;

  mutable std::mutex mutex_;  // guards everything below
  std::vector<std::string> errors_;
  std::set<size_t> failed_;   // indices whose load failed (reported once)
  std::list<CacheItem> lru_;  // most recently used first
  std::unordered_map<size_t, std::list<CacheItem>::iterator> cached_;
  TrainingSetCacheStats stats_;
  size_t cache_limit_bytes_ = 0;  // options_.cache_bytes, or where the cache stopped growing
  size_t next_memory_check_bytes_ = 0;
};

// A seed for item `index` of a stream seeded with `seed` (SplitMix64 of both).
uint64_t MixSeed(uint64_t seed, uint64_t index);

}  // namespace gos
