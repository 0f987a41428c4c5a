// The five articulated-object tasks of the GoS paper: what a task adds to a scene, how it
// randomises, its language goals, its success check and its scripted expert.
//
// A TaskSpec is immutable and shared; everything about one episode lives in TaskEpisode and
// the Scene. AllTasks() (task.cc) lists the five, made by the factories in scenes/tasks/tasks.h.
#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/motion_executor.h"
#include "engine/physics_world.h"
#include "scenes/scene.h"

namespace gos {

// canonical: 0-2 seen distractors. challenging: 1-2 constraint objects and 3-4 unseen
// distractors (the test scenes). challenging_train: constraint objects as in challenging but
// 3-4 *seen* distractors, so that training demos teach detours without showing the test
// scenes' unseen objects (its seeds draw other scenes than challenging's).
enum class Variant { kCanonical, kChallenging, kChallengingTrain };
const char* VariantName(Variant variant);
// Throws InputError("unknown variant '...' (known: canonical, challenging, challenging_train)").
Variant ParseVariant(const std::string& name);

struct SuccessCheck {
  bool success = false;
  // Always set, e.g. "door opened to 1.31 rad (needs > 1.20)" or
  // "door at 0.20 rad, needs > 1.20"; "knocked constraint object 'notebooks' (moved 3.1 cm)".
  std::string reason;
};

// An axis-aligned box in the world frame, metres.
struct WorldBox {
  Eigen::Vector3d min_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_W = Eigen::Vector3d::Zero();
  bool Contains(const Eigen::Vector3d& p_W) const;
  // True when the segment a_W -> b_W passes through the box.
  bool IntersectsSegment(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W) const;
};

// A box with its own axes: X_WorldBox places its centre and axes in the world, half_extent
// is along those axes, metres. Implicitly made from a WorldBox (same box, world axes).
struct OrientedBox {
  Eigen::Isometry3d X_WorldBox = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half_extent = Eigen::Vector3d::Zero();

  OrientedBox() = default;
  OrientedBox(const WorldBox& box);  // NOLINT(google-explicit-constructor): same box
  OrientedBox(const Eigen::Isometry3d& X_WorldBox, const Eigen::Vector3d& half_extent)
      : X_WorldBox(X_WorldBox), half_extent(half_extent) {}
  // The box min_F..max_F given in the frame X_WorldFrame.
  static OrientedBox InFrame(const Eigen::Isometry3d& X_WorldFrame, const Eigen::Vector3d& min_F,
                             const Eigen::Vector3d& max_F);

  // The world-aligned box around it.
  WorldBox Bounds() const;
  bool Contains(const Eigen::Vector3d& p_W) const;
  bool IntersectsSegment(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W) const;
  // True when `other` overlaps this box grown by `gap` along its own axes (the 15 axes of the
  // separating-axis test). Conservative for a gap: boxes turned against each other count as
  // overlapping up to sqrt(3) * gap apart.
  bool Overlaps(const OrientedBox& other, double gap = 0) const;
};

// Per-episode facts about the task, filled by TaskSpec::AddTaskObjects and the variant
// builder (scenes/variants.h).
struct TaskEpisode {
  std::string task;
  Variant variant = Variant::kCanonical;
  uint64_t seed = 0;
  std::string language_goal;
  BodyId task_body = -1;                  // the articulated object
  std::vector<BodyId> extra_task_bodies;  // e.g. the cup of get_ice_from_fridge
  std::vector<BodyId> distractor_bodies;
  std::vector<BodyId> constraint_bodies;
  // Per constraint body: true when it stands on the straight approach (the expert detours
  // round it), false when it flanks the working space (where no spot on the approach is
  // free of it; scenes/variants.h).
  std::vector<bool> constraint_blocks_approach;
  // Poses of the constraint objects right after the scene settled (for the knock check).
  std::vector<Eigen::Isometry3d> constraint_start_poses;
  // Task-specific start values (e.g. the lid angle at the start), by name.
  std::vector<std::pair<std::string, double>> start_values;

  double StartValue(const std::string& name) const;  // GOS_CHECKs that it exists
};

// Where a constraint object may be put to block the expert's straight approach: the segment
// from the TCP's start to the first contact pose, and regions that must stay free (the door's
// sweep, the cup's path) so that the task itself stays feasible.
struct ApproachGeometry {
  Eigen::Vector3d start_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();  // the pre-grasp / first contact point
  std::vector<OrientedBox> keep_free;
  // The TCP poses of the expert's plan without obstacles, the start first. MakeTaskScene fills
  // it (tasks need not): constraint objects keep off the hand along it, and flanking ones keep
  // their obstacle box off the TCP's way.
  std::vector<Eigen::Isometry3d> expert_path;
};

class TaskSpec {
 public:
  virtual ~TaskSpec() = default;

  virtual std::string name() const = 0;
  // Several phrasings after RLBench's; one is drawn per episode.
  virtual std::vector<std::string> language_goals() const = 0;
  // Adds the task object(s) at a seeded pose (position in the spawn region, yaw range of the
  // design) with role "goal" on the goal parts; records bodies and start values in `episode`.
  virtual void AddTaskObjects(Scene& scene, std::mt19937_64& rng, TaskEpisode* episode) const = 0;
  // Called once after the scene has settled: e.g. to record start values.
  virtual void OnSettled(const Scene& scene, TaskEpisode* episode) const {}
  virtual ApproachGeometry Approach(const Scene& scene, const TaskEpisode& episode) const = 0;
  // The task's own check (the knock check of constraint objects is added by CheckEpisode).
  virtual SuccessCheck Check(const Scene& scene, const TaskEpisode& episode) const = 0;
  // The expert's keyframe actions from the current (start) state. `obstacles` are inflated
  // boxes of the constraint objects: the plan must not pass through them (add a detour).
  virtual std::vector<KeyframeAction> PlanExpert(const Scene& scene, const TaskEpisode& episode,
                                                 const std::vector<WorldBox>& obstacles) const = 0;
  // The TCP poses the expert's hand passes from the current (start) state without obstacles,
  // densely enough that straight lines between them stay near the hand's real path: the plan's
  // poses, with waypoints along the arcs that held-joint moves follow. Constraint objects and
  // the arm's clearance are checked against it. Default: PlanExpert's poses.
  virtual std::vector<Eigen::Isometry3d> ExpertSweptPoses(const Scene& scene,
                                                          const TaskEpisode& episode) const;
  // Names of the parts (RenderPart names) related to the goal: the `vlm` oracle list.
  virtual std::vector<std::string> GoalPartNames() const = 0;
  // Raised whenever PlanExpert's plans change, so that demos of an older expert (stored in
  // their meta.json) are refused instead of mixed with the new one's.
  virtual int expert_revision() const { return 1; }
};

// All tasks in the paper's order: open_oven, turn_oven_on, open_grill, close_grill,
// get_ice_from_fridge.
const std::vector<std::shared_ptr<const TaskSpec>>& AllTasks();
// Throws InputError("unknown task '...' (known: ...)").
std::shared_ptr<const TaskSpec> FindTask(const std::string& name);

// Makes FindTask (and so MakeTaskScene) find `task` as well; it does not join AllTasks(). For
// tests of code that runs any task (datasets, evaluation) without depending on a real one.
void RegisterTaskForTesting(std::shared_ptr<const TaskSpec> task);

}  // namespace gos
