// The grill asset and the open_grill / close_grill tasks: parts, checks, experts.
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scenes/expert.h"
#include "scenes/task_scene.h"
#include "scenes/tasks/grill_common.h"

namespace gos {
namespace {

void SetLidAngle(TaskScene& task_scene, double angle) {
  PhysicsWorld& world = task_scene.scene->world();
  const BodyId grill = task_scene.episode.task_body;
  Eigen::VectorXd q = world.GetJointPositions(grill);
  q[world.body_model(grill).PositionIndex(grill::kLidJoint)] = angle;
  world.SetJointPositions(grill, q);
}

TEST(GrillTasksTest, UrdfLoadsWithNamedPartsAndGoalRoles) {
  const TaskScene task_scene = MakeTaskScene("open_grill", Variant::kCanonical, 0);
  std::set<std::string> names;
  for (const RenderPart& part : task_scene.scene->render_model()->parts) {
    names.insert(part.name);
  }
  for (const char* name :
       {"grill/body", "grill/lid", "grill/handle", "grill/thermometer", "grill/grate",
        "grill/shelf", "grill/leg_0", "grill/leg_1", "grill/leg_2", "grill/leg_3"}) {
    EXPECT_TRUE(names.count(name)) << "missing part " << name;
  }
  const RobotModel& model = task_scene.scene->world().body_model(task_scene.episode.task_body);
  const int hinge = model.FindJoint(grill::kLidJoint);
  ASSERT_GE(hinge, 0);
  EXPECT_EQ(model.joints[hinge].type, JointType::kRevolute);
  EXPECT_GT(model.joints[hinge].friction, 0);
  EXPECT_EQ(task_scene.task->GoalPartNames(),
            (std::vector<std::string>{"grill/lid", "grill/handle"}));
}

TEST(GrillTasksTest, LidStaysWhereItIsLeft) {
  TaskScene task_scene = MakeTaskScene("close_grill", Variant::kCanonical, 3);
  const double start = task_scene.episode.StartValue(grill::kStartLidAngle);
  EXPECT_GE(start, 1.29);
  EXPECT_LE(start, 1.51);
  for (const double angle : {0.5, start}) {
    SetLidAngle(task_scene, angle);
    task_scene.scene->Step(240);
    EXPECT_NEAR(grill::LidAngle(task_scene.scene->world(), task_scene.episode.task_body), angle,
                0.01);
  }
}

TEST(GrillTasksTest, OpenCheckFlipsPastTheThreshold) {
  TaskScene task_scene = MakeTaskScene("open_grill", Variant::kCanonical, 1);
  SuccessCheck check = CheckEpisode(task_scene);
  EXPECT_FALSE(check.success);
  EXPECT_EQ(check.reason, "lid at 0.00 rad, needs >= 1.00");
  SetLidAngle(task_scene, 0.95);
  EXPECT_FALSE(CheckEpisode(task_scene).success);
  SetLidAngle(task_scene, 1.12);
  check = CheckEpisode(task_scene);
  EXPECT_TRUE(check.success);
  EXPECT_EQ(check.reason, "lid raised to 1.12 rad (needs >= 1.00)");
}

TEST(GrillTasksTest, CloseCheckFlipsPastFiftyDegrees) {
  TaskScene task_scene = MakeTaskScene("close_grill", Variant::kCanonical, 1);
  const double start = task_scene.episode.StartValue(grill::kStartLidAngle);
  const double deg = 3.14159265358979 / 180;
  SuccessCheck check = CheckEpisode(task_scene);
  EXPECT_FALSE(check.success);
  EXPECT_NE(check.reason.find("lid lowered by 0 deg from"), std::string::npos) << check.reason;
  SetLidAngle(task_scene, start - 31 * deg);
  check = CheckEpisode(task_scene);
  EXPECT_FALSE(check.success);
  const std::string from = std::to_string(static_cast<int>(start / deg + 0.5));
  EXPECT_EQ(check.reason, "lid lowered by 31 deg from " + from + " deg, needs >= 50");
  SetLidAngle(task_scene, start - 55 * deg);
  check = CheckEpisode(task_scene);
  EXPECT_TRUE(check.success);
  EXPECT_EQ(check.reason, "lid lowered by 55 deg from " + from + " deg (needs >= 50)");
}

struct ExpertCase {
  const char* task;
  Variant variant;
  uint64_t seed;
};

class GrillExpertTest : public testing::TestWithParam<ExpertCase> {};

TEST_P(GrillExpertTest, Succeeds) {
  const ExpertCase& c = GetParam();
  TaskScene task_scene = MakeTaskScene(c.task, c.variant, c.seed);
  const ExpertRun run = RunExpert(task_scene);
  EXPECT_TRUE(run.check.success) << c.task << " seed " << c.seed << ": " << run.check.reason;
  EXPECT_FALSE(task_scene.scene->panda().grasped().has_value()) << "the expert lets go";
}

// Each stroke grips the handle one way, so a closed lid's plan is one set of poses in the
// grill's frame whatever the grill's pose: a label the network can read off the grill, where
// grips chosen by what the arm could track spread the first pre-grasp over 8 cm.
TEST(GrillExpertPlanTest, OpenGrillPlanIsOneSetOfPosesInTheGrillFrame) {
  std::vector<Eigen::Vector3d> first_seed_p_Grill;
  for (uint64_t seed = 0; seed < 6; ++seed) {
    const TaskScene task_scene = MakeTaskScene("open_grill", Variant::kCanonical, seed);
    const Eigen::Isometry3d X_GrillWorld =
        task_scene.scene->world().GetRootPose(task_scene.episode.task_body).inverse();
    const std::vector<KeyframeAction> plan =
        task_scene.task->PlanExpert(*task_scene.scene, task_scene.episode, {});
    // Two strokes of pre-grasp, grasp and carry, then the retreat: RLBench-like, <= 8.
    ASSERT_EQ(plan.size(), 7u) << "seed " << seed;
    for (size_t k = 0; k < plan.size(); ++k) {
      const Eigen::Vector3d p_Grill = X_GrillWorld * plan[k].X_WorldTcp.translation();
      if (seed == 0) {
        first_seed_p_Grill.push_back(p_Grill);
      } else {
        EXPECT_LT((p_Grill - first_seed_p_Grill[k]).norm(), 1e-3)
            << "seed " << seed << " action " << k;
      }
    }
  }
}

TEST(GrillExpertPlanTest, CloseGrillPlanHasSevenActions) {
  for (uint64_t seed = 0; seed < 3; ++seed) {
    const TaskScene task_scene = MakeTaskScene("close_grill", Variant::kCanonical, seed);
    EXPECT_EQ(task_scene.task->PlanExpert(*task_scene.scene, task_scene.episode, {}).size(), 7u)
        << "seed " << seed;
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, GrillExpertTest,
                         testing::Values(ExpertCase{"open_grill", Variant::kCanonical, 0},
                                         ExpertCase{"open_grill", Variant::kCanonical, 1},
                                         ExpertCase{"open_grill", Variant::kCanonical, 2},
                                         ExpertCase{"open_grill", Variant::kChallenging, 0},
                                         ExpertCase{"open_grill", Variant::kChallenging, 1},
                                         ExpertCase{"close_grill", Variant::kCanonical, 0},
                                         ExpertCase{"close_grill", Variant::kCanonical, 1},
                                         ExpertCase{"close_grill", Variant::kCanonical, 2},
                                         ExpertCase{"close_grill", Variant::kChallenging, 0},
                                         ExpertCase{"close_grill", Variant::kChallenging, 1}),
                         [](const testing::TestParamInfo<ExpertCase>& info) {
                           return std::string(info.param.task) + "_" +
                                  VariantName(info.param.variant) + "_" +
                                  std::to_string(info.param.seed);
                         });

}  // namespace
}  // namespace gos
