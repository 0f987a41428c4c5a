// Writes a checkpoint without its optimizer state (a third of the size): what we ship under
// assets/ for inference. The parameters and metadata (config, schedule, vocabulary, training
// record) are kept; `gos train --resume` refuses the result, everything else loads it.
//   export_checkpoint IN.ckpt OUT.ckpt [--camera-size PX]
// --camera-size records the camera size of the demos the checkpoint was trained on in its
// training record ("camera_size_px", which gos train writes since 2026-12-18 and gos eval /
// record / diagnose render at), for checkpoints trained before it did.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

#include <nlohmann/json.hpp>

#include "policy/checkpoint.h"

int main(int argc, char** argv) {
  int camera_size_px = 0;
  if (argc == 5 && std::strcmp(argv[3], "--camera-size") == 0) {
    char* end = nullptr;
    const long px = std::strtol(argv[4], &end, 10);
    if (end == argv[4] || *end != '\0' || px < 8 || px > 4096) {
      std::fprintf(stderr, "export_checkpoint: --camera-size must be 8..4096 px, not '%s'\n",
                   argv[4]);
      return 2;
    }
    camera_size_px = static_cast<int>(px);
  } else if (argc != 3) {
    std::fprintf(stderr, "usage: export_checkpoint IN.ckpt OUT.ckpt [--camera-size PX]\n");
    return 2;
  }
  try {
    const gos::LoadedCheckpoint loaded = gos::LoadCheckpoint(argv[1]);
    gos::CheckpointMeta meta;
    meta.training_json = loaded.meta.training_json;
    if (camera_size_px > 0) {
      nlohmann::ordered_json training = nlohmann::ordered_json::parse(meta.training_json);
      training["camera_size_px"] = camera_size_px;
      meta.training_json = training.dump();
    }
    gos::SaveCheckpoint(argv[2], loaded.policy, meta);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "export_checkpoint: %s\n", error.what());
    return 2;
  }
  return 0;
}
