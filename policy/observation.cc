#include "policy/observation.h"

#include <utility>
#include <vector>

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

PolicySample MakePolicySample(const Scene& scene, const TaskScene& task_scene, ModelVariant variant,
                              const std::string& segment_source, Renderer& renderer,
                              const SegmentOptions& segment_options, int network_image_px) {
  RenderPose pose;
  scene.CalcRenderPose(&pose);
  const std::vector<Camera> cameras = scene.Cameras();
  std::vector<RgbdFrame> frames;
  renderer.Render(pose, cameras, &frames);
  std::vector<std::vector<Segment>> segments(cameras.size());
  if (segment_source != "grid" && UsesSegments(variant)) {
    segments = ExtractSegments(ParseSegmentSource(segment_source), cameras, frames,
                               PartList(*scene.render_model()), task_scene.task->GoalPartNames(),
                               segment_options);
  }
  PolicySample sample;
  sample.views.reserve(cameras.size());
  for (size_t v = 0; v < cameras.size(); ++v) {
    PolicyView view;
    view.camera = cameras[v];
    view.frame = std::move(frames[v]);
    view.segments = std::move(segments[v]);
    DownsampleView(DownsampleFactor(view.frame.width, network_image_px), &view.camera, &view.frame,
                   &view.segments);
    if (variant == ModelVariant::kClip) {
      // The CLIP stand-in, as in training (policy/relevance.h).
      view.relevance = GoalRelevanceMap(view.frame, PartList(*scene.render_model()),
                                        task_scene.task->GoalPartNames());
    }
    sample.views.push_back(std::move(view));
  }
  const Eigen::VectorXd arm = scene.panda().arm_positions();
  const Eigen::Vector2d fingers = scene.panda().finger_positions();
  sample.proprio.assign(arm.data(), arm.data() + arm.size());
  sample.proprio.push_back(fingers[0]);
  sample.proprio.push_back(fingers[1]);
  sample.language = task_scene.episode.language_goal;
  return sample;
}

}  // namespace gos
