#include "policy/checkpoint.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <optional>
#include <utility>
#include <vector>

#include <torch/serialize.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "policy/torch_network.h"

namespace gos {

namespace {

constexpr char kMetaKey[] = "gos_meta";
constexpr char kOptimizerKey[] = "gos_optimizer";

std::string ShapeText(const std::vector<int64_t>& shape) {
  std::string text = "[";
  for (size_t i = 0; i < shape.size(); ++i) text += (i ? ", " : "") + std::to_string(shape[i]);
  return text + "]";
}

// The sizes GosNetImpl checks with GOS_CHECK (an abort), refused here as bad input instead.
void CheckBuildable(const ModelConfig& config, const std::string& source_name) {
  const auto refuse = [&](const std::string& problem) {
    throw InputError(source_name + ": config: " + problem);
  };
  for (const ModelConfigField& field : ModelConfigIntFields()) {
    const std::string name = field.name;
    const bool may_be_zero = name == "mask_encoder_layers" || name == "per_view_layers" ||
                             name == "cross_view_layers" || name == "decoder_stages";
    if (config.*field.member == 0 && !may_be_zero) refuse(name + " is 0");
  }
  if (config.mask_crop_px % config.mask_patch_px != 0) {
    refuse("mask_crop_px is not a multiple of mask_patch_px");
  }
  if (config.heatmap_size_px % (1 << std::min(config.decoder_stages, 20)) != 0) {
    refuse("heatmap_size_px is not a multiple of 2^decoder_stages");
  }
  if (config.translation_views > config.num_views) refuse("translation_views > num_views");
  if (config.dim % config.heads != 0) refuse("dim is not a multiple of heads");
  if (config.layers_per_block < 1) refuse("layers_per_block is 0");
}

}  // namespace

std::string ModelConfigToJson(const ModelConfig& config) {
  nlohmann::ordered_json json;
  json["name"] = config.name;
  for (const ModelConfigField& field : ModelConfigIntFields())
    json[field.name] = config.*field.member;
  return json.dump();
}

ModelConfig ModelConfigFromJson(const std::string& text, const std::string& source_name) {
  const nlohmann::json json = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!json.is_object()) throw InputError(source_name + ": config is not a JSON object");
  ModelConfig config;
  for (const auto& [key, value] : json.items()) {
    if (key == "name") {
      if (!value.is_string()) throw InputError(source_name + ": config.name is not a string");
      config.name = value.get<std::string>();
      continue;
    }
    const ModelConfigField* field = nullptr;
    for (const ModelConfigField& candidate : ModelConfigIntFields()) {
      if (key == candidate.name) field = &candidate;
    }
    if (field == nullptr)
      throw InputError(source_name + ": config has an unknown field '" + key + "'");
    if (!value.is_number_integer() || value.get<int64_t>() < 0 || value.get<int64_t>() > 1 << 20) {
      throw InputError(source_name + ": config." + key + " is not a valid size");
    }
    config.*field->member = value.get<int>();
  }
  CheckBuildable(config, source_name);
  return config;
}

void SaveCheckpoint(const std::filesystem::path& path, const Policy& policy,
                    const CheckpointMeta& meta) {
  nlohmann::ordered_json json;
  json["format"] = kCheckpointFormat;
  json["model"] = ModelVariantName(policy.variant());
  json["config"] = nlohmann::json::parse(ModelConfigToJson(policy.config()));
  json["schedule"] = policy.schedule();
  json["vocabulary"] = policy.tokenizer().words();
  const nlohmann::json training = nlohmann::json::parse(meta.training_json, nullptr, false);
  GOS_CHECK(!training.is_discarded());
  json["training"] = training;

  torch::serialize::OutputArchive archive;
  policy.net().save(archive);
  archive.write(kMetaKey, c10::IValue(json.dump()));
  if (!meta.optimizer_state.empty()) {
    // A byte tensor attribute (not a parameter or buffer: state_dict() leaves it out).
    at::Tensor bytes = at::empty({static_cast<int64_t>(meta.optimizer_state.size())}, at::kByte);
    std::memcpy(bytes.data_ptr<uint8_t>(), meta.optimizer_state.data(),
                meta.optimizer_state.size());
    archive.write(kOptimizerKey, c10::IValue(bytes));
  }
  // Temporary file, then rename: an interrupted save leaves the previous checkpoint.
  std::filesystem::path temporary = path;
  temporary += ".partial";
  try {
    archive.save_to(temporary.string());
  } catch (const c10::Error& error) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw std::runtime_error(path.string() + ": cannot write the checkpoint");
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) throw std::runtime_error(path.string() + ": cannot write: " + error.message());
}

LoadedCheckpoint LoadCheckpoint(const std::filesystem::path& path) {
  const std::string name = path.string();
  if (!std::filesystem::is_regular_file(path)) throw InputError(name + ": no such checkpoint file");
  torch::serialize::InputArchive archive;
  c10::IValue meta_value;
  try {
    archive.load_from(name);
    if (!archive.try_read(kMetaKey, meta_value) || !meta_value.isString()) {
      throw InputError(name + ": not a GoS checkpoint (no metadata)");
    }
  } catch (const c10::Error&) {
    throw InputError(name + ": not a GoS checkpoint (not a LibTorch archive, or truncated)");
  }
  const nlohmann::json json = nlohmann::json::parse(meta_value.toStringRef(), nullptr, false);
  if (!json.is_object()) throw InputError(name + ": checkpoint metadata is not JSON");
  const auto field = [&](const char* key) -> const nlohmann::json& {
    if (!json.contains(key)) throw InputError(name + ": checkpoint metadata lacks '" + key + "'");
    return json.at(key);
  };
  if (field("format") != kCheckpointFormat) {
    throw InputError(name + ": checkpoint format " + field("format").dump() +
                     " is not supported (expected " + kCheckpointFormat + ")");
  }
  if (!field("model").is_string() || !field("vocabulary").is_array() ||
      !field("schedule").is_string()) {
    throw InputError(name + ": checkpoint metadata has mistyped fields");
  }
  ModelVariant variant;
  try {
    variant = ParseModelVariant(field("model").get<std::string>());
  } catch (const InputError& error) {
    throw InputError(name + ": " + error.what());
  }
  const ModelConfig config = ModelConfigFromJson(field("config").dump(), name);
  std::vector<std::string> words;
  for (const nlohmann::json& word : field("vocabulary")) {
    if (!word.is_string()) throw InputError(name + ": checkpoint vocabulary holds a non-string");
    words.push_back(word.get<std::string>());
  }
  // The tokenizer rebuilds <pad>, <unk> and the sorted words from the stored words.
  std::vector<std::string> phrasing;
  std::string joined;
  for (size_t i = 2; i < words.size(); ++i) joined += words[i] + " ";
  phrasing.push_back(joined);
  const TextTokenizer tokenizer(phrasing);
  if (tokenizer.words() != words) throw InputError(name + ": checkpoint vocabulary is malformed");

  std::optional<Policy> built;
  try {
    built.emplace(variant, config, tokenizer, /*seed=*/0);
  } catch (const InputError& error) {
    throw InputError(name + ": " + error.what());
  }
  Policy policy = std::move(*built);
  if (policy.schedule() != field("schedule").get<std::string>()) {
    throw InputError(name + ": checkpoint schedule '" + field("schedule").get<std::string>() +
                     "' does not match the " + ModelVariantName(variant) + " network's '" +
                     policy.schedule() + "'");
  }
  // default and clip decode with the grid decoder since issue 13; their older checkpoints
  // hold the per-token decoder's parameters.
  const std::string hint =
      UsesSegments(variant)
          ? ""
          : "; a " + std::string(ModelVariantName(variant)) +
                " checkpoint from before the grid decoder (issue 13) cannot be loaded: retrain it";
  std::vector<std::pair<std::string, std::vector<int64_t>>> shapes;
  for (const auto& item : policy.net().named_parameters()) {
    shapes.emplace_back(item.key(), item.value().sizes().vec());
  }
  try {
    policy.net().load(archive);
  } catch (const c10::Error& error) {
    std::string what = error.what_without_backtrace();
    what = what.substr(0, what.find('\n'));
    throw InputError(name + ": parameters do not fit the stored network (" + what + ")" + hint);
  }
  // The archive replaces each tensor whatever its shape: compare them with the network's.
  for (const auto& [key, shape] : shapes) {
    const std::vector<int64_t> loaded = policy.net().named_parameters()[key].sizes().vec();
    if (loaded != shape) {
      throw InputError(name + ": parameters do not fit the stored network (" + key + " is " +
                       ShapeText(loaded) + ", the " + ModelVariantName(variant) + " network's is " +
                       ShapeText(shape) + ")" + hint);
    }
  }
  policy.net().eval();
  LoadedCheckpoint loaded{std::move(policy), {}};
  loaded.meta.training_json = json.contains("training") ? json.at("training").dump() : "{}";
  c10::IValue optimizer;
  if (archive.try_read(kOptimizerKey, optimizer)) {
    if (!optimizer.isTensor() || optimizer.toTensor().scalar_type() != at::kByte) {
      throw InputError(name + ": checkpoint optimizer state is not a byte tensor");
    }
    const at::Tensor bytes = optimizer.toTensor().contiguous();
    loaded.meta.optimizer_state.assign(reinterpret_cast<const char*>(bytes.data_ptr<uint8_t>()),
                                       bytes.numel());
  }
  return loaded;
}

LoadedCheckpoint LoadCheckpoint(const std::filesystem::path& path, ModelVariant expected) {
  LoadedCheckpoint loaded = LoadCheckpoint(path);
  if (loaded.policy.variant() != expected) {
    throw InputError(path.string() + ": holds a '" + ModelVariantName(loaded.policy.variant()) +
                     "' network, not '" + ModelVariantName(expected) + "'");
  }
  return loaded;
}

}  // namespace gos
