#include "scenes/expert_reference.h"

#include <gtest/gtest.h>

#include "engine/motion_executor.h"
#include "scenes/expert.h"
#include "scenes/task.h"
#include "scenes/task_scene.h"
#include "scenes/tasks/oven_common.h"

namespace gos {
namespace {

bool SameAction(const KeyframeAction& a, const KeyframeAction& b) {
  return a.X_WorldTcp.isApprox(b.X_WorldTcp, 1e-12) && a.gripper_open == b.gripper_open &&
         a.ignore_collisions == b.ignore_collisions;
}

class ExpertReferenceAlongThePath : public testing::TestWithParam<const char*> {};

TEST_P(ExpertReferenceAlongThePath, EqualsTheScriptedKeyframesActionByAction) {
  for (const Variant variant : {Variant::kCanonical, Variant::kChallenging}) {
    TaskScene task_scene = MakeTaskScene(GetParam(), variant, 3);
    Scene& scene = *task_scene.scene;
    ExpertReference reference(task_scene);
    const std::vector<KeyframeAction> plan = PlanExpertWithDetours(task_scene);
    ASSERT_EQ(reference.plan().size(), plan.size());
    MotionExecutor executor(&scene.panda(), [&] { scene.Step(); });
    const KeyframeAction* executed = nullptr;
    for (size_t k = 0; k < plan.size(); ++k) {
      const ExpertAnswer answer = reference.Next(task_scene, executed);
      ASSERT_TRUE(answer.action.has_value()) << GetParam() << " step " << k << " " << answer.phase;
      EXPECT_EQ(answer.phase, "plan") << k;
      EXPECT_EQ(answer.plan_index, static_cast<int>(k));
      EXPECT_TRUE(SameAction(*answer.action, plan[k])) << GetParam() << " step " << k;
      executor.Execute(plan[k]);
      executed = &plan[k];
    }
    EXPECT_TRUE(CheckEpisode(task_scene).success) << GetParam();
    // Past the end of the plan with the task done and nothing held: nothing left to do.
    EXPECT_EQ(reference.Next(task_scene, executed).phase, "done");
  }
}

INSTANTIATE_TEST_SUITE_P(EveryTask, ExpertReferenceAlongThePath,
                         testing::Values("open_oven", "turn_oven_on", "open_grill", "close_grill",
                                         "get_ice_from_fridge"));

TEST(ExpertReferenceTest, AMissedWaypointIsAskedForAgainUntilItIsReached) {
  TaskScene task_scene = MakeTaskScene("open_oven", Variant::kCanonical, 2);
  Scene& scene = *task_scene.scene;
  ExpertReference reference(task_scene);
  const std::vector<KeyframeAction> plan = reference.plan();
  ASSERT_GE(plan.size(), 3u);
  MotionExecutor executor(&scene.panda(), [&] { scene.Step(); });
  // A move 10 cm short of the first waypoint: the reference still asks for it.
  KeyframeAction short_of_it = plan[0];
  short_of_it.X_WorldTcp.translation() += Eigen::Vector3d(0, 0, 0.10);
  ExpertAnswer answer = reference.Next(task_scene);
  executor.Execute(short_of_it);
  answer = reference.Next(task_scene, &short_of_it);
  ASSERT_TRUE(answer.action.has_value());
  EXPECT_EQ(answer.plan_index, 0);
  EXPECT_TRUE(SameAction(*answer.action, plan[0]));
  // Once it is reached the next one is asked for.
  executor.Execute(plan[0]);
  answer = reference.Next(task_scene, &plan[0]);
  EXPECT_EQ(answer.plan_index, 1);
}

TEST(ExpertReferenceTest, AViaPoseCountsAsDoneWithinTheReferencesTolerance) {
  // A move that ends 25 mm beside the first waypoint (a via pose without contact): outside the
  // expert's own 2 cm, inside a judge's 3 cm.
  for (const double position_m : {kAchievedPositionM, 0.03}) {
    TaskScene task_scene = MakeTaskScene("open_oven", Variant::kCanonical, 2);
    Scene& scene = *task_scene.scene;
    ExpertReference reference(task_scene, ReferenceTolerance{position_m, kAchievedRotationRad});
    const std::vector<KeyframeAction> plan = reference.plan();
    ASSERT_GE(plan.size(), 3u);
    ASSERT_FALSE(plan[0].ignore_collisions);
    MotionExecutor executor(&scene.panda(), [&] { scene.Step(); });
    KeyframeAction beside_it = plan[0];
    beside_it.X_WorldTcp.translation() += Eigen::Vector3d(0.025, 0, 0);
    reference.Next(task_scene);
    executor.Execute(beside_it);
    const double off_m =
        (scene.panda().X_WorldTcp().translation() - plan[0].X_WorldTcp.translation()).norm();
    ASSERT_GT(off_m, 0.021);
    ASSERT_LT(off_m, 0.029);
    const ExpertAnswer answer = reference.Next(task_scene, &beside_it);
    ASSERT_TRUE(answer.action.has_value());
    EXPECT_EQ(answer.phase, "plan");
    EXPECT_EQ(answer.plan_index, position_m < off_m ? 0 : 1) << "tolerance " << position_m;
  }
}

TEST(ExpertReferenceTest, AGripperClosedOnNothingMakesTheExpertPlanAfresh) {
  TaskScene task_scene = MakeTaskScene("get_ice_from_fridge", Variant::kCanonical, 1);
  Scene& scene = *task_scene.scene;
  ExpertReference reference(task_scene);
  MotionExecutor executor(&scene.panda(), [&] { scene.Step(); });
  // Close the hand in the air where it starts: the plan expects an open, empty hand.
  KeyframeAction close_here;
  close_here.X_WorldTcp = scene.panda().X_WorldTcp();
  close_here.gripper_open = false;
  reference.Next(task_scene);
  executor.Execute(close_here);
  ASSERT_FALSE(scene.panda().grasped().has_value());
  const ExpertAnswer answer = reference.Next(task_scene, &close_here);
  EXPECT_TRUE(answer.replanned);
  EXPECT_EQ(answer.phase, "replan");
  ASSERT_TRUE(answer.action.has_value());
  // The fresh plan starts with the open-handed approach of the cup.
  EXPECT_TRUE(answer.action->gripper_open);
  EXPECT_EQ(answer.plan_index, 0);
}

TEST(ExpertReferenceTest, AnObjectMovedByAFreeHandMakesTheExpertPlanAfresh) {
  // A policy that pushed the oven door half open without holding its handle: the plan's grasp,
  // fixed in the door frame when the plan was made, is where the handle no longer is.
  TaskScene task_scene = MakeTaskScene("open_oven", Variant::kCanonical, 2);
  Scene& scene = *task_scene.scene;
  ExpertReference reference(task_scene);
  const std::vector<KeyframeAction> stale = reference.plan();
  EXPECT_EQ(reference.Next(task_scene).phase, "plan");
  // A joint change below kObjectMovedRad (a part settling) keeps the plan.
  oven::SetJointPosition(scene.world(), task_scene.episode.task_body, oven::kDoorJoint,
                         0.5 * kObjectMovedRad);
  EXPECT_EQ(reference.Next(task_scene).phase, "plan");
  oven::SetJointPosition(scene.world(), task_scene.episode.task_body, oven::kDoorJoint, 0.6);
  const ExpertAnswer answer = reference.Next(task_scene);
  EXPECT_TRUE(answer.replanned);
  EXPECT_EQ(answer.phase, "replan");
  ASSERT_TRUE(answer.action.has_value());
  ASSERT_GE(answer.plan_index, 0);
  ASSERT_LT(answer.plan_index, static_cast<int>(stale.size()));
  EXPECT_GT(
      (answer.action->X_WorldTcp.translation() - stale[answer.plan_index].X_WorldTcp.translation())
          .norm(),
      0.05);
  // What a reference made in this state asks for.
  ExpertReference fresh(task_scene);
  const ExpertAnswer fresh_answer = fresh.Next(task_scene);
  ASSERT_TRUE(fresh_answer.action.has_value());
  EXPECT_TRUE(SameAction(*answer.action, *fresh_answer.action));
}

}  // namespace
}  // namespace gos
