// Training throughput of every model variant: forward + loss + backward + AdamW step per
// sample, on synthetic samples (the Trainer of policy/training.h on samples in memory, no
// augmentation, no data loading), and the target of issue 13 beside it: every row should train
// at >= 0.7 x gos's samples/s x (gos GFLOPs / the row's GFLOPs).
//   build/bench/policy_train_step [--config small|small_boxes|paper] [--threads 2] [--batch 16]
//                                 [--samples 48] [--models gos,sam,...] [--vlm-segments 6]
// The first epoch warms up (allocations); the second is timed. Run it at low priority on a
// shared machine (nice -n 19) and quote the load average it prints.

#include <cstdio>
#include <cstdlib>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "base/bench_support.h"
#include "base/idle_workers.h"
#include "policy/flops.h"
#include "policy/network.h"
#include "policy/training.h"

namespace {

struct Args {
  std::string config = "small";
  int threads = 2, batch = 16, samples = 48, vlm_segments = 6;
  std::vector<gos::ModelVariant> models;
};

constexpr const char* kProgram = "policy_train_step";

[[noreturn]] void Refuse(const std::string& problem) { gos::RefuseCommandLine(kProgram, problem); }

int PositiveInt(const std::string& flag, const char* text) {
  return gos::PositiveCountFlag(kProgram, flag, text);
}

Args ParseArgs(int argc, char** argv) {
  Args args;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) Refuse(flag + " needs a value (or is unknown)");
    const char* value = argv[++i];
    if (flag == "--config") {
      args.config = value;
    } else if (flag == "--threads") {
      args.threads = PositiveInt(flag, value);
    } else if (flag == "--batch") {
      args.batch = PositiveInt(flag, value);
    } else if (flag == "--samples") {
      args.samples = PositiveInt(flag, value);
    } else if (flag == "--vlm-segments") {
      args.vlm_segments = PositiveInt(flag, value);
    } else if (flag == "--models") {
      std::stringstream list(value);
      std::string name;
      while (std::getline(list, name, ',')) {
        try {
          args.models.push_back(gos::ParseModelVariant(name));
        } catch (const std::exception& error) {
          Refuse(std::string("--models: ") + error.what());
        }
      }
    } else {
      Refuse("unknown flag " + flag);
    }
  }
  if (args.models.empty())
    args.models.assign(std::begin(gos::kAllModelVariants), std::end(gos::kAllModelVariants));
  return args;
}

// Synthetic samples labelled with a target in the workspace and random rotation bins.
std::vector<gos::TrainingSample> MakeSamples(const gos::ModelConfig& config, int count,
                                             int segments_per_view) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> bin(0, config.rotation_bins - 1);
  std::vector<gos::TrainingSample> samples;
  for (int i = 0; i < count; ++i) {
    gos::TrainingSample sample;
    sample.input =
        gos::MakeSyntheticSample(config, segments_per_view, config.image_size_px, 100 + i);
    sample.target.target_W = Eigen::Vector3d(0.2 + 0.01 * (i % 10), 0.0, 0.9);
    sample.target.rotation_bins = {bin(rng), bin(rng), bin(rng)};
    sample.target.num_bins = config.rotation_bins;
    sample.target.gripper_open = i % 2 == 0;
    sample.task = "open_oven";
    samples.push_back(std::move(sample));
  }
  return samples;
}

struct Measured {
  double samples_per_s = 0, gflops = 0;
};

Measured Measure(gos::ModelVariant variant, const gos::ModelConfig& config, const Args& args) {
  const int segments = variant == gos::ModelVariant::kVlm ? args.vlm_segments : 20;
  gos::TrainerOptions options;
  options.epochs = 2;
  options.batch_size = args.batch;
  options.threads = args.threads;
  options.augment = false;
  options.balance_tasks = false;
  options.prefetch = false;
  options.progress = false;
  gos::Trainer trainer(gos::Policy(variant, config, 1), MakeSamples(config, args.samples, segments),
                       options);
  trainer.RunEpoch();  // warm-up
  Measured measured;
  measured.samples_per_s = trainer.RunEpoch().samples_per_s;
  measured.gflops = gos::CountFlops(variant, config, config.num_views, segments).total_gflops;
  return measured;
}

}  // namespace

int main(int argc, char** argv) {
  gos::SleepIdleWorkersOrRerun(argv);  // as gos does (cli/main.cc)
  const Args args = ParseArgs(argc, argv);
  gos::ModelConfig config;
  try {
    config = gos::ParseModelConfig(args.config);
  } catch (const std::exception& error) {
    Refuse(std::string("--config: ") + error.what());
  }
  std::printf("machine: %s, %u hardware threads; %d LibTorch threads; load average %s (start)\n",
              gos::CpuModelName().c_str(), std::thread::hardware_concurrency(), args.threads,
              gos::LoadAverage().c_str());
  std::printf(
      "%s config, batch %d, %d synthetic samples per epoch (20 segments per view; vlm %d)\n",
      config.name.c_str(), args.batch, args.samples, args.vlm_segments);
  std::printf("%-8s %9s %11s %11s %8s\n", "model", "GFLOPs", "samples/s", "target", "ratio");
  const Measured gos_row = Measure(gos::ModelVariant::kGos, config, args);
  for (const gos::ModelVariant variant : args.models) {
    const Measured row =
        variant == gos::ModelVariant::kGos ? gos_row : Measure(variant, config, args);
    const double target = 0.7 * gos_row.samples_per_s * gos_row.gflops / row.gflops;
    std::printf("%-8s %9.3f %11.2f %11.2f %8.2f\n", gos::ModelVariantName(variant), row.gflops,
                row.samples_per_s, target, row.samples_per_s / target);
    std::fflush(stdout);
  }
  std::printf("load average %s (end)\n", gos::LoadAverage().c_str());
  return 0;
}
