// gos train: imitation learning on a dataset folder (policy/training.h), a checkpoint every epoch,
// --resume (which options it keeps: PlanTrainingResume in policy/training.h), and data-parallel
// ranks (policy/distributed.h).
//
// Checks, in order, so that bad input fails before any rank waits for the others: the flags,
// the config, the dataset (a folder with samples of the asked tasks), the checkpoint at --out
// (must exist with --resume and hold the same model and config; must not exist without it, so a
// trained checkpoint is never overwritten by accident), the checkpoint of --init (the same
// model and config; its weights only); then the group joins and training runs.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/machine_memory.h"
#include "cli/flag_checks.h"
#include "cli/output_paths.h"
#include "cli/verbs.h"
#include "policy/checkpoint.h"
#include "policy/distributed.h"
#include "policy/evaluation.h"
#include "policy/model_config.h"
#include "policy/network.h"
#include "policy/training.h"
#include "policy/training_data.h"
#include "scenes/dataset.h"
#include "scenes/task.h"

namespace gos {
namespace {

namespace fs = std::filesystem;

struct TrainArgs {
  std::filesystem::path data;    // a dataset folder (gos demos); every task in it
  std::string model = "gos";     // default, clip, vlm, sam, merge, prune or gos
  std::string config = "small";  // a named config (small, ...) or a JSON file of ModelConfig fields
  std::filesystem::path out;     // the checkpoint, rewritten at the end of every epoch
  bool resume = false;           // continue `out`
  std::filesystem::path init;    // start from this checkpoint's weights (fine-tuning); empty: none
  bool init_partial = false;     // --init of another config: copy what matches by name and shape
  int epochs = 10;
  int batch = 8;
  double lr = 5e-4;
  double weight_decay = 0.01;
  int64_t warmup = 200;                     // steps
  double label_sigma = kHeatmapSigmaCells;  // the heatmap label's Gaussian, cells
  uint64_t seed = 0;
  int threads = 2;
  std::string tasks;       // "a,b": only these; empty: all
  std::string train_only;  // "anchor,head": only parameters named so; empty: all
  // anchor_head: "part" (AnchorPartTable), "part-views" (its view rule too) or "nearest"
  std::string anchor_assign = "part";
  double anchor_view_tolerance_mm = kAnchorViewToleranceMm;  // with "part-views"
  bool no_augment = false;
  bool no_balance = false;  // visit samples uniformly instead of the same share per task
  // Pair --every frames whose hand already achieved their keyframe with that keyframe (the rule
  // before 2026-12-23) instead of the next one (TrainingSetOptions::advance_achieved).
  bool no_advance_achieved = false;
  bool no_prefetch = false;  // load batches on the training thread
  int cache_mb = 1024;       // decoded samples kept in memory
  int world_size = 1;
  int rank = 0;
  std::string master = "127.0.0.1:29500";  // HOST:PORT of rank 0's rendezvous
  // The flags given on the command line ("--lr"), for --resume.
  std::set<std::string> given;
};

// "a,b" -> {"a", "b"}; "" -> {}. An empty field, a trailing one included (std::getline yields
// none for it), is InputError("<flag>: empty <what> in '<csv>'").
std::vector<std::string> SplitCommaList(const std::string& csv, const std::string& flag,
                                        const std::string& what) {
  const auto empty_field = [&] {
    return InputError(flag + ": empty " + what + " in '" + csv + "'");
  };
  if (!csv.empty() && csv.back() == ',') throw empty_field();
  std::vector<std::string> fields;
  std::stringstream stream(csv);
  std::string field;
  while (std::getline(stream, field, ',')) {
    if (field.empty()) throw empty_field();
    fields.push_back(field);
  }
  return fields;
}

std::vector<std::string> SplitTasks(const std::string& csv) {
  const std::vector<std::string> tasks = SplitCommaList(csv, "--tasks", "task name");
  for (const std::string& name : tasks) FindTask(name);  // InputError("unknown task ...")
  return tasks;
}

// 1. The flags of data parallelism: refused before any rank waits for the others.
DataParallelOptions CheckParallelFlags(const TrainArgs& args) {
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
  return parallel_options;
}

// 2. The dataset: warns about broken episodes; refuses one without the asked tasks or without
// samples. Returns the usable episodes per task.
std::map<std::string, int> CheckTrainingSet(const TrainArgs& args, const TrainingSet& set,
                                            const std::vector<std::string>& tasks, bool talk) {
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
  return episodes_per_task;
}

// 3. The options the flags ask for (a resume replaces some: PlanTrainingResume).
TrainerOptions RequestedOptions(const TrainArgs& args, const TrainingSet& set,
                                const std::map<std::string, int>& episodes_per_task) {
  TrainerOptions options;
  options.epochs = args.epochs;
  options.batch_size = args.batch;
  options.learning_rate = args.lr;
  options.weight_decay = args.weight_decay;
  options.warmup_steps = args.warmup;
  options.seed = args.seed;
  options.augment = !args.no_augment;
  options.balance_tasks = !args.no_balance;
  options.label_sigma_cells = args.label_sigma;
  // Checked against the network's parameter names when the trainer starts.
  options.trainable_prefixes = SplitCommaList(args.train_only, "--train-only", "name");
  options.threads = args.threads;
  options.prefetch = !args.no_prefetch;
  options.checkpoint = args.out;
  nlohmann::ordered_json info;
  info["data"] = fs::absolute(args.data).lexically_normal().string();
  info["tasks"] = nlohmann::json::array();
  for (const auto& [task, count] : episodes_per_task) info["tasks"].push_back(task);
  info["episodes"] = set.episodes().size();
  if (!args.init.empty()) {
    info["initialised_from"] = fs::absolute(args.init).lexically_normal().string();
    if (args.init_partial) info["initialised_partially"] = true;
  }
  // The demos' camera size, which gos eval / record / diagnose then render at by default
  // (PolicyCameraSizePx); only when every episode has the same.
  std::set<int> sizes;
  for (const DemoEpisode& episode : set.episodes()) sizes.insert(episode.camera_size_px);
  if (sizes.size() == 1) {
    info["camera_size_px"] = *sizes.begin();
  } else {
    std::fprintf(stderr,
                 "gos train: note: %s mixes %zu camera sizes; the checkpoint records none, so "
                 "gos eval renders at %d px unless --size says otherwise\n",
                 args.data.string().c_str(), sizes.size(), kPolicyRenderSizePx);
  }
  options.info_json = info.dump();
  return options;
}

// The schedule options whose flags were given, which a resume keeps.
ExplicitTrainerOptions GivenOptions(const std::set<std::string>& flags) {
  const auto given = [&](const char* flag) { return flags.count(flag) > 0; };
  ExplicitTrainerOptions options;
  options.epochs = given("--epochs");
  options.batch_size = given("--batch");
  options.learning_rate = given("--lr");
  options.weight_decay = given("--weight-decay");
  options.warmup_steps = given("--warmup");
  options.seed = given("--seed");
  options.augment = given("--no-augment");
  options.balance_tasks = given("--no-balance");
  options.label_sigma_cells = given("--label-sigma");
  options.advance_achieved = given("--no-advance-achieved");
  options.trainable_prefixes = given("--train-only");
  options.anchor_parts = given("--anchor-assign");
  return options;
}

void PrintRunStart(const TrainArgs& args, ModelVariant variant, const ModelConfig& config,
                   const TrainingSet& set, const std::map<std::string, int>& episodes_per_task,
                   bool resumed, const Trainer& trainer) {
  const TrainerOptions& options = trainer.options();
  std::string per_task;
  for (const auto& [task, count] : episodes_per_task) {
    per_task += (per_task.empty() ? "" : ", ") + task + " " + std::to_string(count);
  }
  std::fprintf(stderr, "gos train: %s: %zu episodes (%s), %zu samples\n",
               args.data.string().c_str(), set.episodes().size(), per_task.c_str(), set.size());
  for (const std::string& mismatch : ExpertRevisionMismatches(set.episodes())) {
    std::fprintf(stderr, "gos train: warning: %s: %s: demos of another expert than this build's\n",
                 args.data.string().c_str(), mismatch.c_str());
  }
  if (set.options().advance_achieved) {
    std::fprintf(stderr,
                 "gos train: %d --every frames whose hand had reached their keyframe are paired "
                 "with the one after it\n",
                 set.advanced_pairs());
  } else {
    std::fprintf(stderr,
                 "gos train: --every frames are paired with the keyframe they move to, reached or "
                 "not (--no-advance-achieved)\n");
  }
  if (resumed) {
    std::fprintf(stderr, "gos train: resuming %s at epoch %d, step %lld\n",
                 args.out.string().c_str(), trainer.progress().epoch,
                 static_cast<long long>(trainer.progress().step));
  }
  std::fprintf(
      stderr,
      "gos train: %s (%s, %s), %lld parameters; %d epochs x %lld steps of %d; "
      "lr %.2e, warm-up %lld, label sigma %.2f cells, %d threads%s\n",
      ModelVariantName(variant), config.name.c_str(), trainer.policy().schedule().c_str(),
      static_cast<long long>(trainer.policy().num_parameters()), options.epochs,
      static_cast<long long>(trainer.steps_per_epoch()), options.batch_size, options.learning_rate,
      static_cast<long long>(options.warmup_steps), options.label_sigma_cells, options.threads,
      args.world_size > 1 ? (", rank 0 of " + std::to_string(args.world_size)).c_str() : "");
  if (!options.trainable_prefixes.empty()) {
    std::string names;
    for (const std::string& prefix : options.trainable_prefixes)
      names += (names.empty() ? "" : ", ") + prefix;
    std::fprintf(stderr, "gos train: training only %s; every other parameter is frozen\n",
                 names.c_str());
  }
}

// One line per task: the part each keyframe's label is assigned to.
void PrintAnchorParts(const AnchorPartTable& table) {
  for (const auto& [task, parts] : table.parts) {
    std::string line;
    for (size_t k = 0; k < parts.size(); ++k) {
      line += (k ? ", " : "") + std::to_string(k) + " " + (parts[k].empty() ? "-" : parts[k]);
      const std::vector<std::string> views = table.ViewsOf(task, static_cast<int>(k));
      for (size_t v = 0; v < views.size(); ++v) line += (v ? "+" : " in ") + views[v];
    }
    std::fprintf(stderr, "gos train: anchor parts of %s: %s\n", task.c_str(), line.c_str());
  }
}

// 4. The group, the trainer, the epochs.
int Train(const TrainArgs& args, ModelVariant variant, const ModelConfig& config,
          const DataParallelOptions& parallel_options, Policy policy,
          const std::optional<LoadedCheckpoint>& resumed, TrainerOptions options, TrainingSet* set,
          const std::map<std::string, int>& episodes_per_task) {
  const bool talk = args.rank == 0;
  std::unique_ptr<DataParallel> parallel;
  if (args.world_size > 1) {
    if (talk) {
      std::fprintf(stderr, "gos train: waiting for %d ranks at %s\n", args.world_size,
                   args.master.c_str());
    }
    parallel = std::make_unique<DataParallel>(parallel_options);
    options.parallel = parallel.get();
  }
  Trainer trainer(std::move(policy), set, options);
  if (resumed) trainer.Resume(resumed->meta, args.out.string());  // refuses changed options
  if (talk) {
    PrintRunStart(args, variant, config, *set, episodes_per_task, resumed.has_value(), trainer);
  }
  const std::vector<EpochStats> epochs = trainer.Run();
  if (talk && !epochs.empty()) {
    const EpochStats& last = epochs.back();
    std::printf("gos train: %s after epoch %d: %s, %.1f samples/s\n", args.out.string().c_str(),
                last.epoch, HeadLossesText(last.mean, config.anchor_head != 0).c_str(),
                last.samples_per_s);
  }
  return 0;
}

// --init: a checkpoint of the same model and config whose weights training starts from (its
// optimizer state, schedule and epochs are not used: a fresh run, e.g. fine-tuning on more demos).
// With --init-partial the config may differ: the parameters of the same name and shape are
// copied, the rest (e.g. another decoder) start from --seed's initialisation.
Policy InitialWeights(const fs::path& path, ModelVariant variant, const ModelConfig& config,
                      bool partial, uint64_t seed, bool talk) {
  LoadedCheckpoint loaded = LoadCheckpoint(path, variant);  // InputError for another model
  if (partial) {
    Policy policy(variant, config, loaded.policy.tokenizer(), seed);
    const std::vector<std::string> fresh = CopyMatchingParameters(loaded.policy, &policy);
    if (talk) {
      std::string names;
      for (const std::string& name : fresh) {
        if (!names.empty()) names += ", ";
        names += name;
      }
      std::fprintf(stderr, "gos train: --init-partial %s: %zu parameter tensors fresh%s%s\n",
                   path.string().c_str(), fresh.size(), fresh.empty() ? "" : ": ", names.c_str());
    }
    return policy;
  }
  if (ModelConfigToJson(loaded.policy.config()) != ModelConfigToJson(config)) {
    throw InputError("--init " + path.string() + ": holds a network of config '" +
                     loaded.policy.config().name + "', not '" + config.name +
                     "' (the sizes differ)");
  }
  return std::move(loaded.policy);
}

int RunTrain(const TrainArgs& args) {
  const ModelVariant variant = ParseModelVariant(args.model);
  const ModelConfig config = LoadModelConfigFlag(args.config);
  const DataParallelOptions parallel_options = CheckParallelFlags(args);
  const std::vector<std::string> tasks = SplitTasks(args.tasks);
  const bool talk = args.rank == 0;
  if (args.resume && !args.init.empty()) {
    throw InputError("--init and --resume: a resumed run continues --out's own weights");
  }
  if (args.init_partial && args.init.empty()) {
    throw InputError("--init-partial needs --init (the checkpoint to copy parameters from)");
  }
  if (!args.init.empty() && !fs::is_regular_file(args.init)) {
    throw InputError("--init " + args.init.string() + ": no such checkpoint file");
  }
  // Flag combinations before the dataset is read.
  if (args.given.count("--anchor-view-tolerance") && args.anchor_assign != "part-views") {
    throw InputError("--anchor-view-tolerance: only with --anchor-assign part-views");
  }
  // Rank 0 writes the checkpoint: an unwritable --out fails here, not after the first epoch.
  if (args.rank == 0) CheckWritableOutputFile(args.out);
  if (!fs::is_directory(args.data)) {
    throw InputError("--data " + args.data.string() + ": no such dataset folder");
  }
  // The checkpoint at --out: continued with --resume, never overwritten without it. Loaded
  // before the data, whose pairing rule a resume takes from it.
  const std::string out_name = args.out.string();
  std::optional<LoadedCheckpoint> resumed;
  if (args.resume) {
    if (!fs::exists(args.out)) {
      throw InputError(out_name + ": no checkpoint to resume (--resume continues --out)");
    }
    resumed.emplace(LoadCheckpoint(args.out, variant));
  } else if (fs::exists(args.out)) {
    throw InputError(out_name + ": exists (pass --resume to continue it, or choose another --out)");
  }
  // A cache that outgrows the memory gets the process killed, often epochs in; say so first.
  // A warning, not an error: a dataset smaller than --cache-mb never fills it.
  if (const std::optional<int64_t> available_mib = AvailableMemoryMiB();
      talk && available_mib && args.cache_mb > *available_mib) {
    std::fprintf(stderr,
                 "gos train: warning: --cache-mb %d is more than the %lld MiB of memory available "
                 "now; a dataset that fills the cache would run out of memory (lower --cache-mb)\n",
                 args.cache_mb, static_cast<long long>(*available_mib));
  }
  TrainingSetOptions set_options;
  set_options.sample = SampleOptionsFor(variant, config);
  set_options.tasks = tasks;
  set_options.cache_bytes = static_cast<size_t>(args.cache_mb) << 20;
  set_options.advance_achieved = !args.no_advance_achieved;
  if (resumed && !args.given.count("--no-advance-achieved")) {
    TrainerOptions stored;
    ParseTrainingState(resumed->meta.training_json, out_name, &stored);
    set_options.advance_achieved = stored.advance_achieved;
  }
  TrainingSet set(args.data, set_options);
  const std::map<std::string, int> episodes_per_task = CheckTrainingSet(args, set, tasks, talk);
  TrainerOptions options = RequestedOptions(args, set, episodes_per_task);
  if (args.given.count("--anchor-assign") && config.anchor_head == 0) {
    throw InputError("--anchor-assign: config '" + config.name +
                     "' has no anchor head (anchor_head = 0)");
  }
  if (config.anchor_head != 0 && args.anchor_assign != "nearest" &&
      (!args.resume || args.given.count("--anchor-assign"))) {
    options.anchor_parts = ChooseAnchorParts(
        &set, config.translation_views, static_cast<AnchorOffsetFrame>(config.anchor_frame),
        /*episodes_per_task=*/30, /*min_share=*/0.8,
        args.anchor_assign == "part-views" ? args.anchor_view_tolerance_mm : 0);
    if (talk) PrintAnchorParts(options.anchor_parts);
  }

  if (resumed) {
    const TrainingResumePlan plan =
        PlanTrainingResume(*resumed, config, options, GivenOptions(args.given), out_name);
    options = plan.options;
    if (plan.finished()) {
      if (talk) {
        std::fprintf(stderr, "gos train: %s has trained %d of %d epochs already; nothing to do\n",
                     out_name.c_str(), plan.progress.epoch, options.epochs);
      }
      return 0;
    }
  }
  std::optional<Policy> initial;
  if (!args.init.empty() && !resumed) {
    initial.emplace(InitialWeights(args.init, variant, config, args.init_partial, args.seed, talk));
  }
  Policy policy = resumed   ? std::move(resumed->policy)
                  : initial ? std::move(*initial)
                            : Policy(variant, config, args.seed);
  return Train(args, variant, config, parallel_options, std::move(policy), resumed, options, &set,
               episodes_per_task);
}

VerbRunner AddTrainFlags(CLI::App* command) {
  const auto args = std::make_shared<TrainArgs>();
  command->add_option("--data", args->data, "dataset folder (gos demos)")->required();
  command->add_option("--model", args->model, "default, clip, vlm, sam, merge, prune or gos")
      ->capture_default_str();
  command
      ->add_option("--config", args->config,
                   NamedModelConfigList() + ", or a JSON file of config fields")
      ->capture_default_str();
  command->add_option("--out", args->out, "checkpoint to write (every epoch)")->required();
  command->add_flag("--resume", args->resume, "continue the checkpoint at --out");
  command->add_option("--init", args->init,
                      "start from this checkpoint's weights (same model and config; a fresh "
                      "optimizer and schedule: fine-tuning)");
  command->add_flag("--init-partial", args->init_partial,
                    "with --init: allow another config; copy the parameters of the same name and "
                    "shape, initialise the rest from --seed");
  command->add_option("--epochs", args->epochs, "epochs in all (with --resume: the total)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  command->add_option("--batch", args->batch, "samples per step (all ranks together)")
      ->capture_default_str()
      ->check(CLI::Range(1, 65536));
  command->add_option("--lr", args->lr, "peak learning rate (AdamW)")
      ->capture_default_str()
      ->check(CLI::Range(1e-9, 10.0));
  command->add_option("--weight-decay", args->weight_decay, "AdamW weight decay")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10.0));
  command
      ->add_option("--warmup", args->warmup,
                   "linear warm-up steps (at most a tenth of all steps), then cosine decay")
      ->capture_default_str()
      ->check(CLI::Range(int64_t{0}, int64_t{1} << 40));
  command
      ->add_option("--label-sigma", args->label_sigma,
                   "the heatmap label's Gaussian sigma, heatmap cells")
      ->capture_default_str()
      ->check(CLI::Range(0.25, 10.0));
  command->add_option("--seed", args->seed, "initialisation, shuffling, augmentation")
      ->capture_default_str();
  command->add_option("--threads", args->threads, "LibTorch threads")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  command->add_option("--tasks", args->tasks, "only these tasks, comma-separated");
  command->add_option("--train-only", args->train_only,
                      "train only the parameters whose names start so, comma-separated (e.g. "
                      "'anchor': the anchor head on a frozen network; usually with --init)");
  command
      ->add_option("--anchor-assign", args->anchor_assign,
                   "anchor-head configs: assign each label to the part whose offset is the most "
                   "constant for its keyframe, chosen from the data ('part'), to it only in the "
                   "views where that offset is near constant ('part-views'), or to the nearest "
                   "centroids ('nearest', the rule before)")
      ->capture_default_str()
      ->check(CLI::IsMember({"part", "part-views", "nearest"}));
  command
      ->add_option("--anchor-view-tolerance", args->anchor_view_tolerance_mm,
                   "with --anchor-assign part-views: a view takes the label when its constant "
                   "offset misses by at most max(this, 1.5 x the best view's), mm")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 1000.0));
  command->add_flag("--no-augment", args->no_augment, "train without augmentation");
  command->add_flag("--no-advance-achieved", args->no_advance_achieved,
                    "pair an --every frame whose hand already reached its next keyframe with that "
                    "keyframe (the rule before 2026-12-23), not with the one after it");
  command->add_flag("--no-balance", args->no_balance,
                    "visit samples uniformly (default: every task gets the same share of an "
                    "epoch)");
  command->add_flag("--no-prefetch", args->no_prefetch,
                    "load each batch on the training thread (no loader thread)");
  command->add_option("--cache-mb", args->cache_mb, "decoded samples kept in memory, MiB")
      ->capture_default_str()
      ->check(CLI::Range(0, 1 << 24));
  command->add_option("--world-size", args->world_size, "data-parallel processes")
      ->capture_default_str()
      ->check(CLI::Range(1, 4096));
  command->add_option("--rank", args->rank, "this process's rank, 0 .. world size - 1")
      ->capture_default_str()
      ->check(CLI::Range(0, 4095));
  command->add_option("--master", args->master, "HOST:PORT of rank 0's rendezvous")
      ->capture_default_str();
  return [args, command] {
    for (const CLI::Option* option : command->get_options()) {
      if (option->count() > 0) args->given.insert(option->get_name());
    }
    return RunTrain(*args);
  };
}

}  // namespace

Verb TrainVerb() {
  return {"train",
          "train a policy by imitation on a dataset folder (every task in it); a checkpoint "
          "every epoch",
          AddTrainFlags};
}

}  // namespace gos
