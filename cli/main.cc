// The `gos` binary: one CLI11 subcommand per verb of cli/verbs.h, parsed, then run. Every error is
// one line on stderr and a non-zero exit (cli/verb.h); --help works on every verb.

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "base/error.h"
#include "base/idle_workers.h"
#include "base/message_text.h"
#include "cli/flag_checks.h"
#include "cli/verbs.h"

namespace gos {
namespace {

// "render, robot, ...": every verb, for the unknown-command message.
std::string VerbNames() {
  std::string names;
  for (const Verb& verb : AllVerbs()) {
    if (!names.empty()) names += ", ";
    names += verb.name;
  }
  return names;
}

bool IsVerb(const std::string& name) {
  for (const Verb& verb : AllVerbs()) {
    if (name == verb.name) return true;
  }
  return false;
}

// Parses the command line into the verbs' flags; the exit code when gos is done after it (help
// printed, or bad usage reported), nullopt when a verb is to run.
std::optional<int> Parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    std::cout << app.help("", CLI::AppFormatMode::All);
    return 0;
  } catch (const CLI::ParseError& error) {
    // CLI11 raises help for a subcommand as CallForHelp too; anything else is bad usage.
    std::fprintf(stderr, "gos: %s (see gos --help)\n", ShortenForMessage(error.what()).c_str());
    return kExitBadInput;
  }
  return std::nullopt;
}

int Run(const VerbRunner& run) {
  try {
    return run();
  } catch (const std::exception& error) {
    // Bad input (a file, a value) exits 2; a failing system (EGL, disk) exits 1.
    std::fprintf(stderr, "gos: error: %s\n", ShortenForMessage(error.what()).c_str());
    const bool bad_input = dynamic_cast<const InputError*>(&error) != nullptr ||
                           dynamic_cast<const std::invalid_argument*>(&error) != nullptr;
    return bad_input ? kExitBadInput : kExitFailure;
  }
}

int Main(int argc, char** argv) {
  CLI::App app{"GoS Studio: Panda manipulation scenes, the GoS policy, and its token views", "gos"};
  app.require_subcommand(1);
  app.fallthrough(false);
  std::vector<std::pair<const CLI::App*, VerbRunner>> commands;
  for (const Verb& verb : AllVerbs()) {
    CLI::App* command = app.add_subcommand(verb.name, verb.help);
    commands.emplace_back(command, verb.add_flags(command));
  }
  RequireDecimalIntegers(&app);
  // A clearer message than CLI11's for a verb we do not have.
  if (argc >= 2 && argv[1][0] != '-' && !IsVerb(argv[1])) {
    std::fprintf(stderr, "gos: unknown command '%s' (commands: %s; see gos --help)\n", argv[1],
                 VerbNames().c_str());
    return kExitBadInput;
  }
  if (const std::optional<int> exit_code = Parse(app, argc, argv)) return *exit_code;
  for (const auto& [command, run] : commands) {
    if (command->parsed()) return Run(run);
  }
  return kExitBadInput;
}

}  // namespace
}  // namespace gos

int main(int argc, char** argv) {
  // oneDNN (LibTorch's CPU convolutions) caches a primitive, with its scratch buffers, per
  // input shape, 1024 of them by default. The per-token decoder's batch is the number of valid
  // tokens, which differs from batch to batch: training sam (about 1,900 tokens a batch) grew
  // by ~0.5 GB a step until the kernel killed it at 22 GB. 16 shapes bound it (RSS steady at
  // ~5 GB) and cost nothing measurable; a user's own setting wins.
  setenv("ONEDNN_PRIMITIVE_CACHE_CAPACITY", "16", /*overwrite=*/0);
  gos::SleepIdleWorkersOrRerun(argv);
  return gos::Main(argc, argv);
}
