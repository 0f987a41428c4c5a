// Tokens per view each segment source gives on real (rendered) scenes: the mean over the views
// of samples spread over a dataset, per task and overall. vlm's cost depends on it (its FLOPs
// are counted at this mean in `gos table`); docs/POLICY.md quotes the figures.
//   build/bench/tokens_per_view DATA [SAMPLES_PER_TASK]   (default 12)
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "policy/flops.h"
#include "policy/training_data.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: tokens_per_view DATA [SAMPLES_PER_TASK]\n");
    return 2;
  }
  const int per_task = argc > 2 ? std::atoi(argv[2]) : 12;
  if (per_task < 1) {
    std::fprintf(stderr, "tokens_per_view: SAMPLES_PER_TASK must be a positive number\n");
    return 2;
  }
  const gos::ModelConfig config = gos::SmallConfig();
  std::printf("%s: up to %d samples per task, max_segments %d, image %d px\n", argv[1], per_task,
              config.max_segments, config.image_size_px);
  std::printf("%-8s %-22s %8s %8s %14s\n", "model", "task", "samples", "views", "tokens/view");
  for (const gos::ModelVariant variant : {gos::ModelVariant::kVlm, gos::ModelVariant::kSam}) {
    gos::TrainingSetOptions options;
    options.sample = gos::SampleOptionsFor(variant, config);
    options.cache_bytes = 0;
    try {
      gos::TrainingSet set(argv[1], options);
      std::map<std::string, std::vector<size_t>> by_task;
      for (size_t i = 0; i < set.size(); ++i) {
        by_task[set.episodes()[set.entry(i).episode].task].push_back(i);
      }
      double all_tokens = 0;
      int all_views = 0;
      for (const auto& [task, indices] : by_task) {
        const size_t count = std::min<size_t>(indices.size(), per_task);
        double tokens = 0;
        int views = 0;
        for (size_t k = 0; k < count; ++k) {
          const auto sample = set.Get(indices[k * indices.size() / count]);
          for (const gos::PolicyView& view : sample->input.views) {
            tokens += view.segments.size();
            ++views;
          }
        }
        std::printf("%-8s %-22s %8zu %8d %14.2f\n", gos::ModelVariantName(variant), task.c_str(),
                    count, views, views ? tokens / views : 0.0);
        std::fflush(stdout);
        all_tokens += tokens;
        all_views += views;
      }
      std::printf("%-8s %-22s %8s %8d %14.2f  (%.3f GFLOPs small at the rounded mean)\n",
                  gos::ModelVariantName(variant), "all", "", all_views,
                  all_views ? all_tokens / all_views : 0.0,
                  gos::CountFlops(variant, config, config.num_views,
                                  all_views ? static_cast<int>(all_tokens / all_views + 0.5) : 0)
                      .total_gflops);
    } catch (const std::exception& error) {
      std::fprintf(stderr, "tokens_per_view: %s\n", error.what());
      return 2;
    }
  }
  return 0;
}
