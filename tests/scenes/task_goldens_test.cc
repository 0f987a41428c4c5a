// Golden front views of every task at seed 0, canonical and challenging.
#include <gtest/gtest.h>

#include "engine/image_io.h"
#include "engine/renderer.h"
#include "scenes/task.h"
#include "scenes/task_scene.h"
#include "tests/support/golden.h"

namespace gos {
namespace {

class TaskGoldenTest : public ::testing::TestWithParam<std::tuple<std::string, Variant>> {};

TEST_P(TaskGoldenTest, FrontViewAtSeedZero) {
  const auto& [task, variant] = GetParam();
  const TaskScene task_scene = MakeTaskScene(task, variant, 0);
  const auto renderer = Renderer::Create(task_scene.scene->render_model());
  RenderPose pose;
  task_scene.scene->CalcRenderPose(&pose);
  const std::vector<Camera> cameras = task_scene.scene->Cameras();
  ASSERT_EQ(cameras[0].name, "front");
  std::vector<RgbdFrame> frames;
  renderer->Render(pose, {cameras[0]}, &frames);
  const std::string name = "scenes/" + task + "_" + VariantName(variant) + "_front";
  testing::ExpectImageMatchesGolden(name + "_rgb", MakeRgbPngImage(frames[0]), {24, 0.01});
  testing::ExpectImageMatchesGolden(name + "_seg", MakePartIdPngImage(frames[0]), {0, 0.01});
}

std::vector<std::tuple<std::string, Variant>> AllTaskVariants() {
  std::vector<std::tuple<std::string, Variant>> cases;
  for (const char* task :
       {"open_oven", "turn_oven_on", "open_grill", "close_grill", "get_ice_from_fridge"}) {
    cases.emplace_back(task, Variant::kCanonical);
    cases.emplace_back(task, Variant::kChallenging);
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Tasks, TaskGoldenTest, ::testing::ValuesIn(AllTaskVariants()),
                         [](const auto& info) {
                           return std::get<0>(info.param) + "_" +
                                  VariantName(std::get<1>(info.param));
                         });

}  // namespace
}  // namespace gos
