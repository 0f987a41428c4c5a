#include "cli/child_process.h"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace gos {

int RunGosChild(const std::vector<std::string>& args, const std::function<void()>& poll) {
  std::vector<std::string> argv_text = {"gos"};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& arg : argv_text) argv.push_back(arg.data());
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("cannot start gos: ") + std::strerror(errno));
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(137);  // the parent died before prctl
    ::execv("/proc/self/exe", argv.data());
    ::_exit(127);
  }
  int status = 0;
  while (true) {
    const pid_t done = ::waitpid(pid, &status, poll ? WNOHANG : 0);
    if (done == pid) break;
    if (done < 0 && errno != EINTR) {
      throw std::runtime_error(std::string("waiting for gos: ") + std::strerror(errno));
    }
    if (poll && done == 0) {
      poll();
      ::usleep(1000 * 1000);
    }
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 1;
}

std::string GosCommandLine(const std::vector<std::string>& args) {
  std::string line = "gos";
  for (const std::string& arg : args) line += " " + arg;
  return line;
}

std::vector<std::string> GosEvalCommand(const EvalCommandSpec& spec) {
  return {"eval",
          "--checkpoint",
          spec.checkpoint,
          "--task",
          spec.task,
          "--variant",
          spec.variant,
          "--episodes",
          std::to_string(spec.episodes),
          "--seed",
          std::to_string(spec.seed),
          "--size",
          std::to_string(spec.camera_size_px),
          "--max-steps",
          std::to_string(spec.max_steps),
          "--out",
          spec.out};
}

}  // namespace gos
