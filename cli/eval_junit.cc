#include "cli/eval_junit.h"

#include <string>

#include "cli/junit_xml.h"

namespace gos {

void WriteEvalJunit(const std::filesystem::path& path, const EvalResults& results) {
  JunitSuite suite;
  suite.name = "gos eval " + results.model + (results.config.empty() ? "" : " " + results.config) +
               (results.checkpoint.empty() ? "" : " " + results.checkpoint);
  for (const EvalEpisodeResult& episode : results.episodes) {
    JunitCase test_case;
    test_case.classname = "gos.eval." + episode.task + "." + VariantName(episode.variant);
    test_case.name = "seed " + std::to_string(episode.seed);
    test_case.time_s = episode.wall_s;
    suite.time_s += episode.wall_s;
    if (!episode.success) {
      test_case.status = JunitCase::Status::kFailed;
      test_case.type = "episode failed";
      test_case.message = episode.reason;
      test_case.details = episode.task + " " + VariantName(episode.variant) + " seed " +
                          std::to_string(episode.seed) + ": " + episode.reason + " (" +
                          std::to_string(episode.steps) + " steps)";
    }
    suite.cases.push_back(test_case);
  }
  WriteJunitXml(path, "gos eval", {suite});
}

}  // namespace gos
