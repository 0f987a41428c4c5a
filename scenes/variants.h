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

// Where constraint objects may stand: most of the table top in front of the robot.
WorldBox ConstraintArea();

// How distractors are fitted around what is already there. kWorldBoxes tests world-aligned
// boxes around everything (what the canonical datasets were drawn with: changing it would
// redraw every canonical scene); kShapes tests each collision box as it is turned, which
// leaves room beside turned objects (the challenging variants, whose tables are fuller).
enum class DistractorFit { kWorldBoxes, kShapes };

// Adds `count` distractors from the seen or unseen set on free table spots, avoiding
// `keep_free` and everything already placed; records them in episode->distractor_bodies.
void AddDistractors(Scene& scene, std::mt19937_64& rng, bool unseen, int count,
                    const std::vector<OrientedBox>& keep_free, TaskEpisode* episode,
                    DistractorFit fit = DistractorFit::kWorldBoxes);

// Adds `count` constraint objects in ConstraintArea(), each collision geometry clear of every
// object's geometry, 2.5 cm clear of approach.keep_free and of the hand where the expert's
// path (approach.expert_path) stops, 0.1 m clear of the arm's links along it. Records them in
// episode->constraint_bodies and episode->constraint_blocks_approach.
//
// First as many as fit on the straight segment approach.start_W -> approach.goal_W: it passes
// through each, and the expert has a detour over or around them. The rest flank the working
// space instead, for where the segment has no such spot (it runs above the working space: the
// oven's and the grill's approaches): the free spots nearest its ground track whose obstacle
// box (grown by kObstacleMarginM) keeps off the segment and the expert's path, so the expert
// needs no detour. Fewer when the table has no room.
void AddConstraintObjects(Scene& scene, std::mt19937_64& rng, const ApproachGeometry& approach,
                          int count, TaskEpisode* episode);

// Success unless a constraint object moved > 2 cm or tipped > 10 deg since the start poses;
// then the reason names it and the amount.
SuccessCheck CheckConstraintsUndisturbed(const Scene& scene, const TaskEpisode& episode);

}  // namespace gos
