// A --checkpoint loaded for closed-loop episodes (gos eval, diagnose, record), and the camera
// size those episodes render at.
#pragma once

#include <filesystem>
#include <memory>

#include "policy/network.h"

namespace gos {

struct EpisodePolicy {
  std::unique_ptr<Policy> policy;
  int trained_camera_size_px = 0;  // the size of its demos (TrainedCameraSizePx); 0: unknown
};
EpisodePolicy LoadEpisodePolicy(const std::filesystem::path& checkpoint);

// PolicyCameraSizePx(requested_px, trained_px); when the demos' size is taken, says so on
// stderr: "gos VERB: cameras at N px, the size of the checkpoint's demos".
int EpisodeCameraSizePx(const char* verb, int requested_px, int trained_px);

}  // namespace gos
