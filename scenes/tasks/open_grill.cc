// open_grill (after RLBench): grasp the handle on the front of the grill's lid and raise the
// lid about its back hinge. Success: the lid is raised to >= 1.0 rad (57 deg; closed = 0).
#include <cmath>
#include <cstdio>
#include <numbers>

#include "scenes/task_scene.h"
#include "scenes/tasks/grill_common.h"
#include "scenes/tasks/tasks.h"

namespace gos {

namespace {

constexpr double kOpenThresholdRad = 1.0;
// The expert raises the lid past the threshold with margin, short of where the raised handle
// (at the back, ~0.6 m above the table) leaves the Panda's reach.
constexpr double kExpertTargetRad = 1.2;

class OpenGrillTask : public TaskSpec {
 public:
  std::string name() const override { return "open_grill"; }

  std::vector<std::string> language_goals() const override {
    return {"open the grill", "grab the handle and raise the grill lid",
            "lift the lid of the grill", "raise the grill lid by its handle",
            "open the barbecue lid"};
  }

  void AddTaskObjects(Scene& scene, std::mt19937_64& rng, TaskEpisode* episode) const override {
    grill::AddGrill(scene, rng, /*lid_angle=*/0.0, episode);
  }

  void OnSettled(const Scene& scene, TaskEpisode* episode) const override {
    episode->start_values.emplace_back(grill::kStartLidAngle,
                                       grill::LidAngle(scene.world(), episode->task_body));
  }

  ApproachGeometry Approach(const Scene& scene, const TaskEpisode& episode) const override {
    const grill::LidPlan plan = Plan(scene, episode);
    ApproachGeometry approach;
    approach.start_W = ReadyTcpPoseInWorld().translation();
    approach.goal_W = plan.pregrasp_W;
    approach.keep_free = grill::KeepFreeBoxes(
        grill::ReadGrillKinematics(scene.world(), episode.task_body), plan.swept);
    return approach;
  }

  SuccessCheck Check(const Scene& scene, const TaskEpisode& episode) const override {
    const double raw = grill::LidAngle(scene.world(), episode.task_body);
    // Printed rounded, so that a closed lid's -1e-5 rad does not read "-0.00".
    const double angle = std::round(raw * 100) / 100 + 0.0;
    SuccessCheck check;
    check.success = raw >= kOpenThresholdRad;
    char reason[128];
    if (check.success) {
      std::snprintf(reason, sizeof(reason), "lid raised to %.2f rad (needs >= %.2f)", angle,
                    kOpenThresholdRad);
    } else {
      std::snprintf(reason, sizeof(reason), "lid at %.2f rad, needs >= %.2f", angle,
                    kOpenThresholdRad);
    }
    check.reason = reason;
    return check;
  }

  std::vector<KeyframeAction> PlanExpert(const Scene& scene, const TaskEpisode& episode,
                                         const std::vector<WorldBox>&) const override {
    return Plan(scene, episode).keyframes;
  }

  std::vector<Eigen::Isometry3d> ExpertSweptPoses(const Scene& scene,
                                                  const TaskEpisode& episode) const override {
    return Plan(scene, episode).swept;
  }

  std::vector<std::string> GoalPartNames() const override {
    return {grill::kLidPart, grill::kHandlePart};
  }

  // 2: two strokes with one grip each (was three choosing among nine grips).
  int expert_revision() const override { return 2; }

 private:
  static grill::LidPlan Plan(const Scene& scene, const TaskEpisode& episode) {
    // Two strokes of 0.6 rad, each with one grip, tilted down 0.6 rad at its middle: every
    // pre-grasp is then one pose in the lid's frame for every grill pose, where three strokes,
    // each taking the first of nine grips the arm could track, put the first at 7 positions up
    // to 8 cm apart (expert_sweep --object-frame), a label the network had to guess. As
    // reliable (expert_sweep, canonical and challenging seeds 1000-1099 and 7000-7099: 392/400
    // against 396/400) in 7 keyframe actions instead of 10. One stroke needs only 4 but fails
    // more often (384/400: the arm loses the arc near the end).
    const double start = grill::LidAngle(scene.world(), episode.task_body);
    return grill::PlanLidMotion(scene, episode.task_body,
                                grill::EqualStrokes(start, kExpertTargetRad, 2, {0.6}));
  }
};

}  // namespace

std::shared_ptr<const TaskSpec> MakeOpenGrillTask() { return std::make_shared<OpenGrillTask>(); }

}  // namespace gos
