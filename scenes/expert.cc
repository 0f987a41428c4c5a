#include "scenes/expert.h"

#include <random>

#include "scenes/expert_reference.h"
#include "scenes/expert_util.h"
#include "scenes/variants.h"

namespace gos {

std::vector<KeyframeAction> PlanExpertWithDetours(const TaskScene& task_scene) {
  const std::vector<WorldBox> obstacles = ConstraintObstacles(task_scene, kObstacleMarginM);
  const std::vector<KeyframeAction> plan =
      task_scene.task->PlanExpert(*task_scene.scene, task_scene.episode, obstacles);
  return InsertDetours(task_scene.scene->panda().X_WorldTcp(), plan, obstacles);
}

ExpertRun RunExpert(TaskScene& task_scene, const std::function<void(int)>& after_step) {
  ExpertRun run;
  run.plan = PlanExpertWithDetours(task_scene);
  Scene& scene = *task_scene.scene;
  MotionExecutor executor(&scene.panda(), [&] {
    scene.Step();
    if (after_step) after_step(run.steps);
    ++run.steps;
  });
  for (const KeyframeAction& action : run.plan) {
    run.motions.push_back(executor.Execute(action));
    if (run.motions.back().failure == "unreachable pose") break;
  }
  run.check = CheckEpisode(task_scene);
  return run;
}

PerturbedExpertRun RunPerturbedExpert(TaskScene& task_scene, const ExpertPerturbation& noise,
                                      uint64_t seed, const std::function<void(int)>& after_step) {
  std::mt19937_64 rng(seed ^ 0x444152545f4e4fULL);  // "DART_NO"
  std::uniform_real_distribution<double> uniform(0, 1);
  std::normal_distribution<double> normal(0, 1);
  const auto perturb = [&](const TaskScene&, int, const KeyframeAction& reference) {
    KeyframeAction action = reference;
    if (uniform(rng) < noise.probability) {
      action.X_WorldTcp.translation() +=
          noise.position_m * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
      const Eigen::Vector3d axis =
          Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
      action.X_WorldTcp.linear() =
          Eigen::AngleAxisd(noise.rotation_rad * normal(rng), axis).toRotationMatrix() *
          action.X_WorldTcp.linear();
    }
    return std::optional<KeyframeAction>(action);
  };
  RelabelledRunOptions options;
  options.max_actions = noise.max_actions;
  return RunRelabelledExpert(task_scene, perturb, options, after_step);
}

PerturbedExpertRun RunRelabelledExpert(TaskScene& task_scene, const ExecutedActionChooser& choose,
                                       const RelabelledRunOptions& options,
                                       const std::function<void(int)>& after_step) {
  PerturbedExpertRun run;
  Scene& scene = *task_scene.scene;
  MotionExecutor executor(&scene.panda(), [&] {
    scene.Step();
    if (after_step) after_step(run.steps);
    ++run.steps;
  });
  ExpertReference reference(task_scene, options.tolerance);
  // labels and label_plan_indices stay in step; nullptr: no label (the run is over).
  const auto add_label = [&](const ExpertAnswer* answer) {
    const bool has_action = answer != nullptr && answer->action.has_value();
    run.labels.push_back(has_action ? answer->action : std::nullopt);
    run.label_plan_indices.push_back(has_action && !answer->replanned ? answer->plan_index : -1);
  };
  const KeyframeAction* executed = nullptr;
  for (int a = 0; a < options.max_actions; ++a) {
    const ExpertAnswer answer = reference.Next(task_scene, executed);
    add_label(&answer);
    if (!answer.action) break;
    std::optional<KeyframeAction> action = choose(task_scene, a, *answer.action);
    if (!action) break;
    if (options.stop_when_repeated && executed != nullptr &&
        SameKeyframe(*action, *executed, kRepeatedActionTolerance)) {
      break;
    }
    run.plan.push_back(*action);
    run.motions.push_back(executor.Execute(*action));
    executed = &run.plan.back();
    const std::string& failure = run.motions.back().failure;
    if (failure == "unreachable pose" || failure == "non-finite target pose") break;
    // Done as evaluation judges it (which stops at the first success): nothing more to learn.
    run.check = CheckEpisode(task_scene);
    if (run.check.success) {
      add_label(nullptr);
      return run;
    }
    if (options.stop_when_knocked &&
        !CheckConstraintsUndisturbed(scene, task_scene.episode).success) {
      add_label(nullptr);  // nothing to learn from a failed episode's state
      break;
    }
  }
  if (run.labels.size() == run.plan.size()) {
    const ExpertAnswer answer = reference.Next(task_scene, executed);
    add_label(&answer);
  }
  run.check = CheckEpisode(task_scene);
  return run;
}

}  // namespace gos
