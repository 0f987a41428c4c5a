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
    : objects_before_(CaptureObjectState(*task_scene.scene)),
      hand_was_free_(!task_scene.scene->panda().grasped().has_value()),
      tolerance_(tolerance),
      plan_(PlanExpertWithDetours(task_scene)) {}

ObjectState CaptureObjectState(const Scene& scene) {
  const PhysicsWorld& world = scene.world();
  ObjectState state;
  for (BodyId body = 0; body < world.num_bodies(); ++body) {
    if (body == scene.panda().body()) continue;
    state.origins_W.push_back(world.GetRootPose(body).translation());
    state.joints.push_back(world.GetJointPositions(body));
  }
  return state;
}

bool ObjectsMoved(const ObjectState& before, const ObjectState& after, double origin_m,
                  double joint_value) {
  for (size_t i = 0; i < before.origins_W.size() && i < after.origins_W.size(); ++i) {
    if ((before.origins_W[i] - after.origins_W[i]).norm() > origin_m) return true;
    const Eigen::VectorXd& a = before.joints[i];
    const Eigen::VectorXd& b = after.joints[i];
    if (a.size() == b.size() && a.size() > 0 && (a - b).cwiseAbs().maxCoeff() > joint_value) {
      return true;
    }
  }
  return false;
}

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
  // An object moved while the hand held nothing, before and after: the plan's poses are stale.
  const ObjectState objects = CaptureObjectState(*task_scene.scene);
  const bool hand_free = !task_scene.scene->panda().grasped().has_value();
  const bool moved_by_free_hand =
      hand_was_free_ && hand_free &&
      ObjectsMoved(objects_before_, objects, kObjectMovedM, kObjectMovedRad);
  objects_before_ = objects;
  hand_was_free_ = hand_free;
  // Along the plan: the action asked for was done, or the latest achieved one moves it on.
  if (executed != nullptr && last_answer_ >= 0 &&
      SameKeyframe(*executed, plan_[last_answer_], tolerance_)) {
    progress_ = std::max(progress_, last_answer_ + 1);
  }
  const int achieved = LatestAchieved(progress_, task_scene);
  if (achieved >= 0) progress_ = achieved + 1;
  last_answer_ = -1;
  if (progress_ < static_cast<int>(plan_.size()) && !moved_by_free_hand &&
      StateFitsProgress(task_scene)) {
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
