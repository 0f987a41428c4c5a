// gos eval --junit: the episodes of a results file as JUnit test cases (cli/junit_xml.h), one
// per episode, a failed episode a <failure> with its reason, so that a CI system lists them.
// gos eval's exit code is unchanged (a failed episode is a result, not an error).
#pragma once

#include <filesystem>

#include "policy/evaluation.h"

namespace gos {

// classname "gos.eval.<task>.<variant>", name "seed <N>", time the episode's wall time.
void WriteEvalJunit(const std::filesystem::path& path, const EvalResults& results);

}  // namespace gos
