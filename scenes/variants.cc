// Distractors and constraint objects (assets/objects/, written by tools/make_object_urdfs.py
// and tools/make_object_meshes.cc) and their seeded placement on the table.
#include "scenes/variants.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>

#include "base/error.h"
#include "engine/kinematics.h"
#include "scenes/expert.h"
#include "scenes/expert_util.h"
#include "scenes/task_scene.h"

namespace gos {

namespace {

constexpr double kPi = 3.14159265358979323846;
// Objects are dropped from just above the table so that they settle without a bounce.
constexpr double kDropHeightM = 0.002;
// Gap kept between placed objects, and between a distractor and a keep-free box.
constexpr double kGapM = 0.015;
// Between a constraint object and a keep-free box: a knocked constraint object fails the
// episode, so it keeps more room than a distractor (the hand and arm are kept clear apart).
constexpr double kConstraintKeepFreeGapM = 0.025;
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
constexpr int kFlankTries = 600;
// How far constraint objects keep from the axes of the arm's links (the links are ~0.06 m in
// radius), metres.
constexpr double kArmClearanceM = 0.1;
// How far a blocking object may rise above the approach where it crosses it, metres.
constexpr double kMaxHeightAbovePathM = 0.17;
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
  // Each geometry's own box once the kind stands at X_WorldRoot.
  std::vector<OrientedBox> Boxes(const Eigen::Isometry3d& X_WorldRoot) const {
    std::vector<OrientedBox> boxes;
    for (const RootGeometry& geometry : geometries) {
      boxes.emplace_back(X_WorldRoot * geometry.X_RootGeometry, geometry.half_extent);
    }
    return boxes;
  }
};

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
                            GeometryHalfExtent(collision.geometry)};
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

// The same bodies as OccupiedBoxes, each collision geometry as its own box: a turned oven or
// fridge then blocks only where it is, not its whole world-aligned box.
std::vector<OrientedBox> OccupiedShapes(const Scene& scene) {
  std::vector<OrientedBox> boxes;
  for (const SceneObject& object : scene.objects()) {
    if (object.name == "room" || object.name == "table" || object.role == "robot") continue;
    const std::vector<OrientedBox> pieces = BodyGeometryBoxes(scene.world(), object.body);
    boxes.insert(boxes.end(), pieces.begin(), pieces.end());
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

// The oriented version of SpotIsFree: `bounds` inside `area` and off the robot base, each of
// `shape` (the object's geometry boxes) kGapM clear of `objects` and `keep_free_gap` clear of
// `keep_free`.
bool ShapeSpotIsFree(const WorldBox& bounds, const std::vector<OrientedBox>& shape,
                     const std::vector<OrientedBox>& objects,
                     const std::vector<OrientedBox>& keep_free, const WorldBox& area,
                     double keep_free_gap = kConstraintKeepFreeGapM) {
  if (bounds.min_W.x() < area.min_W.x() || bounds.max_W.x() > area.max_W.x() ||
      bounds.min_W.y() < area.min_W.y() || bounds.max_W.y() > area.max_W.y()) {
    return false;
  }
  const Eigen::Vector2d base = PandaBasePoseInWorld().translation().head<2>();
  const Eigen::Vector2d nearest =
      base.cwiseMax(bounds.min_W.head<2>()).cwiseMin(bounds.max_W.head<2>());
  if ((nearest - base).norm() < kRobotBaseKeepOutM) return false;
  const auto clear_of = [&](const std::vector<OrientedBox>& boxes, double gap) {
    for (const OrientedBox& other : boxes) {
      // Cheap rejection first: Overlaps grows a turned box along its own axes, which reaches
      // up to sqrt(3) * gap further along the world's.
      if (!BoxesOverlap(bounds, other.Bounds(), 1.75 * gap)) continue;
      for (const OrientedBox& piece : shape) {
        if (piece.Overlaps(other, gap)) return false;
      }
    }
    return true;
  };
  return clear_of(objects, kGapM) && clear_of(keep_free, keep_free_gap);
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
  // the table for the low ones to reach it; the narrow carton stack fits between objects.
  static const std::vector<ObjectKind> kinds = {
      Kind("notebooks", true, 0.16), Kind("drawer_cabinet", true, 0.2),
      Kind("box_wall", true, 0.235), Kind("box_wall_tall", true, 0.235),
      Kind("shelf", true, 0.2),      Kind("carton_stack", true, 0.14),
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

WorldBox ConstraintArea() {
  // The table top (x [-0.6, 0.8], y [-0.6, 0.6]) less 4 cm at the edges, in front of the
  // robot: constraint objects stand where the arm's paths run, which may be beyond the area
  // of the small objects.
  WorldBox box;
  box.min_W = Eigen::Vector3d(-0.1, -0.56, kTableTopHeightM);
  box.max_W = Eigen::Vector3d(0.76, 0.56, kTableTopHeightM);
  return box;
}

void AddDistractors(Scene& scene, std::mt19937_64& rng, bool unseen, int count,
                    const std::vector<OrientedBox>& keep_free, TaskEpisode* episode,
                    DistractorFit fit) {
  GOS_CHECK(episode != nullptr);
  std::vector<const ObjectKind*> pool;
  for (const ObjectKind& kind : DistractorKinds()) {
    if (kind.seen != unseen) pool.push_back(&kind);
  }
  GOS_CHECK(!pool.empty());
  std::vector<WorldBox> blocked = OccupiedBoxes(scene);
  for (const OrientedBox& box : keep_free) blocked.push_back(box.Bounds());
  std::vector<OrientedBox> shapes = OccupiedShapes(scene);
  // The fuller challenging tables use the constraint objects' (larger) area as well.
  const WorldBox area = fit == DistractorFit::kShapes ? ConstraintArea() : TableArea();
  std::uniform_real_distribution<double> x(area.min_W.x(), area.max_W.x());
  std::uniform_real_distribution<double> y(area.min_W.y(), area.max_W.y());
  std::uniform_real_distribution<double> yaw(-kPi, kPi);
  const int tries = fit == DistractorFit::kShapes ? 5 * kDistractorTries : kDistractorTries;
  // Distinct kinds first (a shuffled pool), repeating only when asked for more than the pool.
  std::shuffle(pool.begin(), pool.end(), rng);
  // One distractor of `kind`; false when no spot fits it after `tries`.
  const auto place = [&](const ObjectKind& kind, int tries) {
    const KindShape& shape = ShapeOf(scene, kind);
    for (int attempt = 0; attempt < tries; ++attempt) {
      const Eigen::Isometry3d X_WorldRoot = PoseOnTable(x(rng), y(rng), yaw(rng));
      const WorldBox box = PredictWorldBox(shape, X_WorldRoot);
      const std::vector<OrientedBox> pieces = shape.Boxes(X_WorldRoot);
      const bool free = fit == DistractorFit::kShapes
                            ? ShapeSpotIsFree(box, pieces, shapes, keep_free, area, kGapM)
                            : SpotIsFree(box, blocked);
      if (!free) continue;
      const BodyId body = scene.AddObject(UniqueName(scene, kind.name), kind.urdf, "distractor",
                                          FloatingOptions(X_WorldRoot));
      episode->distractor_bodies.push_back(body);
      blocked.push_back(box);
      shapes.insert(shapes.end(), pieces.begin(), pieces.end());
      return true;
    }
    return false;
  };
  for (int i = 0; i < count; ++i) {
    if (place(*pool[i % pool.size()], tries)) continue;
    // The fuller challenging tables try the pool's other kinds (smaller ones may fit) before
    // giving up; canonical scenes get fewer distractors (as their datasets were drawn).
    if (fit != DistractorFit::kShapes) continue;
    for (size_t k = 1; k < pool.size(); ++k) {
      if (place(*pool[(i + k) % pool.size()], kDistractorTries)) break;
    }
  }
}

namespace {

// The Panda hand around the TCP (fingers and palm, a little of the wrist), TCP frame: z
// along the approach (the fingertips at 0), y across the fingers (the hand is 0.2 m wide).
OrientedBox HandBox(const Eigen::Isometry3d& X_WorldTcp) {
  return OrientedBox::InFrame(X_WorldTcp, Eigen::Vector3d(-0.045, -0.115, -0.17),
                              Eigen::Vector3d(0.045, 0.115, 0.015));
}

// The hand along the expert's path, every <= 3 cm and 0.1 rad.
std::vector<OrientedBox> HandBoxesAlong(const std::vector<Eigen::Isometry3d>& path) {
  std::vector<OrientedBox> boxes;
  for (size_t i = 0; i < path.size(); ++i) {
    if (i == 0) {
      boxes.push_back(HandBox(path[0]));
      continue;
    }
    const Eigen::Isometry3d& from = path[i - 1];
    const Eigen::Isometry3d& to = path[i];
    const Eigen::Quaterniond q_from(from.linear()), q_to(to.linear());
    const double distance = (to.translation() - from.translation()).norm();
    const int samples =
        1 + static_cast<int>(std::max(distance / 0.03, q_from.angularDistance(q_to) / 0.1));
    for (int k = 1; k <= samples; ++k) {
      const double t = static_cast<double>(k) / samples;
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.translation() = from.translation() + t * (to.translation() - from.translation());
      X.linear() = q_from.slerp(t, q_to).toRotationMatrix();
      boxes.push_back(HandBox(X));
    }
  }
  return boxes;
}

// The arm at one sample of the expert's path: where the TCP is, and points on the arm's links
// (origins of links 3 to the hand and the middle of each link between them).
struct ArmSample {
  Eigen::Vector3d p_WorldTcp;
  std::vector<Eigen::Vector3d> link_points_W;
};

// The arm along the expert's path, tracked by IK as MotionExecutor tracks it. Stops where the
// IK fails. Computed once per scene: both placements read it.
std::vector<ArmSample> ArmAlong(const PandaRobot& panda,
                                const std::vector<Eigen::Isometry3d>& path) {
  static const char* const kLinks[] = {"panda_link3", "panda_link4", "panda_link5",
                                       "panda_link6", "panda_link7", "panda_hand"};
  const SerialChain& arm = panda.arm();
  const RobotModel& model = panda.model();
  std::vector<int> links;
  for (const char* name : kLinks) {
    const int link = model.FindLink(name);
    if (link >= 0) links.push_back(link);  // a user's Panda URDF may name them otherwise
  }
  const KinematicTree tree(model);
  const Eigen::Isometry3d X_WorldBase = panda.X_WorldBase();
  const Eigen::Isometry3d X_BaseWorld = X_WorldBase.inverse();
  Eigen::VectorXd q_full = Eigen::VectorXd::Zero(model.num_positions());
  std::vector<Eigen::Isometry3d> X_BaseLink;
  std::vector<ArmSample> samples_out;
  const auto add = [&](const Eigen::Vector3d& p_WorldTcp, const Eigen::VectorXd& q) {
    for (int i = 0; i < arm.num_joints(); ++i) q_full[arm.position_indices()[i]] = q[i];
    tree.CalcLinkPoses(q_full, &X_BaseLink);
    ArmSample sample{p_WorldTcp, {}};
    for (size_t i = 0; i < links.size(); ++i) {
      const Eigen::Vector3d p_W = X_WorldBase * X_BaseLink[links[i]].translation();
      if (i > 0) sample.link_points_W.push_back(0.5 * (p_W + sample.link_points_W.back()));
      sample.link_points_W.push_back(p_W);
    }
    samples_out.push_back(std::move(sample));
  };
  Eigen::VectorXd q = panda.arm_positions();
  IkOptions tracking;
  tracking.max_restarts = 0;
  for (size_t i = 1; i < path.size(); ++i) {
    const IkResult goal = arm.SolveIk(X_BaseWorld * path[i], q);
    if (!goal.success) break;
    const Eigen::Quaterniond r_from(path[i - 1].linear()), r_to(path[i].linear());
    const double distance = (path[i].translation() - path[i - 1].translation()).norm();
    const int samples =
        1 + static_cast<int>(std::max(distance / 0.04, r_from.angularDistance(r_to) / 0.15));
    for (int k = 1; k <= samples; ++k) {
      const double t = static_cast<double>(k) / samples;
      Eigen::Isometry3d X_WorldTcp = Eigen::Isometry3d::Identity();
      X_WorldTcp.translation() =
          path[i - 1].translation() + t * (path[i].translation() - path[i - 1].translation());
      X_WorldTcp.linear() = r_from.slerp(t, r_to).toRotationMatrix();
      const IkResult ik = arm.SolveIk(X_BaseWorld * X_WorldTcp, q, tracking);
      q = ik.success ? ik.q : goal.q;
      add(X_WorldTcp.translation(), q);
    }
    q = goal.q;
  }
  return samples_out;
}

// The arm's points of every sample except those whose TCP is strictly inside the segment
// skip_a_W -> skip_b_W (the approach a blocking object stands on: the expert detours there);
// a zero-length segment skips none.
std::vector<Eigen::Vector3d> ArmPointsOutside(const std::vector<ArmSample>& arm,
                                              const Eigen::Vector3d& skip_a_W,
                                              const Eigen::Vector3d& skip_b_W) {
  const Eigen::Vector3d skip = skip_b_W - skip_a_W;
  const auto skipped = [&](const Eigen::Vector3d& p_W) {
    if (skip.squaredNorm() < 1e-6) return false;
    const double t = (p_W - skip_a_W).dot(skip) / skip.squaredNorm();
    return t > 0.001 && t < 0.999 && (skip_a_W + t * skip - p_W).norm() < 0.02;
  };
  std::vector<Eigen::Vector3d> points;
  for (const ArmSample& sample : arm) {
    if (skipped(sample.p_WorldTcp)) continue;
    points.insert(points.end(), sample.link_points_W.begin(), sample.link_points_W.end());
  }
  return points;
}

// True when no geometry box of `shape` comes within `clearance` of a point.
bool ClearOfPoints(const WorldBox& bounds, const std::vector<OrientedBox>& shape,
                   const std::vector<Eigen::Vector3d>& points, double clearance) {
  const WorldBox near = Grown(bounds, clearance);
  for (const Eigen::Vector3d& p_W : points) {
    if (!near.Contains(p_W)) continue;
    for (const OrientedBox& piece : shape) {
      OrientedBox grown = piece;
      grown.half_extent += Eigen::Vector3d::Constant(clearance);
      if (grown.Contains(p_W)) return false;
    }
  }
  return true;
}

// One way to put a constraint object in the path.
struct Placement {
  const ObjectKind* kind = nullptr;
  Eigen::Isometry3d X_WorldRoot;
  WorldBox box;
};

// Where the approach a_W -> b_W can be blocked by one more object, given what is placed.
class BlockingSearch {
 public:
  BlockingSearch(const Scene& scene, const ApproachGeometry& approach,
                 const std::vector<ArmSample>& arm)
      : scene_(scene),
        a_W_(approach.start_W),
        b_W_(approach.goal_W),
        keep_free_(approach.keep_free) {
    const Eigen::Vector2d d_xy = (b_W_ - a_W_).head<2>();
    has_direction_ = d_xy.norm() > 0.05;
    path_yaw_ = has_direction_ ? std::atan2(d_xy.y(), d_xy.x()) : 0.0;
    blocked_ = OccupiedShapes(scene);
    // The hand where the expert stops (grasps, pushes): a detour cannot move it off there. On
    // the way between, InsertDetours takes the TCP round; the arm's links stay clear.
    for (const Eigen::Isometry3d& X_WorldTcp : approach.expert_path) {
      blocked_.push_back(HandBox(X_WorldTcp));
    }
    arm_points_ = ArmPointsOutside(arm, a_W_, b_W_);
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
      const double path_height = a_W_.z() + t * (b_W_.z() - a_W_.z()) - kTableTopHeightM;
      std::vector<std::pair<double, Placement>> fits;
      for (const ObjectKind& kind : ConstraintKinds()) {
        const KindShape& shape = ShapeOf(scene_, kind);
        // Much taller than the path is not needed to block it, and leaves a carried object
        // (the fridge's cup hangs below the TCP) no way over it.
        if (shape.height_m() > path_height + kMaxHeightAbovePathM) continue;
        const WorldBox box = PredictWorldBox(shape, X_WorldRoot);
        const std::vector<OrientedBox> pieces = shape.Boxes(X_WorldRoot);
        if (!ShapeSpotIsFree(box, pieces, blocked_, keep_free_, ConstraintArea())) continue;
        if (!ClearOfPoints(box, pieces, arm_points_, kArmClearanceM)) continue;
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
    const std::vector<OrientedBox> shape =
        ShapeOf(scene_, *placement.kind).Boxes(placement.X_WorldRoot);
    blocked_.insert(blocked_.end(), shape.begin(), shape.end());
    obstacles_.push_back(Grown(placement.box, kObstacleMarginM));
    used_.push_back(placement.kind->name);
  }

 private:
  const Scene& scene_;
  Eigen::Vector3d a_W_, b_W_;
  bool has_direction_ = false;
  double path_yaw_ = 0;
  std::vector<OrientedBox> keep_free_;
  std::vector<OrientedBox> blocked_;  // objects' geometry and the hand at the expert's keyframes
  std::vector<Eigen::Vector3d> arm_points_;  // the arm's links along the expert's path
  std::vector<WorldBox> obstacles_;          // placed objects, grown as the expert grows them
  std::vector<std::string> used_;
};

// Distance in the table plane from the box to the segment a_W -> b_W (0 when they overlap).
double GroundDistance(const WorldBox& box, const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W) {
  double best = 1e9;
  constexpr int kSamples = 24;
  for (int i = 0; i <= kSamples; ++i) {
    const Eigen::Vector2d p = (a_W + (b_W - a_W) * i / kSamples).head<2>();
    const Eigen::Vector2d nearest = p.cwiseMax(box.min_W.head<2>()).cwiseMin(box.max_W.head<2>());
    best = std::min(best, (p - nearest).norm());
  }
  return best;
}

// Where the straight approach cannot be blocked (it runs above the task's working space the
// whole way: the oven's and the grill's), a constraint object flanks the working space: a
// free spot (off the keep-free boxes) as near the approach's ground track as they allow. Its
// box grown as the expert grows obstacles keeps off the approach and the expert's path, so
// the expert needs no detour; a path that strays from the working space knocks it.
class FlankSearch {
 public:
  FlankSearch(const Scene& scene, const ApproachGeometry& approach,
              const std::vector<ArmSample>& arm)
      : scene_(scene),
        a_W_(approach.start_W),
        b_W_(approach.goal_W),
        keep_free_(approach.keep_free),
        blocked_(OccupiedShapes(scene)) {
    const Eigen::Vector2d d_xy = (b_W_ - a_W_).head<2>();
    path_yaw_ = d_xy.norm() > 0.05 ? std::atan2(d_xy.y(), d_xy.x()) : 0.0;
    for (const Eigen::Isometry3d& X_WorldTcp : approach.expert_path) {
      path_W_.push_back(X_WorldTcp.translation());
    }
    // All of the hand's and the arm's way: the expert takes no detour round a flanking object.
    const std::vector<OrientedBox> hand = HandBoxesAlong(approach.expert_path);
    blocked_.insert(blocked_.end(), hand.begin(), hand.end());
    arm_points_ = ArmPointsOutside(arm, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  }

  // Seeded spots on ConstraintArea(), the kinds low enough for the arm to pass over; of the
  // free ones, one of those within 3 cm of the nearest to the ground track (a kind already
  // used counts 10 cm further).
  std::vector<Placement> Candidates(std::mt19937_64& rng, int tries) const {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    // Anywhere on the area: the nearest free spot wins, however far the free table is.
    const Eigen::Vector2d lo = ConstraintArea().min_W.head<2>();
    const Eigen::Vector2d hi = ConstraintArea().max_W.head<2>();
    std::vector<std::pair<double, Placement>> fits;
    for (int attempt = 0; attempt < tries; ++attempt) {
      const double x = lo.x() + (hi.x() - lo.x()) * unit(rng);
      const double y = lo.y() + (hi.y() - lo.y()) * unit(rng);
      // Half the spots square to the approach (the task objects face along it, so the free
      // strips beside them run along it), half at any yaw.
      const double square = path_yaw_ + 0.5 * kPi * std::floor(4 * unit(rng));
      const double yaw = unit(rng) < 0.5 ? square : (unit(rng) - 0.5) * 2 * kPi;
      const Eigen::Isometry3d X_WorldRoot = PoseOnTable(x, y, yaw);
      for (const ObjectKind& kind : ConstraintKinds()) {
        const KindShape& shape = ShapeOf(scene_, kind);
        if (shape.height_m() > kMaxFlankHeightM) continue;
        const WorldBox box = PredictWorldBox(shape, X_WorldRoot);
        const std::vector<OrientedBox> pieces = shape.Boxes(X_WorldRoot);
        if (!ShapeSpotIsFree(box, pieces, blocked_, keep_free_, ConstraintArea())) continue;
        if (!ClearOfPoints(box, pieces, arm_points_, kArmClearanceM)) continue;
        // The expert's obstacle box (world-aligned, grown as it grows them) off its path.
        const WorldBox grown = Grown(box, kObstacleMarginM + 0.01);
        bool clear = !grown.IntersectsSegment(a_W_, b_W_);
        for (size_t i = 1; clear && i < path_W_.size(); ++i) {
          clear = !grown.IntersectsSegment(path_W_[i - 1], path_W_[i]);
        }
        if (!clear) continue;
        const bool repeat = std::find(used_.begin(), used_.end(), kind.name) != used_.end();
        fits.emplace_back(GroundDistance(box, a_W_, b_W_) + (repeat ? 0.1 : 0.0),
                          Placement{&kind, X_WorldRoot, box});
      }
    }
    if (fits.empty()) return {};
    std::stable_sort(fits.begin(), fits.end(),
                     [](const auto& l, const auto& r) { return l.first < r.first; });
    size_t choices = 1;
    while (choices < fits.size() && fits[choices].first < fits[0].first + 0.03) ++choices;
    return {fits[std::uniform_int_distribution<size_t>(0, choices - 1)(rng)].second};
  }

  void Accept(const Placement& placement) {
    const std::vector<OrientedBox> shape =
        ShapeOf(scene_, *placement.kind).Boxes(placement.X_WorldRoot);
    blocked_.insert(blocked_.end(), shape.begin(), shape.end());
    used_.push_back(placement.kind->name);
  }

 private:
  // Flanking objects stay below the arm's paths above the working space (the oven's and the
  // grill's approach and pulls run >= 0.3 m above the table).
  static constexpr double kMaxFlankHeightM = 0.31;
  const Scene& scene_;
  Eigen::Vector3d a_W_, b_W_;
  double path_yaw_ = 0;
  std::vector<Eigen::Vector3d> path_W_;
  std::vector<OrientedBox> keep_free_;
  std::vector<OrientedBox> blocked_;  // objects' geometry and the hand along the expert's path
  std::vector<Eigen::Vector3d> arm_points_;  // the arm's links along the expert's path
  std::vector<std::string> used_;
};

void AddPlaced(Scene& scene, const std::vector<Placement>& placements, bool blocking,
               TaskEpisode* episode) {
  for (const Placement& placement : placements) {
    const BodyId body =
        scene.AddObject(UniqueName(scene, placement.kind->name), placement.kind->urdf, "constraint",
                        FloatingOptions(placement.X_WorldRoot));
    episode->constraint_bodies.push_back(body);
    episode->constraint_blocks_approach.push_back(blocking);
  }
}

// Up to `count` objects on the approach; returns how many fitted.
int AddBlockingObjects(Scene& scene, std::mt19937_64& rng, const ApproachGeometry& approach,
                       const std::vector<ArmSample>& arm, int count, TaskEpisode* episode) {
  BlockingSearch search(scene, approach, arm);
  std::vector<Placement> chosen;
  while (static_cast<int>(chosen.size()) < count) {
    const std::vector<Placement> candidates = search.Candidates(rng, kConstraintTries);
    if (candidates.empty()) break;  // no (more) room on the path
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
  AddPlaced(scene, chosen, /*blocking=*/true, episode);
  return static_cast<int>(chosen.size());
}

// Up to `count` objects flanking the working space.
void AddFlankingObjects(Scene& scene, std::mt19937_64& rng, const ApproachGeometry& approach,
                        const std::vector<ArmSample>& arm, int count, TaskEpisode* episode) {
  FlankSearch search(scene, approach, arm);
  std::vector<Placement> chosen;
  while (static_cast<int>(chosen.size()) < count) {
    const std::vector<Placement> candidates = search.Candidates(rng, kFlankTries);
    if (candidates.empty()) break;  // the table is full: the scene gets fewer
    search.Accept(candidates.front());
    chosen.push_back(candidates.front());
  }
  AddPlaced(scene, chosen, /*blocking=*/false, episode);
}

}  // namespace

void AddConstraintObjects(Scene& scene, std::mt19937_64& rng, const ApproachGeometry& approach,
                          int count, TaskEpisode* episode) {
  GOS_CHECK(episode != nullptr);
  const std::vector<ArmSample> arm = ArmAlong(scene.panda(), approach.expert_path);
  const int blocking = AddBlockingObjects(scene, rng, approach, arm, count, episode);
  if (blocking < count) AddFlankingObjects(scene, rng, approach, arm, count - blocking, episode);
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
