// Policy checkpoints: one file holding the network's parameters and everything needed to
// rebuild it -- the variant, the config (every field), the block schedule and the text
// vocabulary -- plus the training state (JSON: schedule options, epoch, step, seed; see
// policy/training.h) and, for --resume, the optimizer's state. Written atomically: to
// "<path>.partial", then renamed over <path>, so an interrupted save leaves the previous file.
//
// Layout: the file is a LibTorch torch::serialize::OutputArchive, i.e. a TorchScript module
// saved as a zip (torch::jit::Module::save). In that module:
//   - the network's parameters and buffers, under their stable names
//     (policy/torch_network.h: "mask_encoder.stem.weight", "blocks.0.layers.0.fc1.bias", ...;
//     each nn submodule is a nested module, each tensor a parameter or buffer of it);
//   - attribute "gos_meta": a string, the JSON {"format", "model", "config", "schedule",
//     "vocabulary", "training"};
//   - attribute "gos_optimizer" (only when the checkpoint holds one): a uint8 tensor holding a
//     second, complete torch::serialize archive -- the AdamW state as torch::optim::AdamW::save
//     writes it. It is an attribute, not a parameter or buffer, so state_dict() leaves it out.
//
// PyTorch reads the tensors (two lines; reasoned from LibTorch 1.13's serialize/archive
// headers -- OutputArchive::write(key, tensor) registers a parameter of a jit::Module,
// write(key, nested) a submodule, save_to() is jit::Module::save -- and not run here, since no
// Python torch is installed on the build machine):
//   import torch
//   state = torch.jit.load("policy.ckpt").state_dict()  # {"mask_encoder.stem.weight": ...}
// and the metadata: json.loads(torch.jit.load("policy.ckpt").gos_meta).
#pragma once

#include <filesystem>
#include <string>

#include "policy/network.h"

namespace gos {

// "format" of the metadata; bumped on incompatible changes.
inline constexpr const char* kCheckpointFormat = "gos-checkpoint-1";

struct CheckpointMeta {
  std::string training_json = "{}";  // e.g. {"epoch": 3, "data": "...", ...}
  // The bytes of a torch::serialize archive of the optimizer (the Trainer writes and reads
  // them); empty: none.
  std::string optimizer_state;
};

void SaveCheckpoint(const std::filesystem::path& path, const Policy& policy,
                    const CheckpointMeta& meta = {});

struct LoadedCheckpoint {
  Policy policy;
  CheckpointMeta meta;
};

// Throws InputError("<path>: <problem>", one line) for a missing file, a file that is not a GoS
// checkpoint (or is truncated), another format version, metadata that is not valid, or
// parameters that do not fit the stored variant and config.
LoadedCheckpoint LoadCheckpoint(const std::filesystem::path& path);

// As LoadCheckpoint, and the checkpoint must hold `expected` (e.g. --resume into --model gos):
// "<path>: holds a 'sam' network, not 'gos'".
LoadedCheckpoint LoadCheckpoint(const std::filesystem::path& path, ModelVariant expected);

// The stored config as JSON (every field) and back; unknown fields and sizes the network cannot
// be built with are refused (InputError naming `source_name`). Fields left out keep the
// defaults (the small config's sizes).
std::string ModelConfigToJson(const ModelConfig& config);
ModelConfig ModelConfigFromJson(const std::string& text, const std::string& source_name);

}  // namespace gos
