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

 private:
  static grill::LidPlan Plan(const Scene& scene, const TaskEpisode& episode) {
    // Strokes of ~0.4 rad: the grip turns with the lid, and one grip for the whole sweep
    // would end pointing steeply down at the raised handle, out of the Panda's reach.
    const double start = grill::LidAngle(scene.world(), episode.task_body);
    return grill::PlanLidMotion(
        scene, episode.task_body,
        grill::EqualStrokes(start, kExpertTargetRad, 3,
                            {0.3, 0.15, 0.45, 0.0, 0.6, 0.8, -0.15, 1.0, 1.2}));
  }
};

}  // namespace

std::shared_ptr<const TaskSpec> MakeOpenGrillTask() { return std::make_shared<OpenGrillTask>(); }

}  // namespace gos
