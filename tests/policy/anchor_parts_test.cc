#include "policy/anchor_parts.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "base/error.h"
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

}  // namespace
}  // namespace gos
