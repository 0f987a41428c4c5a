#include "scenes/tasks/grill_common.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "base/error.h"
#include "scenes/expert_util.h"

namespace gos::grill {

namespace {

constexpr double kPi = std::numbers::pi;

// Spawn region of the grill's root (world), and its yaw about facing the robot. A grill
// turned sideways also comes closer (kSideInM * |sin(yaw offset)|): its handle then faces
// across the reach, so the hand needs the room (found with the expert sweep: the raised
// handle bounds x from above, the cramped horizontal grasp of a near handle from below).
constexpr double kSpawnMinX = 0.31, kSpawnMaxX = 0.40;
constexpr double kSpawnHalfY = 0.08;
constexpr double kSideInM = 0.12;
constexpr double kMaxYawOffsetRad = kPi / 2;

// Pre-grasp / retreat distance along the approach. 0.10 m put the pre-grasp of a grill that
// faces the robot up close out of reach for a fixed grip (expert_sweep, open_grill with two
// fixed-grip strokes: 25 of 30 seeds); 0.05 m still clears the bar with the open fingers.
constexpr double kPregraspBackoffM = 0.05;
constexpr double kArcStepRad = 0.15;  // chord sag at the bar ~1 mm
// Panda finger pads (shipped URDF): inner faces 0.041 m from the TCP when open, 0.02 thick,
// tips 0.007 m beyond the TCP. Used to keep the pad on the lid side off the lid's face.
constexpr double kPadInnerM = 0.041, kPadThicknessM = 0.02, kPadTipM = 0.007;
constexpr double kPadLidClearanceM = 0.012;
// Room kept free of constraint objects around the hand's keyframes: the palm is 0.2 m across
// the fingers, so 0.05 m beyond the TCP-to-palm line plus the expert's own obstacle margin.
constexpr double kHandMarginM = 0.05;

Eigen::Isometry3d Translated(const Eigen::Isometry3d& X, const Eigen::Vector3d& d_W) {
  Eigen::Isometry3d result = X;
  result.translation() += d_W;
  return result;
}

// The grip on the bar, tilted by `tilt` about the bar (handle y): at 0 the gripper points into
// the lid's face (approach -x) with the fingers across the bar along z; at pi/2 it approaches
// along +z. The TCP is shifted along the finger axis away from the lid so that the pad between
// bar and lid keeps kPadLidClearanceM off the face; the bar still lies between the pads.
Eigen::Isometry3d GripInHandle(double tilt, bool flip) {
  const double s = std::sin(tilt), c = std::cos(tilt);
  const Eigen::Vector3d approach_H(-c, 0, s);
  const Eigen::Vector3d fingers_H(s, 0, c);
  const Eigen::Vector3d away_H = fingers_H.x() >= 0 ? fingers_H : Eigen::Vector3d(-fingers_H);
  double shift = 0;
  if (std::abs(s) > 1e-6) {
    const double need = kPadLidClearanceM + (kPadInnerM + kPadThicknessM) * std::abs(s) +
                        kPadTipM * std::abs(c) - kBarCentre_Handle.x();
    shift = std::clamp(need / std::abs(s), 0.0, 0.02);
  }
  // `flip` turns the hand half a turn about the approach: the same grip on the other wrist
  // branch (joint 7 is +-2.9 rad only).
  return TcpPose(kBarCentre_Handle + shift * away_H, approach_H, flip ? -fingers_H : fingers_H);
}

// Mimics MotionExecutor on `plan`, from joints *q at TCP pose *X_previous (both advanced):
// the goal of each straight move is solved from the previous joints (restarts allowed) and
// the line is tracked without restarts. 2: all tracked; 1: only the first move (free space,
// where the executor falls back to the goal's joints; only when `free_first_move`) fails;
// 0: a goal is unreachable or a move near the grill jumps branches.
int TrackPlan(const PandaRobot& panda, const std::vector<KeyframeAction>& plan,
              bool free_first_move, Eigen::VectorXd* q, Eigen::Isometry3d* X_previous) {
  const SerialChain& arm = panda.arm();
  const Eigen::Isometry3d X_BaseWorld = panda.X_WorldBase().inverse();
  IkOptions tracking;
  tracking.max_restarts = 0;
  int score = 2;
  for (size_t k = 0; k < plan.size(); ++k) {
    const Eigen::Isometry3d& X_goal = plan[k].X_WorldTcp;
    const IkResult goal = arm.SolveIk(X_BaseWorld * X_goal, *q);
    if (!goal.success) return 0;
    // About the executor's own resolution (it solves every 240 Hz step): 1 cm, 0.04 rad.
    const Eigen::Quaterniond q_a(X_previous->linear()), q_b(X_goal.linear());
    const double distance = (X_goal.translation() - X_previous->translation()).norm();
    const int samples = std::max(
        1, static_cast<int>(std::ceil(std::max(distance / 0.01, q_a.angularDistance(q_b) / 0.04))));
    bool tracked = true;
    Eigen::VectorXd q_track = *q;
    for (int i = 1; i <= samples && tracked; ++i) {
      const double t = static_cast<double>(i) / samples;
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.translation() =
          X_previous->translation() + t * (X_goal.translation() - X_previous->translation());
      X.linear() = q_a.slerp(t, q_b).toRotationMatrix();
      const IkResult step = arm.SolveIk(X_BaseWorld * X, q_track, tracking);
      tracked = step.success;
      if (tracked) q_track = step.q;
    }
    // A different branch at the goal would make the arm jump at the end of the line.
    tracked = tracked && (q_track - goal.q).cwiseAbs().maxCoeff() < 0.15;
    if (!tracked) {
      if (k > 0 || !free_first_move) return 0;
      score = 1;
    }
    *q = goal.q;
    *X_previous = X_goal;
  }
  return score;
}

// One stroke as straight segments: pre-grasp, grasp (close), waypoints along the arc every
// kArcStepRad (closed), release at the last (open). What TrackPlan checks; the executed stroke
// keeps the pre-grasp, the grasp and the last waypoint (CompactStroke).
std::vector<KeyframeAction> StrokeKeyframes(const GrillKinematics& kinematics, double start_angle,
                                            double target_angle, double tilt, bool flip) {
  const Eigen::Isometry3d X_HandleTcp = GripInHandle(tilt, flip);
  const auto tcp_at = [&](double angle) { return kinematics.X_WorldHandle(angle) * X_HandleTcp; };
  std::vector<KeyframeAction> plan;
  const Eigen::Isometry3d X_grasp = tcp_at(start_angle);
  const Eigen::Vector3d approach_W = X_grasp.linear().col(2);
  plan.push_back(
      MakeKeyframeAction(Translated(X_grasp, -kPregraspBackoffM * approach_W), true, false));
  plan.push_back(MakeKeyframeAction(X_grasp, /*gripper_open=*/false, false));
  const double sweep = target_angle - start_angle;
  const int steps = std::max(2, static_cast<int>(std::ceil(std::abs(sweep) / kArcStepRad)));
  for (int k = 1; k <= steps; ++k) {
    plan.push_back(MakeKeyframeAction(tcp_at(start_angle + sweep * k / steps), false, true));
  }
  plan.push_back(MakeKeyframeAction(plan.back().X_WorldTcp, /*gripper_open=*/true, true));
  return plan;
}

// The stroke's executed actions: the pre-grasp, the grasp, and the carry to the last arc
// waypoint ending open (the executor follows the hinge in between).
std::vector<KeyframeAction> CompactStroke(const std::vector<KeyframeAction>& stroke) {
  std::vector<KeyframeAction> actions;
  for (const KeyframeAction& action : stroke) {
    if (!action.gripper_open && !actions.empty() && !actions.back().gripper_open &&
        action.ignore_collisions) {
      continue;  // an arc waypoint: followed, not stopped at
    }
    actions.push_back(action);
  }
  return actions;
}

Eigen::Isometry3d RetreatPose(const Eigen::Isometry3d& X_last) {
  return Translated(X_last, -kPregraspBackoffM * X_last.linear().col(2));
}

}  // namespace

Eigen::Isometry3d GrillKinematics::X_WorldHandle(double lid_angle) const {
  return X_WorldGrill * X_GrillHinge * Eigen::AngleAxisd(lid_angle, axis_Hinge) * X_LidHandle;
}

GrillKinematics ReadGrillKinematics(const PhysicsWorld& world, BodyId grill) {
  const RobotModel& model = world.body_model(grill);
  const int hinge = model.FindJoint(kLidJoint);
  const int mount = model.FindJoint("handle_mount");
  GOS_CHECK(hinge >= 0 && mount >= 0);
  GrillKinematics kinematics;
  kinematics.X_WorldGrill = world.GetRootPose(grill);
  kinematics.X_GrillHinge = model.joints[hinge].X_ParentJoint;
  kinematics.axis_Hinge = model.joints[hinge].axis;
  kinematics.X_LidHandle = model.joints[mount].X_ParentJoint;
  kinematics.upper_limit = model.joints[hinge].upper;
  return kinematics;
}

double LidAngle(const PhysicsWorld& world, BodyId grill) {
  const int index = world.body_model(grill).PositionIndex(kLidJoint);
  GOS_CHECK(index >= 0);
  return world.GetJointPositions(grill)[index];
}

BodyId AddGrill(Scene& scene, std::mt19937_64& rng, double lid_angle, TaskEpisode* episode) {
  std::uniform_real_distribution<double> x(kSpawnMinX, kSpawnMaxX);
  std::uniform_real_distribution<double> y(-kSpawnHalfY, kSpawnHalfY);
  std::uniform_real_distribution<double> yaw_offset(-kMaxYawOffsetRad, kMaxYawOffsetRad);
  // Drawn in a fixed order so a seed always gives the same pose.
  const double px = x(rng), py = y(rng), offset = yaw_offset(rng);
  const double yaw = kPi + offset;
  BodyOptions options;
  options.fixed_base = true;
  options.motors_enabled = false;  // the URDF's joint friction holds the lid
  options.X_WorldRoot.translation() =
      Eigen::Vector3d(px - kSideInM * std::abs(std::sin(offset)), py, kTableTopHeightM);
  options.X_WorldRoot.linear() =
      Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const BodyId body = scene.AddObject(kObjectName, kUrdf, "scene", options);
  scene.SetPartRole(kLidPart, "goal");
  scene.SetPartRole(kHandlePart, "goal");
  const RobotModel& model = scene.world().body_model(body);
  const int handle_link = model.FindLink("handle");
  GOS_CHECK(handle_link >= 0);
  scene.panda().AddGraspable({body, handle_link});
  if (lid_angle != 0) {
    Eigen::VectorXd q = scene.world().GetJointPositions(body);
    q[model.PositionIndex(kLidJoint)] = lid_angle;
    scene.world().SetJointPositions(body, q);
  }
  episode->task_body = body;
  return body;
}

std::vector<LidStroke> EqualStrokes(double from_angle, double to_angle, int count,
                                    const std::vector<double>& mid_down_rad) {
  std::vector<LidStroke> strokes;
  for (int i = 0; i < count; ++i) {
    strokes.push_back({from_angle + (to_angle - from_angle) * i / count,
                       from_angle + (to_angle - from_angle) * (i + 1) / count, mid_down_rad});
  }
  return strokes;
}

LidPlan PlanLidMotion(const Scene& scene, BodyId grill, const std::vector<LidStroke>& strokes) {
  const GrillKinematics kinematics = ReadGrillKinematics(scene.world(), grill);
  LidPlan result;
  result.trackable = true;
  Eigen::VectorXd q = scene.panda().arm_positions();
  Eigen::Isometry3d X_tcp = scene.panda().X_WorldTcp();
  bool previous_flip = false;
  for (const LidStroke& stroke : strokes) {
    // Only the move from the ready pose is in free space; later ones start next to the lid.
    const bool first = result.keyframes.empty();
    bool best_flip = previous_flip;
    GOS_CHECK(!stroke.mid_down_rad.empty());
    std::vector<KeyframeAction> best;
    Eigen::VectorXd best_q = q;
    Eigen::Isometry3d best_X = X_tcp;
    int best_score = -1;
    for (size_t i = 0; i < 2 * stroke.mid_down_rad.size() && best_score < 2; ++i) {
      // The approach points along the grill's -x tilted down by `down` at the middle angle;
      // in the handle frame that is a tilt of (lid angle - down) about the bar.
      const double middle = 0.5 * (stroke.from_angle + stroke.to_angle);
      const double tilt = middle - stroke.mid_down_rad[i / 2];
      // The previous stroke's wrist branch first: a half turn of the hand between strokes
      // has no well-defined straight path.
      const bool flip = (i % 2 == 1) != previous_flip;
      // Every stroke from its own pre-grasp: after a release the hand backs off along the
      // new grip's approach (turning the open hand about the bar in place knocks the lid).
      std::vector<KeyframeAction> plan =
          StrokeKeyframes(kinematics, stroke.from_angle, stroke.to_angle, tilt, flip);
      Eigen::VectorXd q_end = q;
      Eigen::Isometry3d X_end = X_tcp;
      const int score = TrackPlan(scene.panda(), plan, first, &q_end, &X_end);
      if (score > best_score) {
        best_flip = flip;
        best_score = score;
        best = std::move(plan);
        best_q = q_end;
        best_X = X_end;
      }
    }
    if (best_score < 2) result.trackable = false;
    if (result.keyframes.empty()) result.pregrasp_W = best.front().X_WorldTcp.translation();
    for (const KeyframeAction& action : best) result.swept.push_back(action.X_WorldTcp);
    const std::vector<KeyframeAction> executed = CompactStroke(best);
    result.keyframes.insert(result.keyframes.end(), executed.begin(), executed.end());
    q = best_q;
    X_tcp = best_X;
    previous_flip = best_flip;
  }
  if (!result.keyframes.empty()) {
    result.keyframes.push_back(
        MakeKeyframeAction(RetreatPose(result.keyframes.back().X_WorldTcp), true, false));
    result.swept.push_back(result.keyframes.back().X_WorldTcp);
  }
  return result;
}

std::vector<OrientedBox> KeepFreeBoxes(const GrillKinematics& kinematics,
                                       const std::vector<Eigen::Isometry3d>& swept) {
  std::vector<OrientedBox> boxes;
  // The grill with the shelf and everything the lid sweeps up to its upper limit (it reaches
  // ~0.1 m behind the hinge and ~0.42 m above the rim), a box in the grill frame.
  boxes.push_back(OrientedBox::InFrame(kinematics.X_WorldGrill, Eigen::Vector3d(-0.28, -0.22, 0.0),
                                       Eigen::Vector3d(0.24, 0.36, 0.70)));
  // The hand around every keyframe: the TCP and the hand behind it, with room for the palm.
  for (const Eigen::Isometry3d& X_WorldTcp : swept) {
    const Eigen::Vector3d p_tcp = X_WorldTcp.translation();
    const Eigen::Vector3d p_hand = p_tcp - 0.1 * X_WorldTcp.linear().col(2);
    WorldBox box{p_tcp.cwiseMin(p_hand), p_tcp.cwiseMax(p_hand)};
    box.min_W -= Eigen::Vector3d::Constant(kHandMarginM);
    box.max_W += Eigen::Vector3d::Constant(kHandMarginM);
    boxes.push_back(box);
  }
  return boxes;
}

}  // namespace gos::grill
