#include "scenes/expert.h"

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

}  // namespace gos
