// Runs a task's scripted expert in its scene: plan (with detours around the constraint
// objects), execute every keyframe action through the engine's MotionExecutor, check.
#pragma once

#include <functional>
#include <vector>

#include "engine/motion_executor.h"
#include "scenes/task_scene.h"

namespace gos {

// Margin added around constraint objects for the expert's path, metres.
inline constexpr double kObstacleMarginM = 0.06;

struct ExpertRun {
  SuccessCheck check;
  std::vector<KeyframeAction> plan;   // what was executed, detours included
  std::vector<MotionResult> motions;  // one per executed action
  int steps = 0;                      // physics steps
};

// `after_step(step_index)` runs after every physics step (e.g. to record a trajectory).
// Execution stops early at an unreachable pose; the check runs at the end either way.
ExpertRun RunExpert(TaskScene& task_scene,
                    const std::function<void(int step_index)>& after_step = {});

// The expert's plan for the scene's current state, detours included (no execution).
std::vector<KeyframeAction> PlanExpertWithDetours(const TaskScene& task_scene);

}  // namespace gos
