#include "policy/evaluation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <tuple>

#include "base/error.h"
#include "engine/held_joint_path.h"
#include "policy/fine_pass.h"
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
  const ModelConfig& config = policy_.config();
  if (config.fine_zoom > 0) {
    for (const Camera& camera : task_scene.scene->Cameras()) {
      CheckFinePassCameraSize(camera.width, config.fine_zoom, config.image_size_px);
    }
  }
}

std::optional<ProposedAction> PolicyActionSource::NextAction(const TaskScene& task_scene,
                                                             int step) {
  GOS_CHECK(renderer_ != nullptr);
  SegmentOptions segment_options;
  segment_options.max_segments = policy_.config().max_segments;
  const ModelConfig& config = policy_.config();
  PolicyObservation observation =
      MakePolicyObservation(*task_scene.scene, task_scene, policy_.variant(), segment_source_,
                            *renderer_, segment_options, config.image_size_px,
                            /*keep_full_frames=*/config.fine_zoom > 0);
  batch_.resize(1);
  batch_[0] = std::move(observation.sample);
  PolicyForwardOptions forward;
  forward.record_blocks = options_.record_blocks;
  const auto infer = [&] {
    output_ = policy_.Infer(batch_, forward);
    for (const std::string& warning : output_.warnings) {
      if (std::find(warnings_.begin(), warnings_.end(), warning) == warnings_.end()) {
        warnings_.push_back(warning);
      }
    }
  };
  infer();
  if (config.fine_zoom > 0) {
    const Eigen::Vector3d coarse_W = output_.samples[0].action.target_W;
    observation.sample = std::move(batch_[0]);
    batch_[0] = MakeFineSample(observation, coarse_W, config.fine_zoom, config.translation_views,
                               config.image_size_px);
    infer();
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
  ObjectState objects;
};

SceneState CaptureSceneState(const Scene& scene) {
  return {scene.panda().X_WorldTcp().translation(), CaptureObjectState(scene)};
}

bool NothingMoved(const SceneState& a, const SceneState& b) {
  return (a.p_WorldTcp - b.p_WorldTcp).norm() <= 0.005 &&
         !ObjectsMoved(a.objects, b.objects, /*origin_m=*/0.005, /*joint_value=*/0.01);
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
  if (options.reference) reference.emplace(task_scene, options.reference_tolerance);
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
    diagnosis.stuck = previous_action &&
                      SameKeyframe(*previous_action, proposed->action, kRepeatedActionTolerance) &&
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

bool HoldsThePlan(const EvalResults& results, const std::vector<EvalEpisodeSpec>& plan) {
  if (results.episodes.size() != plan.size()) return false;
  std::vector<EvalEpisodeSpec> held;
  for (const EvalEpisodeResult& episode : results.episodes) {
    held.push_back({episode.task, episode.variant, episode.seed});
  }
  const auto key = [](const EvalEpisodeSpec& spec) {
    return std::make_tuple(spec.task, static_cast<int>(spec.variant), spec.seed);
  };
  std::vector<EvalEpisodeSpec> wanted = plan;
  const auto less = [&](const EvalEpisodeSpec& a, const EvalEpisodeSpec& b) {
    return key(a) < key(b);
  };
  std::sort(held.begin(), held.end(), less);
  std::sort(wanted.begin(), wanted.end(), less);
  return held == wanted;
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

}  // namespace gos
