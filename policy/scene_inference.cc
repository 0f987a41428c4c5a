#include "policy/scene_inference.h"

#include <algorithm>
#include <memory>
#include <optional>
#include <utility>

#include "base/error.h"
#include "engine/renderer.h"
#include "policy/fine_pass.h"
#include "policy/observation.h"
#include "policy/relevance.h"
#include "policy/segments.h"
#include "scenes/task_scene.h"

namespace gos {

EpisodeTrace InferFirstObservationTrace(const Policy& policy, const SceneInferenceOptions& options,
                                        const std::function<void(const std::string&)>& on_warning) {
  const ModelVariant variant = policy.variant();
  const ModelConfig& config = policy.config();
  SceneOptions scene_options;
  // A second pass reads windows of renders fine_zoom times the network's size.
  scene_options.camera_size_px = options.camera_size_px > 0
                                     ? options.camera_size_px
                                     : config.image_size_px * std::max(1, config.fine_zoom);
  if (config.fine_zoom > 0) {
    CheckFinePassCameraSize(scene_options.camera_size_px, config.fine_zoom, config.image_size_px);
    if (!options.relevance_dir.empty()) {
      throw InputError(options.relevance_dir.string() +
                       ": relevance maps cannot be given to a two-pass (fine_zoom) network");
    }
  }
  const TaskScene task_scene =
      MakeTaskScene(options.task, options.variant, options.seed, scene_options);
  const std::string source = SegmentSourceFor(variant, options.segments);
  const std::unique_ptr<Renderer> renderer = Renderer::Create(task_scene.scene->render_model());
  SegmentOptions segment_options;
  segment_options.max_segments = config.max_segments;
  PolicyObservation observation =
      MakePolicyObservation(*task_scene.scene, task_scene, variant, source, *renderer,
                            segment_options, config.fine_zoom > 0 ? config.image_size_px : 0,
                            /*keep_full_frames=*/config.fine_zoom > 0);
  PolicySample sample = observation.sample;
  if (!options.relevance_dir.empty()) {
    if (variant != ModelVariant::kClip) {
      throw InputError(options.relevance_dir.string() + ": relevance maps are read by the clip " +
                       "model only, not " + ModelVariantName(variant));
    }
    for (PolicyView& view : sample.views) {
      view.relevance = ReadRelevanceMap(options.relevance_dir / (view.camera.name + ".png"),
                                        view.frame.width, view.frame.height);
    }
  }

  PolicyForwardOptions forward;
  forward.record_blocks = true;
  PolicyOutput output = policy.Infer({sample}, forward);
  if (config.fine_zoom > 0) {  // the second pass is the action, as in closed-loop evaluation
    sample = MakeFineSample(observation, output.samples[0].action.target_W, config.fine_zoom,
                            config.translation_views, config.image_size_px);
    output = policy.Infer({sample}, forward);
  }
  if (on_warning) {
    for (const std::string& warning : output.warnings) on_warning(warning);
  }
  Trace trace;
  FillTrace(policy, sample, output.samples[0], &trace);
  trace.task = options.task;
  trace.variant = VariantName(options.variant);
  trace.seed = options.seed;
  trace.step = 0;
  trace.segment_source = source;
  EpisodeTrace episode{{std::move(trace)}, std::nullopt};
  ValidateEpisodeTrace(episode, "gos infer");
  return episode;
}

}  // namespace gos
