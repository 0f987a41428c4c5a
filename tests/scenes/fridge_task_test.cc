// get_ice_from_fridge: the fridge and cup assets, the success check and the scripted expert.
#include <algorithm>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "engine/panda.h"
#include "scenes/expert.h"
#include "scenes/expert_util.h"
#include "scenes/task_scene.h"

namespace gos {
namespace {

constexpr char kTask[] = "get_ice_from_fridge";

BodyId Cup(const TaskScene& task_scene) { return task_scene.episode.extra_task_bodies.at(0); }

Eigen::Isometry3d DispenserPose(const TaskScene& task_scene) {
  const PhysicsWorld& world = task_scene.scene->world();
  const BodyId fridge = task_scene.episode.task_body;
  return world.GetLinkPose(fridge, world.body_model(fridge).FindLink("dispenser"));
}

void SetTongue(TaskScene& task_scene, double position_m) {
  PhysicsWorld& world = task_scene.scene->world();
  const BodyId fridge = task_scene.episode.task_body;
  Eigen::VectorXd q = world.GetJointPositions(fridge);
  q[world.body_model(fridge).PositionIndex("tongue_slide")] = position_m;
  world.SetJointPositions(fridge, q);
}

TEST(FridgeTaskTest, AssetsLoadWithNamedParts) {
  const TaskScene task_scene = MakeTaskScene(kTask, Variant::kCanonical, 0);
  std::set<std::string> names;
  std::string tongue_role, body_role, cup_role;
  for (const RenderPart& part : task_scene.scene->render_model()->parts) {
    names.insert(part.name);
    if (part.name == "fridge/tongue") tongue_role = part.role;
    if (part.name == "fridge/body") body_role = part.role;
    if (part.name == "cup/handle") cup_role = part.role;
  }
  for (const char* name :
       {"fridge/body", "fridge/grille", "fridge/door_left", "fridge/door_right",
        "fridge/handle_left", "fridge/handle_right", "fridge/dispenser", "fridge/drip_tray",
        "fridge/nozzle", "fridge/display", "fridge/tongue", "cup/body", "cup/handle"}) {
    EXPECT_TRUE(names.count(name)) << "missing part " << name;
  }
  EXPECT_EQ(tongue_role, "goal");
  EXPECT_EQ(body_role, "scene");
  EXPECT_EQ(cup_role, "goal");
  for (const std::string& name : task_scene.task->GoalPartNames()) {
    EXPECT_TRUE(names.count(name)) << "goal part " << name << " is not a part";
  }

  const PhysicsWorld& world = task_scene.scene->world();
  const RobotModel& fridge = world.body_model(task_scene.episode.task_body);
  for (const char* joint : {"door_left_hinge", "door_right_hinge", "tongue_slide"}) {
    EXPECT_GE(fridge.PositionIndex(joint), 0) << joint;
  }
  // The task's frame constants follow the URDF: the dispenser frame at F (0.17, -0.086, 0.13).
  const Eigen::Isometry3d X_WF = world.GetRootPose(task_scene.episode.task_body);
  EXPECT_LT((X_WF.inverse() * DispenserPose(task_scene).translation() -
             Eigen::Vector3d(0.17, -0.086, 0.13))
                .norm(),
            1e-6);
  // Settled: the doors shut, the tongue out, the cup upright on the table.
  EXPECT_NEAR(world.GetJointPositions(task_scene.episode.task_body).cwiseAbs().maxCoeff(), 0, 1e-3);
  const Eigen::Isometry3d X_WC = world.GetRootPose(Cup(task_scene));
  EXPECT_NEAR(X_WC.translation().z(), kTableTopHeightM + 0.045, 0.003);
  EXPECT_GT(X_WC.linear()(2, 2), 0.999);
  EXPECT_GE(task_scene.task->language_goals().size(), 3u);
}

TEST(FridgeTaskTest, CheckNeedsTonguePushedAndCupUnderDispenser) {
  TaskScene task_scene = MakeTaskScene(kTask, Variant::kCanonical, 1);
  SuccessCheck check = CheckEpisode(task_scene);
  EXPECT_FALSE(check.success);
  EXPECT_NE(check.reason.find("tongue not pushed (0.0 cm, needs 0.5 cm)"), std::string::npos)
      << check.reason;
  EXPECT_NE(check.reason.find("cm from the dispenser"), std::string::npos) << check.reason;

  // The tongue pushed but the cup still on the table.
  SetTongue(task_scene, 0.009);
  check = CheckEpisode(task_scene);
  EXPECT_FALSE(check.success);
  EXPECT_NE(check.reason.find("tongue pushed 0.9 cm but the cup is"), std::string::npos)
      << check.reason;

  // The cup under the nozzle, where the expert holds it.
  Eigen::Isometry3d X_WCup = DispenserPose(task_scene);
  X_WCup.translation() = X_WCup * Eigen::Vector3d(0.045, 0, 0.095);
  PhysicsWorld& world = task_scene.scene->world();
  world.SetRootPose(Cup(task_scene), X_WCup);
  check = CheckEpisode(task_scene);
  EXPECT_TRUE(check.success) << check.reason;
  EXPECT_EQ(check.reason, "tongue pushed 0.9 cm and the cup is under the dispenser");

  // Below the threshold.
  SetTongue(task_scene, 0.003);
  check = CheckEpisode(task_scene);
  EXPECT_FALSE(check.success);
  EXPECT_EQ(check.reason,
            "tongue not pushed (0.3 cm, needs 0.5 cm); the cup is under the dispenser");

  // Pushed, but the cup tipped over under the nozzle.
  SetTongue(task_scene, 0.012);
  Eigen::Isometry3d X_WTipped = X_WCup;
  X_WTipped.linear() =
      X_WCup.linear() * Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY()).toRotationMatrix();
  world.SetRootPose(Cup(task_scene), X_WTipped);
  check = CheckEpisode(task_scene);
  EXPECT_FALSE(check.success);
  EXPECT_EQ(check.reason,
            "tongue pushed 1.2 cm but the cup is under the dispenser but tipped 40 deg");

  // Pushed, the cup beside the recess.
  X_WCup.translation() += DispenserPose(task_scene).linear().col(1) * 0.12;
  world.SetRootPose(Cup(task_scene), X_WCup);
  check = CheckEpisode(task_scene);
  EXPECT_FALSE(check.success);
  EXPECT_NE(check.reason.find("the cup is 12."), std::string::npos) << check.reason;
}

TEST(FridgeTaskTest, ExpertSucceedsCanonical) {
  for (const uint64_t seed : {0, 1, 2}) {
    TaskScene task_scene = MakeTaskScene(kTask, Variant::kCanonical, seed);
    const ExpertRun run = RunExpert(task_scene);
    EXPECT_TRUE(run.check.success) << "seed " << seed << ": " << run.check.reason;
    EXPECT_TRUE(task_scene.scene->panda().grasped().has_value()) << "seed " << seed;
  }
}

TEST(FridgeTaskTest, NaiveCarryKnocksTheConstraintObjectTheExpertGoesOverIt) {
  // The first two seeds whose scene has a constraint object on the carry.
  int runs = 0;
  for (uint64_t seed = 0; seed < 20 && runs < 2; ++seed) {
    SCOPED_TRACE(seed);
    TaskScene naive = MakeTaskScene(kTask, Variant::kChallenging, seed);
    const auto& blocks = naive.episode.constraint_blocks_approach;
    const auto blocking = std::find(blocks.begin(), blocks.end(), true);
    if (blocking == blocks.end()) continue;
    ++runs;
    const BodyId blocker = naive.episode.constraint_bodies[blocking - blocks.begin()];
    const std::string blocker_name = naive.scene->world().body_name(blocker);
    // Its box crosses the straight carry.
    const ApproachGeometry approach = naive.task->Approach(*naive.scene, naive.episode);
    EXPECT_TRUE(BodyWorldBox(naive.scene->world(), blocker)
                    .IntersectsSegment(approach.start_W, approach.goal_W));
    // Executed without detours, the plan really runs into it (physics, not boxes).
    const std::vector<KeyframeAction> straight =
        naive.task->PlanExpert(*naive.scene, naive.episode, {});
    MotionExecutor executor(&naive.scene->panda(), [&] { naive.scene->Step(); });
    for (const KeyframeAction& action : straight) executor.Execute(action);
    const SuccessCheck knocked = CheckEpisode(naive);
    EXPECT_FALSE(knocked.success);
    EXPECT_EQ(knocked.reason.rfind("knocked constraint object '" + blocker_name + "'", 0), 0u)
        << knocked.reason;
    // The same scene with the expert: its plan clears every object's box, and it succeeds.
    TaskScene expert = MakeTaskScene(kTask, Variant::kChallenging, seed);
    const std::vector<WorldBox> boxes = ConstraintObstacles(expert, 0.0);
    EXPECT_FALSE(PlanHitsObstacles(expert.scene->panda().X_WorldTcp(),
                                   PlanExpertWithDetours(expert), boxes));
    const ExpertRun run = RunExpert(expert);
    EXPECT_TRUE(run.check.success) << run.check.reason;
  }
  EXPECT_EQ(runs, 2);
}

}  // namespace
}  // namespace gos
