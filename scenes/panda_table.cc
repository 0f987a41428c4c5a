// The panda_table test scene: every joint type and every camera exercised before the task
// scenes exist.
#include <random>

#include "engine/panda.h"
#include "scenes/scene.h"

namespace gos {

namespace {

Eigen::Isometry3d PoseOnTable(double x, double y, double z_above_top, double yaw_rad) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, kTableTopHeightM + z_above_top);
  return X;
}

}  // namespace

std::unique_ptr<Scene> MakePandaTableScene(uint64_t seed, const SceneOptions& options) {
  auto scene = std::make_unique<Scene>("panda_table", seed, options);
  // One generator, drawn in a fixed order, so a seed always gives the same layout.
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.04, 0.04);
  std::uniform_real_distribution<double> yaw(-0.5, 0.5);

  scene->AddRoomAndTable();
  BodyOptions fixed;
  fixed.fixed_base = true;

  BodyOptions lidbox = fixed;
  lidbox.motors_enabled = false;  // passive joints with URDF friction
  lidbox.X_WorldRoot = PoseOnTable(0.35 + jitter(rng), 0.22 + jitter(rng), 0.0, yaw(rng) - 0.3);
  const BodyId lidbox_body =
      scene->AddObject("lidbox", "scenes/panda_table/lidbox.urdf", "goal", lidbox);

  BodyOptions loose;
  loose.fixed_base = false;
  loose.rolling_friction = 0.002;
  loose.X_WorldRoot = PoseOnTable(0.30 + jitter(rng), -0.15 + jitter(rng), 0.025, yaw(rng));
  const BodyId cube = scene->AddObject("cube", "scenes/panda_table/cube.urdf", "distractor", loose);
  loose.X_WorldRoot = PoseOnTable(0.45 + jitter(rng), -0.02 + jitter(rng), 0.05, 0.0);
  scene->AddObject("can", "scenes/panda_table/can.urdf", "distractor", loose);
  loose.X_WorldRoot = PoseOnTable(0.15 + jitter(rng), -0.30 + jitter(rng), 0.03, 0.0);
  scene->AddObject("ball", "scenes/panda_table/ball.urdf", "distractor", loose);

  PandaOptions panda;
  panda.X_WorldBase = PandaBasePoseInWorld();
  scene->AddPanda(panda);
  scene->panda().AddGraspable({cube, 0});
  const RobotModel& lidbox_model = scene->world().body_model(lidbox_body);
  scene->panda().AddGraspable({lidbox_body, lidbox_model.FindLink("lid")});

  // The lid starts slightly open by a seeded amount.
  Eigen::VectorXd q_lidbox = Eigen::VectorXd::Zero(lidbox_model.num_positions());
  q_lidbox[lidbox_model.PositionIndex("lid_hinge")] =
      std::uniform_real_distribution<double>(0.0, 0.6)(rng);
  scene->world().SetJointPositions(lidbox_body, q_lidbox);

  scene->FinishBuilding();
  scene->Settle(options.settle_time_s);
  return scene;
}

}  // namespace gos
