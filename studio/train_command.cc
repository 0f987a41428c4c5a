// gos train: imitation learning on a dataset folder (policy/training.h), a checkpoint every
// epoch, --resume, and data-parallel ranks (policy/distributed.h).
//
// Checks, in order, so that bad input fails before any rank waits for the others: the flags,
// the config, --out's folder (on rank 0: a file can be created there), the dataset (a folder
// with samples of the asked tasks), the checkpoint at --out (must exist with --resume and hold
// the same model and config; must not exist without it, so a trained checkpoint is never
// overwritten by accident); then the group joins and training runs.
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/error.h"
#include "policy/checkpoint.h"
#include "policy/distributed.h"
#include "policy/model_config.h"
#include "policy/network.h"
#include "policy/training.h"
#include "policy/training_data.h"
#include "scenes/task.h"
#include "studio/commands.h"
#include "studio/output_paths.h"

namespace gos {

namespace {

namespace fs = std::filesystem;

// "small", "paper", or a JSON file of ModelConfig fields (missing fields: the small config's).
ModelConfig LoadModelConfig(const std::string& text) {
  if (text == "small" || text == "paper") return ParseModelConfig(text);
  if (!fs::is_regular_file(text)) {
    throw InputError("--config: '" + text + "' is neither small, paper nor a JSON file");
  }
  std::ifstream in(text);
  const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ModelConfig config = ModelConfigFromJson(json, text);
  if (config.name.empty()) config.name = fs::path(text).stem().string();
  return config;
}

std::vector<std::string> SplitTasks(const std::string& csv) {
  std::vector<std::string> tasks;
  std::stringstream stream(csv);
  std::string name;
  while (std::getline(stream, name, ',')) {
    if (name.empty()) throw InputError("--tasks: empty task name in '" + csv + "'");
    FindTask(name);  // InputError("unknown task ...")
    tasks.push_back(name);
  }
  return tasks;
}

}  // namespace

int RunTrain(const TrainArgs& args) {
  // 1. Flags and the network's description.
  const ModelVariant variant = ParseModelVariant(args.model);
  const ModelConfig config = LoadModelConfig(args.config);
  if (args.rank >= args.world_size) {
    throw InputError("--rank " + std::to_string(args.rank) + " is not below --world-size " +
                     std::to_string(args.world_size));
  }
  if (args.world_size > 1 && args.batch < args.world_size) {
    throw InputError("--batch " + std::to_string(args.batch) + " is smaller than --world-size " +
                     std::to_string(args.world_size) + " (each rank needs samples)");
  }
  DataParallelOptions parallel_options;
  parallel_options.world_size = args.world_size;
  parallel_options.rank = args.rank;
  ParseMasterAddress(args.master, &parallel_options.master_host, &parallel_options.master_port);
  if (args.world_size > 1 && !DataParallel::Available()) {
    throw std::runtime_error(
        "--world-size " + std::to_string(args.world_size) +
        ": this gos was built without the Gloo headers (install libgloo-dev and rebuild)");
  }
  const std::vector<std::string> tasks = SplitTasks(args.tasks);
  const bool talk = args.rank == 0;
  // Rank 0 writes the checkpoint: an unwritable --out fails here, not after the first epoch.
  if (args.rank == 0) CheckWritableOutputFile(args.out);

  // 2. The dataset.
  if (!fs::is_directory(args.data)) {
    throw InputError("--data " + args.data.string() + ": no such dataset folder");
  }
  TrainingSetOptions set_options;
  set_options.sample = SampleOptionsFor(variant, config);
  set_options.tasks = tasks;
  set_options.cache_bytes = static_cast<size_t>(args.cache_mb) << 20;
  TrainingSet set(args.data, set_options);
  for (const std::string& error : set.errors()) {
    if (talk) std::fprintf(stderr, "gos train: warning: skipped %s\n", error.c_str());
  }
  std::map<std::string, int> episodes_per_task;
  for (const DemoEpisode& episode : set.episodes()) ++episodes_per_task[episode.task];
  for (const std::string& task : tasks) {
    if (!episodes_per_task.count(task)) {
      throw InputError("--tasks: " + args.data.string() + " has no episodes of '" + task + "'");
    }
  }
  if (set.size() == 0) {
    throw InputError(args.data.string() + ": no training samples (" +
                     std::to_string(set.episodes().size()) + " usable episodes, " +
                     std::to_string(set.filtered_out()) + " left out by --tasks or as failed, " +
                     std::to_string(set.errors().size()) + " broken)");
  }

  // 3. The options, and the checkpoint to continue.
  TrainerOptions options;
  options.epochs = args.epochs;
  options.batch_size = args.batch;
  options.learning_rate = args.lr;
  options.weight_decay = args.weight_decay;
  options.warmup_steps = args.warmup;
  options.seed = args.seed;
  options.augment = !args.no_augment;
  options.threads = args.threads;
  options.prefetch = !args.no_prefetch;
  options.checkpoint = args.out;
  nlohmann::ordered_json info;
  info["data"] = fs::absolute(args.data).lexically_normal().string();
  info["tasks"] = nlohmann::json::array();
  for (const auto& [task, count] : episodes_per_task) info["tasks"].push_back(task);
  info["episodes"] = set.episodes().size();
  options.info_json = info.dump();

  const std::string out_name = args.out.string();
  std::optional<LoadedCheckpoint> resumed;
  if (args.resume) {
    if (!fs::exists(args.out)) {
      throw InputError(out_name + ": no checkpoint to resume (--resume continues --out)");
    }
    resumed.emplace(LoadCheckpoint(args.out, variant));
    if (ModelConfigToJson(resumed->policy.config()) != ModelConfigToJson(config)) {
      throw InputError(out_name + ": holds a network of config '" + resumed->policy.config().name +
                       "', not '" + config.name + "' (the sizes differ)");
    }
    // The stored schedule, unless a flag says otherwise (Trainer::Resume refuses a change).
    TrainerOptions stored = options;
    const TrainingProgress progress =
        ParseTrainingState(resumed->meta.training_json, out_name, &stored);
    const auto keep = [&](const char* flag) { return args.given.count(flag) == 0; };
    if (keep("--epochs")) options.epochs = stored.epochs;
    if (keep("--batch")) options.batch_size = stored.batch_size;
    if (keep("--lr")) options.learning_rate = stored.learning_rate;
    if (keep("--weight-decay")) options.weight_decay = stored.weight_decay;
    if (keep("--warmup")) options.warmup_steps = stored.warmup_steps;
    if (keep("--seed")) options.seed = stored.seed;
    if (keep("--no-augment")) options.augment = stored.augment;
    options.final_lr_fraction = stored.final_lr_fraction;
    options.gradient_clip_norm = stored.gradient_clip_norm;
    if (progress.epoch >= options.epochs) {
      if (talk) {
        std::fprintf(stderr, "gos train: %s has trained %d of %d epochs already; nothing to do\n",
                     out_name.c_str(), progress.epoch, options.epochs);
      }
      return 0;
    }
  } else if (fs::exists(args.out)) {
    throw InputError(out_name + ": exists (pass --resume to continue it, or choose another --out)");
  }

  // 4. The group, the trainer, the epochs.
  std::unique_ptr<DataParallel> parallel;
  if (args.world_size > 1) {
    if (talk) {
      std::fprintf(stderr, "gos train: waiting for %d ranks at %s\n", args.world_size,
                   args.master.c_str());
    }
    parallel = std::make_unique<DataParallel>(parallel_options);
    options.parallel = parallel.get();
  }
  Policy policy = resumed ? std::move(resumed->policy) : Policy(variant, config, args.seed);
  Trainer trainer(std::move(policy), &set, options);
  if (resumed) trainer.Resume(resumed->meta, out_name);  // refuses changed options
  if (talk) {
    std::string per_task;
    for (const auto& [task, count] : episodes_per_task) {
      per_task += (per_task.empty() ? "" : ", ") + task + " " + std::to_string(count);
    }
    std::fprintf(stderr, "gos train: %s: %zu episodes (%s), %zu samples\n",
                 args.data.string().c_str(), set.episodes().size(), per_task.c_str(), set.size());
  }
  if (resumed && talk) {
    std::fprintf(stderr, "gos train: resuming %s at epoch %d, step %lld\n", out_name.c_str(),
                 trainer.progress().epoch, static_cast<long long>(trainer.progress().step));
  }
  if (talk) {
    std::fprintf(
        stderr,
        "gos train: %s (%s, %s), %lld parameters; %d epochs x %lld steps of %d; "
        "lr %.2e, warm-up %lld, %d threads%s\n",
        ModelVariantName(variant), config.name.c_str(), trainer.policy().schedule().c_str(),
        static_cast<long long>(trainer.policy().num_parameters()), options.epochs,
        static_cast<long long>(trainer.steps_per_epoch()), options.batch_size,
        options.learning_rate, static_cast<long long>(options.warmup_steps), options.threads,
        args.world_size > 1 ? (", rank 0 of " + std::to_string(args.world_size)).c_str() : "");
  }
  const std::vector<EpochStats> epochs = trainer.Run();
  if (talk && !epochs.empty()) {
    const EpochStats& last = epochs.back();
    std::printf(
        "gos train: %s after epoch %d: loss %.4f (heatmap %.4f rotation %.4f gripper %.4f "
        "collision %.4f), %.1f samples/s\n",
        out_name.c_str(), last.epoch, last.mean.total, last.mean.heatmap, last.mean.rotation,
        last.mean.gripper, last.mean.collision, last.samples_per_s);
  }
  return 0;
}

}  // namespace gos
