// The scripted expert's next keyframe from any state of an episode: the ground truth that
// `gos diagnose` compares a policy with, and the label of off-path training states.
//
// Along the expert's own path the answer is its scripted plan, action by action. Elsewhere it
// comes from the plan's progress:
//   - the action asked for last is done when the action executed since matches it (within the
//     reference's tolerance -- kAchievedPositionM and kAchievedRotationRad unless given --, the
//     gripper's half-turn symmetry counted, the same gripper command), wherever the hand ended up:
//     a push against a tongue or a pull of a heavy door stops short of its target by design;
//   - from the state, an action without contact (not ignore_collisions) counts as achieved
//     when the TCP is within those tolerances of its pose and the gripper is commanded as the
//     action leaves it; the answer is the action after the latest achieved one at or after the
//     current progress (so a policy that skips a via pose moves on), else the next in order;
//   - when the state contradicts the plan (the hand holds nothing where the plan expects a
//     grasp, or holds something it should not, or the gripper is commanded otherwise, or an
//     object moved -- a joint by more than kObjectMovedRad, a body by more than kObjectMovedM --
//     between two calls while the hand held nothing: a policy that pushed a door half open
//     without its handle, or knocked the cup, left the plan's poses behind), the
//     expert plans afresh from the current state (PlanExpertWithDetours: every task plans
//     from its objects' current joint values and poses) and the same rule picks the action;
//   - off the plan (or past its end), once the task's check succeeds (which for the tasks that
//     need it includes letting go), the expert has nothing left to do.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/motion_executor.h"
#include "scenes/task_scene.h"

namespace gos {

inline constexpr double kAchievedPositionM = 0.02;
inline constexpr double kAchievedRotationRad = 0.2;
// An object moved by a free hand (see above): joint values (rad, or m for a sliding joint),
// body origins (m). Above what a part settles by after the expert lets go of it.
inline constexpr double kObjectMovedRad = 0.1;
inline constexpr double kObjectMovedM = 0.02;

// How close a pose must be to a keyframe to count as it. The expert's own labels use the
// defaults; a reference that judges a policy (policy/evaluation.h kPolicyStepTolerance) uses
// the tolerance its steps are judged by, so that a via pose the judge passes is not asked for
// again.
struct ReferenceTolerance {
  double position_m = kAchievedPositionM;
  double rotation_rad = kAchievedRotationRad;
};

// Every body's origin and joint values but the Panda's: what "an object moved" compares (the
// reference's replan below; policy/evaluation.cc's stuck flag).
struct ObjectState {
  std::vector<Eigen::Vector3d> origins_W;  // m
  std::vector<Eigen::VectorXd> joints;     // rad, or m for a sliding joint
};
ObjectState CaptureObjectState(const Scene& scene);
// True when a body's origin moved by more than `origin_m` or one of its joints by more than
// `joint_value` from `before` to `after`.
bool ObjectsMoved(const ObjectState& before, const ObjectState& after, double origin_m,
                  double joint_value);

// Two actions this close (and with the same gripper command, SameKeyframe) are one action
// repeated: 5 mm, 0.05 rad.
inline constexpr ReferenceTolerance kRepeatedActionTolerance{0.005, 0.05};

struct ExpertAnswer {
  std::optional<KeyframeAction> action;  // nullopt: done (the task's check succeeds)
  int plan_index = -1;                   // into the plan in use
  bool replanned = false;                // this answer needed a fresh plan
  // "plan" (along the plan), "replan" (from the current state), "done".
  std::string phase;
};

class ExpertReference {
 public:
  // Plans from the scene's current state (call it after MakeTaskScene, before any action).
  explicit ExpertReference(const TaskScene& task_scene, ReferenceTolerance tolerance = {});

  // The expert's next keyframe action from the scene's current state; `executed` is the action
  // executed since the previous call (none before the first). Advances the progress.
  ExpertAnswer Next(const TaskScene& task_scene, const KeyframeAction* executed = nullptr);

  const std::vector<KeyframeAction>& plan() const { return plan_; }
  int progress() const { return progress_; }  // actions of plan() done
  ReferenceTolerance tolerance() const { return tolerance_; }

 private:
  // The latest achieved action index in [from, plan.size()), or -1.
  int LatestAchieved(int from, const TaskScene& task_scene) const;
  bool StateFitsProgress(const TaskScene& task_scene) const;

  // The objects at the previous call (or at the start), and whether the hand held nothing then.
  ObjectState objects_before_;
  bool hand_was_free_ = true;

  ReferenceTolerance tolerance_;
  std::vector<KeyframeAction> plan_;
  int progress_ = 0;
  int last_answer_ = -1;  // index into plan_ of the previous answer; -1 none
};

// True when `action` has no contact (not ignore_collisions), the TCP is at its pose (within
// `tolerance`) and the gripper is commanded as the action leaves it.
bool ActionAchieved(const KeyframeAction& action, const PandaRobot& panda,
                    ReferenceTolerance tolerance = {});
// The same for a hand at X_WorldTcp whose gripper is commanded open or not (a recorded state:
// the training pairs of policy/training_data.h).
bool ActionAchievedAt(const KeyframeAction& action, const Eigen::Isometry3d& X_WorldTcp,
                      bool gripper_commanded_open, ReferenceTolerance tolerance = {});

// True when two actions are the same keyframe within `tolerance`.
bool SameKeyframe(const KeyframeAction& a, const KeyframeAction& b,
                  ReferenceTolerance tolerance = {});

}  // namespace gos
