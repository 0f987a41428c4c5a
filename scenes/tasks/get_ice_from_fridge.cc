// get_ice_from_fridge (after RLBench): pick up the cup by its handle and push it against the
// fridge's ice-dispenser tongue so that it sits under the nozzle.
//
// Frames: F is the fridge's root (bottom centre, +x out of the front); D is the dispenser
// link's frame (the recess's bottom centre on the door face, axes as F while the door is shut);
// C is the cup's root (its centre, handle on +x). Numbers below follow fridge.urdf and cup.urdf.
//
// Spawn: the fridge's yaw is drawn within +-90 deg of facing the robot. Its position is drawn
// so that the dispenser lands in a region in front of the robot (x [0.25, 0.50], y [-0.38,
// 0.38]) with the robot's base at least 0.3 m in front of the dispenser's plane: with the
// fridge turned sideways a fixed region for its centre would put the dispenser out of reach
// or make the forearm reach round the door. The cup stands in front of the fridge, 0.5 to 0.6 m
// to either side of the dispenser (room for a constraint object on the carry), its handle
// within +-70 deg of pointing away from the fridge. Draws that put anything off the table or
// near the robot's base, that the arm cannot follow by IK without its links nearing the
// cabinet, or where the executor would swing the arm in its null space, are redrawn from the
// same generator (same seed, same scene).
//
// Challenging variant: the straight path a constraint object blocks is the carry (the lifted
// cup to 15 cm in front of the recess); the expert lifts the cup over it.
//
// Check: success when the tongue moved >= 0.5 cm (of its 1.5 cm travel; the expert pushes
// 1.2 cm) and the cup is under the dispenser: upright within 25 deg, its axis within 3.1 cm
// (the cup's inner radius) of the nozzle horizontally and its centre 3.5 to 10.5 cm below the
// nozzle's outlet (its rim below the outlet, its bottom above the drip tray).
//
// Expert: top-down grasp of the handle (the hand stays off the cup's opening, which must be
// free under the nozzle), lift to the dispenser's height, turn the handle away from the fridge
// while carrying the cup to 15 cm in front of the recess, push in along the dispenser's normal
// (moving the tongue 1.2 cm), and ease off 0.5 cm. The cup stays in the hand at the end.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "base/error.h"
#include "engine/kinematics.h"
#include "engine/panda.h"
#include "scenes/expert_util.h"
#include "scenes/task_scene.h"
#include "scenes/tasks/tasks.h"
#include "scenes/variants.h"

namespace gos {

namespace {

using Eigen::Isometry3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr char kFridgeUrdf[] = "tasks/fridge/fridge.urdf";
constexpr char kCupUrdf[] = "tasks/fridge/cup.urdf";
constexpr char kTongueJoint[] = "tongue_slide";
constexpr char kTongueStart[] = "tongue_start_m";

// fridge.urdf: the dispenser frame D in F (door closed), the cabinet's footprint in F (doors
// and dispenser included), its height, and the nozzle outlet in D.
const Vector3d p_FD(0.17, -0.086, 0.13);
constexpr double kFridgeBackX = -0.17, kFridgeFrontX = 0.225, kFridgeHalfWidth = 0.175;
constexpr double kCabinetFrontX = 0.17;  // the doors' front face
constexpr double kFridgeHeight = 0.55;
const Vector3d p_DNozzleOutlet(0.028, 0, 0.18);
constexpr double kTongueRestFaceX_D = 0.022;
// The fridge stands 1 mm above the table so that its fixed links make no resting contacts.
constexpr double kFridgeLiftM = 0.001;

// cup.urdf.
constexpr double kCupRadius = 0.035;
constexpr double kCupHalfHeight = 0.045;
constexpr double kCupInnerRadius = 0.031;

// The expert: the TCP in the cup frame when holding the handle (between the fingers, just
// above the rim so the hand clears the cup), how far the cup pushes the tongue, and the
// cup's height in the recess (its bottom 2 cm above the drip tray).
const Vector3d p_CTcp(0.06, 0, 0.007);
constexpr double kPushDepthM = 0.012;
constexpr double kCupCentreZ_D = 0.095;
constexpr double kPrePushDistanceM = 0.15;
constexpr double kEaseOffM = 0.005;
constexpr double kPreGraspHeightM = 0.12;

// The check.
constexpr double kTonguePushedM = 0.005;
constexpr double kMaxCupTiltRad = 25.0 * M_PI / 180.0;
constexpr double kCupBelowOutletMinM = 0.035, kCupBelowOutletMaxM = 0.105;

// Spawn.
constexpr double kMaxFridgeYawOffsetRad = M_PI / 2;
constexpr double kMaxHandleAngleRad = 70.0 * M_PI / 180.0;
constexpr int kMaxSpawnTries = 400;
// Where the dispenser (the pushed cup's centre) may be, world x y.
const Vector2d kServiceMin(0.25, -0.38), kServiceMax(0.50, 0.38);
constexpr double kMinBaseInFrontM = 0.30;
// Where the cup may stand, in F: in front of the fridge, 0.3 to 0.4 m to either side of the
// dispenser (y -0.086), leaving room for a constraint object on the carry in between.
constexpr double kCupMinX_F = 0.36, kCupMaxX_F = 0.50;
constexpr double kCupRightMinY_F = 0.42, kCupRightMaxY_F = 0.55;
constexpr double kCupLeftMinY_F = -0.70, kCupLeftMaxY_F = -0.58;
// How far the arm's link axes keep from the cabinet (the links are ~0.06 m in radius).
constexpr double kArmClearanceM = 0.085;
constexpr double kMaxNullSpaceJumpRad = 0.3;
// The highest TCP a detour over a constraint object needs: the tallest (0.39 m) plus the
// expert's margins (scenes/expert_util.cc).
constexpr double kDetourHeightM = 0.50;
// Keep-free boxes (Approach): half-width around the hand's and the cup's path (the hand is
// 0.2 m across its fingers), and height above the TCP.
constexpr double kKeepFreeHalfWidthM = 0.09;
constexpr double kKeepFreeAboveM = 0.10;

Isometry3d YawPose(const Vector3d& p_W, double yaw) {
  Isometry3d X = Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = p_W;
  return X;
}

Vector3d Horizontal(const Vector3d& v) {
  Vector3d h(v.x(), v.y(), 0);
  return h.normalized();
}

// The cup's centre in D when it presses the tongue in by kPushDepthM.
Vector3d PushedCupCentre_D() {
  return Vector3d(kTongueRestFaceX_D - kPushDepthM + kCupRadius, 0, kCupCentreZ_D);
}

// Key TCP poses of the expert, from the dispenser frame and the cup's pose.
struct FridgePlan {
  Isometry3d X_WPreGrasp, X_WGrasp, X_WLift, X_WPrePush, X_WPush, X_WEaseOff;
};

FridgePlan MakePlan(const Isometry3d& X_WD, const Isometry3d& X_WC) {
  const Vector3d up = Vector3d::UnitZ();
  const Vector3d n_W = Horizontal(X_WD.linear().col(0));  // out of the recess
  const Vector3d h_W = Horizontal(X_WC.linear().col(0));  // along the handle
  const Vector3d c_W = X_WC.translation();
  // The TCP's offset from the cup's centre, world-aligned, for a handle along `handle_W`.
  const auto tcp_offset = [&](const Vector3d& handle_W) {
    return Vector3d(handle_W * p_CTcp.x() + up * p_CTcp.z());
  };
  // Rotation about the vertical that turns the handle from h_W to n_W.
  const double turn = std::atan2(h_W.cross(n_W).z(), h_W.dot(n_W));
  const Eigen::Matrix3d R_turn = Eigen::AngleAxisd(turn, up).toRotationMatrix();

  // Fingers across the handle's thickness. Of the two equivalent hand yaws take the one that
  // keeps joint 7 nearer mid-range: the ready pose's finger axis turned towards the target
  // gives the yaw with joint 7 at its ready value (pi/4); mid-range (0) is pi/4 further
  // counter-clockwise seen from above (joint 7 turns the hand about its own axis, which
  // points down).
  const Isometry3d X_WReady = ReadyTcpPoseInWorld();
  const Vector3d p_WBase = PandaBasePoseInWorld().translation();
  const auto wrist_offset = [&](const Vector3d& p_W, const Vector3d& fingers_W) {
    const double azimuth = std::atan2(p_W.y() - p_WBase.y(), p_W.x() - p_WBase.x());
    const Vector3d ready_W = Eigen::AngleAxisd(azimuth, up) * X_WReady.linear().col(1);
    const double yaw = std::atan2(ready_W.cross(fingers_W).z(), ready_W.dot(fingers_W));
    return std::abs(std::remainder(yaw - kPandaReadyPose[6], 2 * M_PI));
  };
  const Vector3d p_WGrasp = c_W + tcp_offset(h_W);
  const Vector3d c_WPush = X_WD * PushedCupCentre_D();
  const Vector3d p_WPush = c_WPush + tcp_offset(n_W);
  const Vector3d across = up.cross(h_W);
  double best_cost = 1e9;
  Vector3d fingers_grasp = across;
  for (const double sign : {1.0, -1.0}) {
    const Vector3d y_grasp = sign * across;
    const double cost =
        std::max(wrist_offset(p_WGrasp, y_grasp), wrist_offset(p_WPush, R_turn * y_grasp));
    if (cost < best_cost) {
      best_cost = cost;
      fingers_grasp = y_grasp;
    }
  }
  const Vector3d down = -up;
  FridgePlan plan;
  plan.X_WGrasp = TcpPose(p_WGrasp, down, fingers_grasp);
  plan.X_WPreGrasp = TcpPose(p_WGrasp + up * kPreGraspHeightM, down, fingers_grasp);
  plan.X_WLift = TcpPose(Vector3d(p_WGrasp.x(), p_WGrasp.y(), p_WPush.z()), down, fingers_grasp);
  const Vector3d fingers_push = R_turn * fingers_grasp;
  plan.X_WPush = TcpPose(p_WPush, down, fingers_push);
  plan.X_WPrePush = TcpPose(p_WPush + n_W * kPrePushDistanceM, down, fingers_push);
  plan.X_WEaseOff = TcpPose(p_WPush + n_W * kEaseOffM, down, fingers_push);
  return plan;
}

// The fridge's pose from its yaw and where its dispenser (the pushed cup's centre) should be.
Isometry3d FridgePoseForDispenser(double yaw, const Vector2d& p_WService_xy) {
  const Vector3d p_FService = p_FD + PushedCupCentre_D();
  Isometry3d X_WF = YawPose(Vector3d::Zero(), yaw);
  const Vector3d offset_W = X_WF.linear() * p_FService;
  X_WF.translation() = Vector3d(p_WService_xy.x() - offset_W.x(), p_WService_xy.y() - offset_W.y(),
                                kTableTopHeightM + kFridgeLiftM);
  return X_WF;
}

// Distance from p (world, horizontal) to the fridge's footprint rectangle.
double DistanceToFootprint(const Isometry3d& X_WF, const Vector3d& p_W) {
  const Vector3d p_F = X_WF.inverse() * p_W;
  const double dx = std::max({kFridgeBackX - p_F.x(), 0.0, p_F.x() - kFridgeFrontX});
  const double dy = std::max(std::abs(p_F.y()) - kFridgeHalfWidth, 0.0);
  return std::hypot(dx, dy);
}

// The table top is x [-0.6, 0.8], y [-0.6, 0.6] (scenes/panda_table/table.urdf, at x 0.1);
// the fridge may stand beyond the area where small objects are placed (TableArea()).
bool FootprintOnTable(const Isometry3d& X_WF, double margin) {
  for (const double x : {kFridgeBackX, kFridgeFrontX}) {
    for (const double y : {-kFridgeHalfWidth, kFridgeHalfWidth}) {
      const Vector3d p_W = X_WF * Vector3d(x, y, 0);
      if (p_W.x() < -0.6 + margin || p_W.x() > 0.8 - margin || std::abs(p_W.y()) > 0.6 - margin) {
        return false;
      }
    }
  }
  return true;
}

// True when the straight TCP segment a -> b stays `clearance` away from the fridge's box.
bool SegmentClearsFridge(const Isometry3d& X_WF, const Vector3d& a_W, const Vector3d& b_W,
                         double clearance) {
  const Isometry3d X_FW = X_WF.inverse();
  WorldBox box_F;  // in F, not the world: the slab test does not care
  box_F.min_W = Vector3d(kFridgeBackX, -kFridgeHalfWidth, 0) - Vector3d::Constant(clearance);
  box_F.max_W =
      Vector3d(kFridgeFrontX, kFridgeHalfWidth, kFridgeHeight) + Vector3d::Constant(clearance);
  return !box_F.IntersectsSegment(X_FW * a_W, X_FW * b_W);
}

// Distance from p_F to the fridge's cabinet box (handles, dispenser and tray excluded: the
// arm's links never come that close but the hand does at the push), in F.
double DistanceToCabinet(const Vector3d& p_F) {
  const Vector3d lo(kFridgeBackX, -kFridgeHalfWidth, 0);
  const Vector3d hi(kCabinetFrontX, kFridgeHalfWidth, kFridgeHeight);
  return (p_F - p_F.cwiseMax(lo).cwiseMin(hi)).norm();
}

// True when the arm can follow the plan's straight TCP lines from the ready pose with IK as
// the executor does (each keyframe solved with restarts from the previous one, the line in
// between tracked without), and its links stay clear of the cabinet all the way.
bool PlanFeasible(const PandaRobot& panda, const Isometry3d& X_WF, const FridgePlan& plan) {
  const SerialChain& arm = panda.arm();
  const RobotModel& model = panda.model();
  static const std::vector<std::string> kLinks = {"panda_link2", "panda_link3", "panda_link4",
                                                  "panda_link5", "panda_link6", "panda_link7",
                                                  "panda_hand"};
  std::vector<int> links;
  for (const std::string& name : kLinks) links.push_back(model.FindLink(name));
  const KinematicTree tree(model);
  const Isometry3d X_BaseWorld = PandaBasePoseInWorld().inverse();
  const Isometry3d X_FBase = X_WF.inverse() * PandaBasePoseInWorld();
  Eigen::VectorXd q_full = Eigen::VectorXd::Zero(model.num_positions());
  std::vector<Isometry3d> X_BaseLink;
  const auto clear = [&](const Eigen::VectorXd& q) {
    for (int i = 0; i < arm.num_joints(); ++i) q_full[arm.position_indices()[i]] = q[i];
    tree.CalcLinkPoses(q_full, &X_BaseLink);
    Vector3d previous = Vector3d::Zero();
    for (size_t i = 0; i < links.size(); ++i) {
      const Vector3d p_F = X_FBase * X_BaseLink[links[i]].translation();
      // Link origins and the middle of each link between them (the arm is ~0.06 m thick).
      if (DistanceToCabinet(p_F) < kArmClearanceM) return false;
      if (i > 0 && DistanceToCabinet(0.5 * (p_F + previous)) < kArmClearanceM) return false;
      previous = p_F;
    }
    return true;
  };
  Eigen::VectorXd q = PandaReadyPose();
  Isometry3d X_WFrom = ReadyTcpPoseInWorld();
  IkOptions tracking;
  tracking.max_restarts = 0;
  for (const Isometry3d* X_WTo :
       {&plan.X_WPreGrasp, &plan.X_WGrasp, &plan.X_WLift, &plan.X_WPrePush, &plan.X_WPush}) {
    const IkResult goal = arm.SolveIk(X_BaseWorld * *X_WTo, q);
    if (!goal.success) return false;
    const Eigen::Quaterniond r_from(X_WFrom.linear()), r_to(X_WTo->linear());
    constexpr int kSamples = 6;
    for (int s = 1; s <= kSamples; ++s) {
      const double t = static_cast<double>(s) / kSamples;
      Isometry3d X_WTcp = Isometry3d::Identity();
      X_WTcp.translation() =
          X_WFrom.translation() + t * (X_WTo->translation() - X_WFrom.translation());
      X_WTcp.linear() = r_from.slerp(t, r_to).toRotationMatrix();
      const IkResult ik = arm.SolveIk(X_BaseWorld * X_WTcp, q, tracking);
      q = ik.success ? ik.q : goal.q;
      if (!clear(q)) return false;
    }
    // The executor ends each line on the goal's own IK solution: where that differs from the
    // tracked one the arm swings in its null space on the spot (and can knock things over).
    if ((goal.q - q).cwiseAbs().maxCoeff() > kMaxNullSpaceJumpRad) return false;
    q = goal.q;
    X_WFrom = *X_WTo;
  }
  // A detour over a constraint object (challenging variant) comes down onto the cup and onto
  // the lane in front of the dispenser from up to kDetourHeightM above the table.
  for (const Isometry3d* X_WTcp : {&plan.X_WGrasp, &plan.X_WPrePush}) {
    Isometry3d X_WHigh = *X_WTcp;
    X_WHigh.translation().z() = kTableTopHeightM + kDetourHeightM;
    if (!arm.SolveIk(X_BaseWorld * X_WHigh, q).success) return false;
  }
  return true;
}

WorldBox BoxAround(const std::vector<Vector3d>& points_W, double horizontal_margin, double z_min,
                   double z_max) {
  WorldBox box;
  box.min_W = Vector3d(1e9, 1e9, z_min);
  box.max_W = Vector3d(-1e9, -1e9, z_max);
  for (const Vector3d& p : points_W) {
    box.min_W.head<2>() = box.min_W.head<2>().cwiseMin(p.head<2>());
    box.max_W.head<2>() = box.max_W.head<2>().cwiseMax(p.head<2>());
  }
  box.min_W.head<2>() -= Vector2d::Constant(horizontal_margin);
  box.max_W.head<2>() += Vector2d::Constant(horizontal_margin);
  return box;
}

std::string Cm(double metres) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.1f cm", metres * 100);
  return text;
}

class GetIceFromFridgeTask : public TaskSpec {
 public:
  std::string name() const override { return "get_ice_from_fridge"; }

  std::vector<std::string> language_goals() const override {
    return {"get ice from the fridge",
            "use the cup to get ice from the fridge",
            "pick up the cup and use it to get ice from the fridge",
            "pick up the cup and push it against the ice dispenser",
            "push the cup up against the tongue of the ice dispenser to get ice",
            "fill the cup with ice from the fridge's dispenser"};
  }

  void AddTaskObjects(Scene& scene, std::mt19937_64& rng, TaskEpisode* episode) const override {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
    const Vector3d p_WBase = PandaBasePoseInWorld().translation();
    const WorldBox table = TableArea();

    Isometry3d X_WF = Isometry3d::Identity(), X_WC = Isometry3d::Identity();
    bool found = false;
    for (int attempt = 0; attempt < kMaxSpawnTries && !found; ++attempt) {
      // Facing the robot (F's +x along world -x) give or take 90 deg.
      const double yaw = M_PI + uniform(-kMaxFridgeYawOffsetRad, kMaxFridgeYawOffsetRad);
      const Vector2d p_WService(uniform(kServiceMin.x(), kServiceMax.x()),
                                uniform(kServiceMin.y(), kServiceMax.y()));
      X_WF = FridgePoseForDispenser(yaw, p_WService);
      if (!FootprintOnTable(X_WF, 0.02)) continue;
      if (DistanceToFootprint(X_WF, p_WBase) < 0.28) continue;
      // The robot must stand well in front of the dispenser, else its forearm reaches round
      // the door when the fridge is turned sideways.
      const Vector3d n_W = X_WF.linear().col(0);
      if ((p_WBase.head<2>() - p_WService).dot(n_W.head<2>()) < kMinBaseInFrontM) continue;
      // The cup: in front of the fridge, beside the dispenser's lane, either side.
      const bool right = unit(rng) < 0.5;
      const Vector3d p_FCup(uniform(kCupMinX_F, kCupMaxX_F),
                            right ? uniform(kCupRightMinY_F, kCupRightMaxY_F)
                                  : uniform(kCupLeftMinY_F, kCupLeftMaxY_F),
                            kCupHalfHeight - kFridgeLiftM + 0.001);
      const Vector3d p_WCup = X_WF * p_FCup;
      const double handle_angle = uniform(-kMaxHandleAngleRad, kMaxHandleAngleRad);
      // The handle points away from the fridge (F's +x) give or take handle_angle.
      X_WC = YawPose(p_WCup, std::atan2(X_WF.linear()(1, 0), X_WF.linear()(0, 0)) + handle_angle);
      const double cup_margin = kCupRadius + 0.06;
      if (p_WCup.x() < table.min_W.x() + cup_margin || p_WCup.x() > table.max_W.x() - cup_margin ||
          p_WCup.y() < table.min_W.y() + cup_margin || p_WCup.y() > table.max_W.y() - cup_margin) {
        continue;
      }
      if ((p_WCup - p_WBase).head<2>().norm() < 0.32) continue;
      const Isometry3d X_WD = X_WF * Isometry3d(Eigen::Translation3d(p_FD));
      const FridgePlan plan = MakePlan(X_WD, X_WC);
      const Vector3d p_WStart = ReadyTcpPoseInWorld().translation();
      if (!SegmentClearsFridge(X_WF, p_WStart, plan.X_WPreGrasp.translation(), 0.08)) continue;
      if (!SegmentClearsFridge(X_WF, plan.X_WLift.translation(), plan.X_WPrePush.translation(),
                               0.04)) {
        continue;
      }
      if (!PlanFeasible(scene.panda(), X_WF, plan)) continue;
      found = true;
    }
    // Every seed tried so far finds a spawn within a few tries; failing here is a bug.
    GOS_CHECK(found);

    BodyOptions fridge_options;
    fridge_options.X_WorldRoot = X_WF;
    fridge_options.fixed_base = true;
    fridge_options.motors_enabled = false;  // passive joints: URDF friction acts as dry friction
    episode->task_body = scene.AddObject("fridge", kFridgeUrdf, "scene", fridge_options);
    for (const char* part : {"fridge/tongue", "fridge/dispenser", "fridge/nozzle"}) {
      scene.SetPartRole(part, "goal");
    }

    BodyOptions cup_options;
    cup_options.X_WorldRoot = X_WC;
    cup_options.fixed_base = false;
    const BodyId cup = scene.AddObject("cup", kCupUrdf, "goal", cup_options);
    episode->extra_task_bodies.push_back(cup);
    const RobotModel& cup_model = scene.world().body_model(cup);
    scene.panda().AddGraspable({cup, 0});
    scene.panda().AddGraspable({cup, cup_model.FindLink("handle")});
  }

  void OnSettled(const Scene& scene, TaskEpisode* episode) const override {
    episode->start_values.emplace_back(kTongueStart, TonguePosition(scene, *episode));
  }

  ApproachGeometry Approach(const Scene& scene, const TaskEpisode& episode) const override {
    const Isometry3d X_WC = scene.world().GetRootPose(Cup(episode));
    const Isometry3d X_WD = DispenserPose(scene, episode);
    const FridgePlan plan = MakePlan(X_WD, X_WC);
    // The straight path a constraint object blocks is the carry, from the lifted cup to in
    // front of the dispenser: the expert then lifts the cup over the object. (The path from
    // the ready pose down to the cup is short and steep: nothing fits under it.)
    ApproachGeometry approach;
    approach.start_W = plan.X_WLift.translation();
    approach.goal_W = plan.X_WPrePush.translation();
    // Both ends stay free: the cup and the hand coming down on its handle, and the lane in
    // front of the recess (the TCP and the cup's centre from the pre-push to the push).
    const double table_z = kTableTopHeightM;
    approach.keep_free.push_back(BoxAround({X_WC.translation(), plan.X_WGrasp.translation()},
                                           kKeepFreeHalfWidthM, table_z,
                                           plan.X_WPreGrasp.translation().z() + kKeepFreeAboveM));
    const Vector3d p_CupTcp_push = plan.X_WPush.translation() - (X_WD * PushedCupCentre_D());
    for (const Isometry3d* X_WTcp : {&plan.X_WPrePush, &plan.X_WPush}) {
      approach.keep_free.push_back(
          BoxAround({X_WTcp->translation(), X_WTcp->translation() - p_CupTcp_push},
                    kKeepFreeHalfWidthM, table_z, X_WTcp->translation().z() + kKeepFreeAboveM));
    }
    // The doors' swing is not kept free: they stay shut in this task, and a constraint
    // object in front of the fridge cannot stop the cup's way in (kept free above).
    return approach;
  }

  SuccessCheck Check(const Scene& scene, const TaskEpisode& episode) const override {
    const double pushed = TonguePosition(scene, episode) - episode.StartValue(kTongueStart);
    const Isometry3d X_WD = DispenserPose(scene, episode);
    const Isometry3d X_WC = scene.world().GetRootPose(Cup(episode));
    // The cup relative to the nozzle's outlet, in D.
    const Vector3d p_DCup = X_WD.inverse() * X_WC.translation();
    const Vector3d delta = p_DCup - p_DNozzleOutlet;
    const double tilt = std::acos(std::clamp(X_WC.linear()(2, 2), -1.0, 1.0));
    const bool under = delta.head<2>().norm() <= kCupInnerRadius &&
                       -delta.z() >= kCupBelowOutletMinM && -delta.z() <= kCupBelowOutletMaxM;
    const bool upright = tilt <= kMaxCupTiltRad;
    const bool tongue_ok = pushed >= kTonguePushedM;

    std::string cup_text;
    if (under && upright) {
      cup_text = "the cup is under the dispenser";
    } else if (under) {
      cup_text = "the cup is under the dispenser but tipped " +
                 std::to_string(static_cast<int>(std::lround(tilt * 180 / M_PI))) + " deg";
    } else {
      const Vector3d p_DTarget(p_DNozzleOutlet.x(), 0, kCupCentreZ_D);
      cup_text = "the cup is " + Cm((p_DCup - p_DTarget).norm()) + " from the dispenser";
    }
    SuccessCheck check;
    check.success = tongue_ok && under && upright;
    if (tongue_ok) {
      check.reason = "tongue pushed " + Cm(pushed) + (check.success ? " and " : " but ") + cup_text;
    } else {
      check.reason = "tongue not pushed (" + Cm(std::max(pushed, 0.0)) + ", needs " +
                     Cm(kTonguePushedM) + "); " + cup_text;
    }
    return check;
  }

  std::vector<KeyframeAction> PlanExpert(const Scene& scene, const TaskEpisode& episode,
                                         const std::vector<WorldBox>& obstacles) const override {
    const FridgePlan plan =
        MakePlan(DispenserPose(scene, episode), scene.world().GetRootPose(Cup(episode)));
    const auto action = MakeKeyframeAction;
    return {
        action(plan.X_WPreGrasp, true, false),
        action(plan.X_WGrasp, false, false),  // close on the handle
        action(plan.X_WLift, false, false),
        action(plan.X_WPrePush, false, false),  // turn the handle away from the fridge
        action(plan.X_WPush, false, true),      // the cup presses the tongue
        action(plan.X_WEaseOff, false, true),
    };
  }

  std::vector<std::string> GoalPartNames() const override {
    return {"cup/body", "cup/handle", "fridge/tongue", "fridge/dispenser", "fridge/nozzle"};
  }

 private:
  static BodyId Cup(const TaskEpisode& episode) {
    GOS_CHECK(!episode.extra_task_bodies.empty());
    return episode.extra_task_bodies.front();
  }

  static Isometry3d DispenserPose(const Scene& scene, const TaskEpisode& episode) {
    const PhysicsWorld& world = scene.world();
    const int link = world.body_model(episode.task_body).FindLink("dispenser");
    GOS_CHECK(link >= 0);
    return world.GetLinkPose(episode.task_body, link);
  }

  static double TonguePosition(const Scene& scene, const TaskEpisode& episode) {
    const PhysicsWorld& world = scene.world();
    const int index = world.body_model(episode.task_body).PositionIndex(kTongueJoint);
    GOS_CHECK(index >= 0);
    return world.GetJointPositions(episode.task_body)[index];
  }
};

}  // namespace

std::shared_ptr<const TaskSpec> MakeGetIceFromFridgeTask() {
  return std::make_shared<GetIceFromFridgeTask>();
}

}  // namespace gos
