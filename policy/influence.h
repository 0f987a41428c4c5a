// Counterfactual influence of segments (`gos influence`): which segments a policy needed. A
// traced step's forward pass is re-run from the trace (its images and label maps) and the
// step's inputs file (each view's camera and the proprio, which a trace does not hold; `gos
// record` writes them as DIR/inputs.json beside DIR/trace.json) -- the input of the step,
// rebuilt by SampleFromTraceStep -- with one segment removed,
// and the change of the 3D target and of the heatmaps is that segment's influence. A segment
// the network pruned that moves the target a lot when removed is one the pruning should have
// kept (ListInfluentialPruned).
//
// The network is passed as a function (InferSample), so that the bookkeeping is testable with
// a network of known behaviour; RunPolicyOnSample is the real one.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "policy/network.h"
#include "policy/trace.h"

namespace gos {

// The camera that took a view (engine/render_model.h Camera): pinhole intrinsics in pixels of
// the view's image and its pose, OpenCV axes (x right, y down, z forward).
struct InputCamera {
  std::string name;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  Eigen::Matrix4d X_WorldCamera = Eigen::Matrix4d::Identity();  // world_from_camera
  bool operator==(const InputCamera&) const = default;
};

// What a traced step's forward pass read beyond the trace: per view (the trace's order) its
// camera, and the proprio (7 arm joints, rad, then 2 finger positions, m).
struct StepInput {
  int step = 0;  // the trace's step number
  std::vector<InputCamera> cameras;
  std::vector<double> proprio;
  bool fine_pass = false;  // PolicySample::fine_pass: the views are a second pass's windows
  bool operator==(const StepInput&) const = default;
};

// DIR/inputs.json: {"format": "gos-inputs-1", "steps": [{"step", "proprio", "cameras": [{"name",
// "fx", "fy", "cx", "cy", "world_from_camera": 16 numbers row-major}], "fine_pass": true only
// for a two-pass policy's step (absent: false)}]}. Parse throws
// InputError("<source_name>: ..."); the file is written atomically.
struct EpisodeInputs {
  std::vector<StepInput> steps;
};
StepInput StepInputOfSample(const PolicySample& sample, int step);
std::string EpisodeInputsJson(const EpisodeInputs& inputs);
EpisodeInputs ParseEpisodeInputsJson(const std::string& text, const std::string& source_name);
EpisodeInputs ReadEpisodeInputs(const std::filesystem::path& path);
void WriteEpisodeInputs(const std::filesystem::path& path, const EpisodeInputs& inputs);

// The step's forward-pass input rebuilt from its trace and its input: per view the camera, the
// RGB and depth images (PNG, depth in mm), the segments (the trace's, in order, masks from the
// label map, names and boxes as traced); the proprio; the language goal. Throws
// InputError("trace step N: ...") when something needed is missing (images or labels: only
// `gos record` traces hold them all; a camera per view).
PolicySample SampleFromTraceStep(const Trace& step, const StepInput& input);

// One forward pass of one sample.
using InferSample = std::function<PolicySampleOutput(const PolicySample&)>;
// policy.Infer({sample}).samples[0].
InferSample RunPolicyOnSample(const Policy& policy);

struct SegmentInfluence {
  std::string camera;
  int segment = 0;  // index into the view's segments
  std::string name;
  int area_px = 0;
  int pruned_in_block = 0;     // the traced pass pruned it in this block (1-based); 0: kept
  double target_shift_mm = 0;  // |target without it - target with all|
  double heatmap_change = 0;   // mean over the translation views of half the L1 distance
                               // between the heatmaps (0: the same, 1: disjoint)
  bool gripper_changed = false;
  // Pruned segments only: the pass re-run with the segment forced through every prune
  // (PolicyView::forced_kept_segment_ids), compared in the same way.
  bool kept_computed = false;
  double kept_target_shift_mm = 0;
  double kept_heatmap_change = 0;
  bool kept_gripper_changed = false;
};

// The larger of a segment's two target shifts (removed; forced back in, when computed), mm.
double LargestTargetShiftMm(const SegmentInfluence& segment);

// One counterfactual pass: the segment removed, or forced through every prune block.
enum class Counterfactual { kDrop, kKeep };
const char* CounterfactualName(Counterfactual kind);  // "drop", "keep"

// `full` with view `view`'s segment `segment` (an index into its segments) removed or forced
// kept. Throws InputError for an index out of range.
PolicySample CounterfactualSample(const PolicySample& full, int view, int segment,
                                  Counterfactual kind);

// How far a counterfactual pass's output moved from the pass with every segment.
struct OutputChange {
  double target_shift_mm = 0;  // |target - base target|
  double heatmap_change = 0;   // mean over the translation views of half the L1 distance
  bool gripper_changed = false;
};
OutputChange CompareOutputs(const PolicySampleOutput& base, const PolicySampleOutput& changed);

struct StepInfluence {
  int step = 0;                            // the trace's step number
  std::vector<SegmentInfluence> segments;  // every segment of every view, view by view
};

struct InfluenceReport {
  std::string trace;  // the trace file it was computed from
  std::vector<StepInfluence> steps;
};

// Per segment of `step`: the pass re-run without it, compared with the pass with every
// segment (run here too, so that both come from the same rebuilt input); for the segments the
// traced pass pruned, also the pass with the segment forced back in.
StepInfluence ComputeStepInfluence(const Trace& step, const StepInput& input,
                                   const InferSample& infer);

// Pruned segments (pruned_in_block > 0) whose removal, or whose forced keeping, moved the
// target at least `min_shift_mm`, largest shift (LargestTargetShiftMm) first.
std::vector<SegmentInfluence> ListInfluentialPruned(const StepInfluence& step,
                                                    double min_shift_mm = 20);

// {"format": "gos-influence-2", "trace": ..., "steps": [{"step", "segments": [{"camera",
// "segment", "name", "area_px", "pruned_in_block", "target_shift_mm", "heatmap_change",
// "gripper_changed", "kept": null or {"target_shift_mm", "heatmap_change",
// "gripper_changed"}}]}]}. Parse also reads gos-influence-1 (no "kept") and throws
// InputError("<source_name>: ...").
std::string InfluenceReportJson(const InfluenceReport& report);
InfluenceReport ParseInfluenceReportJson(const std::string& text, const std::string& source_name);
// The file: read (InputError naming it) and written atomically.
InfluenceReport ReadInfluenceReport(const std::filesystem::path& path);
void WriteInfluenceReport(const std::filesystem::path& path, const InfluenceReport& report);

}  // namespace gos
