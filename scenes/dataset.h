// Demonstration datasets: expert episodes recorded to disk (keyframes + rendered
// observations), read back for training, and replayed in the simulator. Layout and formats are
// in docs/DATASET.md:
//
//   DIR/summary.json                                   attempts/successes per task and variant
//   DIR/<task>/<variant>/episode_<seed>/meta.json      task, language, keyframes, observations
//   DIR/<task>/<variant>/episode_<seed>/obs_NNNN/      one observation in `gos render` format
//
// An episode is built in "episode_<seed>.partial/" and renamed when complete, so a folder
// without that suffix is always whole. The same (task, variant, seed, options) gives the same
// bytes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/egl_context.h"
#include "engine/motion_executor.h"
#include "engine/render_model.h"
#include "scenes/expert.h"
#include "scenes/task.h"

namespace gos {

// meta.json's "format"; bumped when the layout or the meaning of a field changes. gos-demo-2:
// one keyframe per executed expert action, observed once the executor has settled (gos-demo-1
// detected keyframes from arm stops and dropped waypoints).
inline constexpr const char* kDemoFormat = "gos-demo-2";

struct DemoKeyframe {
  int step = 0;  // physics steps since the start (the state after that many steps)
  // The TCP target of the expert action being executed at this step (world, m; quaternion
  // stored xyzw, w >= 0): the action label, what replay commands.
  Eigen::Vector3d tcp_position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond tcp_quaternion = Eigen::Quaterniond::Identity();
  // The TCP pose measured at this step (under load the arm lags behind the target).
  Eigen::Vector3d reached_tcp_position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond reached_tcp_quaternion = Eigen::Quaterniond::Identity();
  bool gripper_open = true;
  bool ignore_collisions = false;
  Eigen::Matrix<double, 9, 1> joint_positions = Eigen::Matrix<double, 9, 1>::Zero();
  int observation = 0;  // index into DemoEpisode::observations

  // The action that moves there: TCP pose, then the gripper.
  KeyframeAction ToAction() const;
  bool operator==(const DemoKeyframe&) const = default;
};

// The expert's next action from an observation's state, recorded when it is not simply the
// next keyframe: in episodes whose executed actions were perturbed (DemoOptions::
// perturbation), every observation is labelled by the expert's reference from its own state
// (scenes/expert_reference.h), so that training sees off-path states and their corrections.
struct DemoLabel {
  Eigen::Vector3d tcp_position = Eigen::Vector3d::Zero();              // world, m
  Eigen::Quaterniond tcp_quaternion = Eigen::Quaterniond::Identity();  // stored xyzw, w >= 0
  bool gripper_open = true;
  bool ignore_collisions = false;
  // The expert plan's action index this label is (ExpertAnswer::plan_index), stored as
  // "plan_index"; -1 when not recorded (older demos) or the reference had replanned.
  int plan_index = -1;
  KeyframeAction ToAction() const;
  bool operator==(const DemoLabel& other) const {
    return tcp_position == other.tcp_position &&
           tcp_quaternion.coeffs() == other.tcp_quaternion.coeffs() &&
           gripper_open == other.gripper_open && ignore_collisions == other.ignore_collisions &&
           plan_index == other.plan_index;
  }
};

struct DemoObservationRef {
  std::string dir;    // relative to the episode folder, e.g. "obs_0003"
  int step = 0;       // physics steps since the start; observation 0 is step 0
  int keyframe = -1;  // the keyframe rendered here, -1 for the start and --every frames
  // The action to learn from this state when recorded (perturbed episodes); otherwise the
  // next keyframe's (policy/training_data.h). An observation after the task is done has none.
  std::optional<DemoLabel> label;
  bool operator==(const DemoObservationRef&) const = default;
};

struct DemoEpisode {
  std::filesystem::path dir;  // the episode folder; set by the reader, not stored
  std::string task;
  Variant variant = Variant::kCanonical;
  uint64_t seed = 0;
  std::string language;
  bool success = false;
  std::string reason;
  int steps = 0;  // physics steps of the whole episode (240 Hz)
  int camera_size_px = 192;
  int every = 0;                    // observations also every `every` steps; 0 = keyframes only
  ExpertPerturbation perturbation;  // how the executed actions were perturbed (none: 0)
  // The policy whose actions were executed, the expert labelling every observation (DemoOptions::
  // policy); empty: the expert's own (possibly perturbed) actions.
  std::string policy;
  int expert_revision = 1;     // TaskSpec::expert_revision() of the expert that planned it
  int expert_actions = 0;      // planned keyframe actions, detours included
  std::string expert_failure;  // the first motion that failed, empty when none did
  std::vector<DemoKeyframe> keyframes;
  std::vector<DemoObservationRef> observations;

  // Equal content (dir excluded).
  bool SameContent(const DemoEpisode& other) const;
};

// meta.json text (deterministic: fixed key order, no timestamps) and its parser. The parser
// throws InputError("<source_name>: <problem>") on bad JSON or a missing/mistyped field.
std::string DemoEpisodeJson(const DemoEpisode& episode);
DemoEpisode ParseDemoEpisodeJson(const std::string& text, const std::string& source_name);

// DIR/<task>/<variant>/episode_<seed>.
std::filesystem::path EpisodeDir(const std::filesystem::path& root, const std::string& task,
                                 Variant variant, uint64_t seed);

struct DemoOptions {
  int camera_size_px = 192;
  int every = 0;  // also render every K-th physics step; 0 = start and keyframes only
  // Noise on the executed actions, with every observation labelled by the expert's reference
  // (scenes/expert.h); probability 0: the scripted plan.
  ExpertPerturbation perturbation;
  // Policy-driven episodes (DAgger): when `choose_for_episode` is set, it is called once per
  // episode with the scene just built and returns what executes each action (scenes/expert.h);
  // the expert's reference labels every observation, as with perturbation. `policy` names the
  // policy in meta.json; `policy_run` ends the runs (its max_actions, tolerance, stops).
  std::string policy;
  std::function<ExecutedActionChooser(const TaskScene& task_scene)> choose_for_episode;
  RelabelledRunOptions policy_run;
  SceneOptions scene;  // camera_size_px is taken from above
};

// The valid finished episode on disk, or nullopt when there is none (or it is broken: it will
// be redone). Throws InputError when it was recorded with a different size or --every.
std::optional<DemoEpisode> FindFinishedEpisode(const std::filesystem::path& root,
                                               const std::string& task, Variant variant,
                                               uint64_t seed, const DemoOptions& options);

struct RecordResult {
  DemoEpisode episode;
  bool skipped = false;  // was already on disk, finished
  double seconds = 0;    // wall time of this call
};

// Records expert episodes into a dataset folder. Holds one EGL context for all episodes (a
// renderer per episode, since each scene has its own render model); create it after any fork.
class DemoRecorder {
 public:
  DemoRecorder(std::filesystem::path root, DemoOptions options);

  // Records one episode, or returns the finished one already on disk (skipped = true). A
  // leftover "episode_<seed>.partial" or an invalid finished folder is redone. Throws
  // InputError when the episode on disk was recorded with a different size or --every.
  RecordResult Record(const std::string& task, Variant variant, uint64_t seed);

  // Called with "observation" after each observation folder is written and with "meta" just
  // before the finished folder is renamed into place (the tests kill the process there).
  std::function<void(const std::string& event)> hook_for_testing;

 private:
  std::filesystem::path root_;
  DemoOptions options_;
  std::shared_ptr<EglContext> context_;  // created on first use
};

// Attempts and successes per task and variant; episodes are keyed by (task, variant, seed), so
// setting the same episode twice counts once.
class DatasetSummary {
 public:
  void Set(const DemoEpisode& episode);
  // {"format", "attempts", "successes", "tasks": {task: {variant: {"attempts", "successes",
  // "failed_seeds"}}}}, sorted by name and seed.
  std::string ToJson() const;
  int attempts() const { return static_cast<int>(success_.size()); }
  int successes() const;

 private:
  std::map<std::tuple<std::string, std::string, uint64_t>, bool> success_;
};

// Writes DIR/summary.json atomically.
void WriteDatasetSummary(const std::filesystem::path& root, const DatasetSummary& summary);

// One part in segments.json.
struct SegmentInfo {
  uint32_t id = 0;
  std::string name;
  std::string object;
  std::string role;
  bool operator==(const SegmentInfo&) const = default;
};

// One observation read back: cameras (K, world_from_camera; near/far are not stored), frames
// (rgb, depth in metres from the millimetre PNG, part ids) in cameras.json order, and the
// segments.
struct DemoObservation {
  std::vector<Camera> cameras;
  std::vector<RgbdFrame> frames;
  std::vector<SegmentInfo> segments;
};

// Reads an observation folder in `gos render` format. Throws InputError("<file>: <problem>").
DemoObservation ReadObservation(const std::filesystem::path& dir);

// Only its cameras.json (no image is decoded), as ReadObservation reads it.
std::vector<Camera> ReadObservationCameras(const std::filesystem::path& dir);

// Broken episodes are reported, not thrown, so one bad episode does not hide the others.
struct EpisodeListing {
  std::vector<DemoEpisode> episodes;  // sorted by task, variant, seed
  std::vector<std::string> errors;    // "<episode folder>: <file>: <problem>", one per episode
};

class DatasetReader {
 public:
  // Throws InputError when `root` is not a folder.
  explicit DatasetReader(std::filesystem::path root);
  const std::filesystem::path& root() const { return root_; }

  // Every finished episode (".partial" folders are in progress and skipped). Each is loaded
  // with LoadEpisode; with `check_images` every PNG is decoded too (slow: use for validation).
  EpisodeListing ListEpisodes(bool check_images = false) const;

  // Parses the episode's meta.json only (what replay needs). Throws InputError naming the
  // episode folder and the file.
  static DemoEpisode LoadMeta(const std::filesystem::path& episode_dir);
  // Loads meta.json and checks that every observation's files exist (with `check_images`,
  // that they decode with the right size and format). Throws InputError naming the episode
  // folder and the file.
  static DemoEpisode LoadEpisode(const std::filesystem::path& episode_dir,
                                 bool check_images = false);
  // Observation `index` of an episode; throws InputError naming the episode and the file.
  static DemoObservation LoadObservation(const DemoEpisode& episode, int index);

 private:
  std::filesystem::path root_;
};

// One line per task whose episodes were planned by an expert revision other than the task's
// current one (TaskSpec::expert_revision), or by several, e.g. "close_grill: 190 episodes by
// expert revision 1, 192 by revision 2 (the current is 2)". gos demos refuses to mix revisions
// in one folder; this catches folders assembled by hand. Unregistered tasks are left out.
std::vector<std::string> ExpertRevisionMismatches(const std::vector<DemoEpisode>& episodes);

struct ReplayResult {
  SuccessCheck check;
  int steps = 0;             // physics steps of the replay
  int actions_executed = 0;  // keyframes executed (stops at an unreachable one)
  std::string failure;       // the first motion failure, empty when none
};

// Re-executes the recorded keyframes (TCP pose, then gripper) through MotionExecutor in a
// fresh scene of the same task, variant and seed, then runs CheckEpisode.
ReplayResult ReplayEpisode(const DemoEpisode& episode, const SceneOptions& options = {});

}  // namespace gos
