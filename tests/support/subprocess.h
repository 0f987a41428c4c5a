// Running a command line as a user would, for CLI tests.
#pragma once

#include <string>

namespace gos::testing {

struct RunResult {
  int exit_code = -1;  // -1 when the process did not exit normally
  std::string stdout_text;
  std::string stderr_text;
};

// Runs `command` through /bin/sh, capturing stdout and stderr separately.
RunResult RunCommand(const std::string& command);

int CountLines(const std::string& text);

// GoogleTest expectations: a non-zero exit and exactly one stderr line containing `fragment`.
void ExpectOneLineError(const RunResult& result, const std::string& fragment);

}  // namespace gos::testing
