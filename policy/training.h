// Training by imitation (issue 5), torch-free. Sections:
//   1. Heatmap labels: where the target lands in each translation view, and its Gaussian.
//   2. The loss (policy/torch_training.h computes it on tensors), per head.
//   3. The learning-rate schedule: linear warm-up, then cosine decay.
//   4. Trainer options, the training state a checkpoint stores, and per-epoch statistics.
//   5. The Trainer: AdamW, gradient clipping, per-epoch checkpoints, --resume, data-parallel.
//   6. Resuming: which options a resumed run keeps from its checkpoint.
//
// The loss (DESIGN.md, "The network", item 5), per sample, summed over the heads:
//   heatmap   = mean over the translation views the target projects into (in front of the
//               camera, inside the image) of the cross-entropy between the view's heatmap
//               (softmax over its H x H cells) and the label, a Gaussian of sigma
//               TrainerOptions::label_sigma_cells (kHeatmapSigmaCells, 1.5, unless
//               --label-sigma) cells at the target's projection, normalised to sum 1;
//               reported minus the label's entropy (the cross-entropy's floor), i.e. the KL
//               divergence: the same gradient, and 0 is a perfect fit. 0 when no view sees the
//               target.
//   rotation  = the sum over the 3 Euler angles of the cross-entropy on rotation_bins bins;
//   gripper   = cross-entropy on (closed, open);
//   collision = cross-entropy on (avoid, ignore);
//   anchor    = (config.anchor_head only) KL from the assignment to the segments nearest the
//               target to the anchor probabilities, plus the assigned components' pseudo-Huber
//               error (policy/anchor_head.h); 0 when no segment proposes anything.
// A batch's loss is the mean over its samples. With data parallelism every rank sums its
// shard's losses and gradients, the sums are all-reduced with the sample count, and every rank
// divides by the global count: the gradient is that of one process on the whole batch.
//
// Determinism: the same options (seed included), data and thread count give the same
// parameters after every epoch. Epoch e visits N samples in BalancedIndices(tasks, MixSeed(seed,
// e)) order (with balance_tasks; else ShuffledIndices(N, ...)) in batches of batch_size (the
// last one may be smaller); sample i of epoch e is
// augmented with MixSeed(MixSeed(seed ^ kAugmentationStream, e), i), whoever loads it.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/render_model.h"
#include "policy/anchor_parts.h"
#include "policy/checkpoint.h"
#include "policy/network.h"
#include "policy/training_data.h"

namespace gos {

class DataParallel;  // policy/distributed.h

// ---- 1. Heatmap labels --------------------------------------------------------------------------

// The label's standard deviation, in heatmap cells (the network's heatmap is
// heatmap_size_px cells over the whole image: 48 cells for the small config).
inline constexpr double kHeatmapSigmaCells = 1.5;

// The continuous heatmap coordinates (x right, y down, in cells; a cell's centre at +0.5, the
// convention of policy/backproject.h) of world point p_W in `camera`, or nullopt when the point
// is behind the camera or projects outside the image ([0, size) on both axes).
std::optional<std::array<double, 2>> HeatmapTargetCoordinates(const Camera& camera,
                                                              int heatmap_size,
                                                              const Eigen::Vector3d& p_W);

// The label [size * size], row-major: exp(-d^2 / (2 sigma^2)) of each cell centre's distance d
// (cells) to (x, y), normalised to sum 1.
std::vector<float> GaussianHeatmap(int size, double x, double y, double sigma = kHeatmapSigmaCells);

// ---- 2. The loss per head -----------------------------------------------------------------------

struct HeadLosses {
  double total = 0;  // heatmap + rotation + gripper + collision + anchor
  double heatmap = 0;
  double rotation = 0;
  double gripper = 0;
  double collision = 0;
  double anchor = 0;  // 0 without the anchor head
};

// "loss 1.2345 (heatmap 0.1234 rotation 0.1234 gripper 0.1234 collision 0.1234)", with
// " anchor 0.1234" before the parenthesis closes when with_anchor (progress lines, gos train).
std::string HeadLossesText(const HeadLosses& loss, bool with_anchor);

// Mean per-sample losses of a batch under `policy` (no gradient; the network's mode is kept).
HeadLosses EvaluateLoss(const Policy& policy, const std::vector<TrainingSample>& samples,
                        double label_sigma_cells = kHeatmapSigmaCells);

// ---- 3. Learning rate ---------------------------------------------------------------------------

struct LearningRateSchedule {
  double peak = 5e-4;
  int64_t warmup_steps = 200;
  int64_t total_steps = 1;
  double final_fraction = 0.01;  // of the peak, at the last step

  // Step s (0-based): peak * (s + 1) / warmup_steps during the warm-up, then a cosine from the
  // peak down to final_fraction * peak at step total_steps - 1 (held there after it).
  double At(int64_t step) const;
};

// ---- 4. Options, state, statistics --------------------------------------------------------------

struct TrainerOptions {
  int epochs = 10;
  int batch_size = 8;           // samples per optimizer step, all ranks together
  double learning_rate = 5e-4;  // the peak of the schedule
  double weight_decay = 0.01;   // AdamW's decoupled decay; not applied to biases and norms
  int64_t warmup_steps = 200;   // at most a tenth of all steps (epochs x steps per epoch)
  double final_lr_fraction = 0.01;
  double gradient_clip_norm = 1.0;  // global L2 norm; <= 0: no clipping
  uint64_t seed = 0;                // shuffling and augmentation (the caller seeds the network)
  bool augment = true;
  AugmentationOptions augmentation;  // training_data.h documents what it does
  // Every task gets the same share of an epoch's sample visits (BalancedIndices), instead of
  // its share of the samples (the grills have 3x the fridge's keyframes).
  bool balance_tasks = true;
  // The heatmap label's Gaussian, in heatmap cells. 1.5 (RVT's value in pixels) is 3% of the
  // small config's 48-cell view, where RVT's is 0.7% of its 224 px: a peak 1 cell off then
  // costs only d^2 / (2 sigma^2) = 0.22 nats per view.
  double label_sigma_cells = kHeatmapSigmaCells;
  // The pairing rule of the training set (TrainingSetOptions::advance_achieved; a Trainer on a
  // TrainingSet takes it from the set), recorded so that a resume pairs as the run began; false
  // when a checkpoint predates it.
  bool advance_achieved = true;
  // Only parameters whose name (GosNetImpl::named_parameters, e.g. "anchor.fc1.weight") starts
  // with one of these are trained; the others are frozen (no gradient, so autograd stops at the
  // trained modules' inputs: a head trained on a fixed backbone costs about its forward pass).
  // Empty: all. A prefix that names no parameter is an InputError.
  std::vector<std::string> trainable_prefixes;
  // anchor_head: the part each task's keyframe label is assigned to (policy/anchor_parts.h;
  // gos train chooses it from the training data). Empty: the nearest centroids (the rule
  // before 2026-12-22, kept for older runs and to measure against).
  AnchorPartTable anchor_parts;
  int threads = 2;       // at::set_num_threads for the whole process
  bool prefetch = true;  // load the next batch on a second thread while this one trains

  // Written at the end of every epoch (rank 0 only), atomically; empty: no checkpoints.
  std::filesystem::path checkpoint;
  // JSON object merged into the checkpoint's training metadata (e.g. data folder, tasks).
  std::string info_json = "{}";

  bool progress = true;             // lines on stderr
  double progress_interval_s = 10;  // between step lines (the epoch's end always prints)
  std::string progress_prefix = "gos train";

  DataParallel* parallel = nullptr;  // not owned; null: one process
};

// Where a run stands: epochs finished and optimizer steps taken.
struct TrainingProgress {
  int epoch = 0;
  int64_t step = 0;
};

// The checkpoint's "training" metadata: the schedule options (epochs, batch_size,
// learning_rate, weight_decay, warmup_steps, final_lr_fraction, gradient_clip_norm, seed,
// augment, balance_tasks, label_sigma_cells -- 1.5 when a checkpoint predates it,
// advance_achieved -- false when it predates it, trainable_prefixes -- empty when it predates them,
// anchor_parts -- likewise), the progress (epoch, step), and `extra` (a JSON object: loss, data,
// ...) merged in.
std::string TrainingStateJson(const TrainerOptions& options, const TrainingProgress& progress,
                              const std::string& extra_json = "{}");

// Reads TrainingStateJson's text back: the progress, and the schedule options into *options
// (other fields untouched). Throws InputError("<source_name>: checkpoint holds no training
// state ...") when a field is missing or mistyped.
TrainingProgress ParseTrainingState(const std::string& training_json,
                                    const std::string& source_name, TrainerOptions* options);

struct EpochStats {
  int epoch = 0;  // 1-based: the epoch just finished
  int64_t steps = 0;
  size_t samples = 0;  // trained on, all ranks together
  HeadLosses mean;     // over the epoch's samples
  double seconds = 0;
  double samples_per_s = 0;
  double load_seconds = 0;  // waiting for data (not hidden by prefetching)
};

// ---- 5. The Trainer -----------------------------------------------------------------------------

class Trainer {
 public:
  // Trains `policy` (moved in: its parameters are updated in place) on `data` (not owned; it
  // must outlive the Trainer). A fresh AdamW state, epoch 0.
  Trainer(Policy policy, TrainingSet* data, TrainerOptions options);
  // The same on samples held in memory (tests, small experiments).
  Trainer(Policy policy, std::vector<TrainingSample> samples, TrainerOptions options);
  ~Trainer();
  Trainer(const Trainer&) = delete;
  Trainer& operator=(const Trainer&) = delete;

  // Continues the run a checkpoint holds (the policy given to the constructor must be the
  // checkpoint's, from LoadCheckpoint): its optimizer state, epoch and step. The schedule
  // options must equal the Trainer's (epochs may differ: the cosine is then stretched).
  // Throws InputError("<source_name>: ...") for a checkpoint without training state or
  // optimizer state, or one whose options differ ("batch_size 8, not 4").
  void Resume(const CheckpointMeta& meta, const std::string& source_name);

  // One pass over the data; then the checkpoint (rank 0), when options.checkpoint is set.
  EpochStats RunEpoch();
  // Runs the epochs left (options.epochs - epoch()).
  std::vector<EpochStats> Run();

  // The network, its optimizer state and the training state, atomically (SaveCheckpoint).
  void SaveCheckpoint(const std::filesystem::path& path) const;

  const Policy& policy() const;
  const TrainerOptions& options() const;
  TrainingProgress progress() const;
  int64_t steps_per_epoch() const;
  size_t num_samples() const;

  // The gradient one optimizer step would use for the samples `indices` (the whole batch, all
  // ranks together; each rank takes its shard), after the all-reduce and before clipping,
  // flattened in parameter order. Parameters are not changed.
  std::vector<float> BatchGradientForTesting(const std::vector<size_t>& indices, int epoch = 0);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// ---- 6. Resuming --------------------------------------------------------------------------------

// Which schedule options the caller set explicitly (gos train: the flag was on the command line);
// on a resume the others come from the checkpoint.
struct ExplicitTrainerOptions {
  bool epochs = false;
  bool batch_size = false;
  bool learning_rate = false;
  bool weight_decay = false;
  bool warmup_steps = false;
  bool seed = false;
  bool augment = false;
  bool balance_tasks = false;
  bool label_sigma_cells = false;
  bool advance_achieved = false;
  bool trainable_prefixes = false;
  bool anchor_parts = false;
};

struct TrainingResumePlan {
  TrainerOptions options;     // to construct the Trainer with, then Trainer::Resume
  TrainingProgress progress;  // where the checkpoint's run stands
  // The checkpoint has trained options.epochs epochs (or more) already: nothing to do.
  bool finished() const { return progress.epoch >= options.epochs; }
};

// The options that continue `checkpoint`'s run (LoadCheckpoint of the file named source_name),
// starting from `requested` (the caller's options, defaults included):
//   - the network must be the one the checkpoint holds: a config other than `config` is refused
//     (InputError "<source_name>: holds a network of config 'A', not 'B' (the sizes differ)");
//   - each schedule option (epochs, batch size, learning rate, weight decay, warm-up, seed,
//     augmentation, task balancing) is the checkpoint's unless `given` marks it; a given one keeps
//     its requested value, and Trainer::Resume then refuses it if it contradicts the checkpoint,
//     except epochs, which may differ (a larger total stretches the cosine; see finished());
//   - final_lr_fraction and gradient_clip_norm are always the checkpoint's (nothing sets them);
//   - everything else (threads, prefetch, checkpoint path, info, progress, parallel) is
//     `requested`'s.
// Throws InputError as ParseTrainingState does for a checkpoint without training state.
TrainingResumePlan PlanTrainingResume(const LoadedCheckpoint& checkpoint, const ModelConfig& config,
                                      const TrainerOptions& requested,
                                      const ExplicitTrainerOptions& given,
                                      const std::string& source_name);

}  // namespace gos
