// The studio's counterfactuals (`gos studio --trace T --checkpoint C`, issue 14 item 4): the
// selected step's forward pass re-run from the trace with one segment dropped, or a pruned one
// forced back in (policy/influence.h does the passes), so that a click shows how the target and
// the heatmap move. The network is a function (InferSample), so the studio's tests can give a
// network of known behaviour; the CLI gives the checkpoint's.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "policy/influence.h"
#include "policy/trace.h"

namespace gos {

// What was asked: the segment `segment` (an index into the view's segments) of view `view` of
// the trace's step at index `step`.
struct StudioCounterfactualRequest {
  Counterfactual kind = Counterfactual::kDrop;
  int step = 0;
  int view = 0;
  int segment = 0;
  bool operator==(const StudioCounterfactualRequest&) const = default;
};

struct StudioCounterfactualResult {
  StudioCounterfactualRequest request;
  std::string segment_label;  // "oven/handle (segment 3)"
  std::string error;          // the pass could not run (e.g. the trace has no inputs for it)
  OutputChange change;        // against the pass with every segment
  Eigen::Vector3d base_target_W = Eigen::Vector3d::Zero();  // the re-run pass with every segment
  Eigen::Vector3d target_W = Eigen::Vector3d::Zero();       // the counterfactual pass, world, m
  bool gripper_open = true;                                 // the counterfactual pass's
  // The counterfactual pass's heatmap of the request's view, [heatmap_size^2] summing to 1;
  // empty for a view without one (the wrist).
  int heatmap_size = 0;
  std::vector<float> heatmap;
};

// "drop oven/handle (segment 3): target moves 84 mm, heatmap change 0.41" (or the error).
std::string DescribeCounterfactual(const StudioCounterfactualResult& result);

class StudioCounterfactuals {
 public:
  // `trace` and its `inputs` (each step's cameras and proprio: gos record's inputs.json).
  StudioCounterfactuals(InferSample infer, std::shared_ptr<const EpisodeTrace> trace,
                        EpisodeInputs inputs);

  // The trace the inputs belong to (another trace loaded in the studio has no counterfactuals).
  const EpisodeTrace* trace() const { return trace_.get(); }

  // Runs the request on the trace (the pass with every segment is run once per step and
  // kept). Never throws for a request the trace cannot serve: the result's error says why.
  StudioCounterfactualResult Run(const StudioCounterfactualRequest& request) const;

 private:
  InferSample infer_;
  std::shared_ptr<const EpisodeTrace> trace_;
  EpisodeInputs inputs_;
  mutable std::map<int, PolicySampleOutput> base_outputs_;  // step index -> output
};

}  // namespace gos
