#include "scenes/task_scene.h"

#include <random>

#include "base/error.h"
#include "engine/panda.h"
#include "scenes/variants.h"

namespace gos {

Eigen::Isometry3d ReadyTcpPoseInWorld() {
  // The ready pose's TCP, computed once from the shipped Panda's kinematics constants.
  static const Eigen::Isometry3d X_WorldTcp = [] {
    const RobotModel panda = LoadUrdfFile(DefaultPandaUrdfPath());
    return PandaBasePoseInWorld() * MakePandaArmChain(panda).CalcToolPose(PandaReadyPose());
  }();
  return X_WorldTcp;
}

Eigen::Vector3d GeometryHalfExtent(const Geometry& geometry) {
  switch (geometry.type) {
    case GeometryType::kBox:
      return geometry.box_size_m / 2;
    case GeometryType::kCylinder:
      return Eigen::Vector3d(geometry.radius_m, geometry.radius_m, geometry.length_m / 2);
    case GeometryType::kSphere:
      return Eigen::Vector3d::Constant(geometry.radius_m);
    case GeometryType::kMesh:
      break;
  }
  return Eigen::Vector3d::Constant(0.05);
}

std::vector<OrientedBox> BodyGeometryBoxes(const PhysicsWorld& world, BodyId body) {
  const RobotModel& model = world.body_model(body);
  std::vector<OrientedBox> boxes;
  for (int l = 0; l < static_cast<int>(model.links.size()); ++l) {
    const Eigen::Isometry3d X_WorldLink = world.GetLinkPose(body, l);
    for (const CollisionSpec& collision : model.links[l].collisions) {
      boxes.emplace_back(X_WorldLink * collision.X_LinkGeometry,
                         GeometryHalfExtent(collision.geometry));
    }
  }
  return boxes;
}

WorldBox BodyWorldBox(const PhysicsWorld& world, BodyId body) {
  WorldBox box;
  box.min_W = Eigen::Vector3d::Constant(1e9);
  box.max_W = Eigen::Vector3d::Constant(-1e9);
  for (const OrientedBox& piece : BodyGeometryBoxes(world, body)) {
    const WorldBox bounds = piece.Bounds();
    box.min_W = box.min_W.cwiseMin(bounds.min_W);
    box.max_W = box.max_W.cwiseMax(bounds.max_W);
  }
  return box;
}

TaskScene MakeTaskScene(const std::string& task_name, Variant variant, uint64_t seed,
                        const SceneOptions& options) {
  TaskScene result;
  result.task = FindTask(task_name);
  result.scene = std::make_unique<Scene>(task_name, seed, options);
  Scene& scene = *result.scene;
  TaskEpisode& episode = result.episode;
  episode.task = task_name;
  episode.variant = variant;
  episode.seed = seed;
  // One generator drawn in a fixed order: the same seed gives the same episode.
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + static_cast<uint64_t>(variant));
  const std::vector<std::string> goals = result.task->language_goals();
  episode.language_goal = goals[std::uniform_int_distribution<size_t>(0, goals.size() - 1)(rng)];

  scene.AddRoomAndTable();
  PandaOptions panda;
  panda.X_WorldBase = PandaBasePoseInWorld();
  scene.AddPanda(panda);
  result.task->AddTaskObjects(scene, rng, &episode);

  ApproachGeometry approach = result.task->Approach(scene, episode);
  const std::vector<OrientedBox>& keep_free = approach.keep_free;
  if (variant == Variant::kChallenging || variant == Variant::kChallengingTrain) {
    approach.expert_path = {scene.panda().X_WorldTcp()};
    for (const Eigen::Isometry3d& X_WorldTcp : result.task->ExpertSweptPoses(scene, episode)) {
      approach.expert_path.push_back(X_WorldTcp);
    }
    const int constraints = std::uniform_int_distribution<int>(1, 2)(rng);
    AddConstraintObjects(scene, rng, approach, constraints, &episode);
    const int distractors = std::uniform_int_distribution<int>(3, 4)(rng);
    AddDistractors(scene, rng, /*unseen=*/variant == Variant::kChallenging, distractors, keep_free,
                   &episode, DistractorFit::kShapes);
  } else {
    const int distractors = std::uniform_int_distribution<int>(0, 2)(rng);
    AddDistractors(scene, rng, /*unseen=*/false, distractors, keep_free, &episode);
  }
  scene.FinishBuilding();
  scene.Settle(options.settle_time_s);
  for (BodyId body : episode.constraint_bodies) {
    episode.constraint_start_poses.push_back(scene.world().GetRootPose(body));
  }
  result.task->OnSettled(scene, &episode);
  return result;
}

SuccessCheck CheckEpisode(const TaskScene& task_scene) {
  const SuccessCheck constraints =
      CheckConstraintsUndisturbed(*task_scene.scene, task_scene.episode);
  if (!constraints.success) return constraints;
  return task_scene.task->Check(*task_scene.scene, task_scene.episode);
}

std::vector<WorldBox> ConstraintObstacles(const TaskScene& task_scene, double margin_m) {
  std::vector<WorldBox> boxes;
  for (BodyId body : task_scene.episode.constraint_bodies) {
    WorldBox box = BodyWorldBox(task_scene.scene->world(), body);
    box.min_W -= Eigen::Vector3d::Constant(margin_m);
    box.max_W += Eigen::Vector3d::Constant(margin_m);
    boxes.push_back(box);
  }
  return boxes;
}

}  // namespace gos
