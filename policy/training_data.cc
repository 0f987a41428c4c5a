// Training samples from demonstration datasets. Sections: random numbers; rotation bins;
// pairing and proprio; samples; augmentation; the training set.
#include "policy/training_data.h"

#include <algorithm>
#include <cmath>
#include <thread>
#include <utility>

#include "base/error.h"
#include "engine/kinematics.h"
#include "engine/panda.h"
#include "engine/robot_model.h"
#include "policy/fine_pass.h"
#include "policy/relevance.h"
#include "policy/rotation_decode.h"
#include "scenes/camera_rig.h"
#include "scenes/expert_reference.h"
#include "scenes/scene.h"
#include "scenes/task.h"

namespace gos {

namespace {

// ---- Random numbers: SplitMix64, the same stream on every platform (std distributions are
// implementation-defined) ------------------------------------------------------------------------

uint64_t SplitMix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

class Rng {
 public:
  explicit Rng(uint64_t seed) : state_(seed) {}
  uint64_t Next() {
    state_ += 0x9e3779b97f4a7c15ULL;
    uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1).
  double Unit() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Unit(); }
  // Uniform integer in [0, n), unbiased (rejection).
  uint64_t Below(uint64_t n) {
    GOS_CHECK(n > 0);
    const uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    uint64_t x = Next();
    while (x >= limit) x = Next();
    return x % n;
  }
  int UniformInt(int lo, int hi) {  // inclusive
    return lo + static_cast<int>(Below(static_cast<uint64_t>(hi - lo) + 1));
  }
  // Standard normal (Box-Muller; the second value is dropped for simplicity).
  double Normal() {
    const double u1 = 1.0 - Unit();  // (0, 1]
    const double u2 = Unit();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }

 private:
  uint64_t state_;
};

constexpr double kDegPerRad = 180.0 / M_PI;

Eigen::Quaterniond Canonical(Eigen::Quaterniond q) {
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1;
  return q;
}

}  // namespace

uint64_t MixSeed(uint64_t seed, uint64_t index) {
  return SplitMix64(seed ^ SplitMix64(index + 0x632be59bd9b4e019ULL));
}

std::vector<size_t> ShuffledIndices(size_t count, uint64_t seed) {
  std::vector<size_t> order(count);
  for (size_t i = 0; i < count; ++i) order[i] = i;
  Rng rng(MixSeed(seed, 0x5348554646ULL));
  for (size_t i = count; i > 1; --i) std::swap(order[i - 1], order[rng.Below(i)]);
  return order;
}

std::vector<size_t> BalancedIndices(const std::vector<int>& groups, uint64_t seed) {
  int count = 0;
  for (int g : groups) {
    GOS_CHECK(g >= 0);
    count = std::max(count, g + 1);
  }
  std::vector<std::vector<size_t>> members(count);
  for (size_t i = 0; i < groups.size(); ++i) members[groups[i]].push_back(i);
  members.erase(std::remove_if(members.begin(), members.end(),
                               [](const std::vector<size_t>& m) { return m.empty(); }),
                members.end());
  std::vector<size_t> order;
  if (members.empty()) return order;
  const size_t n = groups.size(), g = members.size();
  for (size_t k = 0; k < g; ++k) {
    const size_t visits = n / g + (k < n % g ? 1 : 0);
    for (size_t cycle = 0; order.size() < n && cycle * members[k].size() < visits; ++cycle) {
      const std::vector<size_t> shuffled =
          ShuffledIndices(members[k].size(), MixSeed(seed, k * 1000003 + cycle));
      for (size_t j = 0; j < shuffled.size() && cycle * members[k].size() + j < visits; ++j) {
        order.push_back(members[k][shuffled[j]]);
      }
    }
  }
  const std::vector<size_t> final_order = ShuffledIndices(order.size(), MixSeed(seed, 0xba1a));
  std::vector<size_t> result(order.size());
  for (size_t i = 0; i < order.size(); ++i) result[i] = order[final_order[i]];
  return result;
}

// ---- Rotation bins ------------------------------------------------------------------------------

Eigen::Vector3d EulerXyzDegFromQuaternion(const Eigen::Quaterniond& q) {
  // R = Rz(c) Ry(b) Rx(a): row 2 = (-sb, cb sa, cb ca), column 0 = (cb cc, cb sc, -sb).
  const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
  const double sb = std::clamp(-R(2, 0), -1.0, 1.0);
  const double b = std::asin(sb);
  double a = 0, c = 0;
  if (std::sqrt(R(2, 1) * R(2, 1) + R(2, 2) * R(2, 2)) > 1e-9) {
    a = std::atan2(R(2, 1), R(2, 2));
    c = std::atan2(R(1, 0), R(0, 0));
  } else {
    // Gimbal lock, c = 0: R = Ry(+-90) Rx(a), R(0, 1) = sb sa, R(1, 1) = ca.
    a = std::atan2(sb * R(0, 1), R(1, 1));
  }
  return Eigen::Vector3d(a, b, c) * kDegPerRad;
}

std::array<int, 3> RotationBinsFromQuaternion(const Eigen::Quaterniond& q, int num_bins) {
  GOS_CHECK(num_bins > 0);
  const Eigen::Vector3d euler_deg = EulerXyzDegFromQuaternion(q);
  std::array<int, 3> bins{};
  for (int axis = 0; axis < 3; ++axis) {
    const long bin = std::lround((euler_deg[axis] + 180.0) * num_bins / 360.0);
    bins[axis] = static_cast<int>(((bin % num_bins) + num_bins) % num_bins);
  }
  return bins;
}

Eigen::Quaterniond QuaternionFromRotationBins(const std::array<int, 3>& bins, int num_bins) {
  GOS_CHECK(num_bins > 0);
  Eigen::Vector3d rad;
  for (int axis = 0; axis < 3; ++axis) {
    rad[axis] = (bins[axis] * 360.0 / num_bins - 180.0) / kDegPerRad;
  }
  // As Policy::Infer: extrinsic x, then y, then z.
  const Eigen::Quaterniond q = Eigen::AngleAxisd(rad.z(), Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(rad.y(), Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(rad.x(), Eigen::Vector3d::UnitX());
  return Canonical(q);
}

// ---- Pairing and proprio -----------------------------------------------------------------------

PolicyTarget TargetFromKeyframe(const DemoKeyframe& keyframe, int keyframe_index, int num_bins) {
  PolicyTarget target;
  target.target_W = keyframe.tcp_position;
  // One of the two equal grasps (half a turn about the approach): policy/rotation_decode.h.
  target.rotation_W = CanonicalGripperRotation(keyframe.tcp_quaternion);
  target.rotation_bins = RotationBinsFromQuaternion(target.rotation_W, num_bins);
  target.gripper_open = keyframe.gripper_open;
  target.ignore_collisions = keyframe.ignore_collisions;
  target.num_bins = num_bins;
  target.keyframe = keyframe_index;
  return target;
}

bool KeyframeAchievedAt(const DemoEpisode& episode, int k, const Eigen::Isometry3d& X_WorldTcp) {
  GOS_CHECK(k >= 0 && k < static_cast<int>(episode.keyframes.size()));
  const bool commanded_open = k == 0 || episode.keyframes[k - 1].gripper_open;
  return ActionAchievedAt(episode.keyframes[k].ToAction(), X_WorldTcp, commanded_open);
}

std::vector<std::optional<Eigen::Isometry3d>> ObservationTcpPoses(const DemoEpisode& episode) {
  std::vector<std::optional<Eigen::Isometry3d>> poses(episode.observations.size());
  for (size_t o = 0; o < episode.observations.size(); ++o) {
    const DemoObservationRef& ref = episode.observations[o];
    if (ref.keyframe >= 0 || ref.step <= 0) continue;
    std::vector<Camera> cameras;
    try {
      cameras = ReadObservationCameras(episode.dir / ref.dir);
    } catch (const InputError& error) {
      throw InputError(episode.dir.string() + ": " + error.what());
    }
    for (const Camera& camera : cameras) {
      if (camera.name == kCameraNames.back()) {  // the wrist
        poses[o] = camera.X_WorldCamera * WristCameraInHand().inverse() * PandaX_HandTcp();
      }
    }
  }
  return poses;
}

std::vector<ObservationPair> PairObservationsWithKeyframes(
    const DemoEpisode& episode, const std::vector<std::optional<Eigen::Isometry3d>>* tcp_poses,
    int* advanced) {
  GOS_CHECK(tcp_poses == nullptr || tcp_poses->size() == episode.observations.size());
  std::vector<ObservationPair> pairs;
  const int keyframes = static_cast<int>(episode.keyframes.size());
  const bool labelled =
      std::any_of(episode.observations.begin(), episode.observations.end(),
                  [](const DemoObservationRef& o) { return o.label.has_value(); });
  for (size_t o = 0; o < episode.observations.size(); ++o) {
    const int step = episode.observations[o].step;
    int k = 0;
    while (k < keyframes && episode.keyframes[k].step <= step) ++k;
    if (!labelled && tcp_poses != nullptr && (*tcp_poses)[o] &&
        episode.observations[o].keyframe < 0) {
      const int reached = k;
      while (k < keyframes && KeyframeAchievedAt(episode, k, *(*tcp_poses)[o])) ++k;
      if (advanced != nullptr && k > reached && k < keyframes) ++*advanced;
    }
    if (labelled) {
      // The recorded label is the target; the next keyframe (-1 after the last) is kept for
      // reference only.
      if (episode.observations[o].label) {
        pairs.push_back({static_cast<int>(o), k < keyframes ? k : -1, true});
      }
    } else if (k < keyframes) {
      pairs.push_back({static_cast<int>(o), k});
    }
  }
  return pairs;
}

std::vector<ObservationPair> PairTrainingObservations(const DemoEpisode& episode,
                                                      bool advance_achieved, int* advanced) {
  if (!advance_achieved) return PairObservationsWithKeyframes(episode);
  const std::vector<std::optional<Eigen::Isometry3d>> tcp_poses = ObservationTcpPoses(episode);
  return PairObservationsWithKeyframes(episode, &tcp_poses, advanced);
}

PolicyTarget TargetFromLabel(const DemoLabel& label, int keyframe_index, int num_bins) {
  DemoKeyframe as_keyframe;
  as_keyframe.tcp_position = label.tcp_position;
  as_keyframe.tcp_quaternion = label.tcp_quaternion;
  as_keyframe.gripper_open = label.gripper_open;
  as_keyframe.ignore_collisions = label.ignore_collisions;
  return TargetFromKeyframe(as_keyframe, keyframe_index, num_bins);
}

const char* ProprioSourceName(ProprioSource source) {
  switch (source) {
    case ProprioSource::kKeyframe:
      return "keyframe";
    case ProprioSource::kStart:
      return "start";
    case ProprioSource::kWristCamera:
      return "wrist_camera";
    case ProprioSource::kInterpolated:
      return "interpolated";
  }
  return "?";
}

namespace {

Eigen::Matrix<double, 9, 1> StartProprio() {
  Eigen::Matrix<double, 9, 1> q;
  for (int i = 0; i < kPandaArmJoints; ++i) q[i] = kPandaReadyPose[i];
  q[7] = q[8] = kPandaFingerTravelM;
  return q;
}

// Increments of the TCP line that ObservationProprio's IK follows.
constexpr double kIkStepM = 0.005;
constexpr double kIkStepRad = 0.02;

// The shipped Panda from its base to the TCP.
const SerialChain& PandaTcpChain() {
  static const SerialChain chain = MakePandaArmChain(LoadUrdfFile(DefaultPandaUrdfPath()));
  return chain;
}

}  // namespace

std::vector<double> ObservationProprio(const DemoEpisode& episode, int observation,
                                       const Camera* wrist_camera, ProprioSource* source) {
  GOS_CHECK(observation >= 0 && observation < static_cast<int>(episode.observations.size()));
  const DemoObservationRef& ref = episode.observations[observation];
  Eigen::Matrix<double, 9, 1> q;
  ProprioSource from = ProprioSource::kInterpolated;
  if (ref.keyframe >= 0 && ref.keyframe < static_cast<int>(episode.keyframes.size())) {
    q = episode.keyframes[ref.keyframe].joint_positions;
    from = ProprioSource::kKeyframe;
  } else if (ref.step <= 0) {
    q = StartProprio();
    from = ProprioSource::kStart;
  } else {
    // The recorded states around the step: the start or the last keyframe before it, and the
    // first keyframe after it.
    int before_step = 0;
    Eigen::Matrix<double, 9, 1> before = StartProprio();
    const DemoKeyframe* after = nullptr;
    for (const DemoKeyframe& keyframe : episode.keyframes) {
      if (keyframe.step <= ref.step) {
        before_step = keyframe.step;
        before = keyframe.joint_positions;
      } else {
        after = &keyframe;
        break;
      }
    }
    q = before;
    if (after != nullptr && after->step > before_step) {
      const double t = static_cast<double>(ref.step - before_step) / (after->step - before_step);
      q = before + t * (after->joint_positions - before);
    }
    if (wrist_camera != nullptr) {
      // As MotionExecutor moves the arm: IK along a straight TCP line (no restarts, each
      // solution seeding the next) from the recorded state before, so that the redundant arm
      // stays on the branch it took.
      const SerialChain& chain = PandaTcpChain();
      const Eigen::Isometry3d X_BaseWorld = PandaBasePoseInWorld().inverse();
      const Eigen::Isometry3d X_BaseTcp_goal = X_BaseWorld * wrist_camera->X_WorldCamera *
                                               WristCameraInHand().inverse() * PandaX_HandTcp();
      Eigen::VectorXd q_arm = before.head<7>();
      const Eigen::Isometry3d X_BaseTcp_start = chain.CalcToolPose(q_arm);
      const Eigen::Vector3d p_start = X_BaseTcp_start.translation();
      const Eigen::Vector3d p_goal = X_BaseTcp_goal.translation();
      const Eigen::Quaterniond r_start(X_BaseTcp_start.linear());
      const Eigen::Quaterniond r_goal(X_BaseTcp_goal.linear());
      const int steps = std::max(
          1, static_cast<int>(std::ceil(std::max((p_goal - p_start).norm() / kIkStepM,
                                                 r_start.angularDistance(r_goal) / kIkStepRad))));
      IkOptions tracking;
      tracking.max_restarts = 0;
      bool tracked = true;
      for (int s = 1; s <= steps && tracked; ++s) {
        const double t = static_cast<double>(s) / steps;
        Eigen::Isometry3d X_BaseTcp = Eigen::Isometry3d::Identity();
        X_BaseTcp.translation() = p_start + t * (p_goal - p_start);
        X_BaseTcp.linear() = r_start.slerp(t, r_goal).toRotationMatrix();
        const IkResult ik = chain.SolveIk(X_BaseTcp, q_arm, tracking);
        tracked = ik.success;
        q_arm = ik.q;
      }
      if (tracked) {
        q.head<7>() = q_arm;
        from = ProprioSource::kWristCamera;
      }
    }
  }
  if (source != nullptr) *source = from;
  return std::vector<double>(q.data(), q.data() + q.size());
}

// ---- Samples ------------------------------------------------------------------------------------

std::optional<SegmentSource> SegmentSourceForVariant(ModelVariant variant) {
  if (!UsesSegments(variant)) return std::nullopt;
  if (variant == ModelVariant::kVlm) return SegmentSource::kVlm;
  return SegmentSource::kParts;
}

SampleOptions SampleOptionsFor(ModelVariant variant, const ModelConfig& config) {
  SampleOptions options;
  options.variant = variant;
  options.segments.max_segments = config.max_segments;
  options.rotation_bins = config.rotation_bins;
  options.network_image_px = config.image_size_px;
  options.fine_zoom = config.fine_zoom;
  options.fine_views = config.fine_zoom > 0 ? config.translation_views : 0;
  return options;
}

ViewSegmenter TrainingSegmenter(const SampleOptions& options, const std::string& task,
                                const std::vector<SegmentInfo>& parts) {
  ViewSegmenter segmenter;
  if (UsesSegments(options.variant)) {
    segmenter.source =
        options.segment_source ? options.segment_source : SegmentSourceForVariant(options.variant);
  }
  segmenter.parts = parts;
  segmenter.options = options.segments;
  segmenter.relevance = options.variant == ModelVariant::kClip;
  if ((segmenter.source && *segmenter.source == SegmentSource::kVlm) || segmenter.relevance) {
    segmenter.goal_part_names = FindTask(task)->GoalPartNames();
  }
  return segmenter;
}

TrainingSample MakeTrainingSample(const DemoEpisode& episode, const DemoObservation& observation,
                                  const ObservationPair& pair, const SampleOptions& options) {
  GOS_CHECK(pair.observation >= 0 &&
            pair.observation < static_cast<int>(episode.observations.size()));
  GOS_CHECK(pair.keyframe < static_cast<int>(episode.keyframes.size()));
  GOS_CHECK(pair.keyframe >= 0 ||
            (pair.labelled && episode.observations[pair.observation].label.has_value()));
  const std::string where =
      episode.dir.string() + ": " + episode.observations[pair.observation].dir + ": ";
  if (observation.cameras.size() != observation.frames.size()) {
    throw InputError(where + std::to_string(observation.cameras.size()) + " cameras but " +
                     std::to_string(observation.frames.size()) + " frames");
  }
  // Views in kCameraNames order (cameras.json's order is the rig's, but do not rely on it).
  std::vector<Camera> cameras;
  std::vector<RgbdFrame> frames;
  for (const char* name : kCameraNames) {
    const auto it = std::find_if(observation.cameras.begin(), observation.cameras.end(),
                                 [&](const Camera& camera) { return camera.name == name; });
    if (it == observation.cameras.end()) {
      throw InputError(where + "cameras.json: no camera '" + name + "'");
    }
    cameras.push_back(*it);
    frames.push_back(observation.frames[it - observation.cameras.begin()]);
  }

  std::vector<std::vector<Segment>> segments(cameras.size());
  const ViewSegmenter segmenter = TrainingSegmenter(options, episode.task, observation.segments);
  if (segmenter.source) {
    try {
      segments = ExtractSegments(*segmenter.source, cameras, frames, segmenter.parts,
                                 segmenter.goal_part_names, segmenter.options);
    } catch (const InputError& error) {
      throw InputError(where + error.what());
    }
  }

  TrainingSample sample;
  sample.task = episode.task;
  sample.variant = episode.variant;
  sample.seed = episode.seed;
  sample.observation = pair.observation;
  sample.keyframe = pair.keyframe;
  const DemoLabel* label = pair.labelled ? &*episode.observations[pair.observation].label : nullptr;
  if (label != nullptr) {
    // The anchor table's key is the expert plan's action: a policy-driven episode's own
    // actions do not follow the plan's order (perturbed demos' do, so older ones without a
    // plan_index keep the pairing's).
    if (label->plan_index >= 0) {
      sample.keyframe = label->plan_index;
    } else if (!episode.policy.empty()) {
      sample.keyframe = -1;
    }
  }
  sample.target = label != nullptr ? TargetFromLabel(*label, pair.keyframe, options.rotation_bins)
                                   : TargetFromKeyframe(episode.keyframes[pair.keyframe],
                                                        pair.keyframe, options.rotation_bins);
  if (options.fine_zoom > 0) {
    // From the full-resolution frames, before they are shrunk and lose their part ids.
    const Eigen::Vector3d center_W =
        sample.target.target_W +
        FineWindowJitter(MixSeed(episode.seed, static_cast<uint64_t>(pair.observation)),
                         options.fine_jitter_m);
    const size_t count = std::min(cameras.size(), static_cast<size_t>(options.fine_views));
    for (size_t v = 0; v < count; ++v) {
      try {
        sample.fine_views.push_back(MakeFineView(cameras[v], frames[v], center_W, options.fine_zoom,
                                                 options.network_image_px, segmenter));
      } catch (const InputError& error) {
        throw InputError(where + error.what());
      }
    }
  }
  for (size_t v = 0; v < cameras.size(); ++v) {
    PolicyView view;
    view.camera = std::move(cameras[v]);
    view.frame = std::move(frames[v]);
    view.segments = std::move(segments[v]);
    try {
      DownsampleView(DownsampleFactor(view.frame.width, options.network_image_px), &view.camera,
                     &view.frame, &view.segments);
    } catch (const InputError& error) {
      throw InputError(where + error.what());
    }
    if (options.variant == ModelVariant::kClip && view.relevance.empty()) {
      // The CLIP stand-in (policy/relevance.h), from the part ids before they are dropped.
      view.relevance = GoalRelevanceMap(view.frame, observation.segments,
                                        FindTask(episode.task)->GoalPartNames());
    }
    if (!options.keep_part_ids) std::vector<uint32_t>().swap(view.frame.part_id);
    sample.input.views.push_back(std::move(view));
  }
  // The wrist camera is the last view (kCameraNames).
  sample.input.proprio = ObservationProprio(
      episode, pair.observation, &sample.input.views.back().camera, &sample.proprio_source);
  sample.input.language = episode.language;
  return sample;
}

bool UseFineViews(uint64_t seed, TrainingSample* sample) {
  std::vector<PolicyView> fine = std::move(sample->fine_views);
  sample->fine_views.clear();
  if (fine.empty() || (MixSeed(seed, 0x66696e65) & 1) == 0) return false;  // "fine"
  GOS_CHECK(fine.size() <= sample->input.views.size());
  for (size_t v = 0; v < fine.size(); ++v) sample->input.views[v] = std::move(fine[v]);
  sample->input.fine_pass = true;
  return true;
}

size_t TrainingSampleBytes(const TrainingSample& sample) {
  size_t bytes = sizeof(TrainingSample) + sample.task.size() + sample.input.language.size() +
                 sample.input.proprio.size() * sizeof(double);
  std::vector<const PolicyView*> views;
  for (const PolicyView& view : sample.input.views) views.push_back(&view);
  for (const PolicyView& view : sample.fine_views) views.push_back(&view);
  for (const PolicyView* view_pointer : views) {
    const PolicyView& view = *view_pointer;
    bytes += sizeof(PolicyView) + view.frame.rgb.size() +
             view.frame.depth_m.size() * sizeof(float) +
             view.frame.part_id.size() * sizeof(uint32_t) + view.relevance.size() * sizeof(float);
    for (const Segment& segment : view.segments) {
      bytes += sizeof(Segment) + segment.name.size() + segment.mask.size();
    }
  }
  return bytes;
}

// ---- Augmentation ------------------------------------------------------------------------------

namespace {

bool InsideBox(const WorkspaceBox& box, const Eigen::Vector3d& p_W) {
  return (p_W.array() >= box.min_W.array()).all() && (p_W.array() <= box.max_W.array()).all();
}

// out(u, v) = in(u - du, v - dv), edges replicated; `channels` interleaved values per pixel.
template <typename T>
void ShiftImage(int width, int height, int channels, int du, int dv, std::vector<T>* image) {
  if (image->empty() || (du == 0 && dv == 0)) return;
  GOS_CHECK(image->size() == static_cast<size_t>(width) * height * channels);
  std::vector<T> out(image->size());
  for (int v = 0; v < height; ++v) {
    const int sv = std::clamp(v - dv, 0, height - 1);
    for (int u = 0; u < width; ++u) {
      const int su = std::clamp(u - du, 0, width - 1);
      const T* from = image->data() + (static_cast<size_t>(sv) * width + su) * channels;
      T* to = out.data() + (static_cast<size_t>(v) * width + u) * channels;
      std::copy(from, from + channels, to);
    }
  }
  image->swap(out);
}

// After the masks moved: area and box from each mask, empty ones dropped, re-ranked by area
// (stable) and renumbered 0..n-1.
void RecomputeSegments(int width, int height, std::vector<Segment>* segments) {
  std::vector<Segment> kept;
  for (Segment& segment : *segments) {
    int area = 0, x0 = width, y0 = height, x1 = 0, y1 = 0;
    for (int v = 0; v < height; ++v) {
      for (int u = 0; u < width; ++u) {
        if (!segment.mask[static_cast<size_t>(v) * width + u]) continue;
        ++area;
        x0 = std::min(x0, u);
        y0 = std::min(y0, v);
        x1 = std::max(x1, u + 1);
        y1 = std::max(y1, v + 1);
      }
    }
    if (area == 0) continue;
    segment.area_px = area;
    segment.bbox_px = {x0, y0, x1, y1};
    kept.push_back(std::move(segment));
  }
  std::stable_sort(kept.begin(), kept.end(),
                   [](const Segment& a, const Segment& b) { return a.area_px > b.area_px; });
  for (size_t s = 0; s < kept.size(); ++s) kept[s].id = static_cast<int>(s);
  *segments = std::move(kept);
}

void JitterColours(double brightness, double contrast, double saturation,
                   std::vector<uint8_t>* rgb) {
  if (rgb->empty()) return;
  double mean = 0;
  for (uint8_t c : *rgb) mean += c;
  mean /= static_cast<double>(rgb->size());
  for (size_t i = 0; i + 2 < rgb->size(); i += 3) {
    double c[3];
    for (int k = 0; k < 3; ++k) c[k] = ((*rgb)[i + k] - mean) * contrast + mean;
    for (double& x : c) x *= brightness;
    const double grey = 0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2];
    for (int k = 0; k < 3; ++k) {
      const double x = grey + (c[k] - grey) * saturation;
      (*rgb)[i + k] = static_cast<uint8_t>(std::clamp(std::lround(x), 0L, 255L));
    }
  }
}

}  // namespace

AugmentationDraw Augment(const AugmentationOptions& options, uint64_t seed,
                         TrainingSample* sample) {
  GOS_CHECK(sample != nullptr);
  GOS_CHECK(options.max_translation_m >= 0 && options.max_yaw_deg >= 0 &&
            options.max_shift_px >= 0 && options.depth_noise_m >= 0);
  Rng rng(MixSeed(seed, 0x4155474dULL));
  AugmentationDraw draw;

  // 1. The rigid world motion T (target, cameras, centroids); proprio is unchanged.
  if (options.max_translation_m > 0 || options.max_yaw_deg > 0) {
    const Eigen::Vector3d pivot_W = 0.5 * (options.workspace.min_W + options.workspace.max_W);
    for (int attempt = 0; attempt < 10; ++attempt) {
      Eigen::Vector3d t;
      for (int axis = 0; axis < 3; ++axis) {
        t[axis] = rng.Uniform(-options.max_translation_m, options.max_translation_m);
      }
      const double yaw = rng.Uniform(-options.max_yaw_deg, options.max_yaw_deg) / kDegPerRad;
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      X.translation() = pivot_W + t - X.linear() * pivot_W;
      if (InsideBox(options.workspace, X * sample->target.target_W)) {
        draw.X_NewOld = X;
        break;
      }
    }
    const Eigen::Isometry3d& T = draw.X_NewOld;
    PolicyTarget& target = sample->target;
    target.target_W = T * target.target_W;
    target.rotation_W =
        CanonicalGripperRotation(Eigen::Quaterniond(T.linear()) * target.rotation_W);
    // Bins only change with a rotation (recomputing them could move a label sitting exactly on
    // a bin edge).
    if (!T.linear().isIdentity(0)) {
      target.rotation_bins = RotationBinsFromQuaternion(target.rotation_W, target.num_bins);
    }
    for (PolicyView& view : sample->input.views) {
      view.camera.X_WorldCamera = T * view.camera.X_WorldCamera;
      for (Segment& segment : view.segments) {
        if (!segment.centroid_W.hasNaN()) segment.centroid_W = T * segment.centroid_W;
      }
    }
  }

  // 2. Per view: image shift with the principal point, colour jitter, depth noise.
  for (PolicyView& view : sample->input.views) {
    const int w = view.frame.width, h = view.frame.height;
    const int du = rng.UniformInt(-options.max_shift_px, options.max_shift_px);
    const int dv = rng.UniformInt(-options.max_shift_px, options.max_shift_px);
    draw.shift_px.push_back({du, dv});
    if (du != 0 || dv != 0) {
      ShiftImage(w, h, 3, du, dv, &view.frame.rgb);
      ShiftImage(w, h, 1, du, dv, &view.frame.depth_m);
      ShiftImage(w, h, 1, du, dv, &view.frame.part_id);
      ShiftImage(w, h, 1, du, dv, &view.relevance);
      for (Segment& segment : view.segments) ShiftImage(w, h, 1, du, dv, &segment.mask);
      RecomputeSegments(w, h, &view.segments);
      view.camera.cx += du;
      view.camera.cy += dv;
    }
    const double brightness = rng.Uniform(1 - options.brightness, 1 + options.brightness);
    const double contrast = rng.Uniform(1 - options.contrast, 1 + options.contrast);
    const double saturation = rng.Uniform(1 - options.saturation, 1 + options.saturation);
    if (options.brightness > 0 || options.contrast > 0 || options.saturation > 0) {
      JitterColours(brightness, contrast, saturation, &view.frame.rgb);
    }
    if (options.depth_noise_m > 0) {
      for (float& depth : view.frame.depth_m) {
        if (depth <= 0) continue;
        depth = std::max(1e-3f, depth + static_cast<float>(options.depth_noise_m * rng.Normal()));
      }
    }
  }
  return draw;
}

// ---- The training set --------------------------------------------------------------------------

TrainingSet::TrainingSet(const std::filesystem::path& root, TrainingSetOptions options)
    : options_(std::move(options)), cache_limit_bytes_(options_.cache_bytes) {
  const DatasetReader reader(root);
  EpisodeListing listing = reader.ListEpisodes(/*check_images=*/false);
  errors_ = std::move(listing.errors);
  const auto wanted = [&](const DemoEpisode& episode) {
    if (!options_.tasks.empty() && std::find(options_.tasks.begin(), options_.tasks.end(),
                                             episode.task) == options_.tasks.end()) {
      return false;
    }
    if (!options_.variants.empty() && std::find(options_.variants.begin(), options_.variants.end(),
                                                episode.variant) == options_.variants.end()) {
      return false;
    }
    return episode.success || !options_.only_successful || !episode.policy.empty();
  };
  const SampleOptions& sample_options = options_.sample;
  const bool needs_task =
      UsesSegments(sample_options.variant) &&
      (sample_options.segment_source
           ? *sample_options.segment_source
           : *SegmentSourceForVariant(sample_options.variant)) == SegmentSource::kVlm;
  TrainingSetProgress progress;
  progress.episodes_total = static_cast<int>(listing.episodes.size());
  for (DemoEpisode& episode : listing.episodes) {
    progress.episode = episode.dir.string();
    if (!wanted(episode)) {
      ++filtered_out_;
    } else {
      try {
        if (options_.check_images) DatasetReader::LoadEpisode(episode.dir, /*check_images=*/true);
        if (needs_task) {
          try {
            FindTask(episode.task);
          } catch (const InputError& error) {
            throw InputError(episode.dir.string() + ": meta.json: " + error.what());
          }
        }
        const std::vector<ObservationPair> pairs =
            PairTrainingObservations(episode, options_.advance_achieved, &advanced_pairs_);
        const int index = static_cast<int>(episodes_.size());
        for (const ObservationPair& pair : pairs) entries_.push_back({index, pair});
        episodes_.push_back(std::move(episode));
      } catch (const InputError& error) {
        errors_.push_back(error.what());
      }
    }
    ++progress.episodes_done;
    progress.samples = entries_.size();
    if (options_.progress) options_.progress(progress);
  }
}

std::vector<std::string> TrainingSet::errors() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return errors_;
}

TrainingSetCacheStats TrainingSet::cache_stats() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

struct TrainingSet::PackedSample {
  TrainingSample sample;                                // masks emptied
  std::vector<std::vector<std::vector<uint8_t>>> bits;  // [view][segment]: the mask, 8 px a byte
};

namespace {

std::vector<uint8_t> PackBits(const std::vector<uint8_t>& mask) {
  std::vector<uint8_t> bits((mask.size() + 7) / 8, 0);
  for (size_t i = 0; i < mask.size(); ++i) {
    if (mask[i]) bits[i / 8] |= static_cast<uint8_t>(1u << (i % 8));
  }
  return bits;
}

std::vector<uint8_t> UnpackBits(const std::vector<uint8_t>& bits, size_t pixels) {
  std::vector<uint8_t> mask(pixels, 0);
  for (size_t i = 0; i < pixels; ++i) mask[i] = (bits[i / 8] >> (i % 8)) & 1u;
  return mask;
}

}  // namespace

TrainingSample TrainingSet::Load(size_t i) const {
  const Entry& entry = entries_[i];
  const DemoEpisode& episode = episodes_[entry.episode];
  const DemoObservation observation =
      DatasetReader::LoadObservation(episode, entry.pair.observation);
  return MakeTrainingSample(episode, observation, entry.pair, options_.sample);
}

void TrainingSet::Insert(size_t i, std::shared_ptr<const PackedSample> sample, size_t bytes) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (cached_.count(i)) return;  // another thread loaded it too
  const size_t grown = stats_.bytes + bytes;
  if (!stats_.stopped_growing && options_.keep_free_mib > 0 && options_.available_memory_mib &&
      grown <= cache_limit_bytes_ && grown > next_memory_check_bytes_) {
    const std::optional<int64_t> free_mib = options_.available_memory_mib();
    if (free_mib && *free_mib < options_.keep_free_mib) {
      cache_limit_bytes_ = stats_.bytes;  // keeps what it holds, evicting for what comes
      stats_.stopped_growing = true;
      stats_.stopped_at_bytes = stats_.bytes;
      stats_.free_mib_when_stopped = *free_mib;
    } else {
      next_memory_check_bytes_ = grown + options_.memory_check_step_bytes;
    }
  }
  if (bytes > cache_limit_bytes_) return;  // too big
  lru_.push_front({i, bytes, std::move(sample)});
  cached_[i] = lru_.begin();
  stats_.bytes += bytes;
  while (stats_.bytes > cache_limit_bytes_) {
    const CacheItem& oldest = lru_.back();
    stats_.bytes -= oldest.bytes;
    cached_.erase(oldest.index);
    lru_.pop_back();
  }
  stats_.entries = lru_.size();
}

std::shared_ptr<const TrainingSample> TrainingSet::Get(size_t i) {
  GOS_CHECK(i < entries_.size());
  std::shared_ptr<const PackedSample> packed;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (const auto it = cached_.find(i); it != cached_.end()) {
      lru_.splice(lru_.begin(), lru_, it->second);
      ++stats_.hits;
      packed = lru_.front().sample;
    } else {
      ++stats_.misses;
    }
  }
  if (packed) {
    auto sample = std::make_shared<TrainingSample>(packed->sample);
    const size_t input_views = sample->input.views.size();
    for (size_t v = 0; v < input_views + sample->fine_views.size(); ++v) {
      PolicyView& view =
          v < input_views ? sample->input.views[v] : sample->fine_views[v - input_views];
      const size_t pixels = static_cast<size_t>(view.frame.width) * view.frame.height;
      for (size_t k = 0; k < view.segments.size(); ++k) {
        view.segments[k].mask = UnpackBits(packed->bits[v][k], pixels);
      }
    }
    return sample;
  }
  TrainingSample loaded;
  try {
    loaded = Load(i);
  } catch (const InputError& error) {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (failed_.insert(i).second) errors_.push_back(error.what());
    throw;
  }
  auto to_cache = std::make_shared<PackedSample>();
  to_cache->sample = loaded;
  size_t mask_bytes = 0;
  std::vector<PolicyView*> views_to_pack;
  for (PolicyView& view : to_cache->sample.input.views) views_to_pack.push_back(&view);
  for (PolicyView& view : to_cache->sample.fine_views) views_to_pack.push_back(&view);
  for (PolicyView* view_pointer : views_to_pack) {
    PolicyView& view = *view_pointer;
    std::vector<std::vector<uint8_t>>& view_bits = to_cache->bits.emplace_back();
    for (Segment& segment : view.segments) {
      view_bits.push_back(PackBits(segment.mask));
      mask_bytes += view_bits.back().size();
      std::vector<uint8_t>().swap(segment.mask);
    }
  }
  Insert(i, to_cache, TrainingSampleBytes(to_cache->sample) + mask_bytes);
  return std::make_shared<const TrainingSample>(std::move(loaded));
}

TrainingSet::Batch TrainingSet::GetBatch(const std::vector<size_t>& indices,
                                         const AugmentationOptions* augmentation,
                                         uint64_t augmentation_seed) {
  // Samples are loaded (decoded, segmented on a miss) and augmented by up to loader_threads
  // threads, each taking every n-th index; the batch keeps the order of `indices`.
  std::vector<std::optional<TrainingSample>> loaded(indices.size());
  const auto load = [&](size_t first, size_t stride) {
    for (size_t k = first; k < indices.size(); k += stride) {
      std::shared_ptr<const TrainingSample> sample;
      try {
        sample = Get(indices[k]);
      } catch (const InputError&) {
        continue;  // reported in errors()
      }
      loaded[k] = *sample;
      // Half the samples of a fine-pass network are its windows (the same coin for a sample
      // and seed, with or without augmentation).
      UseFineViews(MixSeed(augmentation_seed, indices[k]), &*loaded[k]);
      if (augmentation != nullptr) {
        Augment(*augmentation, MixSeed(augmentation_seed, indices[k]), &*loaded[k]);
      }
    }
  };
  const size_t threads =
      std::clamp<size_t>(static_cast<size_t>(options_.loader_threads), 1, indices.size() + 1);
  std::vector<std::thread> workers;
  for (size_t t = 1; t < threads; ++t) workers.emplace_back(load, t, threads);
  load(0, threads);
  for (std::thread& worker : workers) worker.join();
  Batch batch;
  for (size_t k = 0; k < indices.size(); ++k) {
    if (!loaded[k]) continue;
    batch.samples.push_back(std::move(*loaded[k]));
    batch.indices.push_back(indices[k]);
  }
  return batch;
}

}  // namespace gos
