// Running `gos` itself as a child process (gos table runs each row's training and evaluation
// this way): the same binary (/proc/self/exe), stdout and stderr shared, killed with its parent
// (PR_SET_PDEATHSIG), so an interrupted gos table leaves no orphan training behind.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace gos {

// Runs `gos <args...>` and waits; while it runs, `poll` (when set) is called about once a second.
// Returns the child's exit code (128 + signal when a signal ended it). Throws
// std::runtime_error when the child cannot be started.
int RunGosChild(const std::vector<std::string>& args, const std::function<void()>& poll = {});

// One gos eval sweep of a checkpoint (gos table's rows, gos recipe's stage 5).
struct EvalCommandSpec {
  std::string checkpoint, task, variant;
  int episodes = 1;
  uint64_t seed = 0;
  int camera_size_px = 192;
  int max_steps = 25;
  std::string out;
};
// "eval --checkpoint C --task T --variant V --episodes N --seed S --size PX --max-steps M
// --out F" (the arguments after "gos").
std::vector<std::string> GosEvalCommand(const EvalCommandSpec& spec);

// "gos train --data ...": the command line as a user would type it (for progress lines).
std::string GosCommandLine(const std::vector<std::string>& args);

}  // namespace gos
