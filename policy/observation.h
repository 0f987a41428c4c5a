// The policy's view of a live task scene: the six cameras rendered, segments extracted, proprio
// and the episode's language goal, as one PolicySample. Used by `gos infer` and closed-loop
// evaluation (policy/evaluation.h), so both see what training saw (policy/training_data.h).
#pragma once

#include <string>

#include "engine/renderer.h"
#include "policy/fine_pass.h"
#include "policy/model_config.h"
#include "policy/network.h"
#include "policy/segments.h"
#include "scenes/task_scene.h"

namespace gos {

// The segment source a variant's tokens come from, as a name: "grid" (no segments: default
// and clip tokenise a grid of patches), "vlm" for vlm (the task's goal parts), otherwise
// `requested` ("parts" or "auto").
std::string SegmentSourceFor(ModelVariant variant, const std::string& requested);

// The scene's current observation: every camera of scene.Cameras() rendered by `renderer`
// (which must have been created for scene.render_model()), in kCameraNames order (the wrist
// last); segments from `segment_source` ("grid": none; "vlm" keeps the task's GoalPartNames());
// proprio = 7 arm joints (rad) + 2 finger positions (m); the episode's language goal. Frames
// keep their part ids. Segments are found at the rendered size; with network_image_px > 0 the
// views are then shrunk to it (DownsampleView) when it divides the rendered size, as training
// samples are (SampleOptions::network_image_px). clip: each view's relevance map from the CLIP
// stand-in (policy/relevance.h), as in training. Throws InputError for an unknown segment
// source.
PolicySample MakePolicySample(const Scene& scene, const TaskScene& task_scene, ModelVariant variant,
                              const std::string& segment_source, Renderer& renderer,
                              const SegmentOptions& segment_options = {}, int network_image_px = 0);

// The same observation with what a coarse-to-fine second pass needs (ModelConfig::fine_zoom):
// the full-resolution cameras and, with keep_full_frames, frames (with part ids), and how their
// segments were made. Without keep_full_frames the frames move into the sample's views
// (`frames` is left empty): a one-pass policy does not pay for a copy of every render.
struct PolicyObservation {
  PolicySample sample;            // as MakePolicySample returns it
  std::vector<Camera> cameras;    // at the rendered size
  std::vector<RgbdFrame> frames;  // at the rendered size, part ids kept; empty unless kept
  ViewSegmenter segmenter;
};

PolicyObservation MakePolicyObservation(const Scene& scene, const TaskScene& task_scene,
                                        ModelVariant variant, const std::string& segment_source,
                                        Renderer& renderer, const SegmentOptions& segment_options,
                                        int network_image_px, bool keep_full_frames);

// The second pass's sample (of an observation made with keep_full_frames): observation.sample
// with its first `fine_views` views replaced by their fine windows around center_W
// (MakeFineView) and fine_pass set. InputError as MakeFineView.
PolicySample MakeFineSample(const PolicyObservation& observation, const Eigen::Vector3d& center_W,
                            int zoom, int fine_views, int network_image_px);

}  // namespace gos
