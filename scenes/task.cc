#include "scenes/task.h"

#include <algorithm>
#include <cmath>

#include "base/error.h"
#include "scenes/tasks/tasks.h"

namespace gos {

const char* VariantName(Variant variant) {
  switch (variant) {
    case Variant::kCanonical:
      return "canonical";
    case Variant::kChallenging:
      return "challenging";
    case Variant::kChallengingTrain:
      return "challenging_train";
  }
  return "?";
}

Variant ParseVariant(const std::string& name) {
  for (const Variant variant :
       {Variant::kCanonical, Variant::kChallenging, Variant::kChallengingTrain}) {
    if (name == VariantName(variant)) return variant;
  }
  throw InputError("unknown variant '" + name +
                   "' (known: canonical, challenging, challenging_train)");
}

OrientedBox::OrientedBox(const WorldBox& box) : half_extent((box.max_W - box.min_W) / 2) {
  X_WorldBox.translation() = (box.min_W + box.max_W) / 2;
}

OrientedBox OrientedBox::InFrame(const Eigen::Isometry3d& X_WorldFrame,
                                 const Eigen::Vector3d& min_F, const Eigen::Vector3d& max_F) {
  Eigen::Isometry3d X_WorldBox = X_WorldFrame;
  X_WorldBox.translation() = X_WorldFrame * ((min_F + max_F) / 2);
  return OrientedBox(X_WorldBox, (max_F - min_F) / 2);
}

WorldBox OrientedBox::Bounds() const {
  const Eigen::Vector3d extent = X_WorldBox.linear().cwiseAbs() * half_extent;
  return WorldBox{X_WorldBox.translation() - extent, X_WorldBox.translation() + extent};
}

bool OrientedBox::Contains(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3d p_B = X_WorldBox.inverse() * p_W;
  return (p_B.cwiseAbs().array() <= half_extent.array()).all();
}

bool OrientedBox::IntersectsSegment(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W) const {
  const Eigen::Isometry3d X_BoxWorld = X_WorldBox.inverse();
  return WorldBox{-half_extent, half_extent}.IntersectsSegment(X_BoxWorld * a_W, X_BoxWorld * b_W);
}

bool OrientedBox::Overlaps(const OrientedBox& other, double gap) const {
  // Separating-axis test (Gottschalk et al.'s OBB tree test), with this box grown by `gap`.
  const Eigen::Matrix3d& A = X_WorldBox.linear();
  const Eigen::Matrix3d& B = other.X_WorldBox.linear();
  const Eigen::Vector3d a = half_extent + Eigen::Vector3d::Constant(gap);
  const Eigen::Vector3d& b = other.half_extent;
  const Eigen::Matrix3d R = A.transpose() * B;  // other's axes in this box's frame
  // Small epsilon: near-parallel edges give cross products close to zero.
  const Eigen::Matrix3d abs_R = R.cwiseAbs().array() + 1e-9;
  const Eigen::Vector3d t =
      A.transpose() * (other.X_WorldBox.translation() - X_WorldBox.translation());  // in this frame
  for (int i = 0; i < 3; ++i) {
    if (std::abs(t[i]) > a[i] + abs_R.row(i).dot(b)) return false;
  }
  for (int j = 0; j < 3; ++j) {
    if (std::abs(t.dot(R.col(j))) > abs_R.col(j).dot(a) + b[j]) return false;
  }
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double distance = std::abs(t[i2] * R(i1, j) - t[i1] * R(i2, j));
      const double reach =
          a[i1] * abs_R(i2, j) + a[i2] * abs_R(i1, j) + b[j1] * abs_R(i, j2) + b[j2] * abs_R(i, j1);
      if (distance > reach) return false;
    }
  }
  return true;
}

bool WorldBox::Contains(const Eigen::Vector3d& p_W) const {
  return (p_W.array() >= min_W.array()).all() && (p_W.array() <= max_W.array()).all();
}

bool WorldBox::IntersectsSegment(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W) const {
  // Slab test on the parametric segment a + t (b - a), t in [0, 1].
  double t_enter = 0, t_exit = 1;
  const Eigen::Vector3d d = b_W - a_W;
  for (int axis = 0; axis < 3; ++axis) {
    if (std::abs(d[axis]) < 1e-12) {
      if (a_W[axis] < min_W[axis] || a_W[axis] > max_W[axis]) return false;
      continue;
    }
    double t0 = (min_W[axis] - a_W[axis]) / d[axis];
    double t1 = (max_W[axis] - a_W[axis]) / d[axis];
    if (t0 > t1) std::swap(t0, t1);
    t_enter = std::max(t_enter, t0);
    t_exit = std::min(t_exit, t1);
    if (t_enter > t_exit) return false;
  }
  return true;
}

double TaskEpisode::StartValue(const std::string& name) const {
  for (const auto& [key, value] : start_values) {
    if (key == name) return value;
  }
  GOS_CHECK(false && "missing start value");
  return 0;
}

std::vector<Eigen::Isometry3d> TaskSpec::ExpertSweptPoses(const Scene& scene,
                                                          const TaskEpisode& episode) const {
  std::vector<Eigen::Isometry3d> poses;
  for (const KeyframeAction& action : PlanExpert(scene, episode, {})) {
    poses.push_back(action.X_WorldTcp);
  }
  return poses;
}

const std::vector<std::shared_ptr<const TaskSpec>>& AllTasks() {
  static const std::vector<std::shared_ptr<const TaskSpec>> tasks = {
      MakeOpenOvenTask(), MakeTurnOvenOnTask(), MakeOpenGrillTask(), MakeCloseGrillTask(),
      MakeGetIceFromFridgeTask()};
  return tasks;
}

namespace {
std::vector<std::shared_ptr<const TaskSpec>>& TestingTasks() {
  static std::vector<std::shared_ptr<const TaskSpec>> tasks;
  return tasks;
}
}  // namespace

void RegisterTaskForTesting(std::shared_ptr<const TaskSpec> task) {
  GOS_CHECK(task != nullptr);
  TestingTasks().push_back(std::move(task));
}

std::shared_ptr<const TaskSpec> FindTask(const std::string& name) {
  std::string known;
  for (const auto& task : AllTasks()) {
    if (task->name() == name) return task;
    known += (known.empty() ? "" : ", ") + task->name();
  }
  for (const auto& task : TestingTasks()) {
    if (task->name() == name) return task;
  }
  throw InputError("unknown task '" + name + "' (known: " + known + ")");
}

}  // namespace gos
