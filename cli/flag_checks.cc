#include "cli/flag_checks.h"

#include <fstream>
#include <iterator>

#include "base/error.h"
#include "policy/checkpoint.h"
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

ModelConfig LoadModelConfigFlag(const std::string& config_flag) {
  if (config_flag == "small" || config_flag == "paper") return ParseModelConfig(config_flag);
  if (!std::filesystem::is_regular_file(config_flag)) {
    throw InputError("--config: '" + config_flag + "' is neither small, paper nor a JSON file");
  }
  std::ifstream in(config_flag);
  const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ModelConfig config = ModelConfigFromJson(json, config_flag);
  if (config.name.empty()) config.name = std::filesystem::path(config_flag).stem().string();
  return config;
}

}  // namespace gos
