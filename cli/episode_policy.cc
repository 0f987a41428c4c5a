#include "cli/episode_policy.h"

#include <cstdio>
#include <utility>

#include "policy/checkpoint.h"
#include "policy/evaluation.h"

namespace gos {

EpisodePolicy LoadEpisodePolicy(const std::filesystem::path& checkpoint) {
  LoadedCheckpoint loaded = LoadCheckpoint(checkpoint);
  EpisodePolicy result;
  result.trained_camera_size_px = TrainedCameraSizePx(loaded.meta.training_json);
  result.policy = std::make_unique<Policy>(std::move(loaded.policy));
  return result;
}

int EpisodeCameraSizePx(const char* verb, int requested_px, int trained_px) {
  if (requested_px == 0 && trained_px > 0) {
    std::fprintf(stderr, "gos %s: cameras at %d px, the size of the checkpoint's demos\n", verb,
                 trained_px);
  }
  return PolicyCameraSizePx(requested_px, trained_px);
}

}  // namespace gos
