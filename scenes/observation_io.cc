#include "scenes/observation_io.h"

#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/file_io.h"
#include "engine/image_io.h"

namespace gos {

namespace {

using Json = nlohmann::ordered_json;

Json MatrixRows(const Eigen::MatrixXd& m) {
  Json rows = Json::array();
  for (int r = 0; r < m.rows(); ++r) {
    Json row = Json::array();
    for (int c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

std::string CamerasJson(const std::vector<Camera>& cameras) {
  Json json = Json::object();
  for (const Camera& camera : cameras) {
    json[camera.name] = {{"width", camera.width},
                         {"height", camera.height},
                         {"K", MatrixRows(camera.K())},
                         {"world_from_camera", MatrixRows(camera.X_WorldCamera.matrix())}};
  }
  return json.dump(2) + "\n";
}

std::string SegmentsJson(const RenderModel& model) {
  Json json = Json::object();
  for (const RenderPart& part : model.parts) {
    json[std::to_string(part.id)] = {
        {"name", part.name}, {"object", part.object}, {"role", part.role}};
  }
  return json.dump(2) + "\n";
}

void WriteObservation(const std::filesystem::path& dir, const std::vector<Camera>& cameras,
                      const std::vector<RgbdFrame>& frames, const RenderModel& model) {
  GOS_CHECK(cameras.size() == frames.size());
  CreateOutputDirectory(dir);
  for (size_t i = 0; i < cameras.size(); ++i) WriteRgbdFramePngs(frames[i], dir, cameras[i].name);
  WriteTextFileAtomically(dir / "cameras.json", CamerasJson(cameras));
  WriteTextFileAtomically(dir / "segments.json", SegmentsJson(model));
}

}  // namespace gos
