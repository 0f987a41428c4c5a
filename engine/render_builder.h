// Turns bodies of a PhysicsWorld into the renderer's plain scene description: one RenderPart
// per link that has visuals, named "<object>/<link>", and the binding that poses it each frame.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/mesh.h"
#include "engine/physics_world.h"
#include "engine/render_model.h"
#include "engine/robot_model.h"

namespace gos {

// Which body and link moves a render part.
struct PartBinding {
  BodyId body = -1;
  int link = 0;
};

class RenderModelBuilder {
 public:
  // Adds a part for every link of `model` with visual geometry; ids are assigned in order
  // from 1. The link name loses a leading "<object>_" ("panda_link3" -> "panda/link3").
  // Throws InputError for a mesh or texture that cannot be loaded.
  void AddBody(const RobotModel& model, BodyId body, const std::string& object,
               const std::string& role);

  // Changes the role of an added part (e.g. "goal" for an oven's door, "scene" for its body).
  // Throws std::invalid_argument when no part has that name.
  void SetRole(const std::string& part_name, const std::string& role);

  std::shared_ptr<const RenderModel> Build() const;
  const std::vector<PartBinding>& bindings() const { return bindings_; }

 private:
  std::vector<RenderPart> parts_;
  std::vector<PartBinding> bindings_;
  std::map<std::string, std::vector<MeshPiece>> mesh_cache_;  // by absolute file + scale
  std::map<std::string, std::shared_ptr<const Texture>> texture_cache_;
};

// Poses of every part for the current world state. pose->X_WorldPart is resized once.
void ComputeRenderPose(const PhysicsWorld& world, const std::vector<PartBinding>& bindings,
                       RenderPose* pose);

}  // namespace gos
