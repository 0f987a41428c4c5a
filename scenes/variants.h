// Distractors and constraint objects: the kinds, the seen / unseen split, and their placement
// for the canonical and challenging variants.
#pragma once

#include <random>
#include <string>
#include <vector>

#include "scenes/scene.h"
#include "scenes/task.h"

namespace gos {

struct ObjectKind {
  std::string name;           // e.g. "mug_red"
  std::string urdf;           // relative to the asset folder, e.g. "objects/mug_red.urdf"
  bool seen = true;           // distractors: in canonical training scenes (seen) or not
  double footprint_radius_m;  // for placement on the table
};

// At least 12 distractor kinds in several colours, split into seen and unseen.
const std::vector<ObjectKind>& DistractorKinds();
// At least 3 constraint kinds (drawer cabinet, notebook stack, shelf/box wall), heavy.
const std::vector<ObjectKind>& ConstraintKinds();

// The table area where objects may be placed (world, z = table top).
WorldBox TableArea();

// Adds `count` distractors from the seen or unseen set on free table spots, avoiding
// `keep_free` and everything already placed; records them in episode->distractor_bodies.
void AddDistractors(Scene& scene, std::mt19937_64& rng, bool unseen, int count,
                    const std::vector<WorldBox>& keep_free, TaskEpisode* episode);

// Adds `count` constraint objects so that the straight segment approach.start_W ->
// approach.goal_W passes through each, outside approach.keep_free; records them in
// episode->constraint_bodies.
void AddConstraintObjects(Scene& scene, std::mt19937_64& rng, const ApproachGeometry& approach,
                          int count, TaskEpisode* episode);

// Success unless a constraint object moved > 2 cm or tipped > 10 deg since the start poses;
// then the reason names it and the amount.
SuccessCheck CheckConstraintsUndisturbed(const Scene& scene, const TaskEpisode& episode);

}  // namespace gos
