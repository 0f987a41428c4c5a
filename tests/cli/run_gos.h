// Runs the real `gos` binary (GOS_BINARY, set for gos_cli_tests) as a user would.
#pragma once

#include <string>

#include "tests/support/subprocess.h"

namespace gos::testing {

// `env` is an optional environment prefix, e.g. "GOS_ASSET_DIR=/nowhere".
inline RunResult RunGos(const std::string& args, const std::string& env = "") {
  return RunCommand(env + " " + GOS_BINARY + " " + args);
}

}  // namespace gos::testing
