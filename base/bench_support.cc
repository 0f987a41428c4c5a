#include "base/bench_support.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "base/error.h"

namespace gos {

std::string CpuModelName() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line)) {
    if (line.rfind("model name", 0) == 0) {
      const size_t colon = line.find(':');
      if (colon != std::string::npos) return line.substr(colon + 2);
    }
  }
  return "unknown";
}

std::string LoadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string one, five, fifteen;
  in >> one >> five >> fifteen;
  return fifteen.empty() ? "unknown" : one + " " + five + " " + fifteen;
}

double Median(std::vector<double> values) {
  GOS_CHECK(!values.empty());
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

std::optional<int> ParsePositiveCount(const char* text) {
  if (text == nullptr || *text == '\0') return std::nullopt;
  char* end = nullptr;
  const long value = std::strtol(text, &end, 10);
  if (*end != '\0' || value < 1 || value > 1L << 20) return std::nullopt;
  return static_cast<int>(value);
}

void RefuseCommandLine(const char* program, const std::string& problem) {
  std::fprintf(stderr, "%s: %s\n", program, problem.c_str());
  std::exit(2);
}

int PositiveCountFlag(const char* program, const std::string& flag, const char* text) {
  const std::optional<int> count = ParsePositiveCount(text);
  if (!count) {
    RefuseCommandLine(program, flag + " must be a positive number, not '" + text + "'");
  }
  return *count;
}

}  // namespace gos
