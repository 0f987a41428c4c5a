// Runs a task's scripted expert in its scene: plan (with detours around the constraint
// objects), execute every keyframe action through the engine's MotionExecutor, check.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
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

// Noise on the expert's executed actions (DART, Laskey et al. 2017): each action is, with
// `probability`, executed with its target moved by a Gaussian of `position_m` per axis and
// turned by a Gaussian angle of `rotation_rad` about a random axis (the gripper command is
// kept); the expert's reference from the state that results (scenes/expert_reference.h) is
// what it does next, so it corrects the error.
struct ExpertPerturbation {
  double probability = 0;  // 0: the scripted plan, unperturbed
  double position_m = 0.03;
  double rotation_rad = 0.15;
  int max_actions = 30;  // the run ends there if the expert has not finished
  bool operator==(const ExpertPerturbation&) const = default;
};

// A run under perturbation: `plan` holds the executed (possibly perturbed) actions; labels[a]
// is the reference's answer from the state before action a and labels[plan.size()] the one
// after the last (nullopt once the task is done).
struct PerturbedExpertRun {
  SuccessCheck check;
  std::vector<KeyframeAction> plan;
  std::vector<MotionResult> motions;
  std::vector<std::optional<KeyframeAction>> labels;
  int steps = 0;
};

// Runs the expert from the reference with perturbed actions, seeded by `seed`, until the
// task's check succeeds (as evaluation stops there), the reference is done, an action is
// unreachable, or max_actions. `after_step` as below.
PerturbedExpertRun RunPerturbedExpert(TaskScene& task_scene, const ExpertPerturbation& noise,
                                      uint64_t seed,
                                      const std::function<void(int step_index)>& after_step = {});

// `after_step(step_index)` runs after every physics step (e.g. to record a trajectory).
// Execution stops early at an unreachable pose; the check runs at the end either way.
ExpertRun RunExpert(TaskScene& task_scene,
                    const std::function<void(int step_index)>& after_step = {});

// The expert's plan for the scene's current state, detours included (no execution).
std::vector<KeyframeAction> PlanExpertWithDetours(const TaskScene& task_scene);

}  // namespace gos
