// Checks of flag values that several verbs share; each throws InputError with a one-line message
// naming the flag.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "policy/model_config.h"

namespace gos {

// --segments: parts or auto.
void CheckSegmentsFlag(const std::string& segments);

// --checkpoint or --expert: exactly one of them.
void CheckCheckpointOrExpert(const std::filesystem::path& checkpoint, bool expert);

// --task: one task's name, or "all" for every task in the paper's order (AllTasks()).
std::vector<std::string> TaskNamesOf(const std::string& task_or_all);

// --config: "small", "paper", or a JSON file of ModelConfig fields (missing fields: the small
// config's; the name, when not given, the file's stem).
ModelConfig LoadModelConfigFlag(const std::string& config);

}  // namespace gos
