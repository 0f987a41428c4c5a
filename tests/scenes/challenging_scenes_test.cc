// The challenging variant of every task: its constraint objects, on the straight approach
// where that crosses free table (get_ice_from_fridge's carry), flanking the working space
// where it does not (the oven's and the grill's approaches run above it the whole way).
#include <gtest/gtest.h>

#include "scenes/task_scene.h"

namespace gos {
namespace {

TEST(ChallengingScenesTest, EveryTaskGetsConstraintObjectsOnOrBesideTheApproach) {
  SceneOptions options;
  options.camera_size_px = 16;
  for (const auto& task : AllTasks()) {
    int blocking = 0;
    for (uint64_t seed = 0; seed < 5; ++seed) {
      SCOPED_TRACE(task->name() + " seed " + std::to_string(seed));
      const TaskScene scene = MakeTaskScene(task->name(), Variant::kChallenging, seed, options);
      const TaskEpisode& episode = scene.episode;
      EXPECT_GE(episode.constraint_bodies.size(), 1u);
      EXPECT_LE(episode.constraint_bodies.size(), 2u);
      ASSERT_EQ(episode.constraint_blocks_approach.size(), episode.constraint_bodies.size());
      const ApproachGeometry approach = task->Approach(*scene.scene, episode);
      for (size_t i = 0; i < episode.constraint_bodies.size(); ++i) {
        const WorldBox box = BodyWorldBox(scene.scene->world(), episode.constraint_bodies[i]);
        const bool blocks = episode.constraint_blocks_approach[i];
        blocking += blocks ? 1 : 0;
        EXPECT_EQ(box.IntersectsSegment(approach.start_W, approach.goal_W), blocks);
        // Off the working space: its geometry keeps >= 2 cm from every keep-free box (the
        // placement keeps 2.5 cm; settling may shift it a little).
        for (const OrientedBox& piece :
             BodyGeometryBoxes(scene.scene->world(), episode.constraint_bodies[i])) {
          for (const OrientedBox& keep : approach.keep_free) {
            EXPECT_FALSE(piece.Overlaps(keep, 0.02));
          }
        }
      }
    }
    if (task->name() == "get_ice_from_fridge") {
      EXPECT_GE(blocking, 2) << "the carry crosses free table: most scenes block it";
    } else {
      EXPECT_EQ(blocking, 0) << task->name() << ": its approach runs above the working space";
    }
  }
}

}  // namespace
}  // namespace gos
