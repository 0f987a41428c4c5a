// Forward time and FLOPs of every model variant in both configs, one sample of 6 views x 20
// segments, on this machine:
//   build/bench/policy_forward [THREADS]
// (`gos bench --policy` gives the gos / sam pair of the small config as JSON.)
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "base/bench_support.h"
#include "base/idle_workers.h"
#include "policy/flops.h"
#include "policy/network.h"

int main(int argc, char** argv) {
  gos::SleepIdleWorkersOrRerun(argv);  // as gos does (cli/main.cc)
  const int threads = argc > 1 ? std::atoi(argv[1]) : 2;
  if (threads < 1) {
    std::fprintf(stderr, "policy_forward: THREADS must be a positive number\n");
    return 2;
  }
  std::printf("machine: %s, %u hardware threads; %d LibTorch threads\n",
              gos::CpuModelName().c_str(), std::thread::hardware_concurrency(), threads);
  std::printf("%-6s %-8s %12s %12s %10s\n", "config", "model", "median ms", "min ms", "GFLOPs");
  for (const gos::ModelConfig& config : {gos::SmallConfig(), gos::PaperConfig()}) {
    for (const gos::ModelVariant variant : gos::kAllModelVariants) {
      const gos::PolicyBenchResult result =
          gos::BenchPolicyForward(variant, config, config.name == "small" ? 40 : 5, threads);
      std::printf("%-6s %-8s %12.2f %12.2f %10.3f\n", config.name.c_str(), result.model.c_str(),
                  result.median_ms, result.min_ms, gos::CountFlops(variant, config).total_gflops);
      std::fflush(stdout);
    }
  }
  return 0;
}
