// TEMPORARY: lets the tree link while the task files are being written. Delete when every
// task file has its real implementation.
#pragma once

#include <stdexcept>

#include "scenes/task.h"

namespace gos {

class PlaceholderTask : public TaskSpec {
 public:
  explicit PlaceholderTask(std::string name) : name_(std::move(name)) {}
  std::string name() const override { return name_; }
  std::vector<std::string> language_goals() const override { return {name_}; }
  void AddTaskObjects(Scene&, std::mt19937_64&, TaskEpisode*) const override { Fail(); }
  ApproachGeometry Approach(const Scene&, const TaskEpisode&) const override { Fail(); }
  SuccessCheck Check(const Scene&, const TaskEpisode&) const override { Fail(); }
  std::vector<KeyframeAction> PlanExpert(const Scene&, const TaskEpisode&,
                                         const std::vector<WorldBox>&) const override {
    Fail();
  }
  std::vector<std::string> GoalPartNames() const override { return {}; }

 private:
  [[noreturn]] void Fail() const { throw std::logic_error(name_ + " is not implemented yet"); }
  std::string name_;
};

}  // namespace gos
