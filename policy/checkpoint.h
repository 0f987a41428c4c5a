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
// checkpoint (or is truncated or corrupt), another format version, metadata that is not valid,
// parameters that do not fit the stored variant and config, and parameters or buffers holding
// NaN, infinities or values beyond kMaxCheckpointValue (random bytes written over tensors).
LoadedCheckpoint LoadCheckpoint(const std::filesystem::path& path);

// Copies into `to` every parameter and buffer of `from` that has the same name and shape
// (fine-tuning into another config: gos train --init-partial); returns the names of `to`'s
// parameters left as initialised.
std::vector<std::string> CopyMatchingParameters(const Policy& from, Policy* to);

// Largest |value| a stored parameter or buffer may hold. Trained weights stay far below it;
// about 4 in 10 random 32-bit patterns read as floats exceed it, so random bytes over a tensor
// of any size are caught.
inline constexpr double kMaxCheckpointValue = 1e6;

// The metadata string of a checkpoint ("gos_meta"), parsed and checked without LibTorch.
struct CheckpointMetadata {
  ModelVariant variant = ModelVariant::kGos;
  ModelConfig config;
  std::string schedule;
  std::vector<std::string> vocabulary;  // the tokenizer's words, <pad> and <unk> first
  std::string training_json = "{}";
};

// Throws InputError("<source_name>: <problem>") for text that is not JSON (or is nested too
// deep, base/json_limits.h), a missing or mistyped field, another format, an unknown model, a
// config ModelConfigFromJson refuses, and a vocabulary the tokenizer would not rebuild.
CheckpointMetadata ParseCheckpointMetadataJson(const std::string& text,
                                               const std::string& source_name);

// As LoadCheckpoint, and the checkpoint must hold `expected` (e.g. --resume into --model gos):
// "<path>: holds a 'sam' network, not 'gos'".
LoadedCheckpoint LoadCheckpoint(const std::filesystem::path& path, ModelVariant expected);

// The stored config as JSON (every field) and back; unknown fields, sizes outside the ranges of
// ModelConfigIntFields and configs ValidateModelConfig refuses (policy/model_config.h) are
// refused (InputError naming `source_name`) before any tensor is allocated. Fields left out keep
// the defaults (the small config's sizes).
std::string ModelConfigToJson(const ModelConfig& config);
ModelConfig ModelConfigFromJson(const std::string& text, const std::string& source_name);

}  // namespace gos
