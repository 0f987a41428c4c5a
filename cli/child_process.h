// Running `gos` itself as a child process (gos table runs each row's training and evaluation
// this way): the same binary (/proc/self/exe), stdout and stderr shared, killed with its parent
// (PR_SET_PDEATHSIG), so an interrupted gos table leaves no orphan training behind.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace gos {

// Runs `gos <args...>` and waits; while it runs, `poll` (when set) is called about once a second.
// Returns the child's exit code (128 + signal when a signal ended it). Throws
// std::runtime_error when the child cannot be started.
int RunGosChild(const std::vector<std::string>& args, const std::function<void()>& poll = {});

// "gos train --data ...": the command line as a user would type it (for progress lines).
std::string GosCommandLine(const std::vector<std::string>& args);

}  // namespace gos
