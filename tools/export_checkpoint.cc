// Writes a checkpoint without its optimizer state (a third of the size): what we ship under
// assets/ for inference. The parameters and metadata (config, schedule, vocabulary, training
// record) are kept; `gos train --resume` refuses the result, everything else loads it.
//   export_checkpoint IN.ckpt OUT.ckpt [--camera-size PX] [--config NAME]
// --camera-size records the camera size of the demos the checkpoint was trained on in its
// training record ("camera_size_px", which gos train writes since 2026-12-18 and gos eval /
// record / diagnose render at), for checkpoints trained before it did.
// --config writes the network as another named config that needs no parameter the input lacks
// (e.g. small_anchor -> small: the anchor head dropped, so the policy acts on its heatmaps);
// refused when the new config has a parameter the input does not hold with the same shape.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "policy/checkpoint.h"
#include "policy/model_config.h"

namespace {

int Usage() {
  std::fprintf(stderr,
               "usage: export_checkpoint IN.ckpt OUT.ckpt [--camera-size PX] [--config NAME]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) return Usage();
  int camera_size_px = 0;
  std::optional<std::string> config_name;
  for (int a = 3; a < argc; a += 2) {
    if (a + 1 >= argc) return Usage();
    if (std::strcmp(argv[a], "--camera-size") == 0) {
      char* end = nullptr;
      const long px = std::strtol(argv[a + 1], &end, 10);
      if (end == argv[a + 1] || *end != '\0' || px < 8 || px > 4096) {
        std::fprintf(stderr, "export_checkpoint: --camera-size must be 8..4096 px, not '%s'\n",
                     argv[a + 1]);
        return 2;
      }
      camera_size_px = static_cast<int>(px);
    } else if (std::strcmp(argv[a], "--config") == 0) {
      config_name = argv[a + 1];
    } else {
      return Usage();
    }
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
    if (!config_name) {
      gos::SaveCheckpoint(argv[2], loaded.policy, meta);
      return 0;
    }
    gos::Policy converted(loaded.policy.variant(), gos::ParseModelConfig(*config_name),
                          loaded.policy.tokenizer(), /*seed=*/0);
    const std::vector<std::string> missing = gos::CopyMatchingParameters(loaded.policy, &converted);
    if (!missing.empty()) {
      std::fprintf(stderr, "export_checkpoint: %s has no parameter '%s' of config %s's shape\n",
                   argv[1], missing.front().c_str(), config_name->c_str());
      return 2;
    }
    nlohmann::ordered_json training = nlohmann::ordered_json::parse(meta.training_json);
    training["exported_from_config"] = loaded.policy.config().name;
    meta.training_json = training.dump();
    gos::SaveCheckpoint(argv[2], converted, meta);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "export_checkpoint: %s\n", error.what());
    return 2;
  }
  return 0;
}
