#include <map>
#include <set>

#include <gtest/gtest.h>

#include "engine/image_io.h"
#include "engine/panda.h"
#include "engine/renderer.h"
#include "scenes/camera_rig.h"
#include "scenes/scene.h"
#include "tests/support/golden.h"

namespace gos {
namespace {

struct Observation {
  std::vector<Camera> cameras;
  std::vector<RgbdFrame> frames;
};

Observation Render(const Scene& scene, Renderer& renderer) {
  Observation observation;
  RenderPose pose;
  scene.CalcRenderPose(&pose);
  observation.cameras = scene.Cameras();
  renderer.Render(pose, observation.cameras, &observation.frames);
  return observation;
}

// Moves the arm to q_goal along a straight joint-space line over `steps` physics steps.
void MoveArm(Scene& scene, const Eigen::VectorXd& q_goal, int steps) {
  const Eigen::VectorXd q_start = scene.panda().arm_positions();
  for (int s = 1; s <= steps; ++s) {
    scene.panda().SetArmTargets(q_start + (q_goal - q_start) * (double(s) / steps));
    scene.Step();
  }
  scene.Step(60);
}

Eigen::VectorXd SolveTcp(const Scene& scene, const Eigen::Vector3d& p_WorldTcp) {
  const PandaRobot& panda = scene.panda();
  // Keep the ready pose's orientation: gripper pointing down.
  Eigen::Isometry3d X_WorldTcp = panda.X_WorldBase() * panda.arm().CalcToolPose(PandaReadyPose());
  X_WorldTcp.translation() = p_WorldTcp;
  const IkResult ik =
      panda.arm().SolveIk(panda.X_WorldBase().inverse() * X_WorldTcp, panda.arm_positions());
  EXPECT_TRUE(ik.success) << p_WorldTcp.transpose();
  return ik.q;
}

TEST(PandaTableTest, EveryPartHasItsOwnIdAndShowsUp) {
  const auto scene = MakePandaTableScene(0);
  const RenderModel& model = *scene->render_model();
  std::set<std::string> names;
  for (const RenderPart& part : model.parts) {
    EXPECT_TRUE(names.insert(part.name).second) << "duplicate part name " << part.name;
  }
  for (const char* name :
       {"panda/link0", "panda/link1", "panda/link2", "panda/link3", "panda/link4", "panda/link5",
        "panda/link6", "panda/link7", "panda/hand", "panda/leftfinger", "panda/rightfinger",
        "table/top", "lidbox/base", "lidbox/lid", "lidbox/knob", "lidbox/button", "cube/body",
        "can/body", "ball/body"}) {
    EXPECT_TRUE(names.count(name)) << "missing part " << name;
  }
  const auto renderer = Renderer::Create(scene->render_model());
  const Observation observation = Render(*scene, *renderer);
  ASSERT_EQ(observation.frames.size(), 6u);
  std::map<uint32_t, int> pixels_per_id;
  for (const RgbdFrame& frame : observation.frames) {
    for (uint32_t id : frame.part_id) ++pixels_per_id[id];
  }
  for (const RenderPart& part : model.parts) {
    if (part.name == "panda/link8") continue;  // the flange has no visual of its own
    EXPECT_GT(pixels_per_id[part.id], 0) << part.name << " is seen by no camera";
  }
  for (const auto& [id, count] : pixels_per_id) {
    EXPECT_LE(id, model.parts.size()) << "an id that names no part";
  }
}

TEST(PandaTableTest, SameSeedGivesIdenticalImagesAndAnotherSeedDiffers) {
  const auto a = MakePandaTableScene(3);
  const auto b = MakePandaTableScene(3);
  const auto c = MakePandaTableScene(4);
  const auto renderer = Renderer::Create(a->render_model());
  const Observation first = Render(*a, *renderer);
  const Observation again = Render(*a, *renderer);
  const Observation twin = Render(*b, *renderer);
  const Observation other = Render(*c, *renderer);
  bool any_difference = false;
  for (size_t i = 0; i < first.frames.size(); ++i) {
    EXPECT_EQ(first.frames[i].rgb, again.frames[i].rgb) << first.cameras[i].name;
    EXPECT_EQ(first.frames[i].depth_m, again.frames[i].depth_m);
    EXPECT_EQ(first.frames[i].part_id, again.frames[i].part_id);
    EXPECT_EQ(first.frames[i].rgb, twin.frames[i].rgb) << first.cameras[i].name;
    EXPECT_EQ(first.frames[i].part_id, twin.frames[i].part_id);
    any_difference |= first.frames[i].rgb != other.frames[i].rgb;
  }
  EXPECT_TRUE(any_difference);
}

TEST(PandaTableTest, WristCameraMovesWithTheHand) {
  auto scene = MakePandaTableScene(0);
  const Camera before = scene->Cameras()[5];
  ASSERT_EQ(before.name, "wrist");
  Eigen::VectorXd q = PandaReadyPose();
  q[0] += 0.5;
  scene->panda().Reset(q, true);
  const Camera after = scene->Cameras()[5];
  EXPECT_GT((after.X_WorldCamera.translation() - before.X_WorldCamera.translation()).norm(), 0.1);
  EXPECT_TRUE(after.X_WorldCamera.isApprox(scene->panda().X_WorldHand() * WristCameraInHand()));
}

TEST(PandaTableTest, GraspAttachesOnCloseAndReleasesOnOpen) {
  auto scene = MakePandaTableScene(0);
  PandaRobot& panda = scene->panda();
  const BodyId cube = scene->world().FindBody("cube");
  const Eigen::Vector3d p_cube = scene->world().GetRootPose(cube).translation();
  MoveArm(*scene, SolveTcp(*scene, p_cube + Eigen::Vector3d(0, 0, 0.12)), 240);
  MoveArm(*scene, SolveTcp(*scene, p_cube + Eigen::Vector3d(0, 0, 0.005)), 240);
  EXPECT_FALSE(panda.grasped().has_value());  // open gripper: no attachment

  panda.SetGripperOpen(false);
  for (int s = 0; s < 120; ++s) {
    scene->Step();
    const Eigen::Vector2d fingers = panda.finger_positions();
    EXPECT_NEAR(fingers[0], fingers[1], 2e-3) << "step " << s;  // coupled fingers
  }
  ASSERT_TRUE(panda.grasped().has_value());
  EXPECT_EQ(panda.grasped()->body, cube);
  // The fingers stop on the 5 cm cube, not closed.
  EXPECT_NEAR(panda.finger_positions().sum(), 0.05, 0.006);

  MoveArm(*scene, SolveTcp(*scene, p_cube + Eigen::Vector3d(0, 0, 0.2)), 240);
  const double lifted_z = scene->world().GetRootPose(cube).translation().z();
  EXPECT_GT(lifted_z, p_cube.z() + 0.15);

  panda.SetGripperOpen(true);
  scene->Step(360);
  EXPECT_FALSE(panda.grasped().has_value());
  EXPECT_NEAR(scene->world().GetRootPose(cube).translation().z(), p_cube.z(), 0.01);
  const Eigen::Vector2d open = panda.finger_positions();
  EXPECT_NEAR(open[0], kPandaFingerTravelM, 2e-3);
  EXPECT_NEAR(open[0], open[1], 2e-3);
}

// Goldens of every camera of the fixed scene. llvmpipe is deterministic on one machine; the
// tolerance absorbs rasterisation differences between Mesa builds and CPUs.
TEST(PandaTableTest, EveryCameraMatchesItsGolden) {
  const auto scene = MakePandaTableScene(0);
  const auto renderer = Renderer::Create(scene->render_model());
  const Observation observation = Render(*scene, *renderer);
  const testing::Tolerance rgb_tolerance{24, 0.01};
  const testing::Tolerance id_tolerance{0, 0.01};
  ASSERT_EQ(observation.cameras.size(), 6u);
  for (size_t index = 0; index < observation.cameras.size(); ++index) {
    const std::string name = "scenes/panda_table_" + observation.cameras[index].name;
    testing::ExpectImageMatchesGolden(name + "_rgb", MakeRgbPngImage(observation.frames[index]),
                                      rgb_tolerance);
    testing::ExpectImageMatchesGolden(name + "_seg", MakePartIdPngImage(observation.frames[index]),
                                      id_tolerance);
  }
}

}  // namespace
}  // namespace gos
