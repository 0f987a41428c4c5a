// A `gos train` child process whose wall time is recorded after every epoch's checkpoint (gos
// table's rows, gos recipe's training stages): each process appends a TrainRun (policy/table.h)
// to a runs file, so an interrupted run keeps the time of the epochs it saved.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace gos {

// Runs `gos <command...>` (a gos train writing `checkpoint`, which held `trained_epochs`
// epochs before it) and updates `runs_path` whenever a new checkpoint lands. Throws
// std::runtime_error("<who>: gos train exited with N") when the child fails.
void RunTrainingChild(const std::vector<std::string>& command,
                      const std::filesystem::path& checkpoint,
                      const std::filesystem::path& runs_path, int trained_epochs,
                      const std::string& who);

}  // namespace gos
