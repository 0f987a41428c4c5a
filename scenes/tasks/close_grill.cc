// close_grill (after RLBench): the grill starts with its lid raised (1.3-1.5 rad, seeded);
// grasp the handle and lower the lid about its back hinge. Success: the lid is lowered by
// >= 50 deg (0.873 rad) from its start angle.
#include <cmath>
#include <cstdio>
#include <numbers>

#include "scenes/task_scene.h"
#include "scenes/tasks/grill_common.h"
#include "scenes/tasks/tasks.h"

namespace gos {

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kLowerThresholdRad = 50.0 / kRadToDeg;
constexpr double kStartMinRad = 1.30, kStartMaxRad = 1.50;
// The expert lowers the lid by 1.0 rad (57 deg): past the threshold with margin, while the
// grip, which turns with the lid, stays comfortable for the Panda. 1.2 rad (69 deg) moved a
// fine-tuned policy's 40-49 deg near misses past 50 deg (runs/gos_small_close_grill_lower_v1),
// but fails other seeds (canonical 2) and, since challenging scenes place their constraint
// objects off the expert's path, would change the challenging benchmark; it stayed 1.0.
constexpr double kExpertLowerRad = 1.0;

class CloseGrillTask : public TaskSpec {
 public:
  std::string name() const override { return "close_grill"; }

  std::vector<std::string> language_goals() const override {
    return {"close the grill", "grasp the handle and lower the grill lid", "shut the grill",
            "lower the lid of the grill", "close the barbecue lid"};
  }

  void AddTaskObjects(Scene& scene, std::mt19937_64& rng, TaskEpisode* episode) const override {
    const double lid_angle =
        std::uniform_real_distribution<double>(kStartMinRad, kStartMaxRad)(rng);
    grill::AddGrill(scene, rng, lid_angle, episode);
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
    const double start = episode.StartValue(grill::kStartLidAngle);
    const double lowered = start - grill::LidAngle(scene.world(), episode.task_body);
    SuccessCheck check;
    check.success = lowered >= kLowerThresholdRad;
    char reason[160];
    // Whole degrees, rounded first so that a lid that did not move never prints "-0".
    std::snprintf(reason, sizeof(reason), "lid lowered by %.0f deg from %.0f deg%s%.0f",
                  std::round(lowered * kRadToDeg) + 0.0, start * kRadToDeg,
                  check.success ? " (needs >= " : ", needs >= ", kLowerThresholdRad * kRadToDeg);
    check.reason = reason;
    if (check.success) check.reason += ")";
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
    // Two strokes of 0.5 rad, each with one grip, tilted down 0.6 rad at its middle: one
    // pre-grasp pose in the lid's frame per stroke for every grill (three strokes choosing
    // among nine grips spread the first target 3.3 cm) in 7 keyframe actions instead of 10,
    // and as reliable (expert_sweep, canonical and challenging seeds 1000-1099 and 7000-7099:
    // 396/400 against 391/400).
    const double start = grill::LidAngle(scene.world(), episode.task_body);
    return grill::PlanLidMotion(scene, episode.task_body,
                                grill::EqualStrokes(start, start - kExpertLowerRad, 2, {0.6}));
  }
};

}  // namespace

std::shared_ptr<const TaskSpec> MakeCloseGrillTask() { return std::make_shared<CloseGrillTask>(); }

}  // namespace gos
