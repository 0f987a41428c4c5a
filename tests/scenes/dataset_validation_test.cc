// Well-formed but wrong demos are refused naming the file and the field (issue 15: a zero
// quaternion, a 1e300 target, the keyframe list twice over, no keyframes, an unknown task, a
// camera size or focal length of zero were all trained on without a word).
#include "scenes/dataset_validation.h"

#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "base/error.h"
#include "scenes/camera_rig.h"

namespace gos {
namespace {

// Two keyframes rendered at observations 1 and 2, after the start.
DemoEpisode ValidEpisode() {
  DemoEpisode episode;
  episode.task = "open_oven";
  episode.success = true;
  episode.steps = 300;
  episode.camera_size_px = 96;
  episode.expert_actions = 2;
  episode.observations = {{"obs_0000", 0, -1, std::nullopt},
                          {"obs_0001", 100, 0, std::nullopt},
                          {"obs_0002", 250, 1, std::nullopt}};
  for (int k = 0; k < 2; ++k) {
    DemoKeyframe keyframe;
    keyframe.step = k == 0 ? 100 : 250;
    keyframe.tcp_position = Eigen::Vector3d(0.2, 0.1 * k, 1.1);
    keyframe.reached_tcp_position = keyframe.tcp_position;
    keyframe.observation = k + 1;
    episode.keyframes.push_back(keyframe);
  }
  DemoLabel label;
  label.tcp_position = Eigen::Vector3d(0.2, 0.0, 1.1);
  episode.observations[0].label = label;
  return episode;
}

// `call` throws one line of InputError starting with `prefix` and holding `fragment`.
void ExpectInputError(const std::function<void()>& call, const std::string& prefix,
                      const std::string& fragment) {
  try {
    call();
    ADD_FAILURE() << "accepted; expected '" << fragment << "'";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_EQ(message.rfind(prefix, 0), 0u) << message;
    EXPECT_NE(message.find(fragment), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

void ExpectRefused(const std::function<void(DemoEpisode*)>& spoil, const std::string& fragment) {
  DemoEpisode episode = ValidEpisode();
  spoil(&episode);
  ExpectInputError([&] { ValidateDemoEpisode(episode, "d/meta.json"); }, "d/meta.json: ", fragment);
}

TEST(DatasetValidationTest, AValidEpisodePasses) {
  EXPECT_NO_THROW(ValidateDemoEpisode(ValidEpisode(), "d/meta.json"));
  DemoEpisode failed = ValidEpisode();  // a failed demo may have no keyframes
  failed.success = false;
  failed.keyframes.clear();
  failed.observations = {{"obs_0000", 0, -1, std::nullopt}};
  EXPECT_NO_THROW(ValidateDemoEpisode(failed, "d/meta.json"));
}

TEST(DatasetValidationTest, ImplausibleEpisodesAreRefusedNamingTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ExpectRefused([](DemoEpisode* e) { e->task = "open_fridge"; },
                "task: unknown task 'open_fridge'");
  ExpectRefused([](DemoEpisode* e) { e->camera_size_px = 0; }, "camera_size_px 0 is outside");
  ExpectRefused([](DemoEpisode* e) { e->camera_size_px = 100000; }, "camera_size_px 100000");
  ExpectRefused([](DemoEpisode* e) { e->every = -5; }, "every is negative");
  ExpectRefused([](DemoEpisode* e) { e->expert_actions = -1; }, "expert_actions is negative");
  ExpectRefused([](DemoEpisode* e) { e->keyframes[1].tcp_quaternion.coeffs().setZero(); },
                "keyframe 1 tcp_quaternion_xyzw is not a rotation (norm 0");
  ExpectRefused([](DemoEpisode* e) { e->keyframes[0].reached_tcp_quaternion.coeffs() *= 3; },
                "keyframe 0 reached_tcp_quaternion_xyzw is not a rotation (norm 3");
  ExpectRefused([](DemoEpisode* e) { e->keyframes[0].tcp_position.x() = 1e300; },
                "keyframe 0 tcp_position (1e+300, 0, 1.1) is beyond 10 m");
  ExpectRefused([&](DemoEpisode* e) { e->keyframes[1].reached_tcp_position.z() = nan; },
                "keyframe 1 reached_tcp_position");
  ExpectRefused([](DemoEpisode* e) { e->keyframes[0].joint_positions[3] = 1e9; },
                "keyframe 0 joint_positions hold a value beyond 10");
  ExpectRefused([](DemoEpisode* e) { e->observations[0].label->tcp_position.y() = -50; },
                "observation 'obs_0000' label tcp_position");
  ExpectRefused([](DemoEpisode* e) { e->observations[0].label->tcp_quaternion.coeffs().setZero(); },
                "observation 'obs_0000' label tcp_quaternion_xyzw is not a rotation");
  // Structure: no keyframes in a success, the list twice over, observations out of order.
  ExpectRefused([](DemoEpisode* e) { e->keyframes.clear(); },
                "a successful episode without keyframes");
  ExpectRefused(
      [](DemoEpisode* e) {
        const std::vector<DemoKeyframe> once = e->keyframes;
        e->keyframes.insert(e->keyframes.end(), once.begin(), once.end());
      },
      "keyframe 2 (step 100, observation 1) does not come after keyframe 1 (step 250, "
      "observation 2)");
  ExpectRefused([](DemoEpisode* e) { e->observations[2].dir = "obs_0001"; },
                "observation 'obs_0001' is listed twice");
  ExpectRefused([](DemoEpisode* e) { e->observations[0].step = 5; },
                "is the first but at step 5, not 0");
  ExpectRefused([](DemoEpisode* e) { e->observations[2].step = 50; },
                "observation 'obs_0002' at step 50 comes after step 100");
  ExpectRefused([](DemoEpisode* e) { e->observations[0].keyframe = 1; },
                "observation 'obs_0000' names keyframe 1, which is not rendered there");
  ExpectRefused([](DemoEpisode* e) { e->observations[1].keyframe = 7; }, "names keyframe 7");
}

TEST(DatasetValidationTest, CamerasMustBeRealPinholesWithRigidPoses) {
  const std::vector<Camera> rig = MakeCameraRig(96, Eigen::Isometry3d::Identity());
  for (const Camera& camera : rig) EXPECT_NO_THROW(ValidateDemoCamera(camera, "c.json"));
  const auto expect_refused = [&](const std::function<void(Camera*)>& spoil,
                                  const std::string& fragment) {
    Camera camera = rig.front();
    spoil(&camera);
    ExpectInputError([&] { ValidateDemoCamera(camera, "o/cameras.json"); },
                     "o/cameras.json: camera '" + rig.front().name + "': ", fragment);
  };
  expect_refused([](Camera* c) { c->fx = 0; }, "focal lengths fx 0");
  expect_refused([](Camera* c) { c->fy = -3; }, "must be positive");
  expect_refused([](Camera* c) { c->fx = std::numeric_limits<double>::infinity(); },
                 "must be positive");
  expect_refused([](Camera* c) { c->cx = 1e6; }, "principal point");
  expect_refused([](Camera* c) { c->width = 0; }, "size 0x96 is outside");
  expect_refused([](Camera* c) { c->X_WorldCamera.matrix()(0, 0) = 2; }, "not a rigid transform");
  expect_refused([](Camera* c) { c->X_WorldCamera.matrix()(3, 3) = 0; }, "not a rigid transform");
  expect_refused([](Camera* c) { c->X_WorldCamera.translation().x() = 1e300; },
                 "not a rigid transform");
}

}  // namespace
}  // namespace gos
