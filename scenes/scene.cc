#include "scenes/scene.h"

#include <cstdlib>

#include "base/error.h"
#include "engine/panda.h"
#include "scenes/camera_rig.h"

namespace gos {

namespace fs = std::filesystem;

namespace {

fs::path DefaultAssetDir() {
  if (const char* env = std::getenv("GOS_ASSET_DIR"); env && *env) return env;
  return DefaultPandaUrdfPath().parent_path().parent_path();
}

}  // namespace

Eigen::Isometry3d PandaBasePoseInWorld() {
  Eigen::Isometry3d X_WorldBase = Eigen::Isometry3d::Identity();
  X_WorldBase.translation() = Eigen::Vector3d(-0.3, 0.0, kTableTopHeightM);
  return X_WorldBase;
}

Scene::Scene(std::string name, uint64_t seed, const SceneOptions& options)
    : name_(std::move(name)),
      seed_(seed),
      options_(options),
      asset_dir_(options.asset_dir.empty() ? DefaultAssetDir() : options.asset_dir),
      camera_size_px_(options.camera_size_px) {
  if (camera_size_px_ < 8 || camera_size_px_ > 4096) {
    throw InputError("camera size " + std::to_string(camera_size_px_) + " px is outside [8, 4096]");
  }
  if (!fs::is_directory(asset_dir_)) {
    throw InputError(asset_dir_.string() + ": asset folder not found");
  }
}

fs::path Scene::AssetPath(const std::string& relative) const { return asset_dir_ / relative; }

BodyId Scene::AddObject(const std::string& object_name, const std::string& relative_urdf,
                        const std::string& role, const BodyOptions& options) {
  GOS_CHECK(!render_model_);
  const fs::path file = AssetPath(relative_urdf);
  auto model = std::make_shared<const RobotModel>(LoadUrdfFile(file, asset_dir_));
  BodyOptions named = options;
  named.name = object_name;
  const BodyId body = world_.AddBody(model, named);
  render_builder_.AddBody(*model, body, object_name, role);
  objects_.push_back({object_name, role, body});
  return body;
}

void Scene::AddPanda(const PandaOptions& panda_options) {
  GOS_CHECK(!panda_ && !render_model_);
  const fs::path urdf = options_.robot_urdf.empty() ? DefaultPandaUrdfPath() : options_.robot_urdf;
  auto model = std::make_shared<const RobotModel>(LoadUrdfFile(urdf, options_.robot_root));
  panda_ = std::make_unique<PandaRobot>(&world_, model, panda_options);
  render_builder_.AddBody(*model, panda_->body(), panda_options.name, "robot");
  objects_.push_back({panda_options.name, "robot", panda_->body()});
}

void Scene::SetPartRole(const std::string& part_name, const std::string& role) {
  GOS_CHECK(!render_model_);
  render_builder_.SetRole(part_name, role);
}

void Scene::AddRoomAndTable() {
  BodyOptions fixed;
  fixed.fixed_base = true;
  AddObject("room", "scenes/panda_table/room.urdf", "scene", fixed);
  BodyOptions table = fixed;
  table.X_WorldRoot.translation() = Eigen::Vector3d(0.1, 0.0, 0.0);
  AddObject("table", "scenes/panda_table/table.urdf", "scene", table);
}

void Scene::Settle(double seconds) { Step(static_cast<int>(seconds / world_.time_step_s() + 0.5)); }

void Scene::FinishBuilding() {
  GOS_CHECK(panda_ != nullptr);
  render_model_ = render_builder_.Build();
  part_bindings_ = render_builder_.bindings();
}

void Scene::Step(int steps) {
  for (int i = 0; i < steps; ++i) {
    world_.Step();
    panda_->UpdateGrasp();
  }
}

void Scene::CalcRenderPose(RenderPose* pose) const {
  ComputeRenderPose(world_, part_bindings_, pose);
}

std::vector<Camera> Scene::Cameras() const {
  return MakeCameraRig(camera_size_px_, panda_->X_WorldHand());
}

std::vector<std::string> SceneNames() { return {"panda_table"}; }

std::unique_ptr<Scene> MakeScene(const std::string& name, uint64_t seed,
                                 const SceneOptions& options) {
  if (name == "panda_table") return MakePandaTableScene(seed, options);
  std::string known;
  for (const std::string& scene : SceneNames()) known += (known.empty() ? "" : ", ") + scene;
  throw InputError("unknown scene '" + name + "' (known: " + known + ")");
}

}  // namespace gos
