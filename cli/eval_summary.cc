#include "cli/eval_summary.h"

#include <cstdio>

namespace gos {

void PrintEvalSummary(const char* verb, const EvalResults& results,
                      const std::filesystem::path& out) {
  const SuccessStats overall = Aggregate(results.episodes);
  std::printf(
      "gos %s: %d/%d episodes succeeded (%.1f%%, 95%% CI %.1f-%.1f%%), mean %.2f s per "
      "episode -> %s\n",
      verb, overall.successes, overall.episodes, 100 * overall.success_rate, 100 * overall.ci95_low,
      100 * overall.ci95_high, overall.mean_wall_s, out.c_str());
}

}  // namespace gos
