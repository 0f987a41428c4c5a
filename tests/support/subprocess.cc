#include "tests/support/subprocess.h"

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "tests/support/temp_dir.h"

namespace gos::testing {

RunResult RunCommand(const std::string& command) {
  TempDir dir;
  const std::string err_file = (dir.path() / "stderr.txt").string();
  RunResult result;
  FILE* pipe = popen((command + " 2>" + err_file).c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buffer;
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) {
    result.stdout_text.append(buffer.data(), n);
  }
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream err(err_file);
  result.stderr_text.assign(std::istreambuf_iterator<char>(err), {});
  return result;
}

int CountLines(const std::string& text) {
  int lines = 0;
  for (char c : text) lines += (c == '\n');
  return lines;
}

void ExpectOneLineError(const RunResult& result, const std::string& fragment) {
  EXPECT_NE(result.exit_code, 0);
  EXPECT_EQ(CountLines(result.stderr_text), 1) << result.stderr_text;
  EXPECT_NE(result.stderr_text.find(fragment), std::string::npos) << result.stderr_text;
}

}  // namespace gos::testing
