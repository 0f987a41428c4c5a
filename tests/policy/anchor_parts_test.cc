#include "policy/anchor_parts.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "base/error.h"
#include "engine/render_model.h"
#include "policy/training.h"

namespace gos {
namespace {

Segment Part(const std::string& name, const Eigen::Vector3d& centroid_W) {
  Segment segment;
  segment.name = name;
  segment.centroid_W = centroid_W;
  return segment;
}

PolicyView View(const std::string& camera, std::vector<Segment> segments) {
  PolicyView view;
  view.camera.name = camera;
  view.segments = std::move(segments);
  return view;
}

// A camera above and in front of the table plane z = 0 (at -x, looking at the origin), and a
// flat part on that plane: the pixels whose ray meets the plane inside a rectangle of
// `length` x `width` m centred at `centre`, its length along (-sin yaw, cos yaw) (at yaw 0
// across the camera's view, as a handle facing it). Depth by ray-plane intersection, so the
// back-projected points lie on the rectangle.
PolicyView FlatPartView(const Eigen::Vector3d& centre, double yaw, double length, double width,
                        const Eigen::Vector3d& eye_W = {-0.8, 0.0, 0.9}) {
  constexpr int kSize = 192;  // the render resolution segments are found at
  PolicyView view;
  // Looking at the origin; up is world z, or world x for a camera straight above.
  const Eigen::Vector3d up =
      eye_W.head<2>().norm() < 1e-9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
  view.camera = MakeLookAtCamera("front", eye_W, {0, 0, 0}, up, 60, kSize, kSize);
  view.frame.width = view.frame.height = kSize;
  view.frame.depth_m.assign(kSize * kSize, 0.0f);
  Segment part;
  part.name = "grill/handle";
  part.mask.assign(kSize * kSize, 0);
  const Eigen::Vector3d eye = view.camera.X_WorldCamera.translation();
  const Eigen::Vector2d along(-std::sin(yaw), std::cos(yaw)), across(std::cos(yaw), std::sin(yaw));
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int count = 0;
  part.bbox_px = {kSize, kSize, 0, 0};
  for (int v = 0; v < kSize; ++v) {
    for (int u = 0; u < kSize; ++u) {
      const Eigen::Vector3d at_depth_1 = BackProjectPixel(view.camera, u + 0.5, v + 0.5, 1.0);
      const double depth = -eye.z() / (at_depth_1.z() - eye.z());
      if (!(depth > 0)) continue;
      const Eigen::Vector3d point = eye + depth * (at_depth_1 - eye);
      const Eigen::Vector2d local = (point - centre).head<2>();
      if (std::abs(local.dot(along)) > length / 2 || std::abs(local.dot(across)) > width / 2)
        continue;
      view.frame.depth_m[v * kSize + u] = static_cast<float>(depth);
      part.mask[v * kSize + u] = 1;
      part.bbox_px = {std::min(part.bbox_px[0], u), std::min(part.bbox_px[1], v),
                      std::max(part.bbox_px[2], u + 1), std::max(part.bbox_px[3], v + 1)};
      sum += point;
      ++count;
    }
  }
  part.area_px = count;
  part.centroid_W = sum / std::max(count, 1);
  view.segments = {part};
  return view;
}

TEST(AnchorPartsTest, LeaveOneOutIsTheMedianMissOfTheOthersMean) {
  // Offsets 0, 3, 6 mm along x: the others' means are 4.5, 3, 1.5 mm -> misses 4.5, 0, 4.5.
  const std::map<uint64_t, Eigen::Vector3d> offsets = {{1, Eigen::Vector3d(0, 0, 0)},
                                                       {2, Eigen::Vector3d(0.003, 0, 0)},
                                                       {3, Eigen::Vector3d(0.006, 0, 0)}};
  EXPECT_NEAR(LeaveOneOutMm(offsets), 4.5, 1e-9);
  EXPECT_TRUE(
      std::isnan(LeaveOneOutMm({{1, Eigen::Vector3d::Zero()}, {2, Eigen::Vector3d::Ones()}})));
}

// The part whose offset to the label is constant wins over one whose centroid is nearer but
// moves about it; a part seen in too few demonstrations is not a candidate.
TEST(AnchorPartsTest, ChooserPrefersAConstantOffsetOverTheNearestCentroid) {
  AnchorPartChooser chooser;
  const int kEpisodes = 10;
  for (int e = 0; e < kEpisodes; ++e) {
    const Eigen::Vector3d label_W(0.4 + 0.03 * e, -0.1 * (e % 3), 1.0);
    const double angle = 0.7 * e;
    std::vector<Segment> front = {
        Part("oven/door", label_W + 0.02 * Eigen::Vector3d(std::cos(angle), std::sin(angle), 0)),
        Part("oven/handle", label_W - Eigen::Vector3d(0.1, 0, 0.001 * (e % 2)))};
    if (e < 3) front.push_back(Part("cup/rare", label_W + Eigen::Vector3d(0.05, 0, 0)));
    // A second region of the handle, further on: only the first (largest) counts.
    front.push_back(Part("oven/handle", label_W + Eigen::Vector3d(0, 0.3 * e, 0)));
    chooser.Add("open_oven", static_cast<uint64_t>(e), 0, label_W,
                {View("front", front), View("wrist", {Part("oven/door", label_W)})},
                /*translation_views=*/1);
  }
  const std::vector<AnchorPartChooser::KeyframeReport> reports = chooser.Report();
  ASSERT_EQ(reports.size(), 1u);
  const AnchorPartChooser::KeyframeReport& report = reports[0];
  EXPECT_EQ(report.task, "open_oven");
  EXPECT_EQ(report.episodes, static_cast<size_t>(kEpisodes));
  EXPECT_NEAR(report.nearest_centroid_mm, 20, 1e-6);  // the door, 2 cm from every label
  ASSERT_EQ(report.ranked.size(), 2u);                // cup/rare (3 of 10) left out
  EXPECT_EQ(report.ranked[0].view, "front");
  EXPECT_EQ(report.ranked[0].part, "oven/handle");
  EXPECT_LT(report.ranked[0].leave_one_out_mm, 1.5);
  EXPECT_EQ(report.ranked[1].part, "oven/door");
  EXPECT_GT(report.ranked[1].leave_one_out_mm, 15);
  EXPECT_GT(report.constant_label_mm, 50);
  const AnchorPartTable table = chooser.Choose();
  EXPECT_EQ(table.PartOf("open_oven", 0), "oven/handle");
  // With a lower share the rare part (an exact offset in its 3 demonstrations) ranks first.
  EXPECT_EQ(chooser.Choose(/*min_share=*/0.2).PartOf("open_oven", 0), "cup/rare");
}

// With a view tolerance the label goes only to the views in which the part's offset is near
// constant: the front's handle sits at a fixed offset, the left one's jumps 10 cm from
// demonstration to demonstration (a yaw frame's sign flipping), the right one's misses a
// constant by 13 mm (kept by the 15 mm floor, dropped with a 5 mm one).
TEST(AnchorPartsTest, ViewToleranceKeepsOnlyTheViewsWithANearConstantOffset) {
  AnchorPartChooser chooser;
  for (int e = 0; e < 10; ++e) {
    const Eigen::Vector3d label_W(0.4 + 0.03 * e, -0.1 * (e % 3), 1.0);
    const Eigen::Vector3d jump(0.1 * (e % 2), 0, 0), wobble(0.024 * (e % 2), 0, 0);
    chooser.Add("close_grill", static_cast<uint64_t>(e), 0, label_W,
                {View("front", {Part("grill/handle", label_W - Eigen::Vector3d(0.1, 0, 0))}),
                 View("left", {Part("grill/handle", label_W - jump)}),
                 View("right", {Part("grill/handle", label_W - wobble)})},
                /*translation_views=*/3);
  }
  const AnchorPartTable all_views = chooser.Choose();
  EXPECT_EQ(all_views.PartOf("close_grill", 0), "grill/handle");
  EXPECT_TRUE(all_views.views.empty());
  EXPECT_TRUE(all_views.ViewsOf("close_grill", 0).empty());  // every view

  const AnchorPartTable table = chooser.Choose(0.8, kAnchorViewToleranceMm);
  EXPECT_EQ(table.PartOf("close_grill", 0), "grill/handle");
  EXPECT_EQ(table.ViewsOf("close_grill", 0), (std::vector<std::string>{"front", "right"}));
  EXPECT_EQ(table.ViewsJson(), R"({"close_grill":[["front","right"]]})");
  EXPECT_EQ(chooser.Choose(0.8, 5).ViewsOf("close_grill", 0), std::vector<std::string>{"front"});
  EXPECT_TRUE(table.ViewsOf("close_grill", 1).empty());
  EXPECT_TRUE(table.ViewsOf("open_oven", 0).empty());

  // The assignment then marks the part in the listed views only.
  PolicySample sample;
  sample.views = {View("front", {Part("grill/handle", Eigen::Vector3d::Ones())}),
                  View("left", {Part("grill/handle", Eigen::Vector3d::Ones())}),
                  View("right", {Part("grill/handle", Eigen::Vector3d::Ones())})};
  EXPECT_EQ(AnchorAssignment(sample, 3, 1, "grill/handle", table.ViewsOf("close_grill", 0)),
            (std::vector<float>{1, 0, 1}));
  EXPECT_EQ(AnchorAssignment(sample, 3, 1, "grill/handle"), (std::vector<float>{1, 1, 1}));

  // The training state carries the view lists; one without them reads as every view, and a
  // malformed list is refused.
  TrainerOptions options;
  options.anchor_parts = table;
  TrainerOptions read;
  ParseTrainingState(TrainingStateJson(options, {}), "x.ckpt", &read);
  EXPECT_EQ(read.anchor_parts.ViewsJson(), table.ViewsJson());
  options.anchor_parts = all_views;
  ParseTrainingState(TrainingStateJson(options, {}), "x.ckpt", &read);
  EXPECT_TRUE(read.anchor_parts.views.empty());
  EXPECT_THROW(ParseTrainingState(R"({"epoch":0,"step":0,"epochs":1,"batch_size":1,)"
                                  R"("learning_rate":1,"weight_decay":0,"warmup_steps":0,)"
                                  R"("final_lr_fraction":1,"gradient_clip_norm":1,"seed":0,)"
                                  R"("augment":true,"anchor_views":{"t":["front"]}})",
                                  "x.ckpt", &read),
               InputError);
}

TEST(AnchorPartsTest, TableLooksUpTaskAndKeyframe) {
  AnchorPartTable table;
  EXPECT_TRUE(table.empty());
  table.parts["close_grill"] = {"grill/body", "", "grill/handle"};
  EXPECT_FALSE(table.empty());
  EXPECT_EQ(table.PartOf("close_grill", 0), "grill/body");
  EXPECT_EQ(table.PartOf("close_grill", 1), "");
  EXPECT_EQ(table.PartOf("close_grill", 2), "grill/handle");
  EXPECT_EQ(table.PartOf("close_grill", 3), "");
  EXPECT_EQ(table.PartOf("close_grill", -1), "");
  EXPECT_EQ(table.PartOf("open_oven", 0), "");
  EXPECT_EQ(table.Json(), R"({"close_grill":["grill/body","","grill/handle"]})");

  // The training state carries it, and a checkpoint without it reads as "nearest" (empty).
  TrainerOptions options;
  options.anchor_parts = table;
  TrainerOptions read;
  ParseTrainingState(TrainingStateJson(options, {}), "x.ckpt", &read);
  EXPECT_EQ(read.anchor_parts.Json(), table.Json());
  TrainerOptions before;
  read.anchor_parts = table;
  ParseTrainingState(TrainingStateJson(before, {}), "x.ckpt", &read);
  EXPECT_TRUE(read.anchor_parts.empty());
  EXPECT_THROW(ParseTrainingState(R"({"epoch":0,"step":0,"epochs":1,"batch_size":1,)"
                                  R"("learning_rate":1,"weight_decay":0,"warmup_steps":0,)"
                                  R"("final_lr_fraction":1,"gradient_clip_norm":1,"seed":0,)"
                                  R"("augment":true,"anchor_parts":{"t":[1]}})",
                                  "x.ckpt", &read),
               InputError);
}

// One slot per translation view: the part's first (largest) region with a centroid, among the
// slots the network reads; the other views and segments get 0.
TEST(AnchorPartsTest, AssignmentMarksThePartsLargestRegionPerTranslationView) {
  const Eigen::Vector3d nan = Eigen::Vector3d::Constant(std::nan(""));
  PolicySample sample;
  sample.views = {
      View("front",
           {Part("wall", Eigen::Vector3d::Zero()), Part("grill/handle", Eigen::Vector3d::Ones()),
            Part("grill/handle", Eigen::Vector3d::Ones())}),
      View("left", {Part("grill/handle", nan), Part("grill/handle", Eigen::Vector3d::Ones())}),
      View("right",
           {Part("a", Eigen::Vector3d::Zero()), Part("b", Eigen::Vector3d::Zero()),
            Part("c", Eigen::Vector3d::Zero()), Part("grill/handle", Eigen::Vector3d::Ones())}),
      View("wrist", {Part("grill/handle", Eigen::Vector3d::Ones())})};
  const int kSlots = 3;
  const std::vector<float> weights = AnchorAssignment(sample, 3, kSlots, "grill/handle");
  const std::vector<float> expected = {0, 1, 0, /*left*/ 0, 1, 0, /*right: 4th slot unread*/ 0,
                                       0, 0};
  EXPECT_EQ(weights, expected);
  EXPECT_EQ(AnchorAssignment(sample, 3, kSlots, ""), std::vector<float>(9, 0.0f));
  EXPECT_EQ(AnchorAssignment(sample, 3, kSlots, "cup/handle"), std::vector<float>(9, 0.0f));
}

// The yaw frame's first axis lies along a bar's length, its second points away from the
// reference point beyond the table, the third up, whichever camera sees the bar (the one
// behind the robot or one straight above, whose own "away" would not tell the sign); a square,
// a bar seen without depth, or one pointing at the reference give no frame.
TEST(AnchorPartsTest, SegmentYawFrameFollowsABarsLength) {
  const Eigen::Vector3d centre(0.05, 0.02, 0);
  for (const double yaw : {0.0, 0.4, 1.2, -0.9, 2.0}) {
    SCOPED_TRACE(yaw);
    const PolicyView view = FlatPartView(centre, yaw, 0.30, 0.04);
    const PolicyView above = FlatPartView(centre, yaw, 0.30, 0.04, {0.0, 0.0, 1.2});
    ASSERT_GT(view.segments[0].area_px, 50);
    ASSERT_GT(above.segments[0].area_px, 50);
    const std::optional<Eigen::Matrix3d> frame = SegmentYawFrame(view, view.segments[0]);
    const std::optional<Eigen::Matrix3d> frame_above = SegmentYawFrame(above, above.segments[0]);
    ASSERT_TRUE(frame.has_value());
    ASSERT_TRUE(frame_above.has_value());
    EXPECT_GT(std::abs(frame->col(0).dot(Eigen::Vector3d(-std::sin(yaw), std::cos(yaw), 0))),
              0.995);
    EXPECT_GT(frame->col(0).dot(frame_above->col(0)), 0.99);  // the same sign from both views
    const Eigen::Vector3d away = view.segments[0].centroid_W - kYawFrameReference_W;
    EXPECT_GT(frame->col(1).dot(away), 0);
    EXPECT_TRUE(frame->col(2).isApprox(Eigen::Vector3d::UnitZ()));
    EXPECT_NEAR(frame->determinant(), 1.0, 1e-9);
  }
  const PolicyView square = FlatPartView(centre, 0.3, 0.1, 0.1);
  EXPECT_FALSE(SegmentYawFrame(square, square.segments[0]).has_value());
  PolicyView no_depth = FlatPartView(centre, 0.3, 0.3, 0.04);
  no_depth.frame.depth_m.assign(no_depth.frame.depth_m.size(), 0.0f);
  EXPECT_FALSE(SegmentYawFrame(no_depth, no_depth.segments[0]).has_value());
  // Along x through y = 0: the bar points at the reference, n is perpendicular to it.
  const PolicyView pointing = FlatPartView({0.05, 0.0, 0}, std::numbers::pi / 2, 0.30, 0.04);
  EXPECT_FALSE(SegmentYawFrame(pointing, pointing.segments[0]).has_value());
  // Signed by the camera instead: n points away from the view's camera, whichever it is, so
  // the camera above and the one behind may disagree.
  for (const Eigen::Vector3d& eye :
       {Eigen::Vector3d(-0.8, 0.0, 0.9), Eigen::Vector3d(0.2, 0.1, 1.2),
        Eigen::Vector3d(-0.2, -0.1, 1.2)}) {
    const PolicyView view = FlatPartView(centre, 0.2, 0.30, 0.04, eye);
    const std::optional<Eigen::Matrix3d> frame =
        SegmentYawFrame(view, view.segments[0], AnchorOffsetFrame::kYawCameraSign);
    ASSERT_TRUE(frame.has_value());
    EXPECT_GT(frame->col(1).dot(view.segments[0].centroid_W - eye), 0);
  }
}

// A label 10 cm in front of a bar that is yawed from demonstration to demonstration (a grill's
// pre-grasp): in the world the offset turns with the bar, in the bar's yaw frame it is constant.
TEST(AnchorPartsTest, YawFrameMakesATurningOffsetConstant) {
  AnchorPartChooser world, yaw_frame(AnchorOffsetFrame::kYawFixedSign);
  for (int e = 0; e < 8; ++e) {
    const double yaw = -1.0 + 0.25 * e;
    const Eigen::Vector3d centre(0.05 * (e % 3), 0.03 * (e % 2), 0);
    const std::vector<PolicyView> views = {FlatPartView(centre, yaw, 0.30, 0.04)};
    // In front of the bar, on the side away from the reference (n), and 5 cm up.
    const Eigen::Vector3d in_front(-std::cos(yaw), -std::sin(yaw), 0);
    const Eigen::Vector3d label =
        views[0].segments[0].centroid_W + 0.10 * in_front + Eigen::Vector3d(0, 0, 0.05);
    world.Add("close_grill", static_cast<uint64_t>(e), 0, label, views, 1);
    yaw_frame.Add("close_grill", static_cast<uint64_t>(e), 0, label, views, 1);
  }
  const std::vector<AnchorPartChooser::KeyframeReport> in_world = world.Report();
  const std::vector<AnchorPartChooser::KeyframeReport> in_yaw = yaw_frame.Report();
  ASSERT_EQ(in_world.size(), 1u);
  ASSERT_EQ(in_yaw.size(), 1u);
  ASSERT_EQ(in_world[0].ranked.size(), 1u);
  ASSERT_EQ(in_yaw[0].ranked.size(), 1u);
  EXPECT_GT(in_world[0].ranked[0].leave_one_out_mm, 30);
  EXPECT_LT(in_yaw[0].ranked[0].leave_one_out_mm, 2);
}

}  // namespace
}  // namespace gos
