// Runs a task's scripted expert in its scene: plan (with detours around the constraint
// objects), execute every keyframe action through the engine's MotionExecutor, check.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "engine/motion_executor.h"
#include "scenes/expert_reference.h"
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
  // Per label, the index of the scripted plan's action it is (ExpertAnswer::plan_index); -1
  // when the reference had replanned, or with no label.
  std::vector<int> label_plan_indices;
  int steps = 0;
};

// Runs the expert from the reference with perturbed actions, seeded by `seed`, until the
// task's check succeeds (as evaluation stops there), the reference is done, an action is
// unreachable, or max_actions. `after_step` as below.
PerturbedExpertRun RunPerturbedExpert(TaskScene& task_scene, const ExpertPerturbation& noise,
                                      uint64_t seed,
                                      const std::function<void(int step_index)>& after_step = {});

// What is executed from the scene's current state, given the expert's reference answer for that
// state: DART's noise on the reference (above), or a policy's own action, which ignores it
// (DAgger, Ross et al. 2011: `gos demos --policy`). nullopt ends the run.
using ExecutedActionChooser = std::function<std::optional<KeyframeAction>(
    const TaskScene& task_scene, int action_index, const KeyframeAction& reference)>;

struct RelabelledRunOptions {
  int max_actions = 30;
  ReferenceTolerance tolerance;  // the reference's "reached" tolerance (ExpertReference)
  // End the run when a constraint object was knocked (the episode cannot succeed any more, as
  // evaluation judges it) or when the chosen action repeats the previous one within 5 mm and
  // 0.05 rad (the state, and so its label, would repeat too).
  bool stop_when_knocked = false;
  bool stop_when_repeated = false;
};

// The general loop behind RunPerturbedExpert: labels[a] is the reference's answer from the
// state before action a, the action executed there is `choose`'s; it ends as RunPerturbedExpert
// does, and as the options ask.
PerturbedExpertRun RunRelabelledExpert(TaskScene& task_scene, const ExecutedActionChooser& choose,
                                       const RelabelledRunOptions& options,
                                       const std::function<void(int step_index)>& after_step = {});

// `after_step(step_index)` runs after every physics step (e.g. to record a trajectory).
// Execution stops early at an unreachable pose; the check runs at the end either way.
ExpertRun RunExpert(TaskScene& task_scene,
                    const std::function<void(int step_index)>& after_step = {});

// The expert's plan for the scene's current state, detours included (no execution).
std::vector<KeyframeAction> PlanExpertWithDetours(const TaskScene& task_scene);

}  // namespace gos
