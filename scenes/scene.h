// A live scene: the physics world, the Panda, the other bodies, their render description and
// the six-camera rig. The render model and bindings are fixed for the episode; physics state
// and poses change as it runs.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "engine/panda_robot.h"
#include "engine/physics_world.h"
#include "engine/render_builder.h"
#include "engine/render_model.h"

namespace gos {

struct SceneOptions {
  std::filesystem::path asset_dir;   // empty: $GOS_ASSET_DIR or the build's assets/
  std::filesystem::path robot_urdf;  // empty: the shipped Panda
  std::filesystem::path robot_root;  // asset root for robot_urdf; empty: its folder
  int camera_size_px = 192;
  double settle_time_s = 0.25;  // physics run before the first observation
};

struct SceneObject {
  std::string name;  // e.g. "lidbox"
  std::string role;  // goal | constraint | distractor | robot | scene
  BodyId body = -1;
};

class Scene {
 public:
  Scene(std::string name, uint64_t seed, const SceneOptions& options);

  const std::string& name() const { return name_; }
  uint64_t seed() const { return seed_; }
  PhysicsWorld& world() { return world_; }
  const PhysicsWorld& world() const { return world_; }
  PandaRobot& panda() { return *panda_; }
  const PandaRobot& panda() const { return *panda_; }
  const std::vector<SceneObject>& objects() const { return objects_; }
  const std::shared_ptr<const RenderModel>& render_model() const { return render_model_; }
  const std::vector<PartBinding>& part_bindings() const { return part_bindings_; }
  int camera_size_px() const { return camera_size_px_; }

  // Adds a body from a URDF under the asset folder and records its role. Used while building.
  BodyId AddObject(const std::string& object_name, const std::string& relative_urdf,
                   const std::string& role, const BodyOptions& options);
  // Sets the segmentation role of one part, e.g. "oven/door" -> "goal". Used while building.
  void SetPartRole(const std::string& part_name, const std::string& role);
  // Adds the room and the table (top at kTableTopHeightM). Used while building.
  void AddRoomAndTable();
  // Creates the Panda; called once while building.
  void AddPanda(const PandaOptions& options);
  // Freezes the render model; called once when the scene is built.
  void FinishBuilding();

  // Physics steps, each followed by the grasp rule.
  void Step(int steps = 1);
  // Runs the physics for `seconds` (used once after building).
  void Settle(double seconds);

  void CalcRenderPose(RenderPose* pose) const;
  // front, back, left, right, overhead, wrist (posed from the current hand pose).
  std::vector<Camera> Cameras() const;

  std::filesystem::path AssetPath(const std::string& relative) const;

 private:
  std::string name_;
  uint64_t seed_;
  SceneOptions options_;
  std::filesystem::path asset_dir_;
  int camera_size_px_;
  PhysicsWorld world_;
  std::unique_ptr<PandaRobot> panda_;
  std::vector<SceneObject> objects_;
  RenderModelBuilder render_builder_;
  std::shared_ptr<const RenderModel> render_model_;
  std::vector<PartBinding> part_bindings_;
};

// The scenes `gos render --scene` knows.
std::vector<std::string> SceneNames();
// Builds a scene by name; throws InputError for an unknown name.
std::unique_ptr<Scene> MakeScene(const std::string& name, uint64_t seed,
                                 const SceneOptions& options = {});

// The test scene: Panda on a table in a room, a cube, a can, a ball and the articulated lid
// box (revolute lid, continuous knob, prismatic button). Seed moves objects on the table.
std::unique_ptr<Scene> MakePandaTableScene(uint64_t seed, const SceneOptions& options = {});

// Where the Panda stands: its base on the table, facing +x; table top at z = 0.75 m.
inline constexpr double kTableTopHeightM = 0.75;
Eigen::Isometry3d PandaBasePoseInWorld();

}  // namespace gos
