#include "policy/evaluation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <tuple>

#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/file_io.h"
#include "base/json_limits.h"
#include "engine/held_joint_path.h"
#include "policy/observation.h"
#include "policy/rotation_decode.h"
#include "policy/training.h"
#include "policy/training_data.h"
#include "scenes/expert.h"
#include "scenes/expert_reference.h"
#include "scenes/task.h"
#include "scenes/variants.h"

namespace gos {

// ---- 1. Action sources ------------------------------------------------------------------------

KeyframeAction KeyframeActionFromPolicy(const PolicyAction& action) {
  KeyframeAction keyframe;
  Eigen::Quaterniond q(action.quaternion_xyzw[3], action.quaternion_xyzw[0],
                       action.quaternion_xyzw[1], action.quaternion_xyzw[2]);
  // A zero quaternion cannot come from the decoder; keep the identity rather than NaNs.
  if (q.norm() > 1e-12)
    q.normalize();
  else
    q = Eigen::Quaterniond::Identity();
  keyframe.X_WorldTcp = Eigen::Isometry3d::Identity();
  keyframe.X_WorldTcp.linear() = q.toRotationMatrix();
  keyframe.X_WorldTcp.translation() = action.target_W;
  keyframe.gripper_open = action.gripper_open;
  keyframe.ignore_collisions = action.ignore_collisions;
  return keyframe;
}

void DecodeReachableRotationInPlace(const PandaRobot& panda, int rotation_bins,
                                    PolicySampleOutput* output) {
  const std::vector<RotationCandidate> candidates =
      TopRotationCandidates(output->rotation_logits, rotation_bins, /*per_axis=*/2);
  const Eigen::Isometry3d X_BaseWorld = panda.X_WorldBase().inverse();
  const Eigen::VectorXd q_now = panda.arm_positions();
  const Eigen::Vector3d target_W = output->action.target_W;
  // A held part moves the hand along its joint's path (engine/held_joint_path.h): there the
  // target's own reachability is not the question, so the best combination is taken.
  const bool holding = panda.grasped().has_value();
  const DecodedRotation decoded =
      DecodeReachableRotation(candidates, [&](const Eigen::Quaterniond& rotation_W) {
        if (holding) return true;
        Eigen::Isometry3d X_WorldTcp = Eigen::Isometry3d::Identity();
        X_WorldTcp.linear() = rotation_W.toRotationMatrix();
        X_WorldTcp.translation() = target_W;
        return panda.arm().SolveIk(X_BaseWorld * X_WorldTcp, q_now).success;
      });
  PolicyAction& action = output->action;
  const RotationCandidate& chosen = candidates[std::max(decoded.candidate, 0)];
  action.rotation_bins = chosen.bins;
  for (int axis = 0; axis < 3; ++axis) {
    action.euler_xyz_deg[axis] = chosen.bins[axis] * 360.0 / rotation_bins - 180.0;
  }
  const Eigen::Quaterniond& q = decoded.rotation_W;
  action.quaternion_xyzw = Eigen::Vector4d(q.x(), q.y(), q.z(), q.w());
  action.rotation_twin = decoded.twin;
  action.rotation_candidate = decoded.candidate;
}

PolicyActionSource::PolicyActionSource(const Policy& policy, PolicySourceOptions options)
    : policy_(policy), options_(std::move(options)) {
  if (options_.segments != "parts" && options_.segments != "auto") {
    throw InputError("unknown segment source '" + options_.segments + "' (known: parts, auto)");
  }
  segment_source_ = SegmentSourceFor(policy_.variant(), options_.segments);
}

PolicyActionSource::~PolicyActionSource() = default;

void PolicyActionSource::BeginEpisode(const TaskScene& task_scene) {
  // Each scene has its own render model; the EGL context is shared by all episodes.
  renderer_.reset();
  if (!context_) context_ = EglContext::Create();
  renderer_ = Renderer::Create(task_scene.scene->render_model(), context_);
}

std::optional<ProposedAction> PolicyActionSource::NextAction(const TaskScene& task_scene,
                                                             int step) {
  GOS_CHECK(renderer_ != nullptr);
  SegmentOptions segment_options;
  segment_options.max_segments = policy_.config().max_segments;
  batch_.resize(1);
  batch_[0] = MakePolicySample(*task_scene.scene, task_scene, policy_.variant(), segment_source_,
                               *renderer_, segment_options, policy_.config().image_size_px);
  PolicyForwardOptions forward;
  forward.record_blocks = options_.record_blocks;
  output_ = policy_.Infer(batch_, forward);
  for (const std::string& warning : output_.warnings) {
    if (std::find(warnings_.begin(), warnings_.end(), warning) == warnings_.end()) {
      warnings_.push_back(warning);
    }
  }
  DecodeReachableRotationInPlace(task_scene.scene->panda(), policy_.config().rotation_bins,
                                 &output_.samples[0]);
  ProposedAction proposed;
  proposed.action = KeyframeActionFromPolicy(output_.samples[0].action);
  proposed.sample = &batch_[0];
  proposed.output = &output_.samples[0];
  return proposed;
}

std::string PolicyActionSource::name() const { return ModelVariantName(policy_.variant()); }

RecordedActionSource::RecordedActionSource(std::vector<KeyframeAction> actions)
    : actions_(std::move(actions)) {}

RecordedActionSource RecordedActionSource::FromDemo(const DemoEpisode& episode) {
  std::vector<KeyframeAction> actions;
  actions.reserve(episode.keyframes.size());
  for (const DemoKeyframe& keyframe : episode.keyframes) actions.push_back(keyframe.ToAction());
  return RecordedActionSource(std::move(actions));
}

void RecordedActionSource::BeginEpisode(const TaskScene&) {}

std::optional<ProposedAction> RecordedActionSource::NextAction(const TaskScene&, int step) {
  if (step < 0 || step >= static_cast<int>(actions_.size())) return std::nullopt;
  ProposedAction proposed;
  proposed.action = actions_[step];
  return proposed;
}

void ExpertActionSource::BeginEpisode(const TaskScene& task_scene) {
  plan_ = PlanExpertWithDetours(task_scene);
}

std::optional<ProposedAction> ExpertActionSource::NextAction(const TaskScene&, int step) {
  if (step < 0 || step >= static_cast<int>(plan_.size())) return std::nullopt;
  ProposedAction proposed;
  proposed.action = plan_[step];
  return proposed;
}

void OracleActionSource::BeginEpisode(const TaskScene& task_scene) {
  reference_.emplace(task_scene);
  executed_.reset();
  episode_seed_ = MixSeed(options_.seed, task_scene.episode.seed);
}

std::optional<ProposedAction> OracleActionSource::NextAction(const TaskScene& task_scene,
                                                             int step) {
  GOS_CHECK(reference_.has_value());
  const ExpertAnswer answer = reference_->Next(task_scene, executed_ ? &*executed_ : nullptr);
  if (!answer.action) return std::nullopt;
  const KeyframeAction& truth = *answer.action;
  // Translation: label-shaped heatmaps, back-projected and refined.
  const std::vector<Camera> all = task_scene.scene->Cameras();
  const std::vector<Camera> cameras(all.begin(), all.begin() + options_.translation_views);
  std::vector<std::vector<float>> heatmaps;
  for (const Camera& camera : cameras) {
    const auto xy =
        HeatmapTargetCoordinates(camera, options_.heatmap_size, truth.X_WorldTcp.translation());
    heatmaps.push_back(
        xy ? GaussianHeatmap(options_.heatmap_size, (*xy)[0], (*xy)[1])
           : std::vector<float>(options_.heatmap_size * options_.heatmap_size,
                                1.0f / (options_.heatmap_size * options_.heatmap_size)));
  }
  const WorkspaceBox box;
  const BackProjection coarse =
      BackProjectHeatmaps(cameras, heatmaps, options_.heatmap_size, box, options_.workspace_grid);
  PolicySampleOutput output;
  output.action.target_W = RefineBackProjection(cameras, heatmaps, options_.heatmap_size, box,
                                                options_.workspace_grid, coarse)
                               .target_W;
  if (options_.noise_m > 0) {
    std::mt19937_64 rng(MixSeed(episode_seed_, static_cast<uint64_t>(step)));
    std::normal_distribution<double> normal(0, options_.noise_m);
    for (int axis = 0; axis < 3; ++axis) output.action.target_W[axis] += normal(rng);
  }
  // Rotation: one-hot logits of the canonical label's bins, decoded as the policy's are.
  const std::array<int, 3> bins = RotationBinsFromQuaternion(
      CanonicalGripperRotation(Eigen::Quaterniond(truth.X_WorldTcp.linear())),
      options_.rotation_bins);
  output.rotation_logits.assign(3 * options_.rotation_bins, -20.0f);
  for (int axis = 0; axis < 3; ++axis) {
    output.rotation_logits[axis * options_.rotation_bins + bins[axis]] = 20.0f;
  }
  DecodeReachableRotationInPlace(task_scene.scene->panda(), options_.rotation_bins, &output);
  output.action.gripper_open = truth.gripper_open;
  output.action.ignore_collisions = truth.ignore_collisions;
  ProposedAction proposed;
  proposed.action = KeyframeActionFromPolicy(output.action);
  executed_ = proposed.action;
  return proposed;
}

// ---- 2. The closed loop -----------------------------------------------------------------------

namespace {

std::string FormatTarget(const Eigen::Vector3d& p_W) {
  char text[96];
  std::snprintf(text, sizeof(text), "target %.3f, %.3f, %.3f m", p_W.x(), p_W.y(), p_W.z());
  return text;
}

// What "nothing moved" compares: the TCP, and every other body's root position and joints.
struct SceneState {
  Eigen::Vector3d p_WorldTcp = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> roots;
  std::vector<Eigen::VectorXd> joints;
};

SceneState CaptureSceneState(const Scene& scene) {
  SceneState state;
  state.p_WorldTcp = scene.panda().X_WorldTcp().translation();
  const PhysicsWorld& world = scene.world();
  for (BodyId body = 0; body < world.num_bodies(); ++body) {
    if (body == scene.panda().body()) continue;
    state.roots.push_back(world.GetRootPose(body).translation());
    state.joints.push_back(world.GetJointPositions(body));
  }
  return state;
}

bool NothingMoved(const SceneState& a, const SceneState& b) {
  if ((a.p_WorldTcp - b.p_WorldTcp).norm() > 0.005) return false;
  for (size_t i = 0; i < a.roots.size() && i < b.roots.size(); ++i) {
    if ((a.roots[i] - b.roots[i]).norm() > 0.005) return false;
    if (a.joints[i].size() == b.joints[i].size() && a.joints[i].size() > 0 &&
        (a.joints[i] - b.joints[i]).cwiseAbs().maxCoeff() > 0.01) {
      return false;
    }
  }
  return true;
}

bool SameAction(const KeyframeAction& a, const KeyframeAction& b) {
  return (a.X_WorldTcp.translation() - b.X_WorldTcp.translation()).norm() <= 0.005 &&
         GripperSymmetricAngle(a.X_WorldTcp.linear(), b.X_WorldTcp.linear()) <= 0.05 &&
         a.gripper_open == b.gripper_open;
}

void CompareWithReference(const ExpertAnswer& answer, const KeyframeAction& proposed,
                          StepDiagnosis* diagnosis) {
  diagnosis->reference_phase = answer.phase;
  diagnosis->reference_plan_index = answer.plan_index;
  if (!answer.action) return;
  diagnosis->has_reference = true;
  diagnosis->reference = *answer.action;
  const KeyframeAction& reference = *answer.action;
  diagnosis->translation_error_m =
      (proposed.X_WorldTcp.translation() - reference.X_WorldTcp.translation()).norm();
  diagnosis->rotation_error_rad =
      GripperSymmetricAngle(proposed.X_WorldTcp.linear(), reference.X_WorldTcp.linear());
  diagnosis->gripper_agrees = proposed.gripper_open == reference.gripper_open;
  diagnosis->collision_agrees = proposed.ignore_collisions == reference.ignore_collisions;
}

std::string ExecutorOutcome(const MotionResult& motion) {
  if (motion.failure == "unreachable pose") return "unreachable";
  if (motion.failure == "non-finite target pose") return "non-finite";
  if (motion.reached) return "reached";
  return "off by " + std::to_string(static_cast<int>(motion.position_error_m * 1000 + 0.5)) + " mm";
}

}  // namespace

TraceStepResult StepResultForTrace(const EvalStep& step) {
  const StepDiagnosis& d = step.diagnosis;
  TraceStepResult result;
  if (d.has_reference) {
    TraceAction& reference = result.reference.emplace();
    reference.target_W = d.reference.X_WorldTcp.translation();
    Eigen::Quaterniond q(d.reference.X_WorldTcp.linear());
    q.normalize();
    if (q.w() < 0) q.coeffs() *= -1;
    reference.quaternion_xyzw = Eigen::Vector4d(q.x(), q.y(), q.z(), q.w());
    reference.euler_xyz_deg = EulerXyzDegFromQuaternion(q);
    reference.gripper_open = d.reference.gripper_open;
    reference.ignore_collisions = d.reference.ignore_collisions;
  }
  result.reference_phase = d.reference_phase;
  result.translation_error_mm = d.translation_error_m * 1000;
  result.rotation_error_deg = d.rotation_error_rad * 180 / M_PI;
  result.gripper_agrees = d.gripper_agrees;
  result.collision_agrees = d.collision_agrees;
  result.executor = d.executor;
  result.executor_error_mm = d.executor_error_m * 1000;
  result.stuck = d.stuck;
  result.check = step.check.reason;
  return result;
}

EvalEpisodeResult RunEvalEpisode(const EvalEpisodeSpec& spec, ActionSource& source,
                                 const EvalOptions& options) {
  GOS_CHECK(options.max_steps >= 1);
  const auto start = std::chrono::steady_clock::now();
  EvalEpisodeResult result;
  result.task = spec.task;
  result.variant = spec.variant;
  result.seed = spec.seed;

  TaskScene task_scene = MakeTaskScene(spec.task, spec.variant, spec.seed, options.scene);
  Scene& scene = *task_scene.scene;
  MotionExecutor executor(
      &scene.panda(),
      [&] {
        scene.Step();
        ++result.physics_steps;
        if (options.on_physics_step) options.on_physics_step(task_scene, result.physics_steps);
      },
      options.motion);
  source.BeginEpisode(task_scene);
  std::optional<ExpertReference> reference;
  if (options.reference) reference.emplace(task_scene);
  std::optional<KeyframeAction> previous_action;

  // Stages per step: observation => action (the source); action => joint targets, physics
  // (the executor); scene => check.
  bool ended = false;
  SuccessCheck check;
  for (int step = 0; step < options.max_steps && !ended; ++step) {
    std::optional<ExpertAnswer> answer;
    if (reference) {
      answer = reference->Next(task_scene, previous_action ? &*previous_action : nullptr);
    }
    const SceneState state_before = CaptureSceneState(scene);
    const auto before_action = std::chrono::steady_clock::now();
    std::optional<ProposedAction> proposed = source.NextAction(task_scene, step);
    const auto before_execute = std::chrono::steady_clock::now();
    result.action_s += std::chrono::duration<double>(before_execute - before_action).count();
    if (!proposed) {
      check = CheckEpisode(task_scene);
      result.reason = "actions ran out after " + std::to_string(step) + " steps: " + check.reason;
      ended = true;
      break;
    }
    EvalStep executed;
    executed.step = step;
    executed.proposed = *proposed;
    executed.motion = executor.Execute(proposed->action);
    result.execute_s +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - before_execute).count();
    ++result.steps;
    executed.check = CheckEpisode(task_scene);
    check = executed.check;
    StepDiagnosis& diagnosis = executed.diagnosis;
    if (answer) CompareWithReference(*answer, proposed->action, &diagnosis);
    diagnosis.executor = ExecutorOutcome(executed.motion);
    diagnosis.executor_error_m = executed.motion.position_error_m;
    const SuccessCheck undisturbed = CheckConstraintsUndisturbed(scene, task_scene.episode);
    if (!undisturbed.success) diagnosis.executor = undisturbed.reason;
    diagnosis.stuck = previous_action && SameAction(*previous_action, proposed->action) &&
                      NothingMoved(state_before, CaptureSceneState(scene));
    previous_action = proposed->action;
    if (options.on_step) options.on_step(task_scene, executed);
    const std::string& failure = executed.motion.failure;
    if (failure == "unreachable pose") {
      result.reason = "step " + std::to_string(step) + ": unreachable pose (" +
                      FormatTarget(proposed->action.X_WorldTcp.translation()) + ")";
      ended = true;
    } else if (failure == "non-finite target pose") {
      result.reason = "step " + std::to_string(step) + ": non-finite target pose";
      ended = true;
    } else if (check.success) {
      result.success = true;
      result.reason = check.reason;
      ended = true;
    } else if (!undisturbed.success) {
      // Knocked: the episode has failed whatever comes next (check.reason says what moved).
      result.reason = "step " + std::to_string(step) + ": " + check.reason;
      ended = true;
    }
  }
  if (!ended) {
    result.reason =
        "no success after " + std::to_string(options.max_steps) + " steps: " + check.reason;
  }
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

// ---- 3. Episode lists and shards --------------------------------------------------------------

std::vector<EvalEpisodeSpec> PlanEvalEpisodes(const std::vector<std::string>& tasks,
                                              Variant variant, int episodes_per_task,
                                              uint64_t seed) {
  std::vector<EvalEpisodeSpec> plan;
  for (const std::string& task : tasks) {
    for (int i = 0; i < episodes_per_task; ++i) {
      plan.push_back({task, variant, seed + static_cast<uint64_t>(i)});
    }
  }
  return plan;
}

Shard ParseShard(const std::string& text) {
  const std::string usage = "--shard: '" + text + "' is not I/N with 0 <= I < N (e.g. 0/4)";
  const size_t slash = text.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == text.size()) {
    throw InputError(usage);
  }
  const auto parse = [&](const std::string& part) {
    if (part.size() > 9 ||
        !std::all_of(part.begin(), part.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      throw InputError(usage);
    }
    return std::stoi(part);
  };
  Shard shard;
  shard.index = parse(text.substr(0, slash));
  shard.count = parse(text.substr(slash + 1));
  if (shard.count < 1 || shard.index >= shard.count) throw InputError(usage);
  return shard;
}

std::vector<EvalEpisodeSpec> SelectShard(const std::vector<EvalEpisodeSpec>& plan, Shard shard) {
  GOS_CHECK(shard.count >= 1 && shard.index >= 0 && shard.index < shard.count);
  std::vector<EvalEpisodeSpec> selected;
  for (size_t i = shard.index; i < plan.size(); i += shard.count) selected.push_back(plan[i]);
  return selected;
}

// ---- 4. Aggregates ----------------------------------------------------------------------------

std::pair<double, double> WilsonInterval(int successes, int trials, double z) {
  if (trials <= 0) return {0.0, 1.0};
  const double n = trials;
  const double p = static_cast<double>(successes) / n;
  const double z2 = z * z;
  const double denominator = 1 + z2 / n;
  const double center = (p + z2 / (2 * n)) / denominator;
  const double half = z / denominator * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n));
  return {std::max(0.0, center - half), std::min(1.0, center + half)};
}

SuccessStats Aggregate(const std::vector<EvalEpisodeResult>& episodes) {
  SuccessStats stats;
  double wall_s = 0;
  for (const EvalEpisodeResult& episode : episodes) {
    ++stats.episodes;
    if (episode.success) ++stats.successes;
    wall_s += episode.wall_s;
  }
  if (stats.episodes > 0) {
    stats.success_rate = static_cast<double>(stats.successes) / stats.episodes;
    stats.mean_wall_s = wall_s / stats.episodes;
  }
  std::tie(stats.ci95_low, stats.ci95_high) = WilsonInterval(stats.successes, stats.episodes);
  return stats;
}

// ---- 5. results.json --------------------------------------------------------------------------

namespace {

using Json = nlohmann::ordered_json;

int TaskOrder(const std::string& task) {
  const auto& tasks = AllTasks();
  for (size_t i = 0; i < tasks.size(); ++i) {
    if (tasks[i]->name() == task) return static_cast<int>(i);
  }
  return static_cast<int>(tasks.size());
}

Json StatsJson(const std::vector<EvalEpisodeResult>& episodes) {
  const SuccessStats stats = Aggregate(episodes);
  Json json;
  json["episodes"] = stats.episodes;
  json["successes"] = stats.successes;
  json["success_rate"] = stats.success_rate;
  json["ci95"] = {stats.ci95_low, stats.ci95_high};
  json["mean_wall_s"] = stats.mean_wall_s;
  return json;
}

// Episodes grouped by task, in the sorted episodes' order.
std::vector<std::pair<std::string, std::vector<EvalEpisodeResult>>> ByTask(
    const std::vector<EvalEpisodeResult>& sorted) {
  std::vector<std::pair<std::string, std::vector<EvalEpisodeResult>>> groups;
  for (const EvalEpisodeResult& episode : sorted) {
    auto it = std::find_if(groups.begin(), groups.end(),
                           [&](const auto& group) { return group.first == episode.task; });
    if (it == groups.end()) {
      groups.push_back({episode.task, {}});
      it = groups.end() - 1;
    }
    it->second.push_back(episode);
  }
  return groups;
}

Json TasksJson(const std::vector<EvalEpisodeResult>& sorted) {
  Json tasks = Json::object();
  for (const auto& [task, episodes] : ByTask(sorted)) tasks[task] = StatsJson(episodes);
  return tasks;
}

Json AggregatesJson(const std::vector<EvalEpisodeResult>& sorted) {
  Json aggregates;
  aggregates["overall"] = StatsJson(sorted);
  double rate_sum = 0;
  const auto groups = ByTask(sorted);
  for (const auto& group : groups) rate_sum += Aggregate(group.second).success_rate;
  aggregates["mean_task_success_rate"] = groups.empty() ? 0.0 : rate_sum / groups.size();
  aggregates["tasks"] = TasksJson(sorted);
  Json variants = Json::object();
  for (const Variant variant :
       {Variant::kCanonical, Variant::kChallenging, Variant::kChallengingTrain}) {
    std::vector<EvalEpisodeResult> of_variant;
    for (const EvalEpisodeResult& episode : sorted) {
      if (episode.variant == variant) of_variant.push_back(episode);
    }
    if (of_variant.empty()) continue;
    variants[VariantName(variant)] = {{"overall", StatsJson(of_variant)},
                                      {"tasks", TasksJson(of_variant)}};
  }
  aggregates["variants"] = variants;
  return aggregates;
}

// Field readers that name the source and the field.
const Json& Field(const Json& object, const char* name, const std::string& where) {
  if (!object.is_object() || !object.contains(name)) {
    throw InputError(where + ": missing field '" + name + "'");
  }
  return object[name];
}

std::string StringField(const Json& object, const char* name, const std::string& where) {
  const Json& value = Field(object, name, where);
  if (!value.is_string()) throw InputError(where + ": '" + name + "' is not a string");
  return value.get<std::string>();
}

int IntField(const Json& object, const char* name, const std::string& where) {
  const Json& value = Field(object, name, where);
  if (!value.is_number_integer() || value.get<int64_t>() < 0 ||
      value.get<int64_t>() > (int64_t{1} << 30)) {
    throw InputError(where + ": '" + name + "' is not a non-negative integer");
  }
  return value.get<int>();
}

double NonNegativeNumber(const Json& object, const char* name, const std::string& where) {
  const Json& value = Field(object, name, where);
  if (!value.is_number() || value.get<double>() < 0) {
    throw InputError(where + ": '" + name + "' is not a non-negative number");
  }
  return value.get<double>();
}

}  // namespace

void SortEpisodes(std::vector<EvalEpisodeResult>* episodes) {
  std::stable_sort(episodes->begin(), episodes->end(),
                   [](const EvalEpisodeResult& a, const EvalEpisodeResult& b) {
                     return std::make_tuple(TaskOrder(a.task), a.task, a.variant, a.seed) <
                            std::make_tuple(TaskOrder(b.task), b.task, b.variant, b.seed);
                   });
}

std::string EvalResultsJson(const EvalResults& results) {
  std::vector<EvalEpisodeResult> sorted = results.episodes;
  SortEpisodes(&sorted);
  Json json;
  json["format"] = kEvalResultsFormat;
  json["model"] = results.model;
  json["config"] = results.config;
  json["checkpoint"] = results.checkpoint;
  json["shard"] = results.shard;
  json["max_steps"] = results.max_steps;
  json["camera_size_px"] = results.camera_size_px;
  json["complete"] = results.complete;
  if (results.sweep) {
    json["sweep"] = {{"tasks", results.sweep->tasks},
                     {"variant", VariantName(results.sweep->variant)},
                     {"episodes_per_task", results.sweep->episodes_per_task},
                     {"seed", results.sweep->seed}};
  }
  Json episodes = Json::array();
  for (const EvalEpisodeResult& episode : sorted) {
    episodes.push_back({{"task", episode.task},
                        {"variant", VariantName(episode.variant)},
                        {"seed", episode.seed},
                        {"success", episode.success},
                        {"reason", episode.reason},
                        {"steps", episode.steps},
                        {"physics_steps", episode.physics_steps},
                        {"wall_s", episode.wall_s},
                        {"action_s", episode.action_s},
                        {"execute_s", episode.execute_s}});
  }
  json["episodes"] = episodes;
  json["aggregates"] = AggregatesJson(sorted);
  return json.dump(2) + "\n";
}

EvalResults ParseEvalResultsJson(const std::string& text, const std::string& source_name) {
  CheckJsonText(text, source_name);
  const Json json = Json::parse(text, nullptr, false);
  if (json.is_discarded()) throw InputError(source_name + ": not valid JSON");
  if (!json.is_object()) throw InputError(source_name + ": not a JSON object");
  const std::string format = StringField(json, "format", source_name);
  if (format != kEvalResultsFormat) {
    throw InputError(source_name + ": format '" + format + "', expected '" + kEvalResultsFormat +
                     "'");
  }
  EvalResults results;
  results.model = StringField(json, "model", source_name);
  results.config = StringField(json, "config", source_name);
  results.checkpoint = StringField(json, "checkpoint", source_name);
  results.shard = StringField(json, "shard", source_name);
  results.max_steps = IntField(json, "max_steps", source_name);
  results.camera_size_px = IntField(json, "camera_size_px", source_name);
  if (json.contains("complete")) {
    if (!json.at("complete").is_boolean()) {
      throw InputError(source_name + ": 'complete' is not true or false");
    }
    results.complete = json.at("complete").get<bool>();
  }
  if (json.contains("sweep")) {
    const std::string where = source_name + ": sweep";
    const Json& item = json["sweep"];
    if (!item.is_object()) throw InputError(where + ": not an object");
    EvalSweep sweep;
    const Json& tasks = Field(item, "tasks", where);
    if (!tasks.is_array() || tasks.empty()) throw InputError(where + ": 'tasks' is not a list");
    for (const Json& task : tasks) {
      if (!task.is_string()) throw InputError(where + ": 'tasks' holds a non-string");
      sweep.tasks.push_back(task.get<std::string>());
    }
    try {
      sweep.variant = ParseVariant(StringField(item, "variant", where));
    } catch (const InputError& error) {
      throw InputError(where + ": " + error.what());
    }
    sweep.episodes_per_task = IntField(item, "episodes_per_task", where);
    const Json& seed = Field(item, "seed", where);
    if (!seed.is_number_unsigned())
      throw InputError(where + ": 'seed' is not a non-negative integer");
    sweep.seed = seed.get<uint64_t>();
    results.sweep = std::move(sweep);
  }
  const Json& episodes = Field(json, "episodes", source_name);
  if (!episodes.is_array()) throw InputError(source_name + ": 'episodes' is not a list");
  for (size_t i = 0; i < episodes.size(); ++i) {
    const std::string where = source_name + ": episodes[" + std::to_string(i) + "]";
    const Json& item = episodes[i];
    if (!item.is_object()) throw InputError(where + ": not an object");
    EvalEpisodeResult episode;
    episode.task = StringField(item, "task", where);
    const std::string variant = StringField(item, "variant", where);
    try {
      episode.variant = ParseVariant(variant);
    } catch (const InputError& error) {
      throw InputError(where + ": " + error.what());
    }
    const Json& seed = Field(item, "seed", where);
    if (!seed.is_number_unsigned()) {
      throw InputError(where + ": 'seed' is not a non-negative integer");
    }
    episode.seed = seed.get<uint64_t>();
    const Json& success = Field(item, "success", where);
    if (!success.is_boolean()) throw InputError(where + ": 'success' is not true or false");
    episode.success = success.get<bool>();
    episode.reason = StringField(item, "reason", where);
    episode.steps = IntField(item, "steps", where);
    if (episode.steps > results.max_steps) {
      throw InputError(where + ": " + std::to_string(episode.steps) +
                       " steps, more than max_steps " + std::to_string(results.max_steps));
    }
    episode.physics_steps = IntField(item, "physics_steps", where);
    episode.wall_s = NonNegativeNumber(item, "wall_s", where);
    episode.action_s = NonNegativeNumber(item, "action_s", where);
    episode.execute_s = NonNegativeNumber(item, "execute_s", where);
    results.episodes.push_back(std::move(episode));
  }
  return results;
}

EvalResults ReadEvalResults(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseEvalResultsJson(text.str(), path.string());
}

void WriteEvalResults(const std::filesystem::path& path, const EvalResults& results) {
  WriteTextFileAtomically(path, EvalResultsJson(results));
}

EvalResults MergeEvalResults(const std::vector<EvalResults>& parts,
                             const std::vector<std::string>& names) {
  GOS_CHECK(parts.size() == names.size());
  EvalResults merged;
  merged.shard = "merged";
  if (parts.empty()) return merged;
  merged.model = parts[0].model;
  merged.config = parts[0].config;
  merged.checkpoint = parts[0].checkpoint;
  merged.max_steps = parts[0].max_steps;
  merged.camera_size_px = parts[0].camera_size_px;
  merged.sweep = parts[0].sweep;
  const auto sweep_text = [](const std::optional<EvalSweep>& sweep) {
    if (!sweep) return std::string("not recorded");
    std::string tasks;
    for (const std::string& task : sweep->tasks) tasks += (tasks.empty() ? "" : ",") + task;
    return "--task " + tasks + " --variant " + VariantName(sweep->variant) + " --episodes " +
           std::to_string(sweep->episodes_per_task) + " --seed " + std::to_string(sweep->seed);
  };
  std::map<std::tuple<std::string, Variant, uint64_t>, size_t> owner;
  const auto shard_of = [&](size_t i) {
    if (parts[i].shard == "merged") {
      throw InputError(names[i] + ": already a merge (eval-merge joins the shards of one sweep)");
    }
    try {
      return ParseShard(parts[i].shard);
    } catch (const InputError&) {
      throw InputError(names[i] + ": shard '" + parts[i].shard.substr(0, 40) + "' is not I/N");
    }
  };
  const Shard first_shard = shard_of(0);
  std::map<int, size_t> shard_owner;  // shard index -> part
  for (size_t i = 0; i < parts.size(); ++i) {
    const EvalResults& part = parts[i];
    if (!part.complete) {
      throw InputError(names[i] + ": an unfinished run (rerun the same gos eval to finish it)");
    }
    const auto differs = [&](const char* what, const std::string& a, const std::string& b) {
      if (a != b) {
        throw InputError(names[i] + ": " + what + " '" + b.substr(0, 300) + "' differs from " +
                         names[0] + "'s '" + a.substr(0, 300) + "'");
      }
    };
    differs("model", merged.model, part.model);
    differs("config", merged.config, part.config);
    differs("checkpoint", merged.checkpoint, part.checkpoint);
    differs("sweep", sweep_text(merged.sweep), sweep_text(part.sweep));
    differs("max_steps", std::to_string(merged.max_steps), std::to_string(part.max_steps));
    differs("camera_size_px", std::to_string(merged.camera_size_px),
            std::to_string(part.camera_size_px));
    const Shard shard = shard_of(i);
    if (shard.count != first_shard.count) {
      throw InputError(names[i] + ": shard " + part.shard + " is not one of " + names[0] + "'s " +
                       std::to_string(first_shard.count) + " shards");
    }
    if (const auto [it, added] = shard_owner.emplace(shard.index, i); !added) {
      throw InputError(names[i] + ": shard " + part.shard + " is also in " + names[it->second]);
    }
    for (const EvalEpisodeResult& episode : part.episodes) {
      try {
        FindTask(episode.task);
      } catch (const InputError& error) {
        throw InputError(names[i] + ": " + error.what());
      }
      if (episode.steps > part.max_steps) {
        throw InputError(names[i] + ": episode " + episode.task + " seed " +
                         std::to_string(episode.seed) + " took " + std::to_string(episode.steps) +
                         " steps, more than max_steps " + std::to_string(part.max_steps));
      }
      const auto key = std::make_tuple(episode.task, episode.variant, episode.seed);
      const auto [it, inserted] = owner.emplace(key, i);
      if (!inserted) {
        throw InputError(names[i] + ": episode " + episode.task + " " +
                         VariantName(episode.variant) + " seed " + std::to_string(episode.seed) +
                         " is also in " + names[it->second]);
      }
      merged.episodes.push_back(episode);
    }
  }
  if (static_cast<int>(shard_owner.size()) != first_shard.count) {
    std::string missing;
    for (int index = 0; index < first_shard.count && missing.size() < 200; ++index) {
      if (shard_owner.count(index) == 0) {
        missing += (missing.empty() ? "" : ", ") + std::to_string(index) + "/" +
                   std::to_string(first_shard.count);
      }
    }
    throw InputError("eval-merge: incomplete shard set: " + missing + " missing (" +
                     std::to_string(shard_owner.size()) + " of " +
                     std::to_string(first_shard.count) + " given)");
  }
  if (merged.sweep) {
    // Every episode of the sweep, and nothing else.
    const EvalSweep& sweep = *merged.sweep;
    size_t planned = 0;
    for (const EvalEpisodeSpec& spec :
         PlanEvalEpisodes(sweep.tasks, sweep.variant, sweep.episodes_per_task, sweep.seed)) {
      ++planned;
      if (owner.count(std::make_tuple(spec.task, spec.variant, spec.seed)) == 0) {
        throw InputError("eval-merge: episode " + spec.task + " " + VariantName(spec.variant) +
                         " seed " + std::to_string(spec.seed) + " of the sweep (" +
                         sweep_text(merged.sweep) + ") is in none of the shards");
      }
    }
    if (owner.size() != planned) {
      for (const auto& [key, part] : owner) {
        const auto& [task, variant, seed] = key;
        const bool in_sweep =
            std::find(sweep.tasks.begin(), sweep.tasks.end(), task) != sweep.tasks.end() &&
            variant == sweep.variant && seed >= sweep.seed &&
            seed - sweep.seed < static_cast<uint64_t>(sweep.episodes_per_task);
        if (!in_sweep) {
          throw InputError(names[part] + ": episode " + task + " " + VariantName(variant) +
                           " seed " + std::to_string(seed) + " is not in the sweep (" +
                           sweep_text(merged.sweep) + ")");
        }
      }
    }
  }
  SortEpisodes(&merged.episodes);
  return merged;
}

}  // namespace gos
