// Writes a checkpoint without its optimizer state (a third of the size): what we ship under
// assets/ for inference. The parameters and metadata (config, schedule, vocabulary, training
// record) are kept; `gos train --resume` refuses the result, everything else loads it.
//   export_checkpoint IN.ckpt OUT.ckpt [--camera-size PX] [--config NAME] [--set FIELD=VALUE]...
// --camera-size records the camera size of the demos the checkpoint was trained on in its
// training record ("camera_size_px", which gos train writes since 2026-12-18 and gos eval /
// record / diagnose render at), for checkpoints trained before it did.
// --config writes the network as another named config that needs no parameter the input lacks
// (e.g. small_anchor -> small: the anchor head dropped, so the policy acts on its heatmaps);
// refused when the new config has a parameter the input does not hold with the same shape.
// --set changes a decoding-only field of the config (kDecodeOnlyFields: no parameter depends on
// it), e.g. anchor_gate_mm=60 to decode a small_anchor_yaw network with the heatmap gate; the
// config's name gets "+FIELD=VALUE" appended so the record says it is not the named config.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "policy/checkpoint.h"
#include "policy/model_config.h"

namespace {

// Config fields that only change how outputs are decoded, not which parameters exist.
constexpr const char* kDecodeOnlyFields[] = {"anchor_gate_mm", "anchor_heatmap_product",
                                             "gripper_open_margin_tenths"};

int Usage() {
  std::fprintf(stderr,
               "usage: export_checkpoint IN.ckpt OUT.ckpt [--camera-size PX] [--config NAME] "
               "[--set FIELD=VALUE]...\n");
  return 2;
}

// "FIELD=VALUE" with FIELD one of kDecodeOnlyFields, applied to `config`; false (and a message)
// when it is not.
bool ApplySetting(const std::string& setting, gos::ModelConfig* config) {
  const size_t equals = setting.find('=');
  const std::string name = setting.substr(0, equals);
  bool decode_only = false;
  for (const char* field : kDecodeOnlyFields) decode_only |= name == field;
  if (equals == std::string::npos || !decode_only) {
    std::fprintf(stderr, "export_checkpoint: --set takes FIELD=VALUE with FIELD one of");
    for (const char* field : kDecodeOnlyFields) std::fprintf(stderr, " %s", field);
    std::fprintf(stderr, ", not '%s'\n", setting.c_str());
    return false;
  }
  const std::string text = setting.substr(equals + 1);
  char* end = nullptr;
  const long value = std::strtol(text.c_str(), &end, 10);
  for (const gos::ModelConfigField& field : gos::ModelConfigIntFields()) {
    if (name != field.name) continue;
    if (text.empty() || *end != '\0' || value < field.min_value || value > field.max_value) {
      std::fprintf(stderr, "export_checkpoint: --set %s: '%s' is not an integer in %d..%d\n",
                   name.c_str(), text.c_str(), field.min_value, field.max_value);
      return false;
    }
    config->*field.member = static_cast<int>(value);
  }
  config->name += "+" + name + "=" + text;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) return Usage();
  int camera_size_px = 0;
  std::optional<std::string> config_name;
  std::vector<std::string> settings;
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
    } else if (std::strcmp(argv[a], "--set") == 0) {
      settings.push_back(argv[a + 1]);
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
    if (!config_name && settings.empty()) {
      gos::SaveCheckpoint(argv[2], loaded.policy, meta);
      return 0;
    }
    gos::ModelConfig config =
        config_name ? gos::ParseModelConfig(*config_name) : loaded.policy.config();
    for (const std::string& setting : settings) {
      if (!ApplySetting(setting, &config)) return 2;
    }
    gos::Policy converted(loaded.policy.variant(), config, loaded.policy.tokenizer(), /*seed=*/0);
    const std::vector<std::string> missing = gos::CopyMatchingParameters(loaded.policy, &converted);
    if (!missing.empty()) {
      std::fprintf(stderr, "export_checkpoint: %s has no parameter '%s' of config %s's shape\n",
                   argv[1], missing.front().c_str(), config.name.c_str());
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
