// Distractors and constraint objects: the kinds and their assets, seeded placement, the
// blocking of the straight approach and the knock check. Scenes are built here with a stand-in
// task object (the panda_table lid box), so these tests do not depend on the five tasks.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "engine/image_io.h"
#include "engine/mesh.h"
#include "engine/renderer.h"
#include "scenes/scene.h"
#include "scenes/task_scene.h"
#include "scenes/variants.h"

namespace gos {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The colour words the kinds end in; what is left is the shape kind ("mug", "block_stack").
std::string ShapeKind(const std::string& name) {
  static const std::set<std::string> colours = {"red",    "blue",  "green", "yellow", "orange",
                                                "purple", "white", "teal",  "brown"};
  const size_t underscore = name.rfind('_');
  if (underscore != std::string::npos && colours.count(name.substr(underscore + 1))) {
    return name.substr(0, underscore);
  }
  return name;
}

double TotalMass(const RobotModel& model) {
  double mass = 0;
  for (const LinkSpec& link : model.links) mass += link.mass_kg;
  return mass;
}

bool Overlap(const WorldBox& a, const WorldBox& b) {
  for (int i = 0; i < 3; ++i) {
    if (a.max_W[i] <= b.min_W[i] || b.max_W[i] <= a.min_W[i]) return false;
  }
  return true;
}

// True when a box of `a` comes within `gap` of a box of `b`.
bool AnyOverlap(const std::vector<OrientedBox>& a, const std::vector<OrientedBox>& b, double gap) {
  for (const OrientedBox& x : a) {
    for (const OrientedBox& y : b) {
      if (x.Overlaps(y, gap)) return true;
    }
  }
  return false;
}

double TiltRad(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return std::acos(std::clamp(a.linear().col(2).dot(b.linear().col(2)), -1.0, 1.0));
}

// A test scene: room, table, Panda and a stand-in task object at (x, y), with the approach
// from the ready TCP down to the box's front top edge and the space in front of it kept free.
struct TestScene {
  std::unique_ptr<Scene> scene;
  TaskEpisode episode;
  ApproachGeometry approach;
  BodyId task_body = -1;
};

TestScene MakeTestScene(uint64_t seed, double x = 0.55, double y = 0.0, double goal_z = 0.84) {
  TestScene result;
  result.scene = std::make_unique<Scene>("variants_test", seed, SceneOptions{});
  Scene& scene = *result.scene;
  scene.AddRoomAndTable();
  PandaOptions panda;
  panda.X_WorldBase = PandaBasePoseInWorld();
  scene.AddPanda(panda);
  BodyOptions fixed;
  fixed.fixed_base = true;
  fixed.X_WorldRoot.translation() = Eigen::Vector3d(x, y, kTableTopHeightM);
  result.task_body = scene.AddObject("lidbox", "scenes/panda_table/lidbox.urdf", "goal", fixed);
  result.episode.task_body = result.task_body;
  result.approach.start_W = ReadyTcpPoseInWorld().translation();
  result.approach.goal_W = Eigen::Vector3d(x - 0.1, y, goal_z);
  WorldBox front;
  front.min_W = Eigen::Vector3d(x - 0.14, y - 0.1, kTableTopHeightM);
  front.max_W = Eigen::Vector3d(x - 0.08, y + 0.1, kTableTopHeightM + 0.15);
  result.approach.keep_free = {front};
  return result;
}

// Builds the challenging layout the way MakeTaskScene does: constraints, then distractors.
void AddChallenging(TestScene* test, std::mt19937_64& rng, int constraints, int distractors) {
  AddConstraintObjects(*test->scene, rng, test->approach, constraints, &test->episode);
  AddDistractors(*test->scene, rng, /*unseen=*/true, distractors, test->approach.keep_free,
                 &test->episode);
}

void FinishAndSettle(TestScene* test) {
  test->scene->FinishBuilding();
  test->scene->Settle(0.25);
  for (BodyId body : test->episode.constraint_bodies) {
    test->episode.constraint_start_poses.push_back(test->scene->world().GetRootPose(body));
  }
}

const SceneObject& ObjectOf(const Scene& scene, BodyId body) {
  for (const SceneObject& object : scene.objects()) {
    if (object.body == body) return object;
  }
  ADD_FAILURE() << "no object for body " << body;
  return scene.objects().front();
}

TEST(VariantsTest, KindsCoverTheDesignAndSplitSeenFromUnseenByShape) {
  const std::vector<ObjectKind>& distractors = DistractorKinds();
  EXPECT_GE(distractors.size(), 12u);
  std::set<std::string> names, seen_shapes, unseen_shapes;
  for (const ObjectKind& kind : distractors) {
    EXPECT_TRUE(names.insert(kind.name).second) << "duplicate kind " << kind.name;
    (kind.seen ? seen_shapes : unseen_shapes).insert(ShapeKind(kind.name));
  }
  EXPECT_GE(seen_shapes.size(), 4u);
  EXPECT_GE(unseen_shapes.size(), 4u);
  for (const std::string& shape : seen_shapes) {
    EXPECT_FALSE(unseen_shapes.count(shape)) << shape << " is both seen and unseen";
  }
  const std::vector<ObjectKind>& constraints = ConstraintKinds();
  EXPECT_GE(constraints.size(), 3u);
  std::set<std::string> constraint_names;
  for (const ObjectKind& kind : constraints) constraint_names.insert(kind.name);
  EXPECT_TRUE(constraint_names.count("drawer_cabinet"));
  EXPECT_TRUE(constraint_names.count("notebooks"));
  EXPECT_TRUE(constraint_names.count("shelf") || constraint_names.count("box_wall"));
}

TEST(VariantsTest, EveryUrdfLoadsWithTheIntendedMassAndSize) {
  const Scene scene("assets", 0, SceneOptions{});
  const auto check = [&](const ObjectKind& kind, double min_kg, double max_kg) {
    SCOPED_TRACE(kind.name);
    const RobotModel model = LoadUrdfFile(scene.AssetPath(kind.urdf), scene.AssetPath(""));
    const double mass = TotalMass(model);
    EXPECT_GE(mass, min_kg);
    EXPECT_LE(mass, max_kg);
    int collisions = 0;
    for (const LinkSpec& link : model.links) {
      EXPECT_GT(link.mass_kg, 0) << link.name;
      EXPECT_FALSE(link.visuals.empty()) << link.name << ": a link is a visible piece";
      collisions += static_cast<int>(link.collisions.size());
      for (const CollisionSpec& collision : link.collisions) {
        EXPECT_NE(collision.geometry.type, GeometryType::kMesh) << "primitives only";
      }
    }
    // Few, simple collision shapes: physics runs at 240 Hz for every demo.
    EXPECT_LE(collisions, 8);
    for (const JointSpec& joint : model.joints) EXPECT_EQ(joint.type, JointType::kFixed);
    // Every round visual mesh stays small for the renderer.
    for (const LinkSpec& link : model.links) {
      for (const VisualSpec& visual : link.visuals) {
        if (visual.geometry.type != GeometryType::kMesh) continue;
        size_t triangles = 0;
        for (const MeshPiece& piece : LoadMeshFile(visual.geometry.mesh_file, model.root_dir)) {
          triangles += piece.mesh->num_triangles();
        }
        EXPECT_LE(triangles, 1500u) << visual.geometry.mesh_file;
      }
    }
  };
  // Distractors are light (the arm may nudge them); constraint objects heavy (it may not).
  for (const ObjectKind& kind : DistractorKinds()) check(kind, 0.05, 0.6);
  for (const ObjectKind& kind : ConstraintKinds()) check(kind, 5.0, 10.0);
}

// All kinds dropped on the table in a grid: each stands still (no rolling, no tipping), and
// its footprint radius covers its box.
TEST(VariantsTest, EveryKindStandsStillOnTheTable) {
  for (const bool constraints : {false, true}) {
    SceneOptions options;
    options.camera_size_px = 384;
    Scene scene("stand", 0, options);
    scene.AddRoomAndTable();
    PandaOptions panda;
    panda.X_WorldBase = PandaBasePoseInWorld();
    scene.AddPanda(panda);
    const std::vector<ObjectKind>& kinds = constraints ? ConstraintKinds() : DistractorKinds();
    const double spacing = constraints ? 0.33 : 0.2;
    const double row_spacing = constraints ? 0.6 : 0.24;
    const int columns = constraints ? 3 : 5;
    std::vector<std::pair<BodyId, Eigen::Isometry3d>> bodies;
    for (size_t i = 0; i < kinds.size(); ++i) {
      BodyOptions options;
      options.fixed_base = false;
      options.X_WorldRoot.translation() =
          Eigen::Vector3d(-0.05 + spacing * (i % columns), -0.3 + row_spacing * (i / columns),
                          kTableTopHeightM + 0.002);
      bodies.emplace_back(scene.AddObject(kinds[i].name, kinds[i].urdf, "distractor", options),
                          options.X_WorldRoot);
      const WorldBox box = BodyWorldBox(scene.world(), bodies.back().first);
      const Eigen::Vector2d centre = options.X_WorldRoot.translation().head<2>();
      const double reach = std::max((box.min_W.head<2>() - centre).cwiseAbs().maxCoeff(),
                                    (box.max_W.head<2>() - centre).cwiseAbs().maxCoeff());
      EXPECT_GE(kinds[i].footprint_radius_m + 1e-6, reach) << kinds[i].name;
      EXPECT_LE(kinds[i].footprint_radius_m, 1.8 * reach) << kinds[i].name;
      EXPECT_LE(box.max_W.z() - box.min_W.z(), constraints ? 0.40 : 0.25) << kinds[i].name;
    }
    scene.FinishBuilding();
    scene.Settle(1.0);
    for (size_t i = 0; i < bodies.size(); ++i) {
      const Eigen::Isometry3d X_now = scene.world().GetRootPose(bodies[i].first);
      EXPECT_LT((X_now.translation() - bodies[i].second.translation()).norm(), 0.005)
          << kinds[i].name;
      EXPECT_LT(TiltRad(X_now, bodies[i].second), 2.0 * kPi / 180) << kinds[i].name;
    }
    // A gallery of the kinds, for a look: test output folder, variants/gallery_*.
    const auto renderer = Renderer::Create(scene.render_model());
    RenderPose pose;
    scene.CalcRenderPose(&pose);
    const std::vector<Camera> cameras = scene.Cameras();
    std::vector<RgbdFrame> frames;
    renderer->Render(pose, cameras, &frames);
    const std::filesystem::path dir = std::filesystem::path(GOS_TEST_OUTPUT_DIR) / "variants" /
                                      (constraints ? "gallery_constraints" : "gallery_distractors");
    std::filesystem::create_directories(dir);
    for (size_t i = 0; i < frames.size(); ++i) WriteRgbdFramePngs(frames[i], dir, cameras[i].name);
  }
}

TEST(VariantsTest, DistractorPlacementIsDeterministicForASeed) {
  const auto layout = [](uint64_t seed) {
    TestScene test = MakeTestScene(seed);
    std::mt19937_64 rng(seed);
    AddChallenging(&test, rng, 2, 4);
    std::vector<std::pair<std::string, Eigen::Vector3d>> result;
    for (const SceneObject& object : test.scene->objects()) {
      result.emplace_back(object.name, test.scene->world().GetRootPose(object.body).translation());
    }
    return result;
  };
  const auto a = layout(7);
  const auto b = layout(7);
  const auto c = layout(8);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].first, b[i].first);
    EXPECT_EQ(a[i].second, b[i].second) << a[i].first;
  }
  EXPECT_NE(a, c);
}

TEST(VariantsTest, DistractorsAvoidKeepFreeTheTaskObjectTheBaseAndEachOther) {
  for (uint64_t seed = 0; seed < 12; ++seed) {
    SCOPED_TRACE(seed);
    TestScene test = MakeTestScene(seed, 0.45 + 0.02 * (seed % 5), -0.1 + 0.05 * (seed % 4));
    std::mt19937_64 rng(seed);
    const bool unseen = seed % 2 == 1;
    AddDistractors(*test.scene, rng, unseen, 4, test.approach.keep_free, &test.episode);
    EXPECT_EQ(test.episode.distractor_bodies.size(), 4u);
    const PhysicsWorld& world = test.scene->world();
    const WorldBox task_box = BodyWorldBox(world, test.task_body);
    const WorldBox area = TableArea();
    std::set<std::string> names;
    for (size_t i = 0; i < test.episode.distractor_bodies.size(); ++i) {
      const BodyId body = test.episode.distractor_bodies[i];
      const SceneObject& object = ObjectOf(*test.scene, body);
      EXPECT_EQ(object.role, "distractor");
      EXPECT_TRUE(names.insert(object.name).second);
      const auto kind =
          std::find_if(DistractorKinds().begin(), DistractorKinds().end(),
                       [&](const ObjectKind& k) { return object.name.rfind(k.name, 0) == 0; });
      ASSERT_NE(kind, DistractorKinds().end()) << object.name;
      EXPECT_EQ(kind->seen, !unseen) << object.name;
      const WorldBox box = BodyWorldBox(world, body);
      EXPECT_FALSE(Overlap(box, task_box)) << object.name;
      EXPECT_FALSE(Overlap(box, test.approach.keep_free[0].Bounds())) << object.name;
      EXPECT_GE(box.min_W.x(), area.min_W.x());
      EXPECT_LE(box.max_W.x(), area.max_W.x());
      EXPECT_GE(box.min_W.y(), area.min_W.y());
      EXPECT_LE(box.max_W.y(), area.max_W.y());
      EXPECT_NEAR(box.min_W.z(), kTableTopHeightM, 0.005) << object.name;
      const Eigen::Vector2d base = PandaBasePoseInWorld().translation().head<2>();
      EXPECT_GT((base.cwiseMax(box.min_W.head<2>()).cwiseMin(box.max_W.head<2>()) - base).norm(),
                0.19);
      for (size_t j = 0; j < i; ++j) {
        EXPECT_FALSE(Overlap(box, BodyWorldBox(world, test.episode.distractor_bodies[j])));
      }
    }
  }
}

TEST(VariantsTest, DistractorsGiveUpGracefullyWhenTheTableIsFull) {
  TestScene test = MakeTestScene(0);
  WorldBox most;
  most.min_W = Eigen::Vector3d(-0.2, -0.6, 0.7);
  most.max_W = Eigen::Vector3d(0.8, 0.42, 1.2);
  std::mt19937_64 rng(0);
  AddDistractors(*test.scene, rng, false, 6, {most}, &test.episode);
  // A strip 8 cm wide is left at y [0.42, 0.5]: some fit, not all, and nothing throws.
  EXPECT_LT(test.episode.distractor_bodies.size(), 6u);
  for (BodyId body : test.episode.distractor_bodies) {
    EXPECT_FALSE(Overlap(BodyWorldBox(test.scene->world(), body), most));
  }
}

TEST(VariantsTest, FullChallengingTablesTrySmallerKinds) {
  // Only an 18 cm square is free: a book drawn first does not fit, and the challenging fit
  // then tries the pool's other kinds until a smaller one does.
  const std::vector<OrientedBox> keep_free = {
      WorldBox{Eigen::Vector3d(-0.2, -0.7, 0.7), Eigen::Vector3d(0.9, 0.28, 1.5)},
      WorldBox{Eigen::Vector3d(-0.2, 0.46, 0.7), Eigen::Vector3d(0.9, 0.7, 1.5)},
      WorldBox{Eigen::Vector3d(-0.2, 0.28, 0.7), Eigen::Vector3d(0.04, 0.46, 1.5)},
      WorldBox{Eigen::Vector3d(0.22, 0.28, 0.7), Eigen::Vector3d(0.9, 0.46, 1.5)}};
  std::set<std::string> kinds;
  // Seeds whose shuffled pool starts with the book (8, 36) or the cereal box (0, 7).
  for (const uint64_t seed : {0, 7, 8, 36}) {
    SCOPED_TRACE(seed);
    TestScene test = MakeTestScene(seed);
    std::mt19937_64 rng(seed);
    AddDistractors(*test.scene, rng, false, 1, keep_free, &test.episode, DistractorFit::kShapes);
    ASSERT_EQ(test.episode.distractor_bodies.size(), 1u);
    const BodyId body = test.episode.distractor_bodies[0];
    kinds.insert(ObjectOf(*test.scene, body).name);
    EXPECT_FALSE(AnyOverlap(BodyGeometryBoxes(test.scene->world(), body), keep_free, 0.014));
  }
  // What fits is never the book.
  for (const std::string& name : kinds) EXPECT_NE(name.rfind("book_", 0), 0u) << name;
}

TEST(VariantsTest, SameKindTwiceGetsUniqueNames) {
  TestScene test = MakeTestScene(0);
  std::mt19937_64 rng(3);
  // More than the unseen pool: kinds repeat with numbered names.
  int unseen = 0;
  for (const ObjectKind& kind : DistractorKinds()) unseen += kind.seen ? 0 : 1;
  AddDistractors(*test.scene, rng, true, unseen + 2, {}, &test.episode);
  std::set<std::string> names;
  bool numbered = false;
  for (const SceneObject& object : test.scene->objects()) {
    EXPECT_TRUE(names.insert(object.name).second) << object.name;
    numbered |= object.name.size() > 2 && object.name.substr(object.name.size() - 2) == "_2";
  }
  EXPECT_TRUE(numbered || test.episode.distractor_bodies.size() <= static_cast<size_t>(unseen));
}

TEST(VariantsTest, ConstraintObjectsBlockTheStraightApproach) {
  std::map<std::string, int> kinds_used;
  for (uint64_t seed = 0; seed < 16; ++seed) {
    SCOPED_TRACE(seed);
    const double y = -0.15 + 0.1 * (seed % 4);
    const double goal_z = 0.80 + 0.05 * (seed % 5);
    TestScene test = MakeTestScene(seed, 0.5 + 0.04 * (seed % 3), y, goal_z);
    std::mt19937_64 rng(seed);
    const int count = 1 + static_cast<int>(seed % 2);
    AddChallenging(&test, rng, count, 3);
    // Two objects need a long stretch of low path (next test); on this short, steep one a
    // single object may be all that fits on it, and the second flanks it.
    ASSERT_EQ(test.episode.constraint_bodies.size(), static_cast<size_t>(count));
    ASSERT_EQ(test.episode.constraint_blocks_approach.size(), static_cast<size_t>(count));
    ASSERT_TRUE(test.episode.constraint_blocks_approach[0]);
    const PhysicsWorld& world = test.scene->world();
    for (size_t i = 0; i < test.episode.constraint_bodies.size(); ++i) {
      const BodyId body = test.episode.constraint_bodies[i];
      const SceneObject& object = ObjectOf(*test.scene, body);
      EXPECT_EQ(object.role, "constraint");
      ++kinds_used[object.name];
      const WorldBox box = BodyWorldBox(world, body);
      EXPECT_EQ(box.IntersectsSegment(test.approach.start_W, test.approach.goal_W),
                test.episode.constraint_blocks_approach[i])
          << object.name;
      // The geometry (not the coarser world boxes: a flanking object may stand turned).
      const std::vector<OrientedBox> pieces = BodyGeometryBoxes(world, body);
      EXPECT_FALSE(AnyOverlap(pieces, BodyGeometryBoxes(world, test.task_body), 0.014))
          << object.name;
      EXPECT_FALSE(AnyOverlap(pieces, test.approach.keep_free, 0.024)) << object.name;
      // The expert's grown obstacle leaves the path's ends free, so a detour exists.
      WorldBox grown = box;
      grown.min_W -= Eigen::Vector3d::Constant(0.06);
      grown.max_W += Eigen::Vector3d::Constant(0.06);
      EXPECT_FALSE(grown.Contains(test.approach.start_W));
      EXPECT_FALSE(grown.Contains(test.approach.goal_W));
      for (BodyId other : test.episode.distractor_bodies) {
        EXPECT_FALSE(Overlap(box, BodyWorldBox(world, other)));
      }
    }
    FinishAndSettle(&test);
    // Still in the way once settled, and undisturbed by settling.
    EXPECT_TRUE(BodyWorldBox(world, test.episode.constraint_bodies[0])
                    .IntersectsSegment(test.approach.start_W, test.approach.goal_W));
    const SuccessCheck check = CheckConstraintsUndisturbed(*test.scene, test.episode);
    EXPECT_TRUE(check.success) << check.reason;
  }
  EXPECT_GE(kinds_used.size(), 2u);
}

TEST(VariantsTest, TwoObjectsOnALongLowPathSitAtDifferentPlaces) {
  int pairs = 0;
  for (uint64_t seed = 0; seed < 6; ++seed) {
    SCOPED_TRACE(seed);
    TestScene test = MakeTestScene(seed, 0.62, 0.0, 0.84);
    // A path that stays low for long: from a TCP 0.25 m above the table near the robot.
    test.approach.start_W = Eigen::Vector3d(-0.05, 0.0, 1.0);
    std::mt19937_64 rng(seed);
    AddConstraintObjects(*test.scene, rng, test.approach, 2, &test.episode);
    ASSERT_EQ(test.episode.constraint_bodies.size(), 2u);
    const PhysicsWorld& world = test.scene->world();
    // Apart: no geometry box of one within 1.5 cm of the other's.
    for (const OrientedBox& a : BodyGeometryBoxes(world, test.episode.constraint_bodies[0])) {
      for (const OrientedBox& b : BodyGeometryBoxes(world, test.episode.constraint_bodies[1])) {
        EXPECT_FALSE(a.Overlaps(b, 0.014));
      }
    }
    const auto& blocks = test.episode.constraint_blocks_approach;
    ASSERT_TRUE(blocks[0]);
    if (!blocks[1]) continue;  // no room left on the path: the second flanks it
    ++pairs;
    EXPECT_TRUE(BodyWorldBox(world, test.episode.constraint_bodies[0])
                    .IntersectsSegment(test.approach.start_W, test.approach.goal_W));
    EXPECT_TRUE(BodyWorldBox(world, test.episode.constraint_bodies[1])
                    .IntersectsSegment(test.approach.start_W, test.approach.goal_W));
  }
  EXPECT_GE(pairs, 4);
}

TEST(VariantsTest, HighApproachGetsATallConstraintObject) {
  // The path stays ~0.3 m above the table: only the tall kinds reach it.
  TestScene test = MakeTestScene(1, 0.55, 0.0, 1.0);
  std::mt19937_64 rng(1);
  AddConstraintObjects(*test.scene, rng, test.approach, 1, &test.episode);
  ASSERT_EQ(test.episode.constraint_bodies.size(), 1u);
  const WorldBox box = BodyWorldBox(test.scene->world(), test.episode.constraint_bodies[0]);
  EXPECT_TRUE(box.IntersectsSegment(test.approach.start_W, test.approach.goal_W));
  EXPECT_GT(box.max_W.z() - kTableTopHeightM, 0.2);
}

TEST(VariantsTest, WhereTheApproachCannotBeBlockedObjectsFlankIt) {
  // Straight down onto the goal: no table spot under the path is outside the task object, so
  // both objects flank the working space, off the hand's and the TCP's way.
  for (uint64_t seed = 2; seed < 6; ++seed) {
    SCOPED_TRACE(seed);
    TestScene test = MakeTestScene(seed);
    test.approach.start_W = test.approach.goal_W + Eigen::Vector3d(0, 0, 0.4);
    // The expert's path: from the ready pose over the goal, down onto it (TCP pointing down).
    Eigen::Isometry3d X_above = ReadyTcpPoseInWorld();
    X_above.translation() = test.approach.start_W;
    Eigen::Isometry3d X_goal = X_above;
    X_goal.translation() = test.approach.goal_W;
    test.approach.expert_path = {ReadyTcpPoseInWorld(), X_above, X_goal};
    std::mt19937_64 rng(seed);
    AddConstraintObjects(*test.scene, rng, test.approach, 2, &test.episode);
    ASSERT_EQ(test.episode.constraint_bodies.size(), 2u);
    const PhysicsWorld& world = test.scene->world();
    const OrientedBox keep_free = test.approach.keep_free[0];
    for (size_t i = 0; i < 2; ++i) {
      EXPECT_FALSE(test.episode.constraint_blocks_approach[i]);
      const BodyId body = test.episode.constraint_bodies[i];
      const WorldBox box = BodyWorldBox(world, body);
      const std::vector<OrientedBox> pieces = BodyGeometryBoxes(world, body);
      EXPECT_FALSE(AnyOverlap(pieces, BodyGeometryBoxes(world, test.task_body), 0.014));
      // 2.5 cm off the keep-free box (the gap constraint objects keep from the working space).
      EXPECT_FALSE(AnyOverlap(pieces, {keep_free}, 0.024)) << ObjectOf(*test.scene, body).name;
      // The expert's obstacle box (grown 6 cm) misses its path: it needs no detour.
      WorldBox grown = box;
      grown.min_W -= Eigen::Vector3d::Constant(0.06);
      grown.max_W += Eigen::Vector3d::Constant(0.06);
      for (size_t k = 1; k < test.approach.expert_path.size(); ++k) {
        EXPECT_FALSE(grown.IntersectsSegment(test.approach.expert_path[k - 1].translation(),
                                             test.approach.expert_path[k].translation()));
      }
      // Near the working space: within 0.45 m of the goal (table plane).
      const Eigen::Vector2d goal = test.approach.goal_W.head<2>();
      const Eigen::Vector2d nearest =
          goal.cwiseMax(box.min_W.head<2>()).cwiseMin(box.max_W.head<2>());
      EXPECT_LT((goal - nearest).norm(), 0.45);
      EXPECT_LE(box.max_W.z() - kTableTopHeightM, 0.32);  // low enough for the arm to pass over
    }
    FinishAndSettle(&test);
    EXPECT_TRUE(CheckConstraintsUndisturbed(*test.scene, test.episode).success);
  }
}

TEST(VariantsTest, KnockCheckFailsWhenMovedOrTipped) {
  TestScene test = MakeTestScene(5);
  std::mt19937_64 rng(5);
  AddConstraintObjects(*test.scene, rng, test.approach, 1, &test.episode);
  ASSERT_EQ(test.episode.constraint_bodies.size(), 1u);
  FinishAndSettle(&test);
  const BodyId body = test.episode.constraint_bodies[0];
  const std::string name = ObjectOf(*test.scene, body).name;
  PhysicsWorld& world = test.scene->world();
  const Eigen::Isometry3d X_start = test.episode.constraint_start_poses[0];

  SuccessCheck check = CheckConstraintsUndisturbed(*test.scene, test.episode);
  EXPECT_TRUE(check.success);
  EXPECT_EQ(check.reason, "constraint objects undisturbed");

  Eigen::Isometry3d X_moved = X_start;
  X_moved.translation() += Eigen::Vector3d(0.03, 0, 0);
  world.SetRootPose(body, X_moved);
  check = CheckConstraintsUndisturbed(*test.scene, test.episode);
  EXPECT_FALSE(check.success);
  EXPECT_EQ(check.reason, "knocked constraint object '" + name + "' (moved 3.0 cm)");

  // 1.5 cm is within the tolerance.
  X_moved.translation() = X_start.translation() + Eigen::Vector3d(0, 0.015, 0);
  world.SetRootPose(body, X_moved);
  EXPECT_TRUE(CheckConstraintsUndisturbed(*test.scene, test.episode).success);

  // Turning about the vertical is not tipping.
  Eigen::Isometry3d X_turned = X_start;
  X_turned.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()) * X_start.linear();
  world.SetRootPose(body, X_turned);
  EXPECT_TRUE(CheckConstraintsUndisturbed(*test.scene, test.episode).success);

  // Tipped 15 deg about its bottom edge's axis through the root (the root does not move).
  Eigen::Isometry3d X_tipped = X_start;
  X_tipped.linear() =
      X_start.linear() * Eigen::AngleAxisd(15 * kPi / 180, Eigen::Vector3d::UnitY());
  world.SetRootPose(body, X_tipped);
  check = CheckConstraintsUndisturbed(*test.scene, test.episode);
  EXPECT_FALSE(check.success);
  EXPECT_EQ(check.reason, "knocked constraint object '" + name + "' (tipped 15 deg)");

  TaskEpisode none;
  EXPECT_TRUE(CheckConstraintsUndisturbed(*test.scene, none).success);
}

// Renders a challenging layout and a canonical one; every placed object shows up in some
// camera. The images are kept in the test output folder for a look.
TEST(VariantsTest, PlacedObjectsAreVisible) {
  for (const bool challenging : {true, false}) {
    TestScene test = MakeTestScene(challenging ? 11 : 12);
    std::mt19937_64 rng(challenging ? 11 : 12);
    if (challenging) {
      AddChallenging(&test, rng, 2, 4);
    } else {
      AddDistractors(*test.scene, rng, false, 2, test.approach.keep_free, &test.episode);
    }
    FinishAndSettle(&test);
    const Scene& scene = *test.scene;
    const auto renderer = Renderer::Create(scene.render_model());
    RenderPose pose;
    scene.CalcRenderPose(&pose);
    const std::vector<Camera> cameras = scene.Cameras();
    std::vector<RgbdFrame> frames;
    renderer->Render(pose, cameras, &frames);
    const std::filesystem::path dir = std::filesystem::path(GOS_TEST_OUTPUT_DIR) / "variants" /
                                      (challenging ? "challenging" : "canonical");
    std::filesystem::create_directories(dir);
    std::map<uint32_t, int> pixels;
    for (size_t i = 0; i < frames.size(); ++i) {
      WriteRgbdFramePngs(frames[i], dir, cameras[i].name);
      for (uint32_t id : frames[i].part_id) ++pixels[id];
    }
    std::map<std::string, int> pixels_per_object;
    for (const RenderPart& part : scene.render_model()->parts) {
      pixels_per_object[part.object] += pixels[part.id];
    }
    std::vector<BodyId> placed = test.episode.distractor_bodies;
    placed.insert(placed.end(), test.episode.constraint_bodies.begin(),
                  test.episode.constraint_bodies.end());
    EXPECT_GE(placed.size(), challenging ? 4u : 2u);
    for (BodyId body : placed) {
      EXPECT_GT(pixels_per_object[ObjectOf(scene, body).name], 20) << ObjectOf(scene, body).name;
    }
  }
}

// challenging_train: constraint objects as in challenging, but 3-4 distractors of the seen
// set (training demos must not show the test scenes' unseen objects).
TEST(VariantsTest, ChallengingTrainHasSeenDistractorsAndConstraintObjects) {
  int with_constraints = 0;
  for (uint64_t seed = 0; seed < 10; ++seed) {
    SCOPED_TRACE(seed);
    SceneOptions options;
    options.camera_size_px = 16;
    const TaskScene train =
        MakeTaskScene("get_ice_from_fridge", Variant::kChallengingTrain, seed, options);
    const std::vector<BodyId>& distractors = train.episode.distractor_bodies;
    EXPECT_GE(distractors.size(), 3u);
    EXPECT_LE(distractors.size(), 4u);
    for (const BodyId body : distractors) {
      const SceneObject& object = ObjectOf(*train.scene, body);
      const auto kind =
          std::find_if(DistractorKinds().begin(), DistractorKinds().end(),
                       [&](const ObjectKind& k) { return object.name.rfind(k.name, 0) == 0; });
      ASSERT_NE(kind, DistractorKinds().end()) << object.name;
      EXPECT_TRUE(kind->seen) << object.name;
    }
    with_constraints += !train.episode.constraint_bodies.empty();
  }
  // On the carry where it is free, flanking the working space where it is not.
  EXPECT_EQ(with_constraints, 10);
  EXPECT_EQ(ParseVariant("challenging_train"), Variant::kChallengingTrain);
  EXPECT_STREQ(VariantName(Variant::kChallengingTrain), "challenging_train");
}

}  // namespace
}  // namespace gos
