#include "policy/observation.h"

#include <algorithm>
#include <utility>
#include <vector>

#include "base/error.h"
#include "policy/relevance.h"
#include "scenes/dataset.h"

namespace gos {

namespace {

std::vector<SegmentInfo> PartList(const RenderModel& model) {
  std::vector<SegmentInfo> parts;
  parts.reserve(model.parts.size());
  for (const RenderPart& part : model.parts) {
    parts.push_back({part.id, part.name, part.object, part.role});
  }
  return parts;
}

}  // namespace

std::string SegmentSourceFor(ModelVariant variant, const std::string& requested) {
  if (!UsesSegments(variant)) return "grid";
  if (variant == ModelVariant::kVlm) return "vlm";
  return requested;
}

PolicyObservation MakePolicyObservation(const Scene& scene, const TaskScene& task_scene,
                                        ModelVariant variant, const std::string& segment_source,
                                        Renderer& renderer, const SegmentOptions& segment_options,
                                        int network_image_px, bool keep_full_frames) {
  PolicyObservation observation;
  RenderPose pose;
  scene.CalcRenderPose(&pose);
  observation.cameras = scene.Cameras();
  renderer.Render(pose, observation.cameras, &observation.frames);
  const std::vector<Camera>& cameras = observation.cameras;
  ViewSegmenter& segmenter = observation.segmenter;
  segmenter.parts = PartList(*scene.render_model());
  segmenter.goal_part_names = task_scene.task->GoalPartNames();
  segmenter.options = segment_options;
  segmenter.relevance = variant == ModelVariant::kClip;
  std::vector<std::vector<Segment>> segments(cameras.size());
  if (segment_source != "grid" && UsesSegments(variant)) {
    segmenter.source = ParseSegmentSource(segment_source);
    segments = ExtractSegments(*segmenter.source, cameras, observation.frames, segmenter.parts,
                               segmenter.goal_part_names, segment_options);
  }
  PolicySample& sample = observation.sample;
  sample.views.reserve(cameras.size());
  for (size_t v = 0; v < cameras.size(); ++v) {
    PolicyView view;
    view.camera = cameras[v];
    view.frame = keep_full_frames ? observation.frames[v] : std::move(observation.frames[v]);
    view.segments = std::move(segments[v]);
    DownsampleView(DownsampleFactor(view.frame.width, network_image_px), &view.camera, &view.frame,
                   &view.segments);
    if (segmenter.relevance) {
      // The CLIP stand-in, as in training (policy/relevance.h).
      view.relevance = GoalRelevanceMap(view.frame, segmenter.parts, segmenter.goal_part_names);
    }
    sample.views.push_back(std::move(view));
  }
  const Eigen::VectorXd arm = scene.panda().arm_positions();
  const Eigen::Vector2d fingers = scene.panda().finger_positions();
  sample.proprio.assign(arm.data(), arm.data() + arm.size());
  sample.proprio.push_back(fingers[0]);
  sample.proprio.push_back(fingers[1]);
  sample.language = task_scene.episode.language_goal;
  if (!keep_full_frames) observation.frames.clear();
  return observation;
}

PolicySample MakePolicySample(const Scene& scene, const TaskScene& task_scene, ModelVariant variant,
                              const std::string& segment_source, Renderer& renderer,
                              const SegmentOptions& segment_options, int network_image_px) {
  return MakePolicyObservation(scene, task_scene, variant, segment_source, renderer,
                               segment_options, network_image_px, /*keep_full_frames=*/false)
      .sample;
}

PolicySample MakeFineSample(const PolicyObservation& observation, const Eigen::Vector3d& center_W,
                            int zoom, int fine_views, int network_image_px) {
  GOS_CHECK(observation.frames.size() == observation.cameras.size());  // made keep_full_frames
  PolicySample sample = observation.sample;
  const size_t count = std::min({observation.cameras.size(), sample.views.size(),
                                 static_cast<size_t>(std::max(0, fine_views))});
  for (size_t v = 0; v < count; ++v) {
    sample.views[v] = MakeFineView(observation.cameras[v], observation.frames[v], center_W, zoom,
                                   network_image_px, observation.segmenter);
  }
  sample.fine_pass = true;
  return sample;
}

}  // namespace gos
