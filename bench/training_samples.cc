// How fast training samples come off a dataset folder, the part of a training step that
// policy_train_step leaves out: TrainingSet::GetBatch over the first --samples samples in
// batches of --batch, first with every sample decoded from its PNGs and segmented ("cold":
// what a first epoch, or one after a resume, does), then again from the cache ("warm"), then
// from the cache with gos train's augmentation. One pass each; figures are samples/s.
//   build/bench/training_samples --data DIR [--model gos] [--config small_anchor_yaw]
//                                [--samples 256] [--batch 16] [--loader-threads 2]
// Run it on an idle machine, or quote the load average it prints; the page cache holds the
// PNGs after the first run, so a first run also measures the disk.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <numeric>
#include <string>
#include <thread>
#include <vector>

#include "base/bench_support.h"
#include "base/idle_workers.h"
#include "policy/model_config.h"
#include "policy/training_data.h"

namespace {

struct Args {
  std::string data, model = "gos", config = "small_anchor_yaw";
  int samples = 256, batch = 16, loader_threads = 2;
};

constexpr const char* kProgram = "training_samples";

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
    if (flag == "--data") {
      args.data = value;
    } else if (flag == "--model") {
      args.model = value;
    } else if (flag == "--config") {
      args.config = value;
    } else if (flag == "--samples") {
      args.samples = PositiveInt(flag, value);
    } else if (flag == "--batch") {
      args.batch = PositiveInt(flag, value);
    } else if (flag == "--loader-threads") {
      args.loader_threads = PositiveInt(flag, value);
    } else {
      Refuse("unknown flag " + flag);
    }
  }
  if (args.data.empty()) Refuse("--data DIR is required (a gos demos folder)");
  return args;
}

// Samples/s of one pass over indices [0, count) in batches.
double Pass(gos::TrainingSet* set, size_t count, int batch,
            const gos::AugmentationOptions* augmentation) {
  const auto start = std::chrono::steady_clock::now();
  size_t served = 0;
  for (size_t first = 0; first < count; first += batch) {
    std::vector<size_t> indices(std::min(count, first + batch) - first);
    std::iota(indices.begin(), indices.end(), first);
    served += set->GetBatch(indices, augmentation, /*augmentation_seed=*/first).samples.size();
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return served / std::max(1e-9, seconds);
}

}  // namespace

int main(int argc, char** argv) {
  gos::SleepIdleWorkersOrRerun(argv);  // as gos does (cli/main.cc)
  const Args args = ParseArgs(argc, argv);
  gos::TrainingSetOptions options;
  try {
    options.sample = gos::SampleOptionsFor(gos::ParseModelVariant(args.model),
                                           gos::ParseModelConfig(args.config));
  } catch (const std::exception& error) {
    Refuse(error.what());
  }
  options.loader_threads = args.loader_threads;
  options.cache_bytes = size_t{8} << 30;
  std::printf("machine: %s, %u hardware threads; %d loader threads; load average %s (start)\n",
              gos::CpuModelName().c_str(), std::thread::hardware_concurrency(), args.loader_threads,
              gos::LoadAverage().c_str());
  try {
    gos::TrainingSet set(args.data, options);
    for (const std::string& error : set.errors())
      std::fprintf(stderr, "warning: %s\n", error.c_str());
    const size_t count = std::min<size_t>(set.size(), args.samples);
    if (count == 0) Refuse(args.data + ": no training samples");
    const gos::AugmentationOptions augmentation;  // as gos train augments (TrainerOptions)
    const double cold = Pass(&set, count, args.batch, nullptr);
    const double warm = Pass(&set, count, args.batch, nullptr);
    const double augmented = Pass(&set, count, args.batch, &augmentation);
    std::printf("%s (%s, %s): %zu of %zu samples, batches of %d\n", args.data.c_str(),
                args.model.c_str(), args.config.c_str(), count, set.size(), args.batch);
    std::printf("  cold (decode + segment): %7.1f samples/s\n", cold);
    std::printf("  warm (cache):            %7.1f samples/s\n", warm);
    std::printf("  warm + augmentation:     %7.1f samples/s\n", augmented);
    std::printf("  cache: %zu MB for %zu samples\n", set.cache_stats().bytes >> 20,
                set.cache_stats().entries);
  } catch (const std::exception& error) {
    Refuse(error.what());
  }
  std::printf("load average %s (end)\n", gos::LoadAverage().c_str());
  return 0;
}
