#include "scenes/dataset.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <optional>
#include <set>

#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/file_io.h"
#include "base/json_limits.h"
#include "base/text_file.h"
#include "engine/image_io.h"
#include "engine/panda.h"
#include "engine/renderer.h"
#include "scenes/camera_rig.h"
#include "scenes/dataset_validation.h"
#include "scenes/expert.h"
#include "scenes/observation_io.h"
#include "scenes/task_scene.h"

namespace gos {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

constexpr const char* kSummaryFormat = "gos-demo-summary-1";
constexpr const char* kPartialSuffix = ".partial";

std::string ObservationDirName(int index) {
  char name[32];
  std::snprintf(name, sizeof(name), "obs_%04d", index);
  return name;
}

// Field access that turns nlohmann's exceptions into one-line InputErrors.
template <typename T>
T Get(const Json& json, const char* key, const std::string& source) {
  if (!json.is_object() || !json.contains(key)) {
    throw InputError(source + ": missing field '" + key + "'");
  }
  if (!JsonNumberFits<T>(json.at(key))) {
    throw InputError(source + ": field '" + key + "' is not an integer in range");
  }
  try {
    return json.at(key).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw InputError(source + ": field '" + key + "' has the wrong type");
  }
}

template <int N>
Eigen::Matrix<double, N, 1> GetVector(const Json& json, const char* key,
                                      const std::string& source) {
  const std::vector<double> values = Get<std::vector<double>>(json, key, source);
  if (static_cast<int>(values.size()) != N) {
    throw InputError(source + ": field '" + key + "' needs " + std::to_string(N) + " numbers");
  }
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = values[i];
  return v;
}

template <typename Derived>
Json ToJsonArray(const Eigen::MatrixBase<Derived>& v) {
  Json array = Json::array();
  for (int i = 0; i < v.size(); ++i) array.push_back(v[i]);
  return array;
}

Json ParseJsonFile(const fs::path& path) {
  const std::string text = ReadTextFile(path);
  CheckJsonText(text, path.string());
  try {
    return Json::parse(text);
  } catch (const nlohmann::json::exception&) {
    throw InputError(path.string() + ": not valid JSON");
  }
}

// "<episode_dir>: <message>", with the episode folder dropped from the message's file name.
InputError EpisodeError(const fs::path& episode_dir, const std::string& message) {
  std::string inner = message;
  const std::string prefix = episode_dir.string() + "/";
  if (inner.rfind(prefix, 0) == 0) inner = inner.substr(prefix.size());
  return InputError(episode_dir.string() + ": " + inner);
}

// The robot's state after one physics step.
struct TrajectoryStep {
  Eigen::Isometry3d X_WorldTcp = Eigen::Isometry3d::Identity();
  Eigen::Matrix<double, 9, 1> joint_positions =  // 7 arm + 2 fingers, rad / m
      Eigen::Matrix<double, 9, 1>::Zero();
};

TrajectoryStep CaptureStep(const Scene& scene) {
  const PandaRobot& panda = scene.panda();
  TrajectoryStep step;
  step.X_WorldTcp = panda.X_WorldTcp();
  step.joint_positions.head<7>() = panda.arm_positions();
  step.joint_positions.tail<2>() = panda.finger_positions();
  return step;
}

// What the renderer needs to draw the state after some step, kept so that observations can
// be rendered once the keyframes are known.
struct RenderSnapshot {
  RenderPose pose;
  Eigen::Isometry3d X_WorldHand = Eigen::Isometry3d::Identity();
};

// One of q and -q: the one with w >= 0, so that files do not depend on the solver's choice.
Eigen::Quaterniond CanonicalQuaternion(const Eigen::Isometry3d& X) {
  Eigen::Quaterniond q(X.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1;
  return q;
}

RenderSnapshot CaptureSnapshot(const Scene& scene) {
  RenderSnapshot snapshot;
  scene.CalcRenderPose(&snapshot.pose);
  snapshot.X_WorldHand = scene.panda().X_WorldHand();
  return snapshot;
}

void RemoveAll(const fs::path& path) {
  std::error_code error;
  fs::remove_all(path, error);
  if (error) throw InputError(path.string() + ": cannot remove (" + error.message() + ")");
}

KeyframeAction MakeAction(const Eigen::Vector3d& p_World, const Eigen::Quaterniond& q_World,
                          bool gripper_open, bool ignore_collisions) {
  KeyframeAction action;
  action.X_WorldTcp = Eigen::Isometry3d::Identity();
  action.X_WorldTcp.linear() = q_World.normalized().toRotationMatrix();
  action.X_WorldTcp.translation() = p_World;
  action.gripper_open = gripper_open;
  action.ignore_collisions = ignore_collisions;
  return action;
}

}  // namespace

KeyframeAction DemoKeyframe::ToAction() const {
  return MakeAction(tcp_position, tcp_quaternion, gripper_open, ignore_collisions);
}

KeyframeAction DemoLabel::ToAction() const {
  return MakeAction(tcp_position, tcp_quaternion, gripper_open, ignore_collisions);
}

bool DemoEpisode::SameContent(const DemoEpisode& other) const {
  return task == other.task && variant == other.variant && seed == other.seed &&
         language == other.language && success == other.success && reason == other.reason &&
         steps == other.steps && camera_size_px == other.camera_size_px && every == other.every &&
         perturbation == other.perturbation && policy == other.policy &&
         expert_revision == other.expert_revision && expert_actions == other.expert_actions &&
         expert_failure == other.expert_failure && keyframes == other.keyframes &&
         observations == other.observations;
}

std::string DemoEpisodeJson(const DemoEpisode& episode) {
  Json json;
  json["format"] = kDemoFormat;
  json["task"] = episode.task;
  json["variant"] = VariantName(episode.variant);
  json["seed"] = episode.seed;
  json["language"] = episode.language;
  json["success"] = episode.success;
  json["reason"] = episode.reason;
  json["steps"] = episode.steps;
  json["physics_hz"] = 240;
  json["camera_size_px"] = episode.camera_size_px;
  json["every"] = episode.every;
  if (episode.perturbation.probability > 0) {
    const ExpertPerturbation& p = episode.perturbation;
    json["perturbation"] = {{"probability", p.probability},
                            {"position_m", p.position_m},
                            {"rotation_rad", p.rotation_rad},
                            {"max_actions", p.max_actions}};
  }
  if (!episode.policy.empty()) json["policy"] = episode.policy;
  json["expert_revision"] = episode.expert_revision;
  json["expert_actions"] = episode.expert_actions;
  json["expert_failure"] = episode.expert_failure;
  Json keyframes = Json::array();
  for (const DemoKeyframe& k : episode.keyframes) {
    const Eigen::Quaterniond& q = k.tcp_quaternion;
    const Eigen::Quaterniond& r = k.reached_tcp_quaternion;
    keyframes.push_back({{"step", k.step},
                         {"tcp_position", ToJsonArray(k.tcp_position)},
                         {"tcp_quaternion_xyzw", Json::array({q.x(), q.y(), q.z(), q.w()})},
                         {"reached_tcp_position", ToJsonArray(k.reached_tcp_position)},
                         {"reached_tcp_quaternion_xyzw", Json::array({r.x(), r.y(), r.z(), r.w()})},
                         {"gripper_open", k.gripper_open},
                         {"ignore_collisions", k.ignore_collisions},
                         {"joint_positions", ToJsonArray(k.joint_positions)},
                         {"observation", k.observation}});
  }
  json["keyframes"] = keyframes;
  Json observations = Json::array();
  for (const DemoObservationRef& o : episode.observations) {
    Json observation = {{"dir", o.dir}, {"step", o.step}, {"keyframe", o.keyframe}};
    if (o.label) {
      const Eigen::Quaterniond& q = o.label->tcp_quaternion;
      observation["label"] = {{"tcp_position", ToJsonArray(o.label->tcp_position)},
                              {"tcp_quaternion_xyzw", Json::array({q.x(), q.y(), q.z(), q.w()})},
                              {"gripper_open", o.label->gripper_open},
                              {"ignore_collisions", o.label->ignore_collisions}};
      if (o.label->plan_index >= 0) observation["label"]["plan_index"] = o.label->plan_index;
    }
    observations.push_back(observation);
  }
  json["observations"] = observations;
  return json.dump(1) + "\n";
}

DemoEpisode ParseDemoEpisodeJson(const std::string& text, const std::string& source) {
  CheckJsonText(text, source);
  Json json;
  try {
    json = Json::parse(text);
  } catch (const nlohmann::json::exception&) {
    throw InputError(source + ": not valid JSON");
  }
  if (!json.is_object()) throw InputError(source + ": not a JSON object");
  const std::string format = Get<std::string>(json, "format", source);
  if (format == "gos-demo-1") {
    throw InputError(source +
                     ": format 'gos-demo-1' (keyframes from arm stops, which dropped "
                     "waypoints) is no longer read; record the demos again with gos demos");
  }
  if (format != kDemoFormat) {
    throw InputError(source + ": format '" + format + "', expected '" + kDemoFormat + "'");
  }
  DemoEpisode episode;
  episode.task = Get<std::string>(json, "task", source);
  try {
    episode.variant = ParseVariant(Get<std::string>(json, "variant", source));
  } catch (const InputError& error) {
    throw InputError(source + ": " + error.what());
  }
  episode.seed = Get<uint64_t>(json, "seed", source);
  episode.language = Get<std::string>(json, "language", source);
  episode.success = Get<bool>(json, "success", source);
  episode.reason = Get<std::string>(json, "reason", source);
  episode.steps = Get<int>(json, "steps", source);
  episode.camera_size_px = Get<int>(json, "camera_size_px", source);
  episode.every = Get<int>(json, "every", source);
  if (json.contains("perturbation")) {
    const Json& p = json.at("perturbation");
    episode.perturbation.probability = Get<double>(p, "probability", source);
    episode.perturbation.position_m = Get<double>(p, "position_m", source);
    episode.perturbation.rotation_rad = Get<double>(p, "rotation_rad", source);
    episode.perturbation.max_actions = Get<int>(p, "max_actions", source);
  }
  if (json.contains("policy")) {
    episode.policy = Get<std::string>(json, "policy", source);
    if (episode.policy.empty()) throw InputError(source + ": 'policy' is empty");
  }
  // Demos recorded before revisions were stored are revision 1.
  if (json.contains("expert_revision")) {
    episode.expert_revision = Get<int>(json, "expert_revision", source);
    if (episode.expert_revision < 1) throw InputError(source + ": 'expert_revision' below 1");
  }
  episode.expert_actions = Get<int>(json, "expert_actions", source);
  episode.expert_failure = Get<std::string>(json, "expert_failure", source);
  const Json observations = Get<Json>(json, "observations", source);
  if (!observations.is_array() || observations.empty()) {
    throw InputError(source + ": 'observations' must be a non-empty list");
  }
  for (const Json& o : observations) {
    DemoObservationRef ref;
    ref.dir = Get<std::string>(o, "dir", source);
    ref.step = Get<int>(o, "step", source);
    ref.keyframe = Get<int>(o, "keyframe", source);
    if (o.contains("label") && !o.at("label").is_null()) {
      const Json& l = o.at("label");
      DemoLabel label;
      label.tcp_position = GetVector<3>(l, "tcp_position", source);
      const Eigen::Vector4d q = GetVector<4>(l, "tcp_quaternion_xyzw", source);
      label.tcp_quaternion = Eigen::Quaterniond(q[3], q[0], q[1], q[2]);
      if (!(label.tcp_quaternion.norm() > 0.5 && label.tcp_quaternion.norm() < 2)) {
        throw InputError(source + ": observation '" + ref.dir +
                         "': label tcp_quaternion_xyzw is not a rotation");
      }
      label.gripper_open = Get<bool>(l, "gripper_open", source);
      label.ignore_collisions = Get<bool>(l, "ignore_collisions", source);
      if (l.contains("plan_index")) {
        label.plan_index = Get<int>(l, "plan_index", source);
        if (label.plan_index < 0) {
          throw InputError(source + ": observation '" + ref.dir + "': label plan_index " +
                           std::to_string(label.plan_index) + " is negative");
        }
      }
      ref.label = label;
    }
    // Observation folders are plain names inside the episode.
    if (ref.dir.empty() || ref.dir.find('/') != std::string::npos || ref.dir[0] == '.') {
      throw InputError(source + ": bad observation folder '" + ref.dir + "'");
    }
    episode.observations.push_back(ref);
  }
  const Json keyframes = Get<Json>(json, "keyframes", source);
  if (!keyframes.is_array()) throw InputError(source + ": 'keyframes' must be a list");
  for (const Json& k : keyframes) {
    DemoKeyframe keyframe;
    keyframe.step = Get<int>(k, "step", source);
    keyframe.tcp_position = GetVector<3>(k, "tcp_position", source);
    const Eigen::Vector4d q = GetVector<4>(k, "tcp_quaternion_xyzw", source);
    keyframe.tcp_quaternion = Eigen::Quaterniond(q[3], q[0], q[1], q[2]);
    keyframe.reached_tcp_position = GetVector<3>(k, "reached_tcp_position", source);
    const Eigen::Vector4d r = GetVector<4>(k, "reached_tcp_quaternion_xyzw", source);
    keyframe.reached_tcp_quaternion = Eigen::Quaterniond(r[3], r[0], r[1], r[2]);
    keyframe.gripper_open = Get<bool>(k, "gripper_open", source);
    keyframe.ignore_collisions = Get<bool>(k, "ignore_collisions", source);
    keyframe.joint_positions = GetVector<9>(k, "joint_positions", source);
    keyframe.observation = Get<int>(k, "observation", source);
    if (keyframe.observation < 0 ||
        keyframe.observation >= static_cast<int>(episode.observations.size())) {
      throw InputError(source + ": keyframe observation " + std::to_string(keyframe.observation) +
                       " is out of range");
    }
    episode.keyframes.push_back(keyframe);
  }
  ValidateDemoEpisode(episode, source);
  return episode;
}

fs::path EpisodeDir(const fs::path& root, const std::string& task, Variant variant, uint64_t seed) {
  return root / task / VariantName(variant) / ("episode_" + std::to_string(seed));
}

// ---------------------------------------------------------------------------------------------
// Recording

std::optional<DemoEpisode> FindFinishedEpisode(const fs::path& root, const std::string& task,
                                               Variant variant, uint64_t seed,
                                               const DemoOptions& options) {
  const fs::path dir = EpisodeDir(root, task, variant, seed);
  if (!fs::exists(dir / "meta.json")) return std::nullopt;
  DemoEpisode episode;
  try {
    episode = DatasetReader::LoadEpisode(dir);
  } catch (const InputError&) {
    return std::nullopt;  // broken: to be redone
  }
  if (episode.task != task || episode.variant != variant) return std::nullopt;
  const int expert_revision = FindTask(task)->expert_revision();
  if (episode.expert_revision != expert_revision) {
    throw InputError(dir.string() + ": recorded by " + task + "'s expert revision " +
                     std::to_string(episode.expert_revision) + ", not the current " +
                     std::to_string(expert_revision) + " (use another --out)");
  }
  if (episode.perturbation != options.perturbation) {
    throw InputError(dir.string() + ": recorded with other --perturb settings (use another --out)");
  }
  if (episode.policy != options.policy) {
    throw InputError(dir.string() + ": recorded with " +
                     (episode.policy.empty() ? std::string("the expert's actions")
                                             : "--policy '" + episode.policy + "'") +
                     ", not " +
                     (options.policy.empty() ? std::string("the expert's")
                                             : "--policy '" + options.policy + "'") +
                     " (use another --out)");
  }
  if (episode.camera_size_px != options.camera_size_px || episode.every != options.every) {
    throw InputError(dir.string() + ": recorded with --size " +
                     std::to_string(episode.camera_size_px) + " --every " +
                     std::to_string(episode.every) + ", not --size " +
                     std::to_string(options.camera_size_px) + " --every " +
                     std::to_string(options.every) + " (use another --out)");
  }
  return episode;
}

DemoRecorder::DemoRecorder(fs::path root, DemoOptions options)
    : root_(std::move(root)), options_(std::move(options)) {
  options_.scene.camera_size_px = options_.camera_size_px;
}

RecordResult DemoRecorder::Record(const std::string& task, Variant variant, uint64_t seed) {
  const auto start_time = std::chrono::steady_clock::now();
  RecordResult result;
  const fs::path final_dir = EpisodeDir(root_, task, variant, seed);
  if (std::optional<DemoEpisode> finished =
          FindFinishedEpisode(root_, task, variant, seed, options_)) {
    result.episode = std::move(*finished);
    result.skipped = true;
    return result;
  }
  // Whatever is there is unfinished or broken: start over.
  const fs::path partial_dir = final_dir.string() + kPartialSuffix;
  RemoveAll(final_dir);
  RemoveAll(partial_dir);
  CreateOutputDirectory(partial_dir);

  TaskScene task_scene = MakeTaskScene(task, variant, seed, options_.scene);
  Scene& scene = *task_scene.scene;
  // snapshots[s] is the state after s physics steps.
  std::vector<RenderSnapshot> snapshots = {CaptureSnapshot(scene)};
  std::vector<TrajectoryStep> trajectory;
  const auto after_step = [&](int) {
    trajectory.push_back(CaptureStep(scene));
    snapshots.push_back(CaptureSnapshot(scene));
  };
  // The scripted plan, or a perturbed or policy-driven run with the reference's labels
  // (scenes/expert.h).
  PerturbedExpertRun run;
  const bool policy_driven = static_cast<bool>(options_.choose_for_episode);
  const bool perturbed = options_.perturbation.probability > 0;
  const bool labelled = perturbed || policy_driven;
  if (policy_driven) {
    run = RunRelabelledExpert(task_scene, options_.choose_for_episode(task_scene),
                              options_.policy_run, after_step);
  } else if (perturbed) {
    run = RunPerturbedExpert(task_scene, options_.perturbation, seed, after_step);
  } else {
    ExpertRun scripted = RunExpert(task_scene, after_step);
    run.check = std::move(scripted.check);
    run.plan = std::move(scripted.plan);
    run.motions = std::move(scripted.motions);
    run.steps = scripted.steps;
  }
  GOS_CHECK(static_cast<int>(trajectory.size()) == run.steps);

  DemoEpisode& episode = result.episode;
  episode.task = task;
  episode.variant = variant;
  episode.seed = seed;
  episode.language = task_scene.episode.language_goal;
  episode.success = run.check.success;
  episode.reason = run.check.reason;
  episode.steps = run.steps;
  episode.camera_size_px = options_.camera_size_px;
  episode.every = options_.every;
  episode.perturbation = options_.perturbation;
  episode.policy = options_.policy;
  episode.expert_revision = task_scene.task->expert_revision();
  episode.expert_actions = static_cast<int>(run.plan.size());
  for (size_t a = 0; a < run.motions.size(); ++a) {
    if (!run.motions[a].failure.empty()) {
      episode.expert_failure = "action " + std::to_string(a) + ": " + run.motions[a].failure;
      break;
    }
  }

  // One keyframe per executed action, at the step where the executor finished it (the arm
  // settled, then the gripper moved and the fingers settled): the executor's settle rule is
  // the keyframe rule, so no waypoint is dropped and every label is the action itself. An
  // unreachable action was not executed and ends the run.
  std::map<int, int> keyframe_at_step;  // step -> keyframe index
  int steps_so_far = 0;
  for (size_t a = 0; a < run.motions.size(); ++a) {
    const MotionResult& motion = run.motions[a];
    if (motion.failure == "unreachable pose" || motion.failure == "non-finite target pose") break;
    steps_so_far += motion.steps;
    GOS_CHECK(motion.steps > 0 && steps_so_far <= run.steps);
    const KeyframeAction& action = run.plan[a];
    const TrajectoryStep& state = trajectory[steps_so_far - 1];
    DemoKeyframe keyframe;
    keyframe.step = steps_so_far;
    keyframe.tcp_position = action.X_WorldTcp.translation();
    keyframe.tcp_quaternion = CanonicalQuaternion(action.X_WorldTcp);
    keyframe.reached_tcp_position = state.X_WorldTcp.translation();
    keyframe.reached_tcp_quaternion = CanonicalQuaternion(state.X_WorldTcp);
    keyframe.gripper_open = action.gripper_open;
    keyframe.ignore_collisions = action.ignore_collisions;
    keyframe.joint_positions = state.joint_positions;
    keyframe_at_step[keyframe.step] = static_cast<int>(episode.keyframes.size());
    episode.keyframes.push_back(keyframe);
  }

  // Observations: the start, every keyframe, and every `every`-th step, in step order.
  std::set<int> observation_steps = {0};
  for (const auto& [step, k] : keyframe_at_step) observation_steps.insert(step);
  if (options_.every > 0) {
    for (int s = options_.every; s <= run.steps; s += options_.every) observation_steps.insert(s);
  }
  // With perturbation every observation carries the reference's answer from its state: the
  // start and an --every frame inside action a the one asked before a, keyframe a's the one
  // after it.
  const auto label_at = [&](int step, int keyframe) -> std::optional<DemoLabel> {
    if (!labelled) return std::nullopt;
    size_t index = 0;
    if (keyframe >= 0) {
      index = static_cast<size_t>(keyframe) + 1;
    } else {
      for (const DemoKeyframe& k : episode.keyframes) index += k.step < step ? 1 : 0;
    }
    if (index >= run.labels.size() || !run.labels[index]) return std::nullopt;
    const KeyframeAction& action = *run.labels[index];
    return DemoLabel{action.X_WorldTcp.translation(), CanonicalQuaternion(action.X_WorldTcp),
                     action.gripper_open, action.ignore_collisions,
                     policy_driven ? run.label_plan_indices[index] : -1};
  };
  for (int step : observation_steps) {
    DemoObservationRef ref;
    ref.dir = ObservationDirName(static_cast<int>(episode.observations.size()));
    ref.step = step;
    if (auto it = keyframe_at_step.find(step); it != keyframe_at_step.end()) {
      ref.keyframe = it->second;
      episode.keyframes[it->second].observation = static_cast<int>(episode.observations.size());
    }
    ref.label = label_at(step, ref.keyframe);
    episode.observations.push_back(ref);
  }

  std::unique_ptr<Renderer> renderer;
  if (!context_) context_ = EglContext::Create();
  renderer = Renderer::Create(scene.render_model(), context_);
  std::vector<RgbdFrame> frames;
  for (const DemoObservationRef& ref : episode.observations) {
    const RenderSnapshot& snapshot = snapshots[ref.step];
    const std::vector<Camera> cameras =
        MakeCameraRig(options_.camera_size_px, snapshot.X_WorldHand);
    renderer->Render(snapshot.pose, cameras, &frames);
    WriteObservation(partial_dir / ref.dir, cameras, frames, *scene.render_model());
    if (hook_for_testing) hook_for_testing("observation");
  }
  WriteTextFileAtomically(partial_dir / "meta.json", DemoEpisodeJson(episode));
  if (hook_for_testing) hook_for_testing("meta");
  std::error_code error;
  fs::rename(partial_dir, final_dir, error);
  if (error) {
    throw InputError(final_dir.string() + ": cannot rename the finished episode into place (" +
                     error.message() + ")");
  }
  episode.dir = final_dir;
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return result;
}

// ---------------------------------------------------------------------------------------------
// Summary

void DatasetSummary::Set(const DemoEpisode& episode) {
  success_[{episode.task, VariantName(episode.variant), episode.seed}] = episode.success;
}

int DatasetSummary::successes() const {
  int n = 0;
  for (const auto& [key, success] : success_) n += success;
  return n;
}

std::string DatasetSummary::ToJson() const {
  Json tasks = Json::object();
  for (const auto& [key, success] : success_) {
    const auto& [task, variant, seed] = key;
    Json& counts = tasks[task][variant];
    if (counts.is_null()) {
      counts = {{"attempts", 0}, {"successes", 0}, {"failed_seeds", Json::array()}};
    }
    counts["attempts"] = counts["attempts"].get<int>() + 1;
    if (success) {
      counts["successes"] = counts["successes"].get<int>() + 1;
    } else {
      counts["failed_seeds"].push_back(seed);
    }
  }
  Json json;
  json["format"] = kSummaryFormat;
  json["attempts"] = attempts();
  json["successes"] = successes();
  json["tasks"] = tasks;
  return json.dump(2) + "\n";
}

void WriteDatasetSummary(const fs::path& root, const DatasetSummary& summary) {
  WriteTextFileAtomically(root / "summary.json", summary.ToJson());
}

// ---------------------------------------------------------------------------------------------
// Reading

std::vector<Camera> ReadObservationCameras(const fs::path& dir) {
  std::vector<Camera> result;
  const fs::path cameras_file = dir / "cameras.json";
  const Json cameras = ParseJsonFile(cameras_file);
  if (!cameras.is_object() || cameras.empty()) {
    throw InputError(cameras_file.string() + ": expected an object of cameras");
  }
  for (const auto& [name, json] : cameras.items()) {
    Camera camera;
    camera.name = name;
    camera.width = Get<int>(json, "width", cameras_file.string());
    camera.height = Get<int>(json, "height", cameras_file.string());
    const auto K = Get<std::vector<std::vector<double>>>(json, "K", cameras_file.string());
    const auto X =
        Get<std::vector<std::vector<double>>>(json, "world_from_camera", cameras_file.string());
    if (K.size() != 3 || X.size() != 4 ||
        std::any_of(K.begin(), K.end(), [](const auto& row) { return row.size() != 3; }) ||
        std::any_of(X.begin(), X.end(), [](const auto& row) { return row.size() != 4; })) {
      throw InputError(cameras_file.string() + ": camera '" + name + "' has a bad matrix");
    }
    camera.fx = K[0][0];
    camera.fy = K[1][1];
    camera.cx = K[0][2];
    camera.cy = K[1][2];
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) m(r, c) = X[r][c];
    }
    camera.X_WorldCamera.matrix() = m;
    ValidateDemoCamera(camera, cameras_file.string());
    result.push_back(camera);
  }
  return result;
}

DemoObservation ReadObservation(const fs::path& dir) {
  DemoObservation observation;
  observation.cameras = ReadObservationCameras(dir);
  const fs::path segments_file = dir / "segments.json";
  const Json segments = ParseJsonFile(segments_file);
  if (!segments.is_object()) throw InputError(segments_file.string() + ": expected an object");
  for (const auto& [id, json] : segments.items()) {
    SegmentInfo segment;
    try {
      segment.id = static_cast<uint32_t>(std::stoul(id));
    } catch (const std::exception&) {
      throw InputError(segments_file.string() + ": bad part id '" + id + "'");
    }
    segment.name = Get<std::string>(json, "name", segments_file.string());
    segment.object = Get<std::string>(json, "object", segments_file.string());
    segment.role = Get<std::string>(json, "role", segments_file.string());
    observation.segments.push_back(segment);
  }
  for (const Camera& camera : observation.cameras) {
    const auto read = [&](const std::string& kind, int channels, int bit_depth) {
      const fs::path file = dir / (camera.name + "_" + kind + ".png");
      PngImage image = ReadPng(file);
      if (image.width != camera.width || image.height != camera.height ||
          image.channels != channels || image.bit_depth != bit_depth) {
        throw InputError(file.string() + ": expected " + std::to_string(camera.width) + "x" +
                         std::to_string(camera.height) + " " + std::to_string(bit_depth) +
                         "-bit with " + std::to_string(channels) + " channel(s)");
      }
      return image;
    };
    const PngImage rgb = read("rgb", 3, 8);
    const PngImage depth = read("depth", 1, 16);
    const PngImage seg = read("seg", 1, 16);
    RgbdFrame frame;
    frame.width = camera.width;
    frame.height = camera.height;
    frame.rgb.assign(rgb.samples.begin(), rgb.samples.end());
    frame.depth_m.resize(depth.samples.size());
    for (size_t i = 0; i < depth.samples.size(); ++i) frame.depth_m[i] = depth.samples[i] * 1e-3f;
    frame.part_id.assign(seg.samples.begin(), seg.samples.end());
    observation.frames.push_back(std::move(frame));
  }
  return observation;
}

DatasetReader::DatasetReader(fs::path root) : root_(std::move(root)) {
  if (!fs::is_directory(root_)) throw InputError(root_.string() + ": dataset folder not found");
}

namespace {

// The rig's camera names: the files every observation has.
const std::vector<std::string>& CameraNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> result;
    for (const Camera& camera : MakeCameraRig(8, Eigen::Isometry3d::Identity())) {
      result.push_back(camera.name);
    }
    return result;
  }();
  return names;
}

// "DIR/episode_3/" names the same folder as "DIR/episode_3".
fs::path WithoutTrailingSlash(const fs::path& dir) {
  return dir.has_filename() ? dir : dir.parent_path();
}

DemoEpisode ParseEpisodeMeta(const fs::path& episode_dir) {
  const fs::path meta = episode_dir / "meta.json";
  if (!fs::exists(meta)) throw InputError(meta.string() + ": missing");
  DemoEpisode episode = ParseDemoEpisodeJson(ReadTextFile(meta), meta.string());
  episode.dir = episode_dir;
  // The folder name must match what meta.json says (a renamed copy would not).
  const std::string expected = "episode_" + std::to_string(episode.seed);
  if (episode_dir.filename() != expected) {
    throw InputError(meta.string() + ": seed " + std::to_string(episode.seed) +
                     " does not match the folder name");
  }
  return episode;
}

}  // namespace

DemoEpisode DatasetReader::LoadMeta(const fs::path& episode_dir_in) {
  const fs::path episode_dir = WithoutTrailingSlash(episode_dir_in);
  try {
    return ParseEpisodeMeta(episode_dir);
  } catch (const InputError& error) {
    throw EpisodeError(episode_dir, error.what());
  }
}

DemoEpisode DatasetReader::LoadEpisode(const fs::path& episode_dir_in, bool check_images) {
  const fs::path episode_dir = WithoutTrailingSlash(episode_dir_in);
  DemoEpisode episode;
  try {
    episode = ParseEpisodeMeta(episode_dir);
    for (const DemoObservationRef& ref : episode.observations) {
      const fs::path dir = episode_dir / ref.dir;
      if (check_images) {
        ReadObservation(dir);
        continue;
      }
      for (const char* file : {"cameras.json", "segments.json"}) {
        if (!fs::is_regular_file(dir / file)) throw InputError((dir / file).string() + ": missing");
      }
      for (const std::string& camera : CameraNames()) {
        for (const char* kind : {"_rgb.png", "_depth.png", "_seg.png"}) {
          const fs::path file = dir / (camera + kind);
          if (!fs::is_regular_file(file)) throw InputError(file.string() + ": missing");
        }
      }
    }
  } catch (const InputError& error) {
    throw EpisodeError(episode_dir, error.what());
  }
  return episode;
}

DemoObservation DatasetReader::LoadObservation(const DemoEpisode& episode, int index) {
  if (index < 0 || index >= static_cast<int>(episode.observations.size())) {
    throw InputError(episode.dir.string() + ": no observation " + std::to_string(index));
  }
  try {
    return ReadObservation(episode.dir / episode.observations[index].dir);
  } catch (const InputError& error) {
    throw EpisodeError(episode.dir, error.what());
  }
}

EpisodeListing DatasetReader::ListEpisodes(bool check_images) const {
  EpisodeListing listing;
  // DIR/<task>/<variant>/episode_<seed>; sorted so that the order does not depend on the
  // file system.
  std::vector<fs::path> episode_dirs;
  const auto sorted_subdirs = [](const fs::path& dir) {
    std::vector<fs::path> dirs;
    std::error_code error;
    for (const auto& entry : fs::directory_iterator(dir, error)) {
      if (entry.is_directory()) dirs.push_back(entry.path());
    }
    std::sort(dirs.begin(), dirs.end());
    return dirs;
  };
  for (const fs::path& task_dir : sorted_subdirs(root_)) {
    for (const fs::path& variant_dir : sorted_subdirs(task_dir)) {
      for (const fs::path& dir : sorted_subdirs(variant_dir)) {
        const std::string name = dir.filename().string();
        if (name.rfind("episode_", 0) != 0) continue;
        if (name.size() >= 8 && name.ends_with(kPartialSuffix)) continue;  // in progress
        episode_dirs.push_back(dir);
      }
    }
  }
  for (const fs::path& dir : episode_dirs) {
    try {
      listing.episodes.push_back(LoadEpisode(dir, check_images));
    } catch (const InputError& error) {
      listing.errors.push_back(error.what());
    }
  }
  std::sort(listing.episodes.begin(), listing.episodes.end(),
            [](const DemoEpisode& a, const DemoEpisode& b) {
              return std::tie(a.task, a.variant, a.seed) < std::tie(b.task, b.variant, b.seed);
            });
  return listing;
}

// ---------------------------------------------------------------------------------------------
// Replay

std::vector<std::string> ExpertRevisionMismatches(const std::vector<DemoEpisode>& episodes) {
  std::map<std::string, std::map<int, int>> counts;  // task -> revision -> episodes
  for (const DemoEpisode& episode : episodes) ++counts[episode.task][episode.expert_revision];
  std::vector<std::string> lines;
  for (const auto& [task, by_revision] : counts) {
    int current = 0;
    try {
      current = FindTask(task)->expert_revision();
    } catch (const InputError&) {
      continue;  // not a task of this build: nothing to compare with
    }
    if (by_revision.size() == 1 && by_revision.begin()->first == current) continue;
    std::string line = task + ":";
    bool first = true;
    for (const auto& [revision, count] : by_revision) {
      line += std::string(first ? " " : ", ") + std::to_string(count) +
              (count == 1 ? " episode" : " episodes") + " by " + (first ? "expert " : "") +
              "revision " + std::to_string(revision);
      first = false;
    }
    lines.push_back(line + " (the current is " + std::to_string(current) + ")");
  }
  return lines;
}

ReplayResult ReplayEpisode(const DemoEpisode& episode, const SceneOptions& options) {
  TaskScene task_scene = MakeTaskScene(episode.task, episode.variant, episode.seed, options);
  Scene& scene = *task_scene.scene;
  ReplayResult result;
  MotionExecutor executor(&scene.panda(), [&] {
    scene.Step();
    ++result.steps;
  });
  for (const DemoKeyframe& keyframe : episode.keyframes) {
    const MotionResult motion = executor.Execute(keyframe.ToAction());
    ++result.actions_executed;
    if (!motion.failure.empty() && result.failure.empty()) {
      result.failure =
          "keyframe " + std::to_string(result.actions_executed - 1) + ": " + motion.failure;
    }
    if (motion.failure == "unreachable pose") break;
  }
  result.check = CheckEpisode(task_scene);
  return result;
}

}  // namespace gos
