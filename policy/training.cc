// Training by imitation (design: policy/training.h). Sections:
//   1. heatmap labels  2. targets and the loss on tensors  3. learning rate  4. training state
//   5. the Trainer: sample sources, batches, one step, epochs, checkpoints, resume
//   6. resuming: the options a resumed run keeps
#include "policy/training.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <future>
#include <sstream>
#include <utility>

#include <ATen/ATen.h>
#include <ATen/Parallel.h>
#include <torch/optim/adamw.h>
#include <torch/serialize/input-archive.h>
#include <torch/serialize/output-archive.h>
#include <nlohmann/json.hpp>

#include "base/duration_text.h"
#include "base/error.h"
#include "policy/anchor_head.h"
#include "policy/backproject.h"
#include "policy/distributed.h"
#include "policy/torch_network.h"
#include "policy/torch_training.h"

namespace gos {

namespace {

using Clock = std::chrono::steady_clock;

// The stream of augmentation seeds, apart from the shuffling's.
constexpr uint64_t kAugmentationStream = 0x4155474d454e54ULL;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// Every head's loss divided by `divisor` (means from sums).
HeadLosses Divided(const HeadLosses& loss, double divisor) {
  return {loss.total / divisor,   loss.heatmap / divisor,   loss.rotation / divisor,
          loss.gripper / divisor, loss.collision / divisor, loss.anchor / divisor};
}

// sum += loss * factor, head by head.
void AddScaled(const HeadLosses& loss, double factor, HeadLosses* sum) {
  sum->total += loss.total * factor;
  sum->heatmap += loss.heatmap * factor;
  sum->rotation += loss.rotation * factor;
  sum->gripper += loss.gripper * factor;
  sum->collision += loss.collision * factor;
  sum->anchor += loss.anchor * factor;
}

}  // namespace

std::string HeadLossesText(const HeadLosses& loss, bool with_anchor) {
  char text[160];
  std::snprintf(text, sizeof(text),
                "loss %.4f (heatmap %.4f rotation %.4f gripper %.4f collision %.4f", loss.total,
                loss.heatmap, loss.rotation, loss.gripper, loss.collision);
  std::string out = text;
  if (with_anchor) {
    std::snprintf(text, sizeof(text), " anchor %.4f", loss.anchor);
    out += text;
  }
  return out + ")";
}

// ---- 1. Heatmap labels --------------------------------------------------------------------------

std::optional<std::array<double, 2>> HeatmapTargetCoordinates(const Camera& camera,
                                                              int heatmap_size,
                                                              const Eigen::Vector3d& p_W) {
  double x = 0, y = 0;
  if (!ProjectToHeatmap(camera, heatmap_size, p_W, &x, &y)) return std::nullopt;
  if (!(x >= 0 && y >= 0 && x < heatmap_size && y < heatmap_size)) return std::nullopt;
  return std::array<double, 2>{x, y};
}

std::vector<float> GaussianHeatmap(int size, double x, double y, double sigma) {
  GOS_CHECK(size > 0 && sigma > 0);
  std::vector<double> values(static_cast<size_t>(size) * size);
  double sum = 0;
  for (int row = 0; row < size; ++row) {
    for (int col = 0; col < size; ++col) {
      const double dx = col + 0.5 - x, dy = row + 0.5 - y;
      const double value = std::exp(-(dx * dx + dy * dy) / (2 * sigma * sigma));
      values[static_cast<size_t>(row) * size + col] = value;
      sum += value;
    }
  }
  std::vector<float> heatmap(values.size());
  for (size_t i = 0; i < values.size(); ++i) heatmap[i] = static_cast<float>(values[i] / sum);
  return heatmap;
}

// ---- 2. Targets and the loss
// ----------------------------------------------------------------------

TrainingTargets BuildTrainingTargets(const std::vector<TrainingSample>& samples,
                                     const ModelConfig& config, double label_sigma_cells,
                                     const AnchorPartTable* anchor_parts) {
  const int64_t B = static_cast<int64_t>(samples.size());
  const int Vt = config.translation_views, H = config.heatmap_size_px;
  const int bins = config.rotation_bins;
  TrainingTargets targets;
  targets.heatmap = at::zeros({B, Vt, H * H}, at::kFloat);
  targets.heatmap_valid = at::zeros({B, Vt}, at::kBool);
  targets.heatmap_entropy = at::zeros({B, Vt}, at::kFloat);
  targets.rotation = at::zeros({B, 3}, at::kLong);
  targets.gripper = at::zeros({B}, at::kLong);
  targets.collision = at::zeros({B}, at::kLong);
  targets.target_W = at::zeros({B, 3}, at::kFloat);
  float* target_W = targets.target_W.data_ptr<float>();
  float* heatmap = targets.heatmap.data_ptr<float>();
  bool* valid = targets.heatmap_valid.data_ptr<bool>();
  float* entropy = targets.heatmap_entropy.data_ptr<float>();
  int64_t* rotation = targets.rotation.data_ptr<int64_t>();
  int64_t* gripper = targets.gripper.data_ptr<int64_t>();
  int64_t* collision = targets.collision.data_ptr<int64_t>();
  for (int64_t b = 0; b < B; ++b) {
    const TrainingSample& sample = samples[b];
    const PolicyTarget& target = sample.target;
    if (static_cast<int>(sample.input.views.size()) < Vt) {
      throw InputError("training sample " + std::to_string(b) + " has " +
                       std::to_string(sample.input.views.size()) + " views, the model " +
                       std::to_string(config.num_views));
    }
    for (int v = 0; v < Vt; ++v) {
      const auto xy = HeatmapTargetCoordinates(sample.input.views[v].camera, H, target.target_W);
      if (!xy) continue;
      const std::vector<float> label = GaussianHeatmap(H, (*xy)[0], (*xy)[1], label_sigma_cells);
      std::copy(label.begin(), label.end(), heatmap + (b * Vt + v) * H * H);
      double h = 0;
      for (const float p : label) {
        if (p > 0) h -= p * std::log(static_cast<double>(p));
      }
      valid[b * Vt + v] = true;
      entropy[b * Vt + v] = static_cast<float>(h);
    }
    const std::array<int, 3> rotation_bins =
        target.num_bins == bins ? target.rotation_bins
                                : RotationBinsFromQuaternion(target.rotation_W, bins);
    for (int axis = 0; axis < 3; ++axis) rotation[b * 3 + axis] = rotation_bins[axis];
    gripper[b] = target.gripper_open ? 1 : 0;
    collision[b] = target.ignore_collisions ? 1 : 0;
    for (int axis = 0; axis < 3; ++axis)
      target_W[b * 3 + axis] = static_cast<float>(target.target_W[axis]);
  }
  if (config.anchor_head != 0 && anchor_parts != nullptr && !anchor_parts->empty()) {
    const int S = config.max_segments;
    targets.anchor_assign = at::zeros({B, Vt, S}, at::kFloat);
    float* assign = targets.anchor_assign.data_ptr<float>();
    for (int64_t b = 0; b < B; ++b) {
      const std::vector<float> weights = AnchorAssignment(
          samples[b].input, Vt, S, anchor_parts->PartOf(samples[b].task, samples[b].keyframe),
          anchor_parts->ViewsOf(samples[b].task, samples[b].keyframe));
      std::copy(weights.begin(), weights.end(), assign + b * Vt * S);
    }
  }
  return targets;
}

namespace {

// The anchor head's loss per sample, [B] (policy/anchor_head.h): the KL divergence from the
// assignment q to the predicted probabilities, plus the q-weighted pseudo-Huber penalty of the
// components' means. q is `assign` normalised over the valid slots (policy/anchor_parts.h)
// where that row has a valid assigned slot, else softly the components whose centroids are
// nearest target_W.
at::Tensor AnchorLoss(const PolicyTensors& tensors, const at::Tensor& target_W,
                      const at::Tensor& assign_weights) {
  const at::Tensor invalid = tensors.anchor_valid.logical_not();
  const at::Tensor y = target_W.unsqueeze(1);                                // [B, 1, 3]
  const at::Tensor centroid_m = (tensors.anchor_centroids - y).norm(2, -1);  // [B, K]
  at::Tensor log_q = at::log_softmax((-centroid_m / kAnchorAssignM).masked_fill(invalid, -1e9), -1);
  if (assign_weights.defined()) {
    // [B, Vt, max_segments] -> the batch's slots per view (BuildPolicyBatch pads every view to
    // the batch's largest segment count, at most max_segments): [B, K = Vt S].
    const int64_t B = assign_weights.size(0), Vt = assign_weights.size(1);
    const int64_t S = tensors.anchor_valid.size(1) / Vt;
    GOS_CHECK(S * Vt == tensors.anchor_valid.size(1) && S <= assign_weights.size(2));
    const at::Tensor weights =
        assign_weights.slice(2, 0, S).reshape({B, Vt * S}).masked_fill(invalid, 0);  // [B, K]
    const at::Tensor total = weights.sum(1, /*keepdim=*/true);                       // [B, 1]
    const at::Tensor log_assigned =
        (weights / total.clamp_min(1e-12)).clamp_min(1e-30).log().masked_fill(weights <= 0, -1e9);
    log_q = at::where(total > 0, log_assigned, log_q);
  }
  const at::Tensor q = log_q.exp().masked_fill(invalid, 0);
  const at::Tensor log_p = at::log_softmax(tensors.anchor_logits, -1);
  const at::Tensor assign = (q * (log_q - log_p)).masked_fill(invalid, 0).sum(1);
  const at::Tensor squared = (tensors.anchor_means - y).pow(2).sum(-1);  // [B, K] m^2
  const at::Tensor penalty = at::sqrt(1 + squared / (kAnchorSigmaM * kAnchorSigmaM)) - 1;
  const at::Tensor offset = (q * penalty).masked_fill(invalid, 0).sum(1);
  const at::Tensor any = tensors.anchor_valid.any(1).to(at::kFloat);  // [B]
  return (assign + offset) * any;
}

}  // namespace

LossSums SumPolicyLoss(const PolicyTensors& tensors, const TrainingTargets& targets) {
  const int64_t B = tensors.heatmap_logits.size(0), Vt = tensors.heatmap_logits.size(1);
  const at::Tensor log_probabilities =
      at::log_softmax(tensors.heatmap_logits.reshape({B, Vt, -1}), -1);  // [B, Vt, H H]
  // Cross-entropy minus the label's entropy (KL), per view; the mean over the valid views.
  const at::Tensor valid = targets.heatmap_valid.to(at::kFloat);                    // [B, Vt]
  const at::Tensor cross_entropy = -(targets.heatmap * log_probabilities).sum(-1);  // [B, Vt]
  const at::Tensor per_view = (cross_entropy - targets.heatmap_entropy) * valid;
  const at::Tensor heatmap = per_view.sum(1) / valid.sum(1).clamp_min(1.0);  // [B]
  const int64_t bins = tensors.rotation_logits.size(2);
  const at::Tensor rotation =
      at::nll_loss(at::log_softmax(tensors.rotation_logits.reshape({B * 3, bins}), -1),
                   targets.rotation.reshape({B * 3}), {}, at::Reduction::None)
          .view({B, 3})
          .sum(1);
  const at::Tensor gripper = at::nll_loss(at::log_softmax(tensors.gripper_logits, -1),
                                          targets.gripper, {}, at::Reduction::None);
  const at::Tensor collision = at::nll_loss(at::log_softmax(tensors.collision_logits, -1),
                                            targets.collision, {}, at::Reduction::None);
  LossSums sums;
  sums.heatmap = heatmap.sum();
  sums.rotation = rotation.sum();
  sums.gripper = gripper.sum();
  sums.collision = collision.sum();
  sums.anchor = tensors.anchor_logits.defined()
                    ? AnchorLoss(tensors, targets.target_W, targets.anchor_assign).sum()
                    : at::zeros({}, at::kFloat);
  sums.total = sums.heatmap + sums.rotation + sums.gripper + sums.collision + sums.anchor;
  return sums;
}

namespace {

std::vector<PolicySample> Inputs(std::vector<TrainingSample>* samples) {
  std::vector<PolicySample> inputs;
  inputs.reserve(samples->size());
  for (TrainingSample& sample : *samples) inputs.push_back(std::move(sample.input));
  return inputs;
}

}  // namespace

HeadLosses EvaluateLoss(const Policy& policy, const std::vector<TrainingSample>& samples,
                        double label_sigma_cells) {
  if (samples.empty()) return {};
  at::NoGradGuard no_grad;
  const TrainingTargets targets = BuildTrainingTargets(samples, policy.config(), label_sigma_cells);
  std::vector<PolicySample> inputs;
  for (const TrainingSample& sample : samples) inputs.push_back(sample.input);
  const PolicyBatch batch =
      BuildPolicyBatch(inputs, policy.variant(), policy.config(), policy.tokenizer());
  const LossSums sums = SumPolicyLoss(policy.net().forward(batch), targets);
  const double n = static_cast<double>(samples.size());
  return Divided(
      {sums.total.item<double>(), sums.heatmap.item<double>(), sums.rotation.item<double>(),
       sums.gripper.item<double>(), sums.collision.item<double>(), sums.anchor.item<double>()},
      n);
}

// ---- 3. Learning rate
// -----------------------------------------------------------------------------

double LearningRateSchedule::At(int64_t step) const {
  if (warmup_steps > 0 && step < warmup_steps) {
    return peak * static_cast<double>(step + 1) / static_cast<double>(warmup_steps);
  }
  const int64_t decay_steps = std::max<int64_t>(1, total_steps - 1 - warmup_steps);
  const double t = std::clamp(static_cast<double>(step - warmup_steps) / decay_steps, 0.0, 1.0);
  return peak * (final_fraction + (1 - final_fraction) * 0.5 * (1 + std::cos(M_PI * t)));
}

// ---- 4. Training state
// ----------------------------------------------------------------------------

std::string TrainingStateJson(const TrainerOptions& options, const TrainingProgress& progress,
                              const std::string& extra_json) {
  nlohmann::ordered_json json;
  json["epoch"] = progress.epoch;
  json["step"] = progress.step;
  json["epochs"] = options.epochs;
  json["batch_size"] = options.batch_size;
  json["learning_rate"] = options.learning_rate;
  json["weight_decay"] = options.weight_decay;
  json["warmup_steps"] = options.warmup_steps;
  json["final_lr_fraction"] = options.final_lr_fraction;
  json["gradient_clip_norm"] = options.gradient_clip_norm;
  json["seed"] = options.seed;
  json["augment"] = options.augment;
  json["balance_tasks"] = options.balance_tasks;
  json["label_sigma_cells"] = options.label_sigma_cells;
  json["advance_achieved"] = options.advance_achieved;
  json["trainable_prefixes"] = options.trainable_prefixes;
  json["anchor_parts"] = nlohmann::ordered_json::parse(options.anchor_parts.Json());
  if (!options.anchor_parts.views.empty())
    json["anchor_views"] = nlohmann::ordered_json::parse(options.anchor_parts.ViewsJson());
  const nlohmann::ordered_json extra = nlohmann::ordered_json::parse(extra_json, nullptr, false);
  GOS_CHECK(extra.is_object());
  for (const auto& [key, value] : extra.items()) json[key] = value;
  return json.dump();
}

namespace {

// `list`'s strings; `error` when it is not an array of strings.
std::vector<std::string> StringList(const nlohmann::json& list, const InputError& error) {
  if (!list.is_array()) throw error;
  std::vector<std::string> strings;
  for (const nlohmann::json& item : list) {
    if (!item.is_string()) throw error;
    strings.push_back(item.get<std::string>());
  }
  return strings;
}

}  // namespace

TrainingProgress ParseTrainingState(const std::string& training_json,
                                    const std::string& source_name, TrainerOptions* options) {
  const nlohmann::json json = nlohmann::json::parse(training_json, nullptr, false);
  const auto field = [&](const char* key) -> const nlohmann::json& {
    if (!json.is_object() || !json.contains(key)) {
      throw InputError(source_name + ": checkpoint holds no training state ('" + key +
                       "' is missing; it was not written by gos train)");
    }
    return json.at(key);
  };
  const auto integer = [&](const char* key) {
    const nlohmann::json& value = field(key);
    if (!value.is_number_integer() || value.get<int64_t>() < 0) {
      throw InputError(source_name + ": checkpoint training." + key + " is not a count");
    }
    return value.get<int64_t>();
  };
  const auto real = [&](const char* key) {
    const nlohmann::json& value = field(key);
    if (!value.is_number()) {
      throw InputError(source_name + ": checkpoint training." + key + " is not a number");
    }
    return value.get<double>();
  };
  TrainingProgress progress;
  progress.epoch = static_cast<int>(integer("epoch"));
  progress.step = integer("step");
  options->epochs = static_cast<int>(integer("epochs"));
  options->batch_size = static_cast<int>(integer("batch_size"));
  options->learning_rate = real("learning_rate");
  options->weight_decay = real("weight_decay");
  options->warmup_steps = integer("warmup_steps");
  options->final_lr_fraction = real("final_lr_fraction");
  options->gradient_clip_norm = real("gradient_clip_norm");
  if (!field("seed").is_number_unsigned()) {
    throw InputError(source_name + ": checkpoint training.seed is not a seed");
  }
  options->seed = field("seed").get<uint64_t>();
  if (!field("augment").is_boolean()) {
    throw InputError(source_name + ": checkpoint training.augment is not a boolean");
  }
  options->augment = field("augment").get<bool>();
  // Checkpoints from before task balancing visited the samples uniformly.
  options->balance_tasks = json.contains("balance_tasks") && json.at("balance_tasks").is_boolean()
                               ? json.at("balance_tasks").get<bool>()
                               : false;
  // Checkpoints from before 2026-12-23 paired every --every frame with the keyframe it is at.
  options->advance_achieved =
      json.contains("advance_achieved") && json.at("advance_achieved").is_boolean()
          ? json.at("advance_achieved").get<bool>()
          : false;
  // Checkpoints from before --label-sigma used kHeatmapSigmaCells.
  options->label_sigma_cells = kHeatmapSigmaCells;
  if (json.contains("label_sigma_cells")) {
    const double sigma = real("label_sigma_cells");
    if (!(sigma > 0 && sigma <= 1000)) {
      throw InputError(source_name + ": checkpoint training.label_sigma_cells is not a width");
    }
    options->label_sigma_cells = sigma;
  }
  // Checkpoints from before the part assignment used the nearest centroids.
  options->anchor_parts = {};
  if (json.contains("anchor_parts")) {
    const nlohmann::json& table = json.at("anchor_parts");
    const auto bad = [&] {
      return InputError(source_name +
                        ": checkpoint training.anchor_parts is not an object of lists of part "
                        "names");
    };
    if (!table.is_object()) throw bad();
    for (const auto& [task, names] : table.items()) {
      options->anchor_parts.parts[task] = StringList(names, bad());
    }
  }
  // Checkpoints from before the view rule assigned every view (no "anchor_views").
  if (json.contains("anchor_views")) {
    const nlohmann::json& table = json.at("anchor_views");
    const auto bad = [&] {
      return InputError(source_name +
                        ": checkpoint training.anchor_views is not an object of lists of view-name "
                        "lists");
    };
    if (!table.is_object()) throw bad();
    for (const auto& [task, lists] : table.items()) {
      if (!lists.is_array()) throw bad();
      std::vector<std::vector<std::string>>& views = options->anchor_parts.views[task];
      for (const nlohmann::json& list : lists) views.push_back(StringList(list, bad()));
    }
  }
  // Checkpoints from before --train-only trained every parameter.
  options->trainable_prefixes.clear();
  if (json.contains("trainable_prefixes")) {
    const nlohmann::json& prefixes = json.at("trainable_prefixes");
    if (!prefixes.is_array()) {
      throw InputError(source_name + ": checkpoint training.trainable_prefixes is not a list");
    }
    for (const nlohmann::json& prefix : prefixes) {
      if (!prefix.is_string()) {
        throw InputError(source_name +
                         ": checkpoint training.trainable_prefixes holds a non-string");
      }
      options->trainable_prefixes.push_back(prefix.get<std::string>());
    }
  }
  return progress;
}

// ---- 5. The Trainer
// -------------------------------------------------------------------------------

namespace {

// A batch ready for the network: the inputs' tensors and the labels.
struct PreparedBatch {
  int64_t count = 0;  // samples loaded (a sample that failed to load is left out)
  PolicyBatch batch;
  TrainingTargets targets;
};

}  // namespace

struct Trainer::Impl {
  Policy policy;
  TrainingSet* set = nullptr;          // or
  std::vector<TrainingSample> memory;  // samples held in memory
  TrainerOptions options;
  std::vector<at::Tensor> parameters;  // GosNetImpl::parameters() order
  int64_t num_values = 0;              // elements of all parameters
  at::Tensor gradient;                 // [num_values]: every parameter's .grad is a view into it
  std::unique_ptr<torch::optim::AdamW> optimizer;
  TrainingProgress progress;
  HeadLosses last_epoch;
  // This run's speed, for the ETA.
  int64_t run_steps = 0;
  double run_seconds = 0;
  size_t errors_reported = 0;
  bool cache_stop_reported = false;

  Impl(Policy policy_in, TrainerOptions options_in)
      : policy(std::move(policy_in)), options(std::move(options_in)) {}

  // The task of every sample, as a group number (for task-balanced epochs).
  std::vector<int> SampleTasks() const {
    std::vector<std::string> names;
    std::vector<int> groups;
    for (size_t i = 0; i < size(); ++i) {
      const std::string& task = set ? set->episodes()[set->entry(i).episode].task : memory[i].task;
      auto it = std::find(names.begin(), names.end(), task);
      if (it == names.end()) it = names.insert(names.end(), task);
      groups.push_back(static_cast<int>(it - names.begin()));
    }
    return groups;
  }

  int rank() const { return options.parallel ? options.parallel->rank() : 0; }
  int world_size() const { return options.parallel ? options.parallel->world_size() : 1; }
  size_t size() const { return set ? set->size() : memory.size(); }
  int64_t steps_per_epoch() const {
    return (static_cast<int64_t>(size()) + options.batch_size - 1) / options.batch_size;
  }
  LearningRateSchedule schedule() const {
    const int64_t total = std::max<int64_t>(1, options.epochs * steps_per_epoch());
    return {options.learning_rate, std::min(options.warmup_steps, total / 10), total,
            options.final_lr_fraction};
  }
  bool printing() const { return options.progress && rank() == 0; }

  // The parameters to train, in GosNetImpl::parameters() order; the others frozen.
  std::vector<at::Tensor> TrainableParameters(GosNetImpl& net) const {
    if (options.trainable_prefixes.empty()) return net.parameters();
    const auto trained = [&](const std::string& name) {
      for (const std::string& prefix : options.trainable_prefixes)
        if (name.rfind(prefix, 0) == 0) return true;
      return false;
    };
    for (const std::string& prefix : options.trainable_prefixes) {
      bool found = false;
      for (const auto& item : net.named_parameters())
        found = found || item.key().rfind(prefix, 0) == 0;
      if (!found) {
        std::string modules;
        for (const auto& item : net.named_children())
          modules += (modules.empty() ? "" : ", ") + item.key();
        throw InputError("no parameter of the " + policy.config().name + " network is named '" +
                         prefix + "...' (its modules: " + modules + ")");
      }
    }
    std::vector<at::Tensor> kept;
    for (auto& item : net.named_parameters()) {
      at::Tensor parameter = item.value();
      if (trained(item.key())) {
        kept.push_back(parameter);
      } else {
        parameter.set_requires_grad(false);
      }
    }
    return kept;
  }

  void Initialise() {
    if (options.batch_size < 1) throw InputError("batch size must be at least 1");
    if (options.epochs < 0) throw InputError("epochs must not be negative");
    if (options.learning_rate <= 0) throw InputError("learning rate must be positive");
    if (size() == 0) throw InputError("no training samples");
    if (options.threads > 0) at::set_num_threads(options.threads);
    GosNetImpl& net = policy.net();
    net.train();
    parameters = TrainableParameters(net);
    std::vector<at::Tensor> decay, no_decay;
    for (const at::Tensor& parameter : parameters) {
      num_values += parameter.numel();
      (parameter.dim() >= 2 ? decay : no_decay).push_back(parameter);
    }
    std::vector<torch::optim::OptimizerParamGroup> groups;
    groups.emplace_back(
        decay,
        std::make_unique<torch::optim::AdamWOptions>(
            torch::optim::AdamWOptions(options.learning_rate).weight_decay(options.weight_decay)));
    groups.emplace_back(no_decay,
                        std::make_unique<torch::optim::AdamWOptions>(
                            torch::optim::AdamWOptions(options.learning_rate).weight_decay(0.0)));
    optimizer = std::make_unique<torch::optim::AdamW>(std::move(groups));
    // Every rank starts from rank 0's parameters (they agree anyway when seeded alike).
    if (world_size() > 1) {
      at::NoGradGuard no_grad;
      at::Tensor flat = FlattenParameters();
      options.parallel->Broadcast(flat.data_ptr<float>(), flat.numel());
      int64_t offset = 0;
      for (at::Tensor& parameter : parameters) {
        parameter.copy_(flat.slice(0, offset, offset + parameter.numel()).view_as(parameter));
        offset += parameter.numel();
      }
    }
  }

  at::Tensor FlattenParameters() const {
    std::vector<at::Tensor> flat;
    for (const at::Tensor& parameter : parameters) flat.push_back(parameter.detach().reshape(-1));
    return at::cat(flat).contiguous();
  }

  // This rank's part of a global batch: every world_size-th sample from its rank.
  std::vector<size_t> Shard(const std::vector<size_t>& global) const {
    std::vector<size_t> shard;
    for (size_t i = rank(); i < global.size(); i += world_size()) shard.push_back(global[i]);
    return shard;
  }

  uint64_t AugmentationSeed(int epoch) const {
    return MixSeed(options.seed ^ kAugmentationStream, static_cast<uint64_t>(epoch));
  }

  // This rank's samples of a batch, augmented. No LibTorch here: it runs on the loader thread
  // when prefetching (LibTorch ops there start a second OpenMP team, and on two cores the two
  // teams' spinning threads slowed training 3x).
  std::vector<TrainingSample> Load(const std::vector<size_t>& shard, int epoch) {
    const AugmentationOptions* augmentation = options.augment ? &options.augmentation : nullptr;
    if (set != nullptr) return set->GetBatch(shard, augmentation, AugmentationSeed(epoch)).samples;
    std::vector<TrainingSample> samples;
    for (const size_t i : shard) {
      samples.push_back(memory.at(i));
      UseFineViews(MixSeed(AugmentationSeed(epoch), i), &samples.back());
      if (augmentation)
        Augment(*augmentation, MixSeed(AugmentationSeed(epoch), i), &samples.back());
    }
    return samples;
  }

  // The tensors of loaded samples (on the training thread).
  PreparedBatch Prepare(std::vector<TrainingSample> samples) const {
    PreparedBatch prepared;
    prepared.count = static_cast<int64_t>(samples.size());
    if (samples.empty()) return prepared;
    prepared.targets = BuildTrainingTargets(samples, policy.config(), options.label_sigma_cells,
                                            &options.anchor_parts);
    prepared.batch =
        BuildPolicyBatch(Inputs(&samples), policy.variant(), policy.config(), policy.tokenizer());
    return prepared;
  }

  // Forward and backward of this rank's shard, the all-reduce of gradient and loss sums, and
  // the gradients divided by the global sample count (left in the parameters' .grad). Returns
  // the global mean losses and sample count.
  std::pair<HeadLosses, int64_t> Gradients(PreparedBatch prepared) {
    for (at::Tensor& parameter : parameters) parameter.mutable_grad() = at::Tensor();
    constexpr int kSums = 7;  // total, heatmap, rotation, gripper, collision, anchor, count
    at::Tensor flat = at::zeros({num_values + kSums}, at::kFloat);
    float* sums = flat.data_ptr<float>() + num_values;
    if (prepared.count > 0) {
      const PolicyTensors tensors = policy.net().forward(prepared.batch);
      const LossSums loss = SumPolicyLoss(tensors, prepared.targets);
      loss.total.backward();
      sums[0] = loss.total.item<float>();
      sums[1] = loss.heatmap.item<float>();
      sums[2] = loss.rotation.item<float>();
      sums[3] = loss.gripper.item<float>();
      sums[4] = loss.collision.item<float>();
      sums[5] = loss.anchor.item<float>();
      sums[6] = static_cast<float>(prepared.count);
      int64_t offset = 0;
      for (const at::Tensor& parameter : parameters) {
        const int64_t n = parameter.numel();
        if (parameter.grad().defined())
          flat.slice(0, offset, offset + n).copy_(parameter.grad().reshape(-1));
        offset += n;
      }
    }
    if (world_size() > 1) options.parallel->AllReduceSum(flat.data_ptr<float>(), flat.numel());
    const int64_t count = static_cast<int64_t>(std::lround(sums[6]));
    HeadLosses mean;
    if (count > 0) {
      flat.slice(0, 0, num_values).div_(static_cast<double>(count));
      mean = {sums[0] / count, sums[1] / count, sums[2] / count,
              sums[3] / count, sums[4] / count, sums[5] / count};
    }
    gradient = flat.slice(0, 0, num_values);
    int64_t offset = 0;
    for (at::Tensor& parameter : parameters) {
      const int64_t n = parameter.numel();
      parameter.mutable_grad() = gradient.slice(0, offset, offset + n).view_as(parameter);
      offset += n;
    }
    return {mean, count};
  }

  void Step() {
    // torch.nn.utils.clip_grad_norm_'s rule on the global L2 norm.
    if (options.gradient_clip_norm > 0) {
      const double norm = gradient.norm().item<double>();
      const double scale = options.gradient_clip_norm / (norm + 1e-6);
      if (scale < 1) gradient.mul_(scale);
    }
    const double lr = schedule().At(progress.step);
    for (torch::optim::OptimizerParamGroup& group : optimizer->param_groups()) {
      static_cast<torch::optim::AdamWOptions&>(group.options()).lr(lr);
    }
    optimizer->step();
    ++progress.step;
  }

  std::string OptimizerBytes() const {
    torch::serialize::OutputArchive archive;
    optimizer->save(archive);
    std::ostringstream stream;
    archive.save_to(stream);
    return stream.str();
  }

  void ReportNewLoadErrors() {
    if (set == nullptr) return;
    const std::vector<std::string> errors = set->errors();
    for (; errors_reported < errors.size(); ++errors_reported) {
      if (printing()) {
        std::fprintf(stderr, "%s: warning: %s\n", options.progress_prefix.c_str(),
                     errors[errors_reported].c_str());
      }
    }
    if (!cache_stop_reported) {
      const TrainingSetCacheStats cache = set->cache_stats();
      if (cache.stopped_growing) {
        cache_stop_reported = true;
        if (printing()) {
          std::fprintf(stderr,
                       "%s: warning: the sample cache stopped growing at %zu of %zu MB: the "
                       "machine has %lld MiB free (under %lld); samples it cannot hold are "
                       "decoded again each epoch\n",
                       options.progress_prefix.c_str(), cache.stopped_at_bytes >> 20,
                       set->options().cache_bytes >> 20,
                       static_cast<long long>(cache.free_mib_when_stopped),
                       static_cast<long long>(set->options().keep_free_mib));
        }
      }
    }
  }

  void PrintLine(const char* what, int epoch, int64_t step_in_epoch, const HeadLosses& loss,
                 double lr, double samples_per_s) const {
    const int64_t total_steps = options.epochs * steps_per_epoch();
    const double per_step = run_steps > 0 ? run_seconds / run_steps : 0;
    std::fprintf(stderr, "%s: %s %d/%d step %lld/%lld %s lr %.2e %.1f samples/s ETA %s\n",
                 options.progress_prefix.c_str(), what, epoch, options.epochs,
                 static_cast<long long>(step_in_epoch), static_cast<long long>(steps_per_epoch()),
                 HeadLossesText(loss, policy.config().anchor_head != 0).c_str(), lr, samples_per_s,
                 FormatDuration(per_step * (total_steps - progress.step)).c_str());
  }

  EpochStats RunEpoch() {
    const int epoch = progress.epoch;  // 0-based: the one being run
    const auto start = Clock::now();
    const std::vector<size_t> order =
        options.balance_tasks ? BalancedIndices(SampleTasks(), MixSeed(options.seed, epoch))
                              : ShuffledIndices(size(), MixSeed(options.seed, epoch));
    const int64_t steps = steps_per_epoch();
    const auto global_batch = [&](int64_t s) {
      const size_t first = static_cast<size_t>(s) * options.batch_size;
      const size_t last = std::min(order.size(), first + options.batch_size);
      return std::vector<size_t>(order.begin() + first, order.begin() + last);
    };
    EpochStats stats;
    stats.epoch = epoch + 1;
    HeadLosses sum;
    auto last_print = Clock::now();
    std::future<std::vector<TrainingSample>> next;
    const auto load_async = [&](int64_t s) {
      return std::async(std::launch::async, [this, shard = Shard(global_batch(s)), epoch] {
        return Load(shard, epoch);
      });
    };
    if (options.prefetch) next = load_async(0);
    for (int64_t s = 0; s < steps; ++s) {
      const auto step_start = Clock::now();
      const auto load_start = Clock::now();
      std::vector<TrainingSample> samples =
          options.prefetch ? next.get() : Load(Shard(global_batch(s)), epoch);
      stats.load_seconds += Seconds(load_start);
      if (options.prefetch && s + 1 < steps) next = load_async(s + 1);
      PreparedBatch prepared = Prepare(std::move(samples));
      const auto [mean, count] = Gradients(std::move(prepared));
      const double lr = schedule().At(progress.step);
      if (count > 0) {
        Step();
        stats.samples += count;
        AddScaled(mean, static_cast<double>(count), &sum);
      } else {
        ++progress.step;  // every sample of the batch failed to load: keep the schedule
      }
      ++stats.steps;
      run_seconds += Seconds(step_start);
      ++run_steps;
      ReportNewLoadErrors();
      if (printing() && s + 1 < steps && Seconds(last_print) >= options.progress_interval_s) {
        last_print = Clock::now();
        const double n = std::max<double>(1, static_cast<double>(stats.samples));
        PrintLine("epoch", epoch + 1, s + 1, Divided(sum, n), lr, stats.samples / Seconds(start));
      }
    }
    const double n = std::max<double>(1, static_cast<double>(stats.samples));
    stats.mean = Divided(sum, n);
    stats.seconds = Seconds(start);
    stats.samples_per_s = stats.samples / std::max(1e-9, stats.seconds);
    last_epoch = stats.mean;
    progress.epoch = epoch + 1;
    if (!options.checkpoint.empty() && rank() == 0) Save(options.checkpoint, stats.samples_per_s);
    if (printing()) {
      PrintLine("done epoch", epoch + 1, steps, stats.mean, schedule().At(progress.step - 1),
                stats.samples_per_s);
      std::fprintf(stderr, "%s: epoch %d took %.1f s, %.1f s of it waiting for data\n",
                   options.progress_prefix.c_str(), epoch + 1, stats.seconds, stats.load_seconds);
      if (!options.checkpoint.empty()) {
        std::fprintf(stderr, "%s: wrote %s (epoch %d, step %lld)\n",
                     options.progress_prefix.c_str(), options.checkpoint.string().c_str(),
                     progress.epoch, static_cast<long long>(progress.step));
      }
    }
    return stats;
  }

  void Save(const std::filesystem::path& path, double samples_per_s) const {
    nlohmann::ordered_json extra = nlohmann::ordered_json::parse(options.info_json, nullptr, false);
    if (!extra.is_object()) extra = nlohmann::ordered_json::object();
    extra["samples"] = size();
    extra["world_size"] = world_size();
    extra["loss"] = {{"total", last_epoch.total},
                     {"heatmap", last_epoch.heatmap},
                     {"rotation", last_epoch.rotation},
                     {"gripper", last_epoch.gripper},
                     {"collision", last_epoch.collision}};
    if (policy.config().anchor_head != 0) extra["loss"]["anchor"] = last_epoch.anchor;
    if (samples_per_s > 0) extra["samples_per_s"] = samples_per_s;
    CheckpointMeta meta;
    meta.training_json = TrainingStateJson(options, progress, extra.dump());
    meta.optimizer_state = OptimizerBytes();
    gos::SaveCheckpoint(path, policy, meta);
  }
};

Trainer::Trainer(Policy policy, TrainingSet* data, TrainerOptions options)
    : impl_(std::make_unique<Impl>(std::move(policy), std::move(options))) {
  GOS_CHECK(data != nullptr);
  impl_->set = data;
  impl_->options.advance_achieved = data->options().advance_achieved;  // the set pairs
  impl_->Initialise();
}

Trainer::Trainer(Policy policy, std::vector<TrainingSample> samples, TrainerOptions options)
    : impl_(std::make_unique<Impl>(std::move(policy), std::move(options))) {
  impl_->memory = std::move(samples);
  impl_->Initialise();
}

Trainer::~Trainer() = default;

void Trainer::Resume(const CheckpointMeta& meta, const std::string& source_name) {
  TrainerOptions stored = impl_->options;
  const TrainingProgress progress = ParseTrainingState(meta.training_json, source_name, &stored);
  const TrainerOptions& mine = impl_->options;
  const auto differ = [&](const char* name, const std::string& theirs, const std::string& ours) {
    if (theirs != ours) {
      throw InputError(source_name + ": the checkpoint was trained with " + name + " " + theirs +
                       ", not " + ours + " (leave the flag out to resume, or start afresh)");
    }
  };
  const auto text = [](double value) {
    std::ostringstream stream;
    stream << value;
    return stream.str();
  };
  differ("batch size", std::to_string(stored.batch_size), std::to_string(mine.batch_size));
  differ("learning rate", text(stored.learning_rate), text(mine.learning_rate));
  differ("weight decay", text(stored.weight_decay), text(mine.weight_decay));
  differ("warm-up steps", std::to_string(stored.warmup_steps), std::to_string(mine.warmup_steps));
  differ("final lr fraction", text(stored.final_lr_fraction), text(mine.final_lr_fraction));
  differ("gradient clip norm", text(stored.gradient_clip_norm), text(mine.gradient_clip_norm));
  differ("seed", std::to_string(stored.seed), std::to_string(mine.seed));
  differ("augmentation", stored.augment ? "on" : "off", mine.augment ? "on" : "off");
  differ("task balancing", stored.balance_tasks ? "on" : "off", mine.balance_tasks ? "on" : "off");
  differ("label sigma", text(stored.label_sigma_cells), text(mine.label_sigma_cells));
  differ("pairing of achieved --every frames",
         stored.advance_achieved ? "with the next keyframe" : "with the keyframe reached",
         mine.advance_achieved ? "with the next keyframe" : "with the keyframe reached");
  const auto joined = [](const std::vector<std::string>& prefixes) {
    std::string text;
    for (const std::string& prefix : prefixes) text += (text.empty() ? "" : ",") + prefix;
    return text.empty() ? std::string("all parameters") : "--train-only " + text;
  };
  const auto assignment = [](const AnchorPartTable& table) {
    return std::string(table.empty() ? "nearest" : table.views.empty() ? "part" : "part-views");
  };
  if (stored.anchor_parts.Json() != mine.anchor_parts.Json() ||
      stored.anchor_parts.ViewsJson() != mine.anchor_parts.ViewsJson()) {
    throw InputError(source_name + ": the checkpoint was trained with another anchor assignment (" +
                     assignment(stored.anchor_parts) + "), not this one (" +
                     assignment(mine.anchor_parts) +
                     "; leave --anchor-assign out to resume, or start afresh)");
  }
  if (joined(stored.trainable_prefixes) != joined(mine.trainable_prefixes)) {
    throw InputError(source_name + ": the checkpoint was trained with " +
                     joined(stored.trainable_prefixes) + ", not " +
                     joined(mine.trainable_prefixes) +
                     " (leave the flag out to resume, or start afresh)");
  }
  if (meta.optimizer_state.empty()) {
    throw InputError(source_name +
                     ": checkpoint holds no optimizer state (not written by gos "
                     "train); it cannot be resumed");
  }
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(meta.optimizer_state.data(), meta.optimizer_state.size());
    impl_->optimizer->load(archive);
  } catch (const c10::Error& error) {
    std::string what = error.what_without_backtrace();
    throw InputError(source_name + ": optimizer state does not fit the network (" +
                     what.substr(0, what.find('\n')) + ")");
  }
  impl_->progress = progress;
}

EpochStats Trainer::RunEpoch() { return impl_->RunEpoch(); }

std::vector<EpochStats> Trainer::Run() {
  std::vector<EpochStats> stats;
  while (impl_->progress.epoch < impl_->options.epochs) stats.push_back(RunEpoch());
  return stats;
}

void Trainer::SaveCheckpoint(const std::filesystem::path& path) const { impl_->Save(path, 0); }

const Policy& Trainer::policy() const { return impl_->policy; }
const TrainerOptions& Trainer::options() const { return impl_->options; }
TrainingProgress Trainer::progress() const { return impl_->progress; }
int64_t Trainer::steps_per_epoch() const { return impl_->steps_per_epoch(); }
size_t Trainer::num_samples() const { return impl_->size(); }

std::vector<float> Trainer::BatchGradientForTesting(const std::vector<size_t>& indices, int epoch) {
  impl_->Gradients(impl_->Prepare(impl_->Load(impl_->Shard(indices), epoch)));
  std::vector<float> gradient;
  gradient.reserve(impl_->num_values);
  for (const at::Tensor& parameter : impl_->parameters) {
    const at::Tensor grad = parameter.grad().contiguous();
    gradient.insert(gradient.end(), grad.data_ptr<float>(), grad.data_ptr<float>() + grad.numel());
  }
  for (at::Tensor& parameter : impl_->parameters) parameter.mutable_grad() = at::Tensor();
  return gradient;
}

// ---- 6. Resuming
// -----------------------------------------------------------------------------------------------

TrainingResumePlan PlanTrainingResume(const LoadedCheckpoint& checkpoint, const ModelConfig& config,
                                      const TrainerOptions& requested,
                                      const ExplicitTrainerOptions& given,
                                      const std::string& source_name) {
  if (ModelConfigToJson(checkpoint.policy.config()) != ModelConfigToJson(config)) {
    throw InputError(source_name + ": holds a network of config '" +
                     checkpoint.policy.config().name + "', not '" + config.name +
                     "' (the sizes differ)");
  }
  TrainerOptions stored = requested;
  TrainingResumePlan plan;
  plan.progress = ParseTrainingState(checkpoint.meta.training_json, source_name, &stored);
  plan.options = requested;
  TrainerOptions& options = plan.options;
  if (!given.epochs) options.epochs = stored.epochs;
  if (!given.batch_size) options.batch_size = stored.batch_size;
  if (!given.learning_rate) options.learning_rate = stored.learning_rate;
  if (!given.weight_decay) options.weight_decay = stored.weight_decay;
  if (!given.warmup_steps) options.warmup_steps = stored.warmup_steps;
  if (!given.seed) options.seed = stored.seed;
  if (!given.augment) options.augment = stored.augment;
  if (!given.balance_tasks) options.balance_tasks = stored.balance_tasks;
  if (!given.label_sigma_cells) options.label_sigma_cells = stored.label_sigma_cells;
  if (!given.advance_achieved) options.advance_achieved = stored.advance_achieved;
  if (!given.trainable_prefixes) options.trainable_prefixes = stored.trainable_prefixes;
  if (!given.anchor_parts) options.anchor_parts = stored.anchor_parts;
  options.final_lr_fraction = stored.final_lr_fraction;
  options.gradient_clip_norm = stored.gradient_clip_norm;
  return plan;
}

}  // namespace gos
