// Recording a demonstration dataset (`gos demos`): every (task, seed) episode of a sweep into one
// folder in the layout of scenes/dataset.h, resumable, in one process or in forked workers.
//
// The folder is locked (DIR/.lock, flock) for the run, so that two recordings never write the
// same episode; workers share the parent's lock. Episodes already finished on disk are skipped
// (FindFinishedEpisode). DIR/summary.json covers the whole folder, earlier runs included: it is
// rewritten after every episode and, at the end, rebuilt from what is on disk.
//
// Workers are forked before any GL context exists (Mesa does not survive a fork). Each takes
// every J-th episode still to do and writes only its own episode folders; it reports each
// finished episode on a pipe, and the parent alone tells the observer and writes summary.json.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "scenes/dataset.h"
#include "scenes/task.h"

namespace gos {

struct DatasetRecordingPlan {
  std::filesystem::path out;       // the dataset folder, created when missing
  std::vector<std::string> tasks;  // task names, as FindTask knows them
  Variant variant = Variant::kCanonical;
  int episodes = 0;  // per task: seeds first_seed .. first_seed + episodes - 1
  uint64_t first_seed = 0;
  DemoOptions options;
  int jobs = 1;  // worker processes; never more than the episodes still to record
};

// Told about the run as it goes, in the parent process.
class DatasetRecordingObserver {
 public:
  virtual ~DatasetRecordingObserver() = default;
  // Once, before the first episode is recorded: `total` episodes, `to_record` not on disk yet.
  virtual void Planned(int total, int to_record) {}
  // An episode finished in an earlier run (after Planned, before any Recorded).
  virtual void Skipped(const DemoEpisode& episode) {}
  // An episode recorded by this run, in `seconds` of its recorder's wall time.
  virtual void Recorded(const DemoEpisode& episode, double seconds) {}
};

struct DatasetRecordingReport {
  size_t episodes = 0;  // in the sweep (tasks x episodes)
  size_t recorded = 0;  // by this run
  size_t skipped = 0;   // finished in an earlier run
  int successes = 0;    // of the sweep's episodes, as on disk at the end
};

// Records the sweep into plan.out. Throws InputError for bad input (the folder cannot be made
// or locked, an episode on disk was recorded with other options), also when a worker met it;
// std::runtime_error when a worker fails otherwise (killed by a signal, a failed fork).
DatasetRecordingReport RecordDataset(const DatasetRecordingPlan& plan,
                                     DatasetRecordingObserver* observer);

}  // namespace gos
