#include "scenes/expert.h"

#include <random>

#include "scenes/expert_reference.h"
#include "scenes/expert_util.h"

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
  PerturbedExpertRun run;
  Scene& scene = *task_scene.scene;
  MotionExecutor executor(&scene.panda(), [&] {
    scene.Step();
    if (after_step) after_step(run.steps);
    ++run.steps;
  });
  std::mt19937_64 rng(seed ^ 0x444152545f4e4fULL);  // "DART_NO"
  std::uniform_real_distribution<double> uniform(0, 1);
  std::normal_distribution<double> normal(0, 1);
  ExpertReference reference(task_scene);
  const KeyframeAction* executed = nullptr;
  for (int a = 0; a < noise.max_actions; ++a) {
    const ExpertAnswer answer = reference.Next(task_scene, executed);
    run.labels.push_back(answer.action);
    if (!answer.action) break;
    KeyframeAction action = *answer.action;
    if (uniform(rng) < noise.probability) {
      action.X_WorldTcp.translation() +=
          noise.position_m * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
      const Eigen::Vector3d axis =
          Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
      action.X_WorldTcp.linear() =
          Eigen::AngleAxisd(noise.rotation_rad * normal(rng), axis).toRotationMatrix() *
          action.X_WorldTcp.linear();
    }
    run.plan.push_back(action);
    run.motions.push_back(executor.Execute(action));
    executed = &run.plan.back();
    if (run.motions.back().failure == "unreachable pose") break;
    // Done as evaluation judges it (which stops at the first success): nothing more to learn.
    run.check = CheckEpisode(task_scene);
    if (run.check.success) {
      run.labels.push_back(std::nullopt);
      return run;
    }
  }
  if (run.labels.size() == run.plan.size()) {
    run.labels.push_back(reference.Next(task_scene, executed).action);
  }
  run.check = CheckEpisode(task_scene);
  return run;
}

}  // namespace gos
