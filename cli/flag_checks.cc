#include "cli/flag_checks.h"

#include "base/error.h"
#include "scenes/task.h"

namespace gos {

void CheckSegmentsFlag(const std::string& segments) {
  if (segments != "parts" && segments != "auto") {
    throw InputError("--segments: unknown source '" + segments + "' (known: parts, auto)");
  }
}

void CheckCheckpointOrExpert(const std::filesystem::path& checkpoint, bool expert) {
  if (checkpoint.empty() == !expert) {
    throw InputError("give exactly one of --checkpoint and --expert");
  }
}

std::vector<std::string> TaskNamesOf(const std::string& task_or_all) {
  std::vector<std::string> tasks;
  if (task_or_all == "all") {
    for (const auto& task : AllTasks()) tasks.push_back(task->name());
  } else {
    tasks.push_back(FindTask(task_or_all)->name());
  }
  return tasks;
}

}  // namespace gos
