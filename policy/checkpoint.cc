#include "policy/checkpoint.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <utility>
#include <vector>

#include <torch/serialize.h>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/json_limits.h"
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

// The first line of a LibTorch error, without its backtrace, at most 200 characters.
std::string FirstLine(const std::exception& error) {
  const auto* torch_error = dynamic_cast<const c10::Error*>(&error);
  const std::string what = torch_error ? torch_error->what_without_backtrace() : error.what();
  return what.substr(0, std::min(what.find('\n'), size_t{200}));
}

// The tokenizer rebuilds <pad>, <unk> and the sorted words from the stored words.
TextTokenizer TokenizerOf(const std::vector<std::string>& words) {
  std::string joined;
  for (size_t i = 2; i < words.size(); ++i) joined += words[i] + " ";
  return TextTokenizer(std::vector<std::string>{joined});
}

// Every floating-point parameter and buffer finite and within kMaxCheckpointValue: NaN weights
// would otherwise evaluate "normally" and surface later as a bad trace.
void CheckTensorValues(const torch::nn::Module& net, const std::string& name) {
  const auto check = [&](const char* kind, const std::string& key, const at::Tensor& tensor) {
    if (!tensor.is_floating_point() || tensor.numel() == 0) return;
    const at::Tensor values = tensor.detach();
    if (!at::isfinite(values).all().item<bool>()) {
      throw InputError(name + ": " + kind + " '" + key + "' holds NaN or infinite values");
    }
    const double largest = values.abs().max().item<double>();
    if (largest > kMaxCheckpointValue) {
      char text[96];
      std::snprintf(text, sizeof(text), "' holds %.3g (more than %g in magnitude: corrupt?)",
                    largest, kMaxCheckpointValue);
      throw InputError(name + ": " + kind + " '" + key + text);
    }
  };
  for (const auto& item : net.named_parameters()) check("parameter", item.key(), item.value());
  for (const auto& item : net.named_buffers()) check("buffer", item.key(), item.value());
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
  const nlohmann::json json = ParseJsonChecked<nlohmann::json>(text, source_name);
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
      throw InputError(source_name + ": config has an unknown field '" + key.substr(0, 80) + "'");
    // Ranges are ValidateModelConfig's; this only keeps the value an int.
    if (!value.is_number_integer() || value.get<int64_t>() < 0 || value.get<int64_t>() > 1 << 20) {
      throw InputError(source_name + ": config." + key + " is not a valid size (" +
                       value.dump().substr(0, 40) + ")");
    }
    config.*field->member = value.get<int>();
  }
  ValidateModelConfig(config, source_name);
  return config;
}

CheckpointMetadata ParseCheckpointMetadataJson(const std::string& text, const std::string& name) {
  const nlohmann::json json =
      ParseJsonChecked<nlohmann::json>(text, name + ": checkpoint metadata");
  if (!json.is_object()) throw InputError(name + ": checkpoint metadata is not a JSON object");
  const auto field = [&](const char* key) -> const nlohmann::json& {
    if (!json.contains(key)) throw InputError(name + ": checkpoint metadata lacks '" + key + "'");
    return json.at(key);
  };
  if (field("format") != kCheckpointFormat) {
    throw InputError(name + ": checkpoint format " + field("format").dump().substr(0, 80) +
                     " is not supported (expected " + kCheckpointFormat + ")");
  }
  if (!field("model").is_string() || !field("vocabulary").is_array() ||
      !field("schedule").is_string() || !field("config").is_object() ||
      (json.contains("training") && !json.at("training").is_object())) {
    throw InputError(name + ": checkpoint metadata has mistyped fields");
  }
  CheckpointMetadata meta;
  try {
    meta.variant = ParseModelVariant(field("model").get<std::string>());
  } catch (const InputError& error) {
    throw InputError(name + ": " + error.what());
  }
  meta.config = ModelConfigFromJson(field("config").dump(), name);
  for (const nlohmann::json& word : field("vocabulary")) {
    if (!word.is_string()) throw InputError(name + ": checkpoint vocabulary holds a non-string");
    meta.vocabulary.push_back(word.get<std::string>());
  }
  if (TokenizerOf(meta.vocabulary).words() != meta.vocabulary) {
    throw InputError(name + ": checkpoint vocabulary is malformed");
  }
  meta.schedule = field("schedule").get<std::string>();
  meta.training_json = json.contains("training") ? json.at("training").dump() : "{}";
  return meta;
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
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& error) {  // c10::Error, or what corrupt bytes make LibTorch throw
    throw InputError(name + ": not a GoS checkpoint, or truncated or corrupt (" + FirstLine(error) +
                     ")");
  }
  const CheckpointMetadata meta = ParseCheckpointMetadataJson(meta_value.toStringRef(), name);
  Policy policy(meta.variant, meta.config, TokenizerOf(meta.vocabulary), /*seed=*/0);
  if (policy.schedule() != meta.schedule) {
    throw InputError(name + ": checkpoint schedule '" + meta.schedule.substr(0, 80) +
                     "' does not match the " + ModelVariantName(meta.variant) + " network's '" +
                     policy.schedule() + "'");
  }
  // default and clip decode with the grid decoder since issue 13; their older checkpoints
  // hold the per-token decoder's parameters.
  const std::string hint =
      UsesSegments(meta.variant)
          ? ""
          : "; a " + std::string(ModelVariantName(meta.variant)) +
                " checkpoint from before the grid decoder (issue 13) cannot be loaded: retrain it";
  std::vector<std::pair<std::string, std::vector<int64_t>>> shapes;
  for (const auto& item : policy.net().named_parameters()) {
    shapes.emplace_back(item.key(), item.value().sizes().vec());
  }
  try {
    policy.net().load(archive);
  } catch (const std::exception& error) {
    throw InputError(name + ": parameters do not fit the stored network (" + FirstLine(error) +
                     ")" + hint);
  }
  // The archive replaces each tensor whatever its shape: compare them with the network's.
  for (const auto& [key, shape] : shapes) {
    const std::vector<int64_t> loaded = policy.net().named_parameters()[key].sizes().vec();
    if (loaded != shape) {
      throw InputError(name + ": parameters do not fit the stored network (" + key + " is " +
                       ShapeText(loaded) + ", the " + ModelVariantName(meta.variant) +
                       " network's is " + ShapeText(shape) + ")" + hint);
    }
  }
  CheckTensorValues(policy.net(), name);
  policy.net().eval();
  LoadedCheckpoint loaded{std::move(policy), {}};
  loaded.meta.training_json = meta.training_json;
  c10::IValue optimizer;
  bool has_optimizer = false;
  try {
    has_optimizer = archive.try_read(kOptimizerKey, optimizer);
  } catch (const std::exception&) {
    throw InputError(name + ": checkpoint optimizer state is corrupt");
  }
  if (has_optimizer) {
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

std::vector<std::string> CopyMatchingParameters(const Policy& from, Policy* to) {
  at::NoGradGuard no_grad;
  std::vector<std::string> fresh;
  const auto source_parameters = from.net().named_parameters();
  for (auto& item : to->net().named_parameters()) {
    const at::Tensor* match = source_parameters.find(item.key());
    if (match != nullptr && match->sizes() == item.value().sizes()) {
      item.value().copy_(*match);
    } else {
      fresh.push_back(item.key());
    }
  }
  const auto source_buffers = from.net().named_buffers();
  for (auto& item : to->net().named_buffers()) {
    const at::Tensor* match = source_buffers.find(item.key());
    if (match != nullptr && match->sizes() == item.value().sizes()) item.value().copy_(*match);
  }
  return fresh;
}

}  // namespace gos
