// `gos diagnose`: closed-loop episodes with the scripted expert's reference at every step
// (scenes/expert_reference.h), so that a failing policy shows where and why it fails.
//
//   1. Per step (policy/evaluation.h StepDiagnosis): the reference next to the prediction,
//      translation and rotation errors, gripper and collision agreement, what the executor did,
//      and whether the policy is stuck.
//   2. Per episode: the first failing step and the cause of failure (FailureCause).
//   3. diagnosis.json (DiagnosisJson) and a self-contained report.html (DiagnosisReportHtml):
//      per task the success, the error per step of every episode (an SVG plot), the first
//      failing steps and a breakdown of the causes.
// Shards (--shard I/N) each write their own file and resume per episode; the report is made
// from all shards once they are complete.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "policy/evaluation.h"

namespace gos {

inline constexpr const char* kDiagnosisFormat = "gos-diagnosis-1";

// A step "fails" when its target is more than this far from the reference, its rotation more
// than kFailingRotationRad off, its gripper disagrees, or the executor did not reach it.
// Both are the reference's tolerance (kPolicyStepTolerance).
inline constexpr double kFailingTranslationM = kPolicyStepTolerance.position_m;
inline constexpr double kFailingRotationRad = kPolicyStepTolerance.rotation_rad;  // 20 deg

// An anchor-head policy's step: the segment its target's mixture mode came from (the trace's
// TraceAnchor in short) and whether the gate gave the action the heatmaps' target instead.
struct DiagnosedAnchor {
  std::string camera;
  std::string segment;  // Segment::name, or "segment N" when it has none
  double probability = 0;
  bool gated = false;
  bool operator==(const DiagnosedAnchor&) const = default;
};

struct DiagnosedStep {
  int step = 0;
  KeyframeAction proposed;
  StepDiagnosis diagnosis;
  std::string check_reason;               // the task's check after the step
  std::optional<DiagnosedAnchor> anchor;  // anchor-head policies only
  bool operator==(const DiagnosedStep& other) const;
};

// The anchor record of a policy's step (nullopt without an anchor head or without a mode).
std::optional<DiagnosedAnchor> AnchorOfStep(const ProposedAction& proposed);

struct DiagnosedEpisode {
  EvalEpisodeResult result;
  std::vector<DiagnosedStep> steps;
  int first_failing_step = -1;  // -1: none failed (a success, or a run with no reference)
  // "success", "unreachable", "knocked", "non-finite", "stuck", "gripper", "far target"
  // (> 5 cm), "imprecise target" (3-5 cm), "rotation", "step limit" (none of these, no
  // success within max_steps).
  std::string cause;
};

// Fills first_failing_step and cause from the steps and the result.
void ClassifyFailure(DiagnosedEpisode* episode);

struct DiagnosisResults {
  std::string model;       // the variant or "expert"
  std::string checkpoint;  // as given; empty for the expert
  std::string shard = "0/1";
  int max_steps = 25;
  int camera_size_px = 96;
  std::vector<DiagnosedEpisode> episodes;  // sorted like eval results (SortEpisodes)
};

// {"format", "model", "checkpoint", "shard", "max_steps", "camera_size_px",
//  "episodes": [{"task", "variant", "seed", "success", "reason", "steps", "first_failing_step",
//                "cause", "trace": [{"step", "proposed": A, "reference": A | null,
//                "reference_phase", "translation_error_mm", "rotation_error_deg",
//                "gripper_agrees", "collision_agrees", "executor", "executor_error_mm",
//                "stuck", "check"}]}],
//  "summary": {"tasks": {task: {"episodes", "successes", "success_rate",
//              "median_step0_translation_error_mm", "causes": {cause: n}}}}}
// with A = {"target": [x, y, z], "quaternion_xyzw": [...], "gripper_open", "ignore_collisions"}.
std::string DiagnosisJson(const DiagnosisResults& results);
// Reads what DiagnosisJson wrote (the summary is recomputed, not read). Throws
// InputError("<source_name>: <problem>").
DiagnosisResults ParseDiagnosisJson(const std::string& text, const std::string& source_name);

// The shards of one run joined: same model, checkpoint, max_steps and camera size, each
// episode once. Throws InputError naming the shard files otherwise.
DiagnosisResults MergeDiagnosis(const std::vector<DiagnosisResults>& parts,
                                const std::vector<std::string>& names);

// The report: one self-contained HTML page (inline CSS and SVG, no script needed), text
// escaped.
std::string DiagnosisReportHtml(const DiagnosisResults& results);

struct DiagnoseRunOptions {
  std::filesystem::path out_dir;  // shard files, diagnosis.json, report.html
  std::string model, checkpoint;
  Shard shard;
  EvalOptions eval;  // reference is switched on
  // Called after each episode with (done, total, episode) for progress lines.
  std::function<void(int, int, const DiagnosedEpisode&)> on_episode;
};

// Runs (or resumes) this shard's episodes from `plan`, rewriting the shard's file
// (out_dir/shard_I_of_N.json) atomically after every episode; when every shard's file is
// complete, writes diagnosis.json and report.html. Returns the merged results when it wrote
// them, else this shard's.
DiagnosisResults RunDiagnosis(const std::vector<EvalEpisodeSpec>& plan, ActionSource& source,
                              const DiagnoseRunOptions& options, bool* wrote_report);

}  // namespace gos
