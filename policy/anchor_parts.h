// Which segment the anchor head's training assigns a label to (ModelConfig::anchor_head;
// issue 12), torch-free.
//
// Why: the first rule, "softly the segments whose centroids are nearest the label"
// (kAnchorAssignM), asks the head to learn offsets that vary from demonstration to
// demonstration. tools/anchor_oracle measured, over 30 demonstrations per task, how far a
// constant offset from one part's centroid misses each keyframe (leave-one-out): the grasps are
// 3-8 mm from a constant offset off the right part (close_grill's grill/handle 6.5 mm, the
// fridge's cup/handle 2.8 mm, turn_oven_on's knob 3.0 mm), while the nearest centroid is often
// another part 10 cm away (the fridge's first keyframe: 107 mm, median). So the assignment
// goes to the part whose offset is the most constant for that task's keyframe k, chosen from
// the training data itself (AnchorPartChooser): the label of a sample paired with keyframe k
// is assigned, uniformly, to that part's largest region in each translation view. Part names
// are training-time knowledge only (like the labels); the network never reads them.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "policy/network.h"
#include "policy/training_data.h"

namespace gos {

// task -> the anchoring part name of keyframe k (index k); "" where none was chosen.
struct AnchorPartTable {
  std::map<std::string, std::vector<std::string>> parts;
  // task -> keyframe k -> the translation views (camera names) in which the part's segment takes
  // the label (AnchorPartChooser::Choose with a view tolerance). No entry, or an empty list:
  // every translation view (the rule before 2026-12-23).
  std::map<std::string, std::vector<std::vector<std::string>>> views;

  bool empty() const { return parts.empty(); }
  // "" when the task or keyframe (negative: after the last) has no entry.
  std::string PartOf(const std::string& task, int keyframe) const;
  // Empty (every view) when the task or keyframe has no entry.
  std::vector<std::string> ViewsOf(const std::string& task, int keyframe) const;
  // {"task": ["part of keyframe 0", ...], ...}
  std::string Json() const;
  // {"task": [["view", ...] of keyframe 0, ...], ...}; "{}" without view lists.
  std::string ViewsJson() const;
};

// Choose's view rule (`view_tolerance_mm` > 0): a view of the chosen part takes the label when
// its constant offset misses by at most max(view_tolerance_mm, kAnchorViewRatio x the best
// view's). Why: tools/anchor_oracle found the part's offset constant in one view and 80-300 mm
// from constant in the others for most keyframes (close_grill's pre-grasp: overhead
// grill/handle 2.8 mm, the four side views 86-94 mm; the yaw frame's sign and the part's
// visible extent differ per view), so labelling every view asked the head for offsets it
// cannot learn, and the closed loop's mode came from those views (gos diagnose: close_grill's
// step 0 anchored on a side view's handle, 67-120 mm off).
inline constexpr double kAnchorViewToleranceMm = 15;
inline constexpr double kAnchorViewRatio = 1.5;

// Median over the seeds of |offset_s - mean of the other seeds' offsets|, mm; NaN below 3
// seeds. The error of predicting each demonstration's offset by a constant learnt from the rest.
double LeaveOneOutMm(const std::map<uint64_t, Eigen::Vector3d>& offset_by_seed);

// The frame an offset label - centroid is expressed in (the values are
// ModelConfig::anchor_frame's). kWorld: the world's axes. The yaw frames: the segment's own
// horizontal frame (SegmentYawFrame), in which an offset that turns with a yawed object (a
// grill's pre-grasp 10 cm in front of its handle, the grill yawed +-90 deg) is constant:
// tools/anchor_oracle measured close_grill's first keyframe 3-6 mm off grill/handle there
// against 31 mm off the best part in world axes. They differ in how the axis's sign is told:
// kYawCameraSign from the view's camera (n points away from it), kYawFixedSign from a fixed
// point beyond the table (the same frame in every view; runs/gos_small_anchor_yaw_v1 compares
// the two).
enum class AnchorOffsetFrame { kWorld = 0, kYawCameraSign = 1, kYawFixedSign = 2 };

// Where kYawFixedSign's second axis points away from: beyond the table, opposite the robot
// (world, m; the robot's base is at the origin facing +x, the objects between the two), so a
// handle facing the robot and one turned +-90 deg both get n pointing out of their object.
inline const Eigen::Vector3d kYawFrameReference_W{1.5, 0.0, 0.0};
// kYawFixedSign: |n . horizontal direction from the reference| below this: no frame.
inline constexpr double kYawFrameMinSide = 0.05;

// A segment's horizontal frame, columns (u, n, z) in world: u the principal axis of the
// horizontal spread of its back-projected pixels (those of its box with depth), z world up,
// n = z x u; u's sign is chosen so that n points (horizontally) away from the view's camera
// (kYawCameraSign) or from kYawFrameReference_W (kYawFixedSign, so every view of a part gives
// it the same frame). nullopt when fewer than 3 pixels have depth, the spread is too round for
// an axis (second eigenvalue above `max_round` times the first), or, with kYawFixedSign, n is
// within kYawFrameMinSide of perpendicular to the reference's direction. `sign` kWorld is
// refused (InternalError).
std::optional<Eigen::Matrix3d> SegmentYawFrame(
    const PolicyView& view, const Segment& segment,
    AnchorOffsetFrame sign = AnchorOffsetFrame::kYawFixedSign, double max_round = 0.8);

// Collects label - centroid offsets of on-path samples and picks each keyframe's part.
class AnchorPartChooser {
 public:
  explicit AnchorPartChooser(AnchorOffsetFrame frame = AnchorOffsetFrame::kWorld) : frame_(frame) {}

  // One sample paired with `keyframe` of a task's episode (`episode`: any id unique within the
  // task): its label and the segments of its first `translation_views` views (each part's
  // largest region, the first in rank order), each offset in the chooser's frame (a segment
  // with no yaw frame is skipped under the yaw frames).
  void Add(const std::string& task, uint64_t episode, int keyframe, const Eigen::Vector3d& label_W,
           const std::vector<PolicyView>& views, int translation_views);

  struct Candidate {
    std::string view, part;
    double leave_one_out_mm = 0;
    size_t episodes = 0;  // demonstrations in which the view shows the part
  };
  struct KeyframeReport {
    std::string task;
    int keyframe = 0;
    size_t episodes = 0;
    double constant_label_mm = 0;    // the label's own LeaveOneOutMm (the objects ignored)
    double nearest_centroid_mm = 0;  // median distance of the nearest centroid to the label
    std::vector<Candidate> ranked;   // best first; only (view, part) seen in >= min_share
  };
  // Per (task, keyframe) in order; candidates seen in fewer than min_share of the keyframe's
  // demonstrations are left out (a part that is usually hidden is not a reliable anchor).
  std::vector<KeyframeReport> Report(double min_share = 0.8) const;
  // Each keyframe's best candidate's part ("" when none qualifies). With view_tolerance_mm > 0
  // also the views that take its label (kAnchorViewToleranceMm's rule; the best view always).
  AnchorPartTable Choose(double min_share = 0.8, double view_tolerance_mm = 0) const;

 private:
  struct Keyframe {
    std::map<uint64_t, Eigen::Vector3d> labels;    // episode -> label
    std::vector<double> nearest_mm;                // per sample
    std::map<std::pair<std::string, std::string>,  // (view, part) ->
             std::map<uint64_t, Eigen::Vector3d>>
        offsets;  //   episode -> offset
  };
  AnchorOffsetFrame frame_;
  std::map<std::pair<std::string, int>, Keyframe> keyframes_;  // (task, keyframe)
};

// The table from a training set (offsets in `frame`): the on-path samples (not labelled, paired
// with a keyframe) of the first `episodes_per_task` episodes of each task (the set's order), loaded
// through set->Get (so they are cached for training). Samples that fail to load are skipped (they
// are in set->errors()).
AnchorPartTable ChooseAnchorParts(TrainingSet* set, int translation_views,
                                  AnchorOffsetFrame frame = AnchorOffsetFrame::kWorld,
                                  int episodes_per_task = 30, double min_share = 0.8,
                                  double view_tolerance_mm = 0);

// The assignment weights of one sample, [translation_views * max_segments] (the anchor head's
// slot order: view-major, segment s of view v at v * max_segments + s): 1 for the largest
// region named `part` in each translation view (among its first max_segments segments, with a
// centroid), 0 elsewhere; with `views` non-empty only in the views whose camera is named there.
// All zero when `part` is "" or not seen.
std::vector<float> AnchorAssignment(const PolicySample& input, int translation_views,
                                    int max_segments, const std::string& part,
                                    const std::vector<std::string>& views = {});

}  // namespace gos
