// TEMPORARY minimal version so the tree links; the objects engineer replaces this file.
#include "scenes/variants.h"

namespace gos {

const std::vector<ObjectKind>& DistractorKinds() {
  static const std::vector<ObjectKind> kinds;
  return kinds;
}
const std::vector<ObjectKind>& ConstraintKinds() {
  static const std::vector<ObjectKind> kinds;
  return kinds;
}
WorldBox TableArea() {
  WorldBox box;
  box.min_W = Eigen::Vector3d(-0.55, -0.55, kTableTopHeightM);
  box.max_W = Eigen::Vector3d(0.75, 0.55, kTableTopHeightM);
  return box;
}
void AddDistractors(Scene&, std::mt19937_64&, bool, int, const std::vector<WorldBox>&,
                    TaskEpisode*) {}
void AddConstraintObjects(Scene&, std::mt19937_64&, const ApproachGeometry&, int, TaskEpisode*) {}
SuccessCheck CheckConstraintsUndisturbed(const Scene&, const TaskEpisode&) { return {true, ""}; }

}  // namespace gos
