// Checks of flag values that several verbs share; each throws InputError with a one-line message
// naming the flag.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace gos {

// --segments: parts or auto.
void CheckSegmentsFlag(const std::string& segments);

// --checkpoint or --expert: exactly one of them.
void CheckCheckpointOrExpert(const std::filesystem::path& checkpoint, bool expert);

// --task: one task's name, or "all" for every task in the paper's order (AllTasks()).
std::vector<std::string> TaskNamesOf(const std::string& task_or_all);

}  // namespace gos
