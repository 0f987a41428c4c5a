#include "scenes/expert_reference.h"

#include <algorithm>

#include "engine/held_joint_path.h"
#include "scenes/expert.h"

namespace gos {

bool SameKeyframe(const KeyframeAction& a, const KeyframeAction& b, ReferenceTolerance tolerance) {
  return a.gripper_open == b.gripper_open &&
         (a.X_WorldTcp.translation() - b.X_WorldTcp.translation()).norm() <= tolerance.position_m &&
         GripperSymmetricAngle(a.X_WorldTcp.linear(), b.X_WorldTcp.linear()) <=
             tolerance.rotation_rad;
}

bool ActionAchievedAt(const KeyframeAction& action, const Eigen::Isometry3d& X_WorldTcp,
                      bool gripper_commanded_open, ReferenceTolerance tolerance) {
  if (action.ignore_collisions) return false;  // contact moves end where the contact stops them
  if (gripper_commanded_open != action.gripper_open) return false;
  if ((X_WorldTcp.translation() - action.X_WorldTcp.translation()).norm() > tolerance.position_m) {
    return false;
  }
  return GripperSymmetricAngle(X_WorldTcp.linear(), action.X_WorldTcp.linear()) <=
         tolerance.rotation_rad;
}

bool ActionAchieved(const KeyframeAction& action, const PandaRobot& panda,
                    ReferenceTolerance tolerance) {
  return ActionAchievedAt(action, panda.X_WorldTcp(), panda.gripper_commanded_open(), tolerance);
}

ExpertReference::ExpertReference(const TaskScene& task_scene, ReferenceTolerance tolerance)
    : tolerance_(tolerance), plan_(PlanExpertWithDetours(task_scene)) {}

int ExpertReference::LatestAchieved(int from, const TaskScene& task_scene) const {
  for (int i = static_cast<int>(plan_.size()) - 1; i >= from; --i) {
    if (ActionAchieved(plan_[i], task_scene.scene->panda(), tolerance_)) return i;
  }
  return -1;
}

bool ExpertReference::StateFitsProgress(const TaskScene& task_scene) const {
  const PandaRobot& panda = task_scene.scene->panda();
  // Before any action the hand is open and free; after action k it is as k left it.
  const bool expect_open = progress_ == 0 || plan_[progress_ - 1].gripper_open;
  if (panda.gripper_commanded_open() != expect_open) return false;
  // A closed hand that the plan has closed on a part must hold it; an open one holds nothing.
  return expect_open ? !panda.grasped().has_value() : panda.grasped().has_value();
}

ExpertAnswer ExpertReference::Next(const TaskScene& task_scene, const KeyframeAction* executed) {
  ExpertAnswer answer;
  // Along the plan: the action asked for was done, or the latest achieved one moves it on.
  if (executed != nullptr && last_answer_ >= 0 &&
      SameKeyframe(*executed, plan_[last_answer_], tolerance_)) {
    progress_ = std::max(progress_, last_answer_ + 1);
  }
  const int achieved = LatestAchieved(progress_, task_scene);
  if (achieved >= 0) progress_ = achieved + 1;
  last_answer_ = -1;
  if (progress_ < static_cast<int>(plan_.size()) && StateFitsProgress(task_scene)) {
    answer.action = plan_[progress_];
    answer.plan_index = progress_;
    answer.phase = "plan";
    last_answer_ = progress_;
    return answer;
  }
  // Off the plan or past its end: done if the task is, else plan again from here.
  if (CheckEpisode(task_scene).success) {
    answer.phase = "done";
    return answer;
  }
  plan_ = PlanExpertWithDetours(task_scene);
  progress_ = LatestAchieved(0, task_scene) + 1;
  answer.replanned = true;
  answer.phase = "replan";
  if (progress_ >= static_cast<int>(plan_.size())) {
    // Everything of the fresh plan is where the hand already is: its last action again.
    progress_ = static_cast<int>(plan_.size()) - 1;
  }
  if (progress_ < 0) return answer;  // an empty plan
  answer.action = plan_[progress_];
  answer.plan_index = progress_;
  last_answer_ = progress_;
  return answer;
}

}  // namespace gos
