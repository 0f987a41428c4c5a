// The last line of gos eval and gos eval-merge: the sweep's success rate with its 95% Wilson
// interval.
#pragma once

#include <filesystem>

#include "policy/evaluation.h"

namespace gos {

// "gos <verb>: S/N episodes succeeded (R%, 95% CI L-H%), mean T s per episode -> <out>".
void PrintEvalSummary(const char* verb, const EvalResults& results,
                      const std::filesystem::path& out);

}  // namespace gos
