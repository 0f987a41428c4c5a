// Sections: the worker processes (fork, reports on pipes, reaping) | the dataset lock |
// RecordDataset.
#include "scenes/dataset_recording.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "base/error.h"
#include "base/file_io.h"

namespace gos {

namespace {

namespace fs = std::filesystem;

struct WorkItem {
  std::string task;
  uint64_t seed = 0;
};

// ---------------------------------------------------------------------------------------------
// Workers

std::string OneLine(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return text;
}

void WriteAll(int fd, const std::string& text) {
  size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n <= 0) ::_exit(1);  // the parent is gone
    written += static_cast<size_t>(n);
  }
}

// A worker: records items[todo[i]] for i = worker, worker + jobs, ...; one line per episode
// ("done INDEX SECONDS") or one error line ("error input|system MESSAGE"). Never returns.
[[noreturn]] void RunWorker(int fd, const DatasetRecordingPlan& plan,
                            const std::vector<WorkItem>& items, const std::vector<size_t>& todo,
                            int worker, int jobs) {
  ::signal(SIGPIPE, SIG_IGN);
  try {
    DemoRecorder recorder(plan.out, plan.options);
    for (size_t i = worker; i < todo.size(); i += jobs) {
      const WorkItem& item = items[todo[i]];
      const RecordResult result = recorder.Record(item.task, plan.variant, item.seed);
      WriteAll(fd, "done " + std::to_string(todo[i]) + " " + std::to_string(result.seconds) + "\n");
    }
  } catch (const InputError& error) {
    WriteAll(fd, "error input " + OneLine(error.what()) + "\n");
    ::_exit(1);
  } catch (const std::exception& error) {
    WriteAll(fd, "error system " + OneLine(error.what()) + "\n");
    ::_exit(1);
  }
  ::_exit(0);
}

struct Worker {
  pid_t pid = -1;
  int fd = -1;  // the read end of its pipe; -1 once closed
  std::string buffer;
};

// The workers of one run, forked by the constructor. The first error stops the others (our own
// children only) and is thrown by Finish(); later ones are dropped.
class WorkerPool {
 public:
  WorkerPool(const DatasetRecordingPlan& plan, const std::vector<WorkItem>& items,
             const std::vector<size_t>& todo, int jobs)
      : items_(items), workers_(jobs) {
    std::fflush(stdout);
    std::fflush(stderr);
    for (int w = 0; w < jobs; ++w) {
      int fds[2];
      if (::pipe(fds) != 0) throw std::runtime_error("cannot create a pipe for the workers");
      const pid_t pid = ::fork();
      if (pid < 0) throw std::runtime_error("cannot fork a worker process");
      if (pid == 0) {
        ::close(fds[0]);
        for (int other = 0; other < w; ++other) ::close(workers_[other].fd);
        RunWorker(fds[1], plan, items, todo, w, jobs);
      }
      ::close(fds[1]);
      workers_[w].pid = pid;
      workers_[w].fd = fds[0];
    }
  }

  // Reads the workers' reports until every pipe has closed; on_done(item index, seconds) runs
  // for every finished episode.
  void Collect(const std::function<void(size_t, double)>& on_done) {
    int open_pipes = static_cast<int>(workers_.size());
    while (open_pipes > 0) {
      std::vector<pollfd> polls;
      std::vector<Worker*> polled;
      for (Worker& worker : workers_) {
        if (worker.fd < 0) continue;
        polls.push_back({worker.fd, POLLIN, 0});
        polled.push_back(&worker);
      }
      if (::poll(polls.data(), polls.size(), -1) < 0) {
        if (errno == EINTR) continue;
        throw std::runtime_error("poll failed while waiting for the workers");
      }
      for (size_t p = 0; p < polls.size(); ++p) {
        if (!(polls[p].revents & (POLLIN | POLLHUP | POLLERR))) continue;
        if (!ReadReports(polled[p], on_done)) --open_pipes;
      }
    }
  }

  // Waits for every worker, then throws the run's first error, if any.
  void Finish() {
    for (size_t w = 0; w < workers_.size(); ++w) {
      const Worker& worker = workers_[w];
      int status = 0;
      if (::waitpid(worker.pid, &status, 0) != worker.pid) continue;
      if (WIFSIGNALED(status)) {
        Fail("worker " + std::to_string(w) + " (pid " + std::to_string(worker.pid) +
                 ") was killed by signal " + std::to_string(WTERMSIG(status)) +
                 "; rerun to finish the unfinished episodes",
             false);
      } else if (WEXITSTATUS(status) != 0) {
        Fail("worker " + std::to_string(w) + " exited with status " +
                 std::to_string(WEXITSTATUS(status)),
             false);
      }
    }
    if (error_message_.empty()) return;
    if (error_is_input_) throw InputError(error_message_);
    throw std::runtime_error(error_message_);
  }

 private:
  // Reads what the worker wrote and handles each whole line; false once its pipe has closed.
  bool ReadReports(Worker* worker, const std::function<void(size_t, double)>& on_done) {
    char chunk[4096];
    const ssize_t n = ::read(worker->fd, chunk, sizeof(chunk));
    if (n > 0) {
      worker->buffer.append(chunk, static_cast<size_t>(n));
      size_t newline;
      while ((newline = worker->buffer.find('\n')) != std::string::npos) {
        const std::string line = worker->buffer.substr(0, newline);
        worker->buffer.erase(0, newline + 1);
        HandleLine(line, on_done);
      }
      return true;
    }
    if (n < 0 && errno == EINTR) return true;
    ::close(worker->fd);
    worker->fd = -1;
    return false;
  }

  void HandleLine(const std::string& line, const std::function<void(size_t, double)>& on_done) {
    if (line.rfind("done ", 0) == 0) {
      size_t index = 0;
      double seconds = 0;
      if (std::sscanf(line.c_str(), "done %zu %lf", &index, &seconds) == 2 &&
          index < items_.size()) {
        on_done(index, seconds);
        return;
      }
    } else if (line.rfind("error input ", 0) == 0) {
      return Fail(line.substr(12), true);
    } else if (line.rfind("error system ", 0) == 0) {
      return Fail(line.substr(13), false);
    }
    Fail("bad report from a worker: " + line, false);
  }

  void Fail(const std::string& message, bool input) {
    if (!error_message_.empty()) return;
    error_message_ = message;
    error_is_input_ = input;
    for (const Worker& worker : workers_) {
      if (worker.pid > 0) ::kill(worker.pid, SIGTERM);  // our own children only
    }
  }

  const std::vector<WorkItem>& items_;
  std::vector<Worker> workers_;
  std::string error_message_;
  bool error_is_input_ = false;
};

// ---------------------------------------------------------------------------------------------
// The dataset lock

// Holds an exclusive lock on DIR/.lock for the run, so that two recordings never write the
// same episode (workers share the parent's lock).
class DatasetLock {
 public:
  explicit DatasetLock(const fs::path& dir) {
    const fs::path file = dir / ".lock";
    fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw InputError(file.string() + ": cannot open the dataset lock");
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      throw InputError(dir.string() + ": another gos demos is writing this dataset");
    }
  }
  ~DatasetLock() { ::close(fd_); }
  DatasetLock(const DatasetLock&) = delete;
  DatasetLock& operator=(const DatasetLock&) = delete;

 private:
  int fd_ = -1;
};

// ---------------------------------------------------------------------------------------------
// RecordDataset

DatasetSummary SummaryOnDisk(const fs::path& root) {
  DatasetSummary summary;
  for (const DemoEpisode& episode : DatasetReader(root).ListEpisodes().episodes) {
    summary.Set(episode);
  }
  return summary;
}

// Records items[todo...] in this process or in `jobs` workers, keeping summary.json current.
void RecordEpisodes(const DatasetRecordingPlan& plan, const std::vector<WorkItem>& items,
                    const std::vector<size_t>& todo, int jobs, DatasetSummary* summary,
                    DatasetRecordingObserver* observer) {
  if (jobs == 1) {
    DemoRecorder recorder(plan.out, plan.options);
    for (size_t i : todo) {
      const RecordResult result = recorder.Record(items[i].task, plan.variant, items[i].seed);
      summary->Set(result.episode);
      WriteDatasetSummary(plan.out, *summary);
      observer->Recorded(result.episode, result.seconds);
    }
    return;
  }
  WorkerPool workers(plan, items, todo, jobs);
  workers.Collect([&](size_t i, double seconds) {
    const DemoEpisode episode = DatasetReader::LoadEpisode(
        EpisodeDir(plan.out, items[i].task, plan.variant, items[i].seed));
    summary->Set(episode);
    WriteDatasetSummary(plan.out, *summary);
    observer->Recorded(episode, seconds);
  });
  workers.Finish();
}

}  // namespace

DatasetRecordingReport RecordDataset(const DatasetRecordingPlan& plan,
                                     DatasetRecordingObserver* observer) {
  DatasetRecordingObserver silent;
  if (observer == nullptr) observer = &silent;
  CreateOutputDirectory(plan.out);
  const DatasetLock lock(plan.out);
  std::vector<WorkItem> items;
  for (const std::string& task : plan.tasks) {
    for (int i = 0; i < plan.episodes; ++i) items.push_back({task, plan.first_seed + i});
  }
  DatasetSummary summary = SummaryOnDisk(plan.out);
  std::vector<size_t> todo;
  std::vector<DemoEpisode> finished;
  for (size_t i = 0; i < items.size(); ++i) {
    if (auto episode = FindFinishedEpisode(plan.out, items[i].task, plan.variant, items[i].seed,
                                           plan.options)) {
      finished.push_back(std::move(*episode));
    } else {
      todo.push_back(i);
    }
  }
  observer->Planned(static_cast<int>(items.size()), static_cast<int>(todo.size()));
  for (const DemoEpisode& episode : finished) {
    summary.Set(episode);
    observer->Skipped(episode);
  }
  WriteDatasetSummary(plan.out, summary);

  const int jobs = std::max(1, std::min<int>(plan.jobs, static_cast<int>(todo.size())));
  RecordEpisodes(plan, items, todo, jobs, &summary, observer);
  // Rebuilt from what is on disk, so that it is exact whatever the workers did.
  WriteDatasetSummary(plan.out, SummaryOnDisk(plan.out));

  DatasetRecordingReport report;
  report.episodes = items.size();
  report.recorded = todo.size();
  report.skipped = finished.size();
  for (const WorkItem& item : items) {
    report.successes +=
        DatasetReader::LoadMeta(EpisodeDir(plan.out, item.task, plan.variant, item.seed)).success;
  }
  return report;
}

}  // namespace gos
