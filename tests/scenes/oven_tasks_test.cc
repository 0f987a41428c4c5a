// The oven asset and the open_oven / turn_oven_on tasks: parts, placement, checks, experts.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "scenes/expert.h"
#include "scenes/task_scene.h"
#include "scenes/tasks/oven_common.h"

namespace gos {
namespace {

double Joint(const TaskScene& task_scene, const std::string& joint) {
  return oven::JointPosition(task_scene.scene->world(), task_scene.episode.task_body, joint);
}

void SetJoint(TaskScene& task_scene, const std::string& joint, double q) {
  oven::SetJointPosition(task_scene.scene->world(), task_scene.episode.task_body, joint, q);
}

TEST(OvenTasksTest, UrdfLoadsWithNamedPartsAndGoalRoles) {
  const TaskScene task_scene = MakeTaskScene("open_oven", Variant::kCanonical, 0);
  std::map<std::string, std::string> roles;
  for (const RenderPart& part : task_scene.scene->render_model()->parts) {
    roles[part.name] = part.role;
  }
  for (const char* name : {"oven/body", "oven/panel", "oven/display", "oven/door", "oven/window",
                           "oven/handle", "oven/tray", "oven/knob_0", "oven/knob_1", "oven/knob_2",
                           "oven/knob_3", "oven/button_0", "oven/button_1"}) {
    EXPECT_TRUE(roles.count(name)) << "missing part " << name;
  }
  EXPECT_EQ(roles["oven/door"], "goal");
  EXPECT_EQ(roles["oven/handle"], "goal");
  EXPECT_EQ(roles["oven/knob_0"], "scene");
  EXPECT_EQ(task_scene.task->GoalPartNames(),
            (std::vector<std::string>{"oven/door", "oven/handle"}));

  const TaskScene knob_scene = MakeTaskScene("turn_oven_on", Variant::kCanonical, 0);
  for (const RenderPart& part : knob_scene.scene->render_model()->parts) {
    if (part.object != "oven") continue;
    EXPECT_EQ(part.role, part.name == "oven/knob_0" ? "goal" : "scene") << part.name;
  }
  EXPECT_EQ(knob_scene.task->GoalPartNames(), (std::vector<std::string>{"oven/knob_0"}));
}

TEST(OvenTasksTest, JointsAndGeometryMatchTheTaskCode) {
  const TaskScene task_scene = MakeTaskScene("open_oven", Variant::kCanonical, 0);
  const PhysicsWorld& world = task_scene.scene->world();
  const BodyId body = task_scene.episode.task_body;
  const RobotModel& model = world.body_model(body);

  const JointSpec& door = model.joints[model.FindJoint(oven::kDoorJoint)];
  EXPECT_EQ(door.type, JointType::kRevolute);
  EXPECT_DOUBLE_EQ(door.lower, 0.0);
  EXPECT_NEAR(door.upper, 1.6, 1e-9);
  EXPECT_GT(door.friction, 0);
  EXPECT_NEAR(door.X_ParentJoint.translation().x(), oven::kFrontX, 1e-9);
  EXPECT_NEAR(model.joints[model.FindJoint(oven::kHandleMount)].X_ParentJoint.translation().x(),
              oven::kDoorOuterX - oven::kFrontX - 0.08, 1e-9);

  // knob_0 .. knob_3 run left to right seen from the front (oven +y is the viewer's left), on
  // revolute joints about the panel normal, which points out of the front (-x) and up.
  const Eigen::Isometry3d X_OvenWorld = world.GetRootPose(body).inverse();
  double previous_y = 1e9;
  for (int i = 0; i < 4; ++i) {
    const std::string joint = "knob_" + std::to_string(i) + "_joint";
    const JointSpec& knob = model.joints[model.FindJoint(joint)];
    EXPECT_EQ(knob.type, JointType::kRevolute) << joint;
    EXPECT_GT(knob.friction, 0) << joint;
    const Eigen::Isometry3d X_OvenKnob =
        X_OvenWorld * oven::JointFrameInWorld(world, body, joint, 0);
    const Eigen::Vector3d axis_O = X_OvenKnob.linear() * knob.axis;
    EXPECT_LT(axis_O.x(), -0.9) << joint;
    EXPECT_GT(axis_O.z(), 0.2) << joint;
    EXPECT_LT(X_OvenKnob.translation().y(), previous_y) << joint;
    previous_y = X_OvenKnob.translation().y();
  }
  // A positive knob angle turns the pointer (up at 0) toward the viewer's left: anti-clockwise
  // seen from the front.
  const Eigen::Isometry3d X_OvenKnob =
      X_OvenWorld * oven::JointFrameInWorld(world, body, oven::kKnobJoint, 0.5);
  EXPECT_GT((X_OvenKnob.linear() * Eigen::Vector3d::UnitZ()).y(), 0.3);
  // A positive door angle swings the door's top out toward the robot (-x) and down.
  const Eigen::Isometry3d X_OvenDoor =
      X_OvenWorld * oven::JointFrameInWorld(world, body, oven::kDoorJoint, 1.0);
  const Eigen::Vector3d up_O = X_OvenDoor.linear() * Eigen::Vector3d::UnitZ();
  EXPECT_LT(up_O.x(), -0.8);
  EXPECT_GT(up_O.z(), 0.5);
}

TEST(OvenTasksTest, PlacementStaysInTheSpawnRegion) {
  for (uint64_t seed = 0; seed < 6; ++seed) {
    const TaskScene task_scene = MakeTaskScene("turn_oven_on", Variant::kCanonical, seed);
    const Eigen::Isometry3d X_WorldOven =
        task_scene.scene->world().GetRootPose(task_scene.episode.task_body);
    const Eigen::Vector3d p = X_WorldOven.translation();
    EXPECT_GE(p.x(), oven::kSpawnMinX);
    EXPECT_LE(p.x(), oven::kSpawnMaxX);
    EXPECT_GE(p.y(), oven::kSpawnMinY);
    EXPECT_LE(p.y(), oven::kSpawnMaxY);
    EXPECT_NEAR(p.z(), kTableTopHeightM, 1e-9);
    const double yaw = std::atan2(X_WorldOven.linear()(1, 0), X_WorldOven.linear()(0, 0));
    EXPECT_LE(std::abs(yaw), oven::kMaxYawRad + 1e-9);
    EXPECT_DOUBLE_EQ(task_scene.episode.StartValue("knob_angle"), 0.0);
  }
}

TEST(OvenTasksTest, DoorAndKnobsStayWhereTheyAreLeft) {
  TaskScene task_scene = MakeTaskScene("open_oven", Variant::kCanonical, 2);
  EXPECT_NEAR(task_scene.episode.StartValue("door_angle"), 0.0, 0.01);
  for (const double angle : {0.6, 1.2, 1.55}) {
    SetJoint(task_scene, oven::kDoorJoint, angle);
    SetJoint(task_scene, oven::kKnobJoint, angle);
    task_scene.scene->Step(240);
    EXPECT_NEAR(Joint(task_scene, oven::kDoorJoint), angle, 0.01);
    EXPECT_NEAR(Joint(task_scene, oven::kKnobJoint), angle, 0.01);
  }
}

TEST(OvenTasksTest, OpenOvenCheckFlipsPastTheThreshold) {
  TaskScene task_scene = MakeTaskScene("open_oven", Variant::kCanonical, 1);
  SuccessCheck check = CheckEpisode(task_scene);
  EXPECT_FALSE(check.success);
  EXPECT_EQ(check.reason, "door at 0.00 rad, needs >= 1.00");
  SetJoint(task_scene, oven::kDoorJoint, 0.95);
  check = CheckEpisode(task_scene);
  EXPECT_FALSE(check.success);
  EXPECT_EQ(check.reason, "door at 0.95 rad, needs >= 1.00");
  SetJoint(task_scene, oven::kDoorJoint, 1.31);
  check = CheckEpisode(task_scene);
  EXPECT_TRUE(check.success);
  EXPECT_EQ(check.reason, "door opened to 1.31 rad (needs >= 1.00), gripper free");
}

TEST(OvenTasksTest, OpenOvenFailsWhileTheHandleIsGrasped) {
  TaskScene task_scene = MakeTaskScene("open_oven", Variant::kCanonical, 0);
  Scene& scene = *task_scene.scene;
  MotionExecutor executor(&scene.panda(), [&] { scene.Step(); });
  // Run the expert up to the end of the pull, holding on instead of letting go there.
  for (KeyframeAction action : PlanExpertWithDetours(task_scene)) {
    const bool pull = action.gripper_open && scene.panda().grasped();
    if (pull) action.gripper_open = false;
    const MotionResult result = executor.Execute(action);
    ASSERT_TRUE(result.reached) << result.failure;
    if (pull) {
      EXPECT_TRUE(result.followed_held_joint);
      break;
    }
  }
  ASSERT_TRUE(scene.panda().grasped().has_value());
  const double angle = Joint(task_scene, oven::kDoorJoint);
  ASSERT_GE(angle, 1.0);
  const SuccessCheck check = CheckEpisode(task_scene);
  EXPECT_FALSE(check.success);
  char expected[96];
  std::snprintf(expected, sizeof(expected),
                "door open (%.2f rad) but the gripper still holds oven/handle", angle);
  EXPECT_EQ(check.reason, expected);
}

TEST(OvenTasksTest, TurnOvenOnCheckFlipsPastTheThreshold) {
  TaskScene task_scene = MakeTaskScene("turn_oven_on", Variant::kCanonical, 1);
  SuccessCheck check = CheckEpisode(task_scene);
  EXPECT_FALSE(check.success);
  EXPECT_EQ(check.reason, "knob_0 turned 0.00 rad anti-clockwise, needs >= 1.50");
  // Another knob does not count.
  SetJoint(task_scene, "knob_1_joint", 2.0);
  SetJoint(task_scene, oven::kKnobJoint, 1.2);
  check = CheckEpisode(task_scene);
  EXPECT_FALSE(check.success);
  EXPECT_EQ(check.reason, "knob_0 turned 1.20 rad anti-clockwise, needs >= 1.50");
  SetJoint(task_scene, oven::kKnobJoint, 1.62);
  check = CheckEpisode(task_scene);
  EXPECT_TRUE(check.success);
  EXPECT_EQ(check.reason, "knob_0 turned 1.62 rad anti-clockwise (needs >= 1.50)");
}

TEST(OvenTasksTest, LanguageGoalsFollowRlbench) {
  const auto open = FindTask("open_oven")->language_goals();
  EXPECT_GE(open.size(), 3u);
  EXPECT_EQ(open[0], "open the oven");
  EXPECT_NE(
      std::find(open.begin(), open.end(), "grab hold of the handle and pull the oven door open"),
      open.end());
  const auto turn = FindTask("turn_oven_on")->language_goals();
  EXPECT_GE(turn.size(), 3u);
  EXPECT_EQ(turn[0], "turn on the oven");
}

struct ExpertCase {
  const char* task;
  Variant variant;
  uint64_t seed;
};

class OvenExpertTest : public ::testing::TestWithParam<ExpertCase> {};

TEST_P(OvenExpertTest, Succeeds) {
  TaskScene task_scene = MakeTaskScene(GetParam().task, GetParam().variant, GetParam().seed);
  const ExpertRun run = RunExpert(task_scene);
  EXPECT_TRUE(run.check.success) << run.check.reason;
  // The expert lets go at the end.
  EXPECT_FALSE(task_scene.scene->panda().grasped().has_value());
}

INSTANTIATE_TEST_SUITE_P(Seeds, OvenExpertTest,
                         ::testing::Values(ExpertCase{"open_oven", Variant::kCanonical, 0},
                                           ExpertCase{"open_oven", Variant::kCanonical, 1},
                                           ExpertCase{"open_oven", Variant::kCanonical, 2},
                                           ExpertCase{"open_oven", Variant::kChallenging, 0},
                                           ExpertCase{"open_oven", Variant::kChallenging, 1},
                                           ExpertCase{"turn_oven_on", Variant::kCanonical, 0},
                                           ExpertCase{"turn_oven_on", Variant::kCanonical, 1},
                                           ExpertCase{"turn_oven_on", Variant::kCanonical, 2},
                                           ExpertCase{"turn_oven_on", Variant::kChallenging, 0},
                                           ExpertCase{"turn_oven_on", Variant::kChallenging, 1}),
                         [](const ::testing::TestParamInfo<ExpertCase>& info) {
                           return std::string(info.param.task) + "_" +
                                  VariantName(info.param.variant) + "_" +
                                  std::to_string(info.param.seed);
                         });

}  // namespace
}  // namespace gos
