// gos demos: records expert demonstrations into a dataset folder (scenes/dataset.h), in one
// process or in --jobs worker processes; and gos render --task: a task's first observation.
//
// Workers are forked before any GL context exists (Mesa does not survive a fork). Each takes
// every J-th episode still to do and writes only its own episode folders; it reports each
// finished episode on a pipe, and the parent alone prints progress and writes summary.json.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/duration_text.h"
#include "base/error.h"
#include "base/file_io.h"
#include "engine/renderer.h"
#include "scenes/dataset.h"
#include "scenes/observation_io.h"
#include "scenes/task_scene.h"
#include "studio/commands.h"

namespace gos {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct WorkItem {
  std::string task;
  uint64_t seed = 0;
};

// One stderr line per episode, with the elapsed time and an ETA from the episodes recorded so
// far in this run (skipped ones cost nothing).
class Progress {
 public:
  Progress(int total, int to_record) : total_(total), to_record_(to_record), start_(Clock::now()) {}

  void Skipped(const DemoEpisode& episode) {
    ++done_;
    std::fprintf(stderr, "gos demos: [%d/%d] %s %s seed %llu: skipped (finished earlier, %s)\n",
                 done_, total_, episode.task.c_str(), VariantName(episode.variant),
                 static_cast<unsigned long long>(episode.seed),
                 episode.success ? "success" : "failure");
  }

  void Recorded(const DemoEpisode& episode, double seconds) {
    ++done_;
    ++recorded_;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    const double eta = elapsed / recorded_ * (to_record_ - recorded_);
    const std::string outcome = episode.success ? "success" : "FAILURE (" + episode.reason + ")";
    std::fprintf(stderr,
                 "gos demos: [%d/%d] %s %s seed %llu: %s, %zu keyframes, %.1f s; elapsed %s, "
                 "ETA %s\n",
                 done_, total_, episode.task.c_str(), VariantName(episode.variant),
                 static_cast<unsigned long long>(episode.seed), outcome.c_str(),
                 episode.keyframes.size(), seconds, FormatDuration(elapsed).c_str(),
                 FormatDuration(eta).c_str());
  }

  double elapsed_s() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  int total_;
  int to_record_;
  int done_ = 0;
  int recorded_ = 0;
  Clock::time_point start_;
};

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
[[noreturn]] void RunWorker(int fd, const fs::path& out, const DemoOptions& options,
                            Variant variant, const std::vector<WorkItem>& items,
                            const std::vector<size_t>& todo, int worker, int jobs) {
  ::signal(SIGPIPE, SIG_IGN);
  try {
    DemoRecorder recorder(out, options);
    for (size_t i = worker; i < todo.size(); i += jobs) {
      const WorkItem& item = items[todo[i]];
      const RecordResult result = recorder.Record(item.task, variant, item.seed);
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

// Forks the workers and collects their reports; on_done(item index, seconds) runs in the
// parent for every finished episode. Throws the first worker error.
void RunWorkers(const fs::path& out, const DemoOptions& options, Variant variant,
                const std::vector<WorkItem>& items, const std::vector<size_t>& todo, int jobs,
                const std::function<void(size_t, double)>& on_done) {
  struct Worker {
    pid_t pid = -1;
    int fd = -1;
    std::string buffer;
  };
  std::vector<Worker> workers(jobs);
  std::fflush(stdout);
  std::fflush(stderr);
  for (int w = 0; w < jobs; ++w) {
    int fds[2];
    if (::pipe(fds) != 0) throw std::runtime_error("cannot create a pipe for the workers");
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error("cannot fork a worker process");
    if (pid == 0) {
      ::close(fds[0]);
      for (int other = 0; other < w; ++other) ::close(workers[other].fd);
      RunWorker(fds[1], out, options, variant, items, todo, w, jobs);
    }
    ::close(fds[1]);
    workers[w].pid = pid;
    workers[w].fd = fds[0];
  }

  std::string error_message;
  bool error_is_input = false;
  const auto fail = [&](const std::string& message, bool input) {
    if (!error_message.empty()) return;
    error_message = message;
    error_is_input = input;
    for (const Worker& worker : workers) {
      if (worker.pid > 0) ::kill(worker.pid, SIGTERM);  // our own children only
    }
  };
  const auto handle_line = [&](const std::string& line) {
    if (line.rfind("done ", 0) == 0) {
      size_t index = 0;
      double seconds = 0;
      if (std::sscanf(line.c_str(), "done %zu %lf", &index, &seconds) == 2 &&
          index < items.size()) {
        on_done(index, seconds);
        return;
      }
    } else if (line.rfind("error input ", 0) == 0) {
      return fail(line.substr(12), true);
    } else if (line.rfind("error system ", 0) == 0) {
      return fail(line.substr(13), false);
    }
    fail("bad report from a worker: " + line, false);
  };

  int open_pipes = jobs;
  while (open_pipes > 0) {
    std::vector<pollfd> polls;
    std::vector<int> which;
    for (int w = 0; w < jobs; ++w) {
      if (workers[w].fd >= 0) {
        polls.push_back({workers[w].fd, POLLIN, 0});
        which.push_back(w);
      }
    }
    if (::poll(polls.data(), polls.size(), -1) < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("poll failed while waiting for the workers");
    }
    for (size_t p = 0; p < polls.size(); ++p) {
      if (!(polls[p].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      Worker& worker = workers[which[p]];
      char chunk[4096];
      const ssize_t n = ::read(worker.fd, chunk, sizeof(chunk));
      if (n > 0) {
        worker.buffer.append(chunk, static_cast<size_t>(n));
        size_t newline;
        while ((newline = worker.buffer.find('\n')) != std::string::npos) {
          const std::string line = worker.buffer.substr(0, newline);
          worker.buffer.erase(0, newline + 1);
          handle_line(line);
        }
      } else if (n == 0 || errno != EINTR) {
        ::close(worker.fd);
        worker.fd = -1;
        --open_pipes;
      }
    }
  }
  for (int w = 0; w < jobs; ++w) {
    int status = 0;
    if (::waitpid(workers[w].pid, &status, 0) != workers[w].pid) continue;
    if (WIFSIGNALED(status)) {
      fail("worker " + std::to_string(w) + " (pid " + std::to_string(workers[w].pid) +
               ") was killed by signal " + std::to_string(WTERMSIG(status)) +
               "; rerun to finish the unfinished episodes",
           false);
    } else if (WEXITSTATUS(status) != 0) {
      fail("worker " + std::to_string(w) + " exited with status " +
               std::to_string(WEXITSTATUS(status)),
           false);
    }
  }
  if (!error_message.empty()) {
    if (error_is_input) throw InputError(error_message);
    throw std::runtime_error(error_message);
  }
}

// Holds an exclusive lock on DIR/.lock for the run, so that two `gos demos` never write the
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

}  // namespace

int RunDemos(const DemosArgs& args) {
  std::vector<std::string> tasks;
  if (args.task == "all") {
    for (const auto& task : AllTasks()) tasks.push_back(task->name());
  } else {
    tasks.push_back(FindTask(args.task)->name());
  }
  const Variant variant = ParseVariant(args.variant);
  if (args.episodes < 1) throw InputError("--episodes must be at least 1");
  CreateOutputDirectory(args.out);
  const DatasetLock lock(args.out);
  DemoOptions options;
  options.camera_size_px = args.size_px;
  options.every = args.every;

  std::vector<WorkItem> items;
  for (const std::string& task : tasks) {
    for (int i = 0; i < args.episodes; ++i) items.push_back({task, args.seed + i});
  }
  // The summary covers the whole folder, earlier runs included.
  DatasetSummary summary;
  for (const DemoEpisode& episode : DatasetReader(args.out).ListEpisodes().episodes) {
    summary.Set(episode);
  }
  std::vector<size_t> todo;
  std::vector<DemoEpisode> finished;
  for (size_t i = 0; i < items.size(); ++i) {
    if (auto episode =
            FindFinishedEpisode(args.out, items[i].task, variant, items[i].seed, options)) {
      finished.push_back(std::move(*episode));
    } else {
      todo.push_back(i);
    }
  }
  Progress progress(static_cast<int>(items.size()), static_cast<int>(todo.size()));
  for (const DemoEpisode& episode : finished) {
    summary.Set(episode);
    progress.Skipped(episode);
  }
  WriteDatasetSummary(args.out, summary);

  const int jobs = std::max(1, std::min<int>(args.jobs, static_cast<int>(todo.size())));
  if (jobs == 1) {
    DemoRecorder recorder(args.out, options);
    for (size_t i : todo) {
      const RecordResult result = recorder.Record(items[i].task, variant, items[i].seed);
      summary.Set(result.episode);
      WriteDatasetSummary(args.out, summary);
      progress.Recorded(result.episode, result.seconds);
    }
  } else {
    RunWorkers(args.out, options, variant, items, todo, jobs, [&](size_t i, double seconds) {
      const DemoEpisode episode =
          DatasetReader::LoadEpisode(EpisodeDir(args.out, items[i].task, variant, items[i].seed));
      summary.Set(episode);
      WriteDatasetSummary(args.out, summary);
      progress.Recorded(episode, seconds);
    });
  }
  // Merge: rebuilt from what is on disk, so that it is exact whatever the workers did.
  DatasetSummary merged;
  for (const DemoEpisode& episode : DatasetReader(args.out).ListEpisodes().episodes) {
    merged.Set(episode);
  }
  WriteDatasetSummary(args.out, merged);

  int successes = 0;
  for (const WorkItem& item : items) {
    successes +=
        DatasetReader::LoadMeta(EpisodeDir(args.out, item.task, variant, item.seed)).success;
  }
  std::printf("gos demos: %zu episodes (%zu recorded, %zu skipped), %d successful, in %s -> %s\n",
              items.size(), todo.size(), finished.size(), successes,
              FormatDuration(progress.elapsed_s()).c_str(), args.out.c_str());
  return 0;
}

int RunRenderTask(const RenderArgs& args) {
  SceneOptions options;
  options.camera_size_px = args.size_px;
  options.robot_urdf = args.robot_urdf;
  options.robot_root = args.robot_root;
  const TaskScene task_scene =
      MakeTaskScene(args.task, ParseVariant(args.variant), args.seed, options);
  const Scene& scene = *task_scene.scene;
  const std::unique_ptr<Renderer> renderer = Renderer::Create(scene.render_model());
  RenderPose pose;
  scene.CalcRenderPose(&pose);
  const std::vector<Camera> cameras = scene.Cameras();
  std::vector<RgbdFrame> frames;
  renderer->Render(pose, cameras, &frames);
  WriteObservation(args.out, cameras, frames, *scene.render_model());
  std::printf("gos render: %s %s seed %llu (\"%s\"), %zu cameras at %dx%d px -> %s\n",
              args.task.c_str(), args.variant.c_str(), static_cast<unsigned long long>(args.seed),
              task_scene.episode.language_goal.c_str(), cameras.size(), args.size_px, args.size_px,
              args.out.c_str());
  return 0;
}

}  // namespace gos
