#include "engine/render_builder.h"

#include <sstream>
#include <stdexcept>

#include "base/error.h"

namespace gos {

namespace {

constexpr float kDefaultGrey = 0.7f;

std::string PartName(const std::string& object, const std::string& link) {
  const std::string prefix = object + "_";
  if (link.rfind(prefix, 0) == 0 && link.size() > prefix.size()) {
    return object + "/" + link.substr(prefix.size());
  }
  return object + "/" + link;
}

std::shared_ptr<const TriangleMesh> PrimitiveMesh(const Geometry& geometry) {
  switch (geometry.type) {
    case GeometryType::kBox:
      return std::make_shared<TriangleMesh>(MakeBoxMesh(geometry.box_size_m));
    case GeometryType::kCylinder:
      return std::make_shared<TriangleMesh>(MakeCylinderMesh(geometry.radius_m, geometry.length_m));
    case GeometryType::kSphere:
      return std::make_shared<TriangleMesh>(MakeSphereMesh(geometry.radius_m));
    case GeometryType::kMesh:
      break;
  }
  return nullptr;
}

}  // namespace

void RenderModelBuilder::AddBody(const RobotModel& model, BodyId body, const std::string& object,
                                 const std::string& role) {
  for (int l = 0; l < static_cast<int>(model.links.size()); ++l) {
    const LinkSpec& link = model.links[l];
    if (link.visuals.empty()) continue;
    RenderPart part;
    part.id = static_cast<uint32_t>(parts_.size() + 1);
    if (part.id >= 65536) throw InputError(model.urdf_file.string() + ": too many render parts");
    part.name = PartName(object, link.name);
    part.object = object;
    part.role = role;
    for (const VisualSpec& visual : link.visuals) {
      const Eigen::Vector4f rgba =
          visual.rgba.value_or(Eigen::Vector4f(kDefaultGrey, kDefaultGrey, kDefaultGrey, 1));
      std::shared_ptr<const Texture> texture;
      if (!visual.texture_file.empty()) {
        auto& cached = texture_cache_[visual.texture_file.string()];
        if (!cached) cached = LoadTextureFile(visual.texture_file);
        texture = cached;
      }
      if (visual.geometry.type != GeometryType::kMesh) {
        RenderGeometry geometry;
        geometry.mesh = PrimitiveMesh(visual.geometry);
        geometry.X_PartMesh = visual.X_LinkGeometry;
        geometry.rgba = rgba;
        geometry.texture = texture;
        part.geometries.push_back(std::move(geometry));
        continue;
      }
      std::ostringstream key;
      key << visual.geometry.mesh_file.string() << '|' << visual.geometry.mesh_scale.transpose();
      auto& pieces = mesh_cache_[key.str()];
      if (pieces.empty()) {
        pieces =
            LoadMeshFile(visual.geometry.mesh_file, model.root_dir, visual.geometry.mesh_scale);
      }
      for (const MeshPiece& piece : pieces) {
        RenderGeometry geometry;
        geometry.mesh = piece.mesh;
        geometry.X_PartMesh = visual.X_LinkGeometry;
        // A URDF material overrides the file's colour, as in ROS tools.
        geometry.rgba = visual.rgba ? *visual.rgba : (piece.has_color ? piece.rgba : rgba);
        geometry.texture = texture;
        if (!geometry.texture && !piece.texture_file.empty()) {
          auto& cached = texture_cache_[piece.texture_file.string()];
          if (!cached) cached = LoadTextureFile(piece.texture_file);
          geometry.texture = cached;
        }
        part.geometries.push_back(std::move(geometry));
      }
    }
    parts_.push_back(std::move(part));
    bindings_.push_back({body, l});
  }
}

void RenderModelBuilder::SetRole(const std::string& part_name, const std::string& role) {
  for (RenderPart& part : parts_) {
    if (part.name == part_name) {
      part.role = role;
      return;
    }
  }
  throw std::invalid_argument("render model: no part named '" + part_name + "'");
}

std::shared_ptr<const RenderModel> RenderModelBuilder::Build() const {
  auto model = std::make_shared<RenderModel>();
  model->parts = parts_;
  return model;
}

void ComputeRenderPose(const PhysicsWorld& world, const std::vector<PartBinding>& bindings,
                       RenderPose* pose) {
  pose->X_WorldPart.resize(bindings.size());
  for (size_t i = 0; i < bindings.size(); ++i) {
    pose->X_WorldPart[i] = world.GetLinkPose(bindings[i].body, bindings[i].link);
  }
}

}  // namespace gos
