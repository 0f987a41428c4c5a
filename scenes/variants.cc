// Distractors and constraint objects (assets/objects/, written by tools/make_object_urdfs.py
// and tools/make_object_meshes.cc) and their seeded placement on the table.
#include "scenes/variants.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>

#include "engine/error.h"
#include "scenes/expert.h"
#include "scenes/expert_util.h"
#include "scenes/task_scene.h"

namespace gos {

namespace {

constexpr double kPi = 3.14159265358979323846;
// Objects are dropped from just above the table so that they settle without a bounce.
constexpr double kDropHeightM = 0.002;
// Gap kept between placed objects, and between an object and a keep-free box.
constexpr double kGapM = 0.015;
// The Panda's base (and the swept space of its lower links) stays free within this radius.
constexpr double kRobotBaseKeepOutM = 0.2;
// The expert's obstacles are the constraint boxes grown by kObstacleMarginM (6 cm, expert.h):
// the approach's start and goal, and the columns above them, stay this much further out, so
// that the hand and fingers fit beside the object at the goal.
constexpr double kEndpointClearanceM = 0.04;
// Highest TCP a detour over the top may need (world z): the ready TCP is at ~1.24 m.
constexpr double kMaxDetourHeightM = 1.36;
constexpr int kDistractorTries = 200;
constexpr int kConstraintTries = 60;
// Knock thresholds of the design.
constexpr double kMaxMovedM = 0.02;
constexpr double kMaxTippedRad = 10.0 * kPi / 180.0;

// One collision geometry of a kind, posed in the object's root frame (fixed joints folded in).
struct RootGeometry {
  Eigen::Isometry3d X_RootGeometry;
  Eigen::Vector3d half_extent;  // of the geometry's own box
};

// A kind's collision geometry, read once from its URDF.
struct KindShape {
  std::vector<RootGeometry> geometries;
  Eigen::Vector3d min_Root, max_Root;  // box of all geometries in the root frame
  double height_m() const { return max_Root.z() - min_Root.z(); }
};

Eigen::Vector3d HalfExtent(const Geometry& geometry) {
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
  return Eigen::Vector3d::Constant(0.05);  // as BodyWorldBox does
}

const KindShape& ShapeOf(const Scene& scene, const ObjectKind& kind) {
  // Keyed by the resolved file: scenes may use different asset folders.
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<KindShape>> cache;
  const std::filesystem::path file = scene.AssetPath(kind.urdf);
  std::lock_guard<std::mutex> lock(mutex);
  std::unique_ptr<KindShape>& entry = cache[file.string()];
  if (entry) return *entry;
  const RobotModel model = LoadUrdfFile(file, scene.AssetPath(""));
  auto shape = std::make_unique<KindShape>();
  std::vector<Eigen::Isometry3d> X_RootLink(model.links.size(), Eigen::Isometry3d::Identity());
  for (const JointSpec& joint : model.joints) {
    // Only fixed joints: the object is rigid, so the zero configuration is its shape.
    X_RootLink[joint.child_link] = X_RootLink[joint.parent_link] * joint.X_ParentJoint;
  }
  shape->min_Root = Eigen::Vector3d::Constant(1e9);
  shape->max_Root = Eigen::Vector3d::Constant(-1e9);
  for (size_t l = 0; l < model.links.size(); ++l) {
    for (const CollisionSpec& collision : model.links[l].collisions) {
      RootGeometry geometry{X_RootLink[l] * collision.X_LinkGeometry,
                            HalfExtent(collision.geometry)};
      const Eigen::Vector3d extent =
          geometry.X_RootGeometry.linear().cwiseAbs() * geometry.half_extent;
      shape->min_Root = shape->min_Root.cwiseMin(geometry.X_RootGeometry.translation() - extent);
      shape->max_Root = shape->max_Root.cwiseMax(geometry.X_RootGeometry.translation() + extent);
      shape->geometries.push_back(geometry);
    }
  }
  GOS_CHECK(!shape->geometries.empty());
  entry = std::move(shape);
  return *entry;
}

// The world box BodyWorldBox will report once the kind is added at X_WorldRoot.
WorldBox PredictWorldBox(const KindShape& shape, const Eigen::Isometry3d& X_WorldRoot) {
  WorldBox box;
  box.min_W = Eigen::Vector3d::Constant(1e9);
  box.max_W = Eigen::Vector3d::Constant(-1e9);
  for (const RootGeometry& geometry : shape.geometries) {
    const Eigen::Isometry3d X_WorldGeometry = X_WorldRoot * geometry.X_RootGeometry;
    const Eigen::Vector3d extent = X_WorldGeometry.linear().cwiseAbs() * geometry.half_extent;
    box.min_W = box.min_W.cwiseMin(X_WorldGeometry.translation() - extent);
    box.max_W = box.max_W.cwiseMax(X_WorldGeometry.translation() + extent);
  }
  return box;
}

// True when the segment a_W -> b_W passes through one of the object's collision geometries
// (their own oriented boxes, not the world-aligned box around the object).
bool SegmentHitsShape(const KindShape& shape, const Eigen::Isometry3d& X_WorldRoot,
                      const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W) {
  for (const RootGeometry& geometry : shape.geometries) {
    const Eigen::Isometry3d X_GeometryWorld = (X_WorldRoot * geometry.X_RootGeometry).inverse();
    WorldBox local;
    local.min_W = -geometry.half_extent;
    local.max_W = geometry.half_extent;
    if (local.IntersectsSegment(X_GeometryWorld * a_W, X_GeometryWorld * b_W)) return true;
  }
  return false;
}

bool BoxesOverlap(const WorldBox& a, const WorldBox& b, double gap) {
  for (int i = 0; i < 3; ++i) {
    if (a.max_W[i] + gap <= b.min_W[i] || b.max_W[i] + gap <= a.min_W[i]) return false;
  }
  return true;
}

WorldBox Grown(const WorldBox& box, double margin) {
  WorldBox grown = box;
  grown.min_W -= Eigen::Vector3d::Constant(margin);
  grown.max_W += Eigen::Vector3d::Constant(margin);
  return grown;
}

// Boxes of every body already in the scene except the room, the table and the robot: the task
// object(s) and objects placed before.
std::vector<WorldBox> OccupiedBoxes(const Scene& scene) {
  std::vector<WorldBox> boxes;
  for (const SceneObject& object : scene.objects()) {
    // By name: a task object's body may carry role "scene" with only its goal parts "goal".
    if (object.name == "room" || object.name == "table" || object.role == "robot") continue;
    boxes.push_back(BodyWorldBox(scene.world(), object.body));
  }
  return boxes;
}

// A name not yet used in the scene: "mug_red", then "mug_red_2", ...
std::string UniqueName(const Scene& scene, const std::string& base) {
  const auto taken = [&](const std::string& name) {
    for (const SceneObject& object : scene.objects()) {
      if (object.name == name) return true;
    }
    return scene.world().FindBody(name) >= 0;
  };
  if (!taken(base)) return base;
  for (int i = 2;; ++i) {
    const std::string name = base + "_" + std::to_string(i);
    if (!taken(name)) return name;
  }
}

Eigen::Isometry3d PoseOnTable(double x, double y, double yaw) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, kTableTopHeightM + kDropHeightM);
  return X;
}

// Inside the placement area, off the robot base, clear of `blocked` (with a gap).
bool SpotIsFree(const WorldBox& box, const std::vector<WorldBox>& blocked) {
  const WorldBox area = TableArea();
  if (box.min_W.x() < area.min_W.x() || box.max_W.x() > area.max_W.x() ||
      box.min_W.y() < area.min_W.y() || box.max_W.y() > area.max_W.y()) {
    return false;
  }
  const Eigen::Vector2d base = PandaBasePoseInWorld().translation().head<2>();
  const Eigen::Vector2d nearest = base.cwiseMax(box.min_W.head<2>()).cwiseMin(box.max_W.head<2>());
  if ((nearest - base).norm() < kRobotBaseKeepOutM) return false;
  for (const WorldBox& other : blocked) {
    if (BoxesOverlap(box, other, kGapM)) return false;
  }
  return true;
}

BodyOptions FloatingOptions(const Eigen::Isometry3d& X_WorldRoot) {
  BodyOptions options;
  options.fixed_base = false;
  options.X_WorldRoot = X_WorldRoot;
  options.lateral_friction = 0.9;
  // A little rolling friction keeps cylinders from creeping on the table.
  options.rolling_friction = 0.002;
  return options;
}

// True when the expert can still get from a_W to b_W: the obstacles (grown as in
// scenes/expert.cc) leave both ends and the goal's vertical free, and InsertDetours finds a
// path over the top (not too high for the arm) or around the side that hits none of them.
bool DetourExists(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W,
                  std::vector<WorldBox> obstacles, const WorldBox& candidate) {
  const WorldBox grown = Grown(candidate, kObstacleMarginM);
  const WorldBox clear = Grown(candidate, kObstacleMarginM + kEndpointClearanceM);
  // The start only needs to be outside the expert's box: the detour first rises from there.
  if (Grown(grown, 0.01).Contains(a_W) || clear.Contains(b_W)) return false;
  // The hand comes down onto (or in towards) the goal: keep the goal's column free.
  if (b_W.x() > clear.min_W.x() && b_W.x() < clear.max_W.x() && b_W.y() > clear.min_W.y() &&
      b_W.y() < clear.max_W.y()) {
    return false;
  }
  obstacles.push_back(grown);
  Eigen::Isometry3d X_WorldTcp_start = Eigen::Isometry3d::Identity();
  X_WorldTcp_start.translation() = a_W;
  KeyframeAction goal;
  goal.X_WorldTcp.translation() = b_W;
  const std::vector<KeyframeAction> plan = InsertDetours(X_WorldTcp_start, {goal}, obstacles);
  if (PlanHitsObstacles(X_WorldTcp_start, plan, obstacles)) return false;
  for (const KeyframeAction& action : plan) {
    if (action.X_WorldTcp.translation().z() > kMaxDetourHeightM) return false;
  }
  return true;
}

ObjectKind Kind(const std::string& name, bool seen, double footprint_radius_m) {
  return ObjectKind{name, "objects/" + name + ".urdf", seen, footprint_radius_m};
}

}  // namespace

const std::vector<ObjectKind>& DistractorKinds() {
  // Seen: mugs, cans, a cereal box, apples, a book. Unseen (challenging only) are other shape
  // kinds, not just other colours: bottles, a bowl, a block stack, a pear, a jar, a carton.
  static const std::vector<ObjectKind> kinds = {
      Kind("mug_red", true, 0.07),
      Kind("mug_blue", true, 0.07),
      Kind("can_green", true, 0.035),
      Kind("can_red", true, 0.035),
      Kind("cereal_box_orange", true, 0.09),
      Kind("apple_red", true, 0.04),
      Kind("apple_green", true, 0.04),
      Kind("book_purple", true, 0.14),
      Kind("bottle_green", false, 0.036),
      Kind("bottle_blue", false, 0.036),
      Kind("bowl_yellow", false, 0.076),
      Kind("block_stack", false, 0.04),
      Kind("pear_yellow", false, 0.035),
      Kind("jar_teal", false, 0.048),
      Kind("milk_carton_white", false, 0.05),
  };
  return kinds;
}

const std::vector<ObjectKind>& ConstraintKinds() {
  // Heavy (5-9 kg), wide-based, 0.12-0.39 m tall; the local x axis is their thin side, the one
  // the approach crosses. The tall ones are only chosen where the approach runs too high above
  // the table for the low ones to reach it.
  static const std::vector<ObjectKind> kinds = {
      Kind("notebooks", true, 0.16), Kind("drawer_cabinet", true, 0.2),
      Kind("box_wall", true, 0.235), Kind("box_wall_tall", true, 0.235),
      Kind("shelf", true, 0.2),
  };
  return kinds;
}

WorldBox TableArea() {
  // The part of the table top the robot reaches and the cameras see (table top x [-0.6, 0.8],
  // y [-0.6, 0.6]); the Panda's base at (-0.3, 0) is kept free separately.
  WorldBox box;
  box.min_W = Eigen::Vector3d(-0.1, -0.5, kTableTopHeightM);
  box.max_W = Eigen::Vector3d(0.7, 0.5, kTableTopHeightM);
  return box;
}

void AddDistractors(Scene& scene, std::mt19937_64& rng, bool unseen, int count,
                    const std::vector<WorldBox>& keep_free, TaskEpisode* episode) {
  GOS_CHECK(episode != nullptr);
  std::vector<const ObjectKind*> pool;
  for (const ObjectKind& kind : DistractorKinds()) {
    if (kind.seen != unseen) pool.push_back(&kind);
  }
  GOS_CHECK(!pool.empty());
  std::vector<WorldBox> blocked = OccupiedBoxes(scene);
  blocked.insert(blocked.end(), keep_free.begin(), keep_free.end());
  const WorldBox area = TableArea();
  std::uniform_real_distribution<double> x(area.min_W.x(), area.max_W.x());
  std::uniform_real_distribution<double> y(area.min_W.y(), area.max_W.y());
  std::uniform_real_distribution<double> yaw(-kPi, kPi);
  // Distinct kinds first (a shuffled pool), repeating only when asked for more than the pool.
  std::shuffle(pool.begin(), pool.end(), rng);
  for (int i = 0; i < count; ++i) {
    const ObjectKind& kind = *pool[i % pool.size()];
    const KindShape& shape = ShapeOf(scene, kind);
    for (int attempt = 0; attempt < kDistractorTries; ++attempt) {
      const Eigen::Isometry3d X_WorldRoot = PoseOnTable(x(rng), y(rng), yaw(rng));
      const WorldBox box = PredictWorldBox(shape, X_WorldRoot);
      if (!SpotIsFree(box, blocked)) continue;
      const BodyId body = scene.AddObject(UniqueName(scene, kind.name), kind.urdf, "distractor",
                                          FloatingOptions(X_WorldRoot));
      episode->distractor_bodies.push_back(body);
      blocked.push_back(box);
      break;
    }
    // No free spot after kDistractorTries: the scene gets fewer distractors.
  }
}

namespace {

// One way to put a constraint object in the path.
struct Placement {
  const ObjectKind* kind = nullptr;
  Eigen::Isometry3d X_WorldRoot;
  WorldBox box;
};

// Where the approach a_W -> b_W can be blocked by one more object, given what is placed.
class BlockingSearch {
 public:
  BlockingSearch(const Scene& scene, const ApproachGeometry& approach)
      : scene_(scene), a_W_(approach.start_W), b_W_(approach.goal_W) {
    const Eigen::Vector2d d_xy = (b_W_ - a_W_).head<2>();
    has_direction_ = d_xy.norm() > 0.05;
    path_yaw_ = has_direction_ ? std::atan2(d_xy.y(), d_xy.x()) : 0.0;
    blocked_ = OccupiedBoxes(scene);
    blocked_.insert(blocked_.end(), approach.keep_free.begin(), approach.keep_free.end());
  }

  // Seeded candidates: centres on the path's projection at t in [t_min, t_max], the object's
  // thin local x axis along the path (so its width blocks it); per centre the kinds that
  // block the path there and leave the expert a detour, lowest first (low objects are easier
  // for the arm to pass over), one of those within 8 cm of the lowest picked.
  std::vector<Placement> Candidates(std::mt19937_64& rng, double t_min, double t_max,
                                    int tries) const {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const Eigen::Vector2d side(-std::sin(path_yaw_), std::cos(path_yaw_));
    std::vector<Placement> result;
    for (int attempt = 0; attempt < tries; ++attempt) {
      const double t = t_min + (t_max - t_min) * unit(rng);
      const double yaw = path_yaw_ + (unit(rng) - 0.5) * (has_direction_ ? 0.2 : 2 * kPi);
      const double lateral = (unit(rng) - 0.5) * 0.04;
      const Eigen::Vector2d centre = (a_W_ + t * (b_W_ - a_W_)).head<2>() + lateral * side;
      const Eigen::Isometry3d X_WorldRoot = PoseOnTable(centre.x(), centre.y(), yaw);
      std::vector<std::pair<double, Placement>> fits;
      for (const ObjectKind& kind : ConstraintKinds()) {
        const KindShape& shape = ShapeOf(scene_, kind);
        const WorldBox box = PredictWorldBox(shape, X_WorldRoot);
        if (!SpotIsFree(box, blocked_)) continue;
        if (!box.IntersectsSegment(a_W_, b_W_) ||
            !SegmentHitsShape(shape, X_WorldRoot, a_W_, b_W_)) {
          continue;
        }
        if (!DetourExists(a_W_, b_W_, obstacles_, box)) continue;
        // A second object prefers another kind.
        const bool repeat = std::find(used_.begin(), used_.end(), kind.name) != used_.end();
        fits.emplace_back(shape.height_m() + (repeat ? 1.0 : 0.0),
                          Placement{&kind, X_WorldRoot, box});
      }
      if (fits.empty()) continue;
      std::stable_sort(fits.begin(), fits.end(),
                       [](const auto& l, const auto& r) { return l.first < r.first; });
      size_t choices = 1;
      while (choices < fits.size() && fits[choices].first < fits[0].first + 0.08) ++choices;
      result.push_back(fits[std::uniform_int_distribution<size_t>(0, choices - 1)(rng)].second);
    }
    return result;
  }

  // First the middle of the path, then wider.
  std::vector<Placement> Candidates(std::mt19937_64& rng, int tries) const {
    std::vector<Placement> result = Candidates(rng, 0.45, 0.8, tries);
    if (result.empty()) result = Candidates(rng, 0.2, 0.95, tries);
    return result;
  }

  void Accept(const Placement& placement) {
    blocked_.push_back(placement.box);
    obstacles_.push_back(Grown(placement.box, kObstacleMarginM));
    used_.push_back(placement.kind->name);
  }

 private:
  const Scene& scene_;
  Eigen::Vector3d a_W_, b_W_;
  bool has_direction_ = false;
  double path_yaw_ = 0;
  std::vector<WorldBox> blocked_;
  std::vector<WorldBox> obstacles_;  // placed objects, grown as the expert grows them
  std::vector<std::string> used_;
};

}  // namespace

void AddConstraintObjects(Scene& scene, std::mt19937_64& rng, const ApproachGeometry& approach,
                          int count, TaskEpisode* episode) {
  GOS_CHECK(episode != nullptr);
  BlockingSearch search(scene, approach);
  std::vector<Placement> chosen;
  while (static_cast<int>(chosen.size()) < count) {
    const std::vector<Placement> candidates = search.Candidates(rng, kConstraintTries);
    if (candidates.empty()) break;  // nothing fits: the scene gets fewer constraint objects
    // When more are to come, take the first candidate that leaves room for the next one
    // (the path is short: one object placed carelessly can take all of it).
    size_t pick = 0;
    if (static_cast<int>(chosen.size()) + 1 < count) {
      for (size_t c = 0; c < candidates.size(); ++c) {
        BlockingSearch next = search;
        next.Accept(candidates[c]);
        std::mt19937_64 probe(rng());
        if (!next.Candidates(probe, kConstraintTries / 2).empty()) {
          pick = c;
          break;
        }
      }
    }
    search.Accept(candidates[pick]);
    chosen.push_back(candidates[pick]);
  }
  for (const Placement& placement : chosen) {
    const BodyId body =
        scene.AddObject(UniqueName(scene, placement.kind->name), placement.kind->urdf, "constraint",
                        FloatingOptions(placement.X_WorldRoot));
    episode->constraint_bodies.push_back(body);
  }
}

SuccessCheck CheckConstraintsUndisturbed(const Scene& scene, const TaskEpisode& episode) {
  GOS_CHECK(episode.constraint_start_poses.size() == episode.constraint_bodies.size());
  for (size_t i = 0; i < episode.constraint_bodies.size(); ++i) {
    const BodyId body = episode.constraint_bodies[i];
    const Eigen::Isometry3d& X_start = episode.constraint_start_poses[i];
    const Eigen::Isometry3d X_now = scene.world().GetRootPose(body);
    const double moved_m = (X_now.translation() - X_start.translation()).norm();
    // Tipping is the tilt of the object's up axis; a turn about the vertical is not tipping.
    const double cos_tilt =
        std::clamp(X_now.linear().col(2).dot(X_start.linear().col(2)), -1.0, 1.0);
    const double tipped_rad = std::acos(cos_tilt);
    const bool moved = moved_m > kMaxMovedM;
    const bool tipped = tipped_rad > kMaxTippedRad;
    if (!moved && !tipped) continue;
    char amount[96];
    if (moved && tipped) {
      std::snprintf(amount, sizeof(amount), "moved %.1f cm, tipped %.0f deg", moved_m * 100,
                    tipped_rad * 180 / kPi);
    } else if (moved) {
      std::snprintf(amount, sizeof(amount), "moved %.1f cm", moved_m * 100);
    } else {
      std::snprintf(amount, sizeof(amount), "tipped %.0f deg", tipped_rad * 180 / kPi);
    }
    return {false,
            "knocked constraint object '" + scene.world().body_name(body) + "' (" + amount + ")"};
  }
  if (episode.constraint_bodies.empty()) return {true, ""};
  return {true, "constraint objects undisturbed"};
}

}  // namespace gos
