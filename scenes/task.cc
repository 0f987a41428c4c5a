#include "scenes/task.h"

#include <algorithm>

#include "engine/error.h"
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
