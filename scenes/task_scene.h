// A scene built for one task episode: room, table, Panda, the task object(s), and for the
// variant its distractors and constraint objects. The same (task, variant, seed) always builds
// the same scene.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "scenes/scene.h"
#include "scenes/task.h"

namespace gos {

struct TaskScene {
  std::unique_ptr<Scene> scene;
  std::shared_ptr<const TaskSpec> task;
  TaskEpisode episode;
};

// Throws InputError for an unknown task or a bad option.
TaskScene MakeTaskScene(const std::string& task_name, Variant variant, uint64_t seed,
                        const SceneOptions& options = {});

// The task's check, failing first when a constraint object was knocked (moved > 2 cm or
// tipped > 10 deg).
SuccessCheck CheckEpisode(const TaskScene& task_scene);

// Boxes around the constraint objects, grown by `margin_m`: what an expert path must avoid.
std::vector<WorldBox> ConstraintObstacles(const TaskScene& task_scene, double margin_m);

// Axis-aligned world box of a body's collision geometry at its current pose.
WorldBox BodyWorldBox(const PhysicsWorld& world, BodyId body);
// Half extents of a collision geometry's own box; a mesh counts as a 0.1 m cube.
Eigen::Vector3d GeometryHalfExtent(const Geometry& geometry);
// Each collision geometry's own box (turned with its link) at the body's current pose.
std::vector<OrientedBox> BodyGeometryBoxes(const PhysicsWorld& world, BodyId body);

// The Panda's TCP in the ready pose, in the world: where every episode starts.
Eigen::Isometry3d ReadyTcpPoseInWorld();

}  // namespace gos
