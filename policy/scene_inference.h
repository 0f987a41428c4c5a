// One forward pass of a policy on a task scene's first observation, recorded as a one-step
// trace: what `gos infer --trace` writes and what `gos studio --checkpoint` opens.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "policy/network.h"
#include "policy/trace.h"
#include "scenes/task.h"

namespace gos {

struct SceneInferenceOptions {
  std::string task;
  Variant variant = Variant::kCanonical;
  uint64_t seed = 0;
  std::string segments = "parts";  // the requested source, parts | auto (SegmentSourceFor)
  int camera_size_px = 0;  // 0: the policy config's image size (x fine_zoom for a second pass)
  // clip only: the relevance maps to use instead of the CLIP stand-in, DIR/<camera>.png per
  // view (ReadRelevanceMap, policy/relevance.h); empty: the stand-in's.
  std::filesystem::path relevance_dir;
};

// The task scene (task, variant, seed) rendered, segmented and run through `policy` with its
// blocks recorded: a trace of one step (step 0, no outcome) naming the task, variant, seed and
// the segment source used, checked with ValidateEpisodeTrace. A two-pass config (fine_zoom)
// runs its second pass on the windows around the first pass's target and traces that one. The
// forward pass's warnings go to on_warning (when set) before the trace is built. Throws InputError
// for an unknown task or segment source, and for a relevance_dir with another variant than clip or
// a map it refuses.
EpisodeTrace InferFirstObservationTrace(
    const Policy& policy, const SceneInferenceOptions& options,
    const std::function<void(const std::string&)>& on_warning = {});

}  // namespace gos
