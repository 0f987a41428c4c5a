#include "cli/training_child.h"

#include <chrono>
#include <stdexcept>

#include "base/error.h"
#include "cli/child_process.h"
#include "policy/checkpoint.h"
#include "policy/table.h"
#include "policy/training.h"

namespace gos {

namespace fs = std::filesystem;

void RunTrainingChild(const std::vector<std::string>& command, const fs::path& checkpoint,
                      const fs::path& runs_path, int trained_epochs, const std::string& who) {
  std::vector<TrainRun> runs = ReadTrainRuns(runs_path);
  runs.push_back({trained_epochs, trained_epochs, 0.0});
  const auto start = std::chrono::steady_clock::now();
  std::error_code error;
  fs::file_time_type seen =
      fs::exists(checkpoint) ? fs::last_write_time(checkpoint, error) : fs::file_time_type::min();
  const auto record = [&] {
    if (!fs::exists(checkpoint)) return;
    const fs::file_time_type written = fs::last_write_time(checkpoint, error);
    if (error || written == seen) return;
    seen = written;
    try {
      TrainerOptions stored;
      runs.back().to_epoch = ParseTrainingState(LoadCheckpoint(checkpoint).meta.training_json,
                                                checkpoint.string(), &stored)
                                 .epoch;
    } catch (const InputError&) {
      return;  // being replaced right now: the next poll reads it
    }
    runs.back().seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    WriteTrainRuns(runs_path, runs);
  };
  const int code = RunGosChild(command, record);
  record();
  if (code != 0) {
    throw std::runtime_error(who + ": gos train exited with " + std::to_string(code));
  }
}

}  // namespace gos
