#include "base/machine_memory.h"

#include <sstream>

#include "base/error.h"
#include "base/text_file.h"

namespace gos {

std::optional<int64_t> ParseMemAvailableMiB(const std::string& meminfo_text) {
  std::istringstream lines(meminfo_text);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind("MemAvailable:", 0) != 0) continue;
    std::istringstream fields(line.substr(13));
    int64_t kib = -1;
    std::string unit;
    if (!(fields >> kib >> unit) || kib < 0 || unit != "kB") return std::nullopt;
    return kib / 1024;
  }
  return std::nullopt;
}

std::optional<int64_t> AvailableMemoryMiB() {
  try {
    return ParseMemAvailableMiB(ReadTextFile("/proc/meminfo"));
  } catch (const InputError&) {
    return std::nullopt;  // not Linux, or no /proc
  }
}

}  // namespace gos
