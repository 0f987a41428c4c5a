// Closed-loop evaluation in the simulator (DESIGN.md "policy/", issue 5 item 3), torch-free.
//
//   1. Actions: an ActionSource proposes the next keyframe action for the scene's current state:
//      the policy (PolicyActionSource: render, segments, Infer, decode) or a recorded action
//      list (RecordedActionSource: a demo's keyframes, the expert's plan) -- the same loop runs
//      both, which is how the loop itself is tested.
//   2. The loop (RunEvalEpisode): MakeTaskScene(task, variant, seed), then up to max_steps
//      keyframe steps: propose, execute with the engine's MotionExecutor (IK with restarts from
//      the current configuration for the goal, a straight TCP line, the gripper, a settle;
//      physics at 240 Hz with the grasp rule), CheckEpisode after each step, stop at success.
//   3. Episode lists and shards (PlanEvalEpisodes, ParseShard, SelectShard).
//   4. Aggregates with a 95% Wilson score interval (Aggregate, WilsonInterval).
//   5. results.json (policy/eval_results.cc): writer, reader, merge of shards
//      (EvalResultsJson, ParseEvalResultsJson, MergeEvalResults, WriteEvalResults).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/egl_context.h"
#include "engine/motion_executor.h"
#include "engine/renderer.h"
#include "policy/network.h"
#include "policy/trace.h"
#include "scenes/dataset.h"
#include "scenes/expert_reference.h"
#include "scenes/task_scene.h"

namespace gos {

// ---- 1. Action sources ------------------------------------------------------------------------

// One proposed keyframe action, and (policy sources only) what the policy saw and produced.
// The pointers stay valid until the source's next NextAction or BeginEpisode call.
struct ProposedAction {
  KeyframeAction action;
  const PolicySample* sample = nullptr;
  const PolicySampleOutput* output = nullptr;
};

// Where an episode's actions come from. One source runs one episode at a time.
class ActionSource {
 public:
  virtual ~ActionSource() = default;
  // Called once per episode, after the scene is built and settled.
  virtual void BeginEpisode(const TaskScene& task_scene) = 0;
  // The action for keyframe step `step` (0-based) from the scene's current state; nullopt when
  // the source has no more actions (a recorded list ran out).
  virtual std::optional<ProposedAction> NextAction(const TaskScene& task_scene, int step) = 0;
  // "gos", "recorded", ...: what results.json calls the source when there is no checkpoint.
  virtual std::string name() const = 0;
};

// The policy's action as the executor's: TCP at target_W with the quaternion's orientation
// (normalised), gripper and collision flag.
KeyframeAction KeyframeActionFromPolicy(const PolicyAction& action);

// Replaces the decoded rotation of `output` (per-axis argmaxes) by the first of the most
// probable bin combinations, each with its half-turned twin, that the arm can reach at the
// target from its current joints (policy/rotation_decode.h); the best one if none can.
void DecodeReachableRotationInPlace(const PandaRobot& panda, int rotation_bins,
                                    PolicySampleOutput* output);

struct PolicySourceOptions {
  std::string segments = "parts";  // parts | auto (vlm always filters parts; default/clip: grid)
  bool record_blocks = false;      // PolicyForwardOptions::record_blocks (for traces)
};

// Renders the observation (a renderer per episode, one EGL context for all), builds the
// PolicySample (policy/observation.h), runs Policy::Infer and decodes the action. With a
// coarse-to-fine config (ModelConfig::fine_zoom > 0) a second Infer reads the fine windows
// around the first pass's target (MakeFineSample) and its output is the action; the proposed
// sample and output are then the second pass's (its views are the windows). The policy is
// borrowed and must outlive the source.
class PolicyActionSource : public ActionSource {
 public:
  PolicyActionSource(const Policy& policy, PolicySourceOptions options = {});
  ~PolicyActionSource() override;
  void BeginEpisode(const TaskScene& task_scene) override;
  std::optional<ProposedAction> NextAction(const TaskScene& task_scene, int step) override;
  std::string name() const override;
  // Warnings of the forward passes so far (e.g. clip without relevance maps), each once.
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  const Policy& policy_;
  PolicySourceOptions options_;
  std::string segment_source_;
  std::shared_ptr<EglContext> context_;  // created on first use
  std::unique_ptr<Renderer> renderer_;   // for the current episode's render model
  std::vector<PolicySample> batch_;      // one sample: Infer's input without a copy
  PolicyOutput output_;
  std::vector<std::string> warnings_;
};

// Replays a fixed list of keyframe actions, the same list for every episode.
class RecordedActionSource : public ActionSource {
 public:
  explicit RecordedActionSource(std::vector<KeyframeAction> actions);
  // The recorded keyframes' actions (DemoKeyframe::ToAction: the commanded TCP target).
  static RecordedActionSource FromDemo(const DemoEpisode& episode);
  void BeginEpisode(const TaskScene& task_scene) override;
  std::optional<ProposedAction> NextAction(const TaskScene& task_scene, int step) override;
  std::string name() const override { return "recorded"; }

 private:
  std::vector<KeyframeAction> actions_;
};

// The scripted expert's plan (PlanExpertWithDetours) for each episode's start state, replayed
// as a recorded list: what the loop achieves with expert actions (the executor's ceiling).
class ExpertActionSource : public ActionSource {
 public:
  void BeginEpisode(const TaskScene& task_scene) override;
  std::optional<ProposedAction> NextAction(const TaskScene& task_scene, int step) override;
  std::string name() const override { return "expert"; }

 private:
  std::vector<KeyframeAction> plan_;
};

// The expert's reference action from the current state (scenes/expert_reference.h) passed
// through the policy's output encoding and decoding: its target as label-shaped heatmaps (a
// Gaussian of kHeatmapSigmaCells cells at its projection) in the first translation_views
// cameras, decoded by back-projection and the sub-cell refinement (policy/backproject.h); its
// rotation as one-hot logits over rotation_bins bins (canonical under the gripper's symmetry),
// decoded jointly with reachability; gripper and collision flag as they are. What a perfect
// network would achieve: the ceiling the encoding leaves. With noise_m, Gaussian noise of that
// standard deviation per axis is added to the decoded target (how precise must a policy be?).
struct OracleOptions {
  int heatmap_size = 48;
  int workspace_grid = 32;
  int rotation_bins = 72;
  int translation_views = 5;
  double noise_m = 0;
  uint64_t seed = 0;
};

class OracleActionSource : public ActionSource {
 public:
  explicit OracleActionSource(OracleOptions options = {}) : options_(options) {}
  void BeginEpisode(const TaskScene& task_scene) override;
  std::optional<ProposedAction> NextAction(const TaskScene& task_scene, int step) override;
  std::string name() const override { return "oracle"; }

 private:
  OracleOptions options_;
  std::optional<ExpertReference> reference_;
  std::optional<KeyframeAction> executed_;  // the previous step's action
  uint64_t episode_seed_ = 0;
};

// ---- 2. The closed loop -----------------------------------------------------------------------

struct EvalEpisodeSpec {
  std::string task;
  Variant variant = Variant::kCanonical;
  uint64_t seed = 0;
  bool operator==(const EvalEpisodeSpec&) const = default;
};

struct EvalEpisodeResult {
  std::string task;
  Variant variant = Variant::kCanonical;
  uint64_t seed = 0;
  bool success = false;
  // Success: the check's reason ("door opened to 1.31 rad (needs > 1.20)"). Failure, one of:
  //   "step K: unreachable pose (target x, y, z m)"   -- ends the episode at once
  //   "step K: non-finite target pose"                -- likewise
  //   "step K: knocked constraint object 'NAME' (moved 3.1 cm)" -- likewise: it cannot succeed
  //   "no success after N steps: <check reason>"      -- the step limit
  //   "actions ran out after N steps: <check reason>" -- a recorded source
  std::string reason;
  int steps = 0;          // keyframe steps executed (an unreachable one counts: it was tried)
  int physics_steps = 0;  // 240 Hz steps of the episode, the settle excluded
  double wall_s = 0;      // all of it: scene building, render, policy and physics
  double action_s = 0;    // in the source: render, segments, policy forward
  double execute_s = 0;   // in the executor: IK and physics
  bool operator==(const EvalEpisodeResult&) const = default;
};

// How a step's proposed action compares with the scripted expert's reference from the same
// state (scenes/expert_reference.h), and what the executor made of it: `gos diagnose`.
struct StepDiagnosis {
  bool has_reference = false;   // false: the expert had nothing left to do (phase "done")
  KeyframeAction reference;     // the expert's next keyframe from the step's state
  std::string reference_phase;  // "plan", "replan" or "done"
  int reference_plan_index = -1;
  double translation_error_m = 0;  // |proposed - reference| target positions
  double rotation_error_rad = 0;   // counting the gripper's half-turn symmetry
  bool gripper_agrees = true;
  bool collision_agrees = true;
  // What the executor did with the proposed action: "reached", "off by N mm", "unreachable",
  // "non-finite", "knocked 'NAME'"; with a held part "reached" means the nearest pose on its
  // joint's path (MotionResult::off_path_m says how far the target was from it).
  std::string executor;
  double executor_error_m = 0;  // the TCP's distance from the move's goal at the end
  // The same action as the step before (5 mm, 0.05 rad, same gripper) and nothing in the scene
  // moved (TCP and every object joint or free body: 5 mm, 0.01 rad): the policy repeats itself.
  bool stuck = false;
};

// One executed keyframe step, for traces and recordings (`gos record`).
struct EvalStep {
  int step = 0;  // 0-based
  ProposedAction proposed;
  MotionResult motion;
  SuccessCheck check;       // after the step
  StepDiagnosis diagnosis;  // the reference only with EvalOptions::reference
};

// What a step's trace records of it (policy/trace.h TraceStepResult): the diagnosis and the
// task's check after the step.
TraceStepResult StepResultForTrace(const EvalStep& step);

// The camera size a policy's observations are rendered at by default (gos eval, record,
// diagnose): the demos' size; segments are found there and the views then shrunk to the
// network's image size, as in training.
inline constexpr int kPolicyRenderSizePx = 192;

// The camera size of the demos a checkpoint was trained on: "camera_size_px" of its training
// record (LoadedCheckpoint::meta.training_json), which gos train writes when every episode has
// the same size; 0 when the record does not say (checkpoints written before it did).
int TrainedCameraSizePx(const std::string& training_json);

// The camera size a policy's episodes render at: `requested_px` when one was asked for (> 0),
// else the size of the demos it was trained on (`trained_px` > 0), else kPolicyRenderSizePx. A
// policy evaluated at another size than its demos' sees other segments (more small parts pass
// the minimum area at 192 px than at 96) than it was trained on.
int PolicyCameraSizePx(int requested_px, int trained_px);

// A policy's step is judged against the expert's reference with one tolerance: a step whose
// target is further than it from the reference's fails (policy/diagnosis.h), and a via pose
// reached within it counts as done, so the reference moves on rather than asking for it again
// (with the expert's own 2 cm a policy 25 mm off a pre-grasp that moved on to the grasp was
// judged against the pre-grasp: a "gripper" failure that was the grasp's precision).
inline constexpr ReferenceTolerance kPolicyStepTolerance{0.03, 0.35};  // 3 cm, 20 deg

struct EvalOptions {
  int max_steps = 25;  // keyframe steps per episode
  // Ask the scripted expert for its next keyframe before every step (EvalStep::diagnosis).
  bool reference = false;
  ReferenceTolerance reference_tolerance = kPolicyStepTolerance;
  SceneOptions scene;  // camera_size_px: the observation size (192: the demos' default)
  MotionOptions motion;
  // Called after every executed step (the scene as the step left it).
  std::function<void(const TaskScene& task_scene, const EvalStep& step)> on_step;
  // Called after every 240 Hz physics step of the executor (the settle before the first step
  // excluded), with the episode's count of them so far (1, 2, ...): `gos record`'s motion frames.
  std::function<void(const TaskScene& task_scene, int physics_steps)> on_physics_step;
};

// Runs one episode. Throws InputError for an unknown task; everything that happens in the
// simulator is a result, not an error.
EvalEpisodeResult RunEvalEpisode(const EvalEpisodeSpec& spec, ActionSource& source,
                                 const EvalOptions& options = {});

// ---- 3. Episode lists and shards --------------------------------------------------------------

// For each task in order, seeds seed .. seed + episodes_per_task - 1.
std::vector<EvalEpisodeSpec> PlanEvalEpisodes(const std::vector<std::string>& tasks,
                                              Variant variant, int episodes_per_task,
                                              uint64_t seed);

// Shard I of N: the episodes at positions I, I + N, I + 2N, ... of the plan (0 <= I < N), so
// every shard gets a mix of tasks and N shards together hold each episode exactly once.
struct Shard {
  int index = 0;
  int count = 1;
};
// "I/N" with 0 <= I < N; throws InputError("--shard: ...") otherwise ("2/2", "a/b", "0/0").
Shard ParseShard(const std::string& text);
std::vector<EvalEpisodeSpec> SelectShard(const std::vector<EvalEpisodeSpec>& plan, Shard shard);

// ---- 4. Aggregates ----------------------------------------------------------------------------

// The Wilson score interval for `successes` of `trials` at normal quantile z (1.96: 95%):
//   center = (p + z^2 / 2n) / (1 + z^2 / n),
//   half   = z / (1 + z^2 / n) * sqrt(p (1 - p) / n + z^2 / 4n^2),   p = successes / n,
// clamped to [0, 1]. Unlike p +- z sqrt(p (1 - p) / n) it is not empty at 0 or n successes.
// trials = 0 gives [0, 1].
std::pair<double, double> WilsonInterval(int successes, int trials, double z = 1.959963984540054);

struct SuccessStats {
  int episodes = 0;
  int successes = 0;
  double success_rate = 0;             // successes / episodes; 0 when there are none
  double ci95_low = 0, ci95_high = 1;  // WilsonInterval
  double mean_wall_s = 0;
};
SuccessStats Aggregate(const std::vector<EvalEpisodeResult>& episodes);

// ---- 5. results.json --------------------------------------------------------------------------

inline constexpr const char* kEvalResultsFormat = "gos-eval-1";

// What one `gos eval` run (or a merge) produced. JSON layout (EvalResultsJson):
//   {"format": "gos-eval-1", "model": "gos", "config": "small", "checkpoint": "...",
//    "shard": "0/1" (a merge: "merged"), "max_steps": 25, "camera_size_px": 192,
//    "sweep": {"tasks": [...], "variant": "canonical", "episodes_per_task": 30, "seed": 1000},
//    "episodes": [{"task", "variant", "seed", "success", "reason", "steps", "physics_steps",
//                  "wall_s", "action_s", "execute_s"}, ...],                       sorted by task
//                  (paper order), variant, seed
//    "aggregates": {"overall": S, "mean_task_success_rate": r, "tasks": {task: S, ...},
//                   "variants": {variant: {"overall": S, "tasks": {task: S, ...}}, ...}}}
// where S = {"episodes", "successes", "success_rate", "ci95": [low, high], "mean_wall_s"} and
// mean_task_success_rate is the unweighted mean of the tasks' rates (the paper's average).
// The sweep a run (or a merge) covers: PlanEvalEpisodes(tasks, variant, episodes_per_task,
// seed), of which `shard` holds a part.
struct EvalSweep {
  std::vector<std::string> tasks;
  Variant variant = Variant::kCanonical;
  int episodes_per_task = 0;
  uint64_t seed = 0;
  bool operator==(const EvalSweep&) const = default;
};

struct EvalResults {
  std::string model;       // the variant's name ("gos") or the source's
  std::string config;      // "small", "paper"; empty for a recorded source
  std::string checkpoint;  // as given
  std::string shard = "0/1";
  std::optional<EvalSweep> sweep;  // absent in files written before it was recorded
  int max_steps = 25;
  int camera_size_px = 192;
  // False while a run is under way: gos eval rewrites its file after every episode and a
  // rerun of the same sweep resumes from it (JSON "complete"; files without it are complete).
  // Merges refuse incomplete files.
  bool complete = true;
  std::vector<EvalEpisodeResult> episodes;
};

// The episodes of `results` are exactly the plan's (any order).
bool HoldsThePlan(const EvalResults& results, const std::vector<EvalEpisodeSpec>& plan);

// Sorts episodes by task (AllTasks() order, unknown names after, by name), variant, seed.
void SortEpisodes(std::vector<EvalEpisodeResult>* episodes);

std::string EvalResultsJson(const EvalResults& results);
// Throws InputError("<source_name>: <problem>") for bad JSON, another format, or a missing or
// mistyped field; the aggregates are not read (they are recomputed).
EvalResults ParseEvalResultsJson(const std::string& text, const std::string& source_name);
// Reads and parses a file; InputError names the file.
EvalResults ReadEvalResults(const std::filesystem::path& path);
// Written atomically; InputError when the folder is not writable.
void WriteEvalResults(const std::filesystem::path& path, const EvalResults& results);

// Joins the shards of one sweep: the episodes of all, sorted; shard "merged". Throws InputError
// naming the sources for an episode (task, variant, seed) or a shard in two of them; for
// results of different models, configs, checkpoints, sweeps, max_steps or camera sizes; for a
// part that is not a shard ("merged"), shards of different counts or an incomplete set (0/2
// without 1/2); for an unknown task or more steps than max_steps; and, where the sweep is
// recorded, for an episode outside it or one of its episodes in no shard. `names[i]` names
// parts[i] in messages.
EvalResults MergeEvalResults(const std::vector<EvalResults>& parts,
                             const std::vector<std::string>& names);

}  // namespace gos
