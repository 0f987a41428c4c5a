#include "studio/counterfactual.h"

#include <cstdio>
#include <utility>

#include "base/error.h"

namespace gos {

std::string DescribeCounterfactual(const StudioCounterfactualResult& result) {
  const std::string what =
      std::string(CounterfactualName(result.request.kind)) + " " + result.segment_label;
  if (!result.error.empty()) return what + ": " + result.error;
  char text[160];
  std::snprintf(text, sizeof(text), ": target moves %.0f mm, heatmap change %.2f%s",
                result.change.target_shift_mm, result.change.heatmap_change,
                result.change.gripper_changed ? ", the gripper flips" : "");
  return what + text;
}

StudioCounterfactuals::StudioCounterfactuals(InferSample infer,
                                             std::shared_ptr<const EpisodeTrace> trace,
                                             EpisodeInputs inputs)
    : infer_(std::move(infer)), trace_(std::move(trace)), inputs_(std::move(inputs)) {
  GOS_CHECK(trace_ != nullptr);
}

StudioCounterfactualResult StudioCounterfactuals::Run(
    const StudioCounterfactualRequest& request) const {
  StudioCounterfactualResult result;
  result.request = request;
  result.segment_label = "segment " + std::to_string(request.segment);
  if (request.step < 0 || request.step >= static_cast<int>(trace_->steps.size())) {
    result.error = "no step " + std::to_string(request.step) + " in the trace";
    return result;
  }
  const Trace& step = trace_->steps[request.step];
  if (request.view < 0 || request.view >= static_cast<int>(step.views.size())) {
    result.error = "no view " + std::to_string(request.view) + " in the step";
    return result;
  }
  const TraceView& view = step.views[request.view];
  if (request.segment < 0 || request.segment >= static_cast<int>(view.segments.size())) {
    result.error = "the view has " + std::to_string(view.segments.size()) + " segments";
    return result;
  }
  const std::string& name = view.segments[request.segment].name;
  result.segment_label = (name.empty() ? std::string("unnamed") : name) + " (segment " +
                         std::to_string(request.segment) + ")";
  const StepInput* input = nullptr;
  for (const StepInput& candidate : inputs_.steps) {
    if (candidate.step == step.step) input = &candidate;
  }
  if (input == nullptr) {
    result.error = "the inputs file has no step " + std::to_string(step.step);
    return result;
  }
  try {
    const PolicySample full = SampleFromTraceStep(step, *input);
    auto base = base_outputs_.find(request.step);
    if (base == base_outputs_.end()) base = base_outputs_.emplace(request.step, infer_(full)).first;
    const PolicySampleOutput changed =
        infer_(CounterfactualSample(full, request.view, request.segment, request.kind));
    result.change = CompareOutputs(base->second, changed);
    result.base_target_W = base->second.action.target_W;
    result.target_W = changed.action.target_W;
    result.gripper_open = changed.action.gripper_open;
    if (request.view < static_cast<int>(changed.heatmaps.size())) {
      result.heatmap_size = changed.heatmap_size;
      result.heatmap = changed.heatmaps[request.view];
    }
  } catch (const InputError& error) {
    result.error = error.what();
  }
  return result;
}

}  // namespace gos
