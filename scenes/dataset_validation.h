// Plausibility checks on what a demos folder says, after its JSON has parsed: a meta.json or
// cameras.json that is well-formed but wrong (a zero quaternion, a target 1e300 m away, the
// keyframe list twice over, an unknown task, zero focal lengths) is refused naming the file
// and the field, instead of being trained on or replayed without a word.
#pragma once

#include <string>

#include "engine/render_model.h"
#include "scenes/dataset.h"

namespace gos {

// Bounds of what a recorded episode may hold (the workspace is about a metre across).
inline constexpr double kDemoMaxPositionM = 10.0;   // |TCP positions| per axis
inline constexpr double kDemoMaxJointValue = 10.0;  // |joint positions|, rad or m
inline constexpr int kDemoMinCameraSizePx = 8;      // gos demos' --size range
inline constexpr int kDemoMaxCameraSizePx = 4096;

// Throws InputError("<source>: <field>: <problem>") unless: the task is one FindTask knows;
// camera_size_px is within gos demos' range and `every`, `steps`, `expert_actions` are not
// negative; every quaternion (keyframe targets, reached poses, labels) is a rotation (norm
// within 1 +- 0.01: meta.json stores unit quaternions); positions and joint values are within
// the bounds above; observations have distinct folders and steps that do not go back, with
// the first at step 0; keyframes are in order (steps and observation indices strictly
// increasing, so a list repeated twice is refused), each observation's `keyframe` index names
// a keyframe rendered there; and a successful episode has at least one keyframe.
void ValidateDemoEpisode(const DemoEpisode& episode, const std::string& source);

// Throws InputError("<source>: camera '<name>': <problem>") unless the camera's size is within
// gos demos' range, its focal lengths are positive and its principal point inside the image,
// and its world_from_camera is a rigid transform (finite, orthonormal rotation, last row 0 0 0
// 1).
void ValidateDemoCamera(const Camera& camera, const std::string& source);

}  // namespace gos
