// One `gos` verb: its name, its help line, and the function that adds its flags and returns what
// runs it. Every verb is listed once, in cli/verbs.cc (a self-registering static object would be
// dropped from the static library by the linker); cli/main.cc makes one CLI11 subcommand per verb.
//
// Errors, the same for every verb: bad input (a flag, a file) throws InputError or
// std::invalid_argument and exits kExitBadInput, as CLI11's parse errors do; any other failure
// (EGL, the disk) exits kExitFailure; each is one line on stderr. A result that is not a success (a
// failed episode) is not an error: exit 0.
#pragma once

#include <functional>

namespace CLI {
class App;
}  // namespace CLI

namespace gos {

inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;

// Runs the verb with the flag values parsed into it; returns the exit code.
using VerbRunner = std::function<int()>;

struct Verb {
  const char* name;  // the subcommand, e.g. "eval-merge"
  const char* help;  // one line, for gos --help
  // Adds the verb's flags (and its own subcommands) to `command`, the subcommand made for it, and
  // returns its runner, which reads the values those flags are parsed into.
  VerbRunner (*add_flags)(CLI::App* command);
};

}  // namespace gos
