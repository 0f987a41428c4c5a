// gos snapshot: a trace file (gos infer --trace, gos record) -> one self-contained HTML page
// (studio/snapshot.h).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>

#include <CLI/CLI.hpp>

#include "base/error.h"
#include "cli/output_paths.h"
#include "cli/verbs.h"
#include "policy/trace.h"
#include "studio/snapshot.h"

namespace gos {
namespace {

struct SnapshotArgs {
  std::filesystem::path trace;  // a trace file (gos infer --trace, gos record)
  std::filesystem::path out;    // the HTML file
};

int RunSnapshot(const SnapshotArgs& args) {
  CheckWritableOutputFile(args.out);
  // --out naming the trace itself (or a link to it) would overwrite the input with the page.
  std::error_code same_error;
  if (std::filesystem::equivalent(args.trace, args.out, same_error)) {
    throw InputError("--out " + args.out.string() + ": is the trace " + args.trace.string() +
                     " itself (it would be overwritten)");
  }
  const EpisodeTrace trace = ReadTrace(args.trace);
  WriteSnapshot(args.out, trace);
  std::error_code error;
  const auto bytes = std::filesystem::file_size(args.out, error);
  std::printf("gos snapshot: %zu steps, %zu views -> %s (%.2f MB)\n", trace.steps.size(),
              trace.steps.front().views.size(), args.out.c_str(),
              error ? 0.0 : static_cast<double>(bytes) / 1e6);
  return 0;
}

VerbRunner AddSnapshotFlags(CLI::App* command) {
  const auto args = std::make_shared<SnapshotArgs>();
  command->add_option("--trace", args->trace, "trace JSON (gos infer, gos record)")->required();
  command->add_option("--out", args->out, "HTML file to write")->required();
  return [args] { return RunSnapshot(*args); };
}

}  // namespace

Verb SnapshotVerb() {
  return {"snapshot",
          "write a self-contained HTML page that steps through a trace's blocks view by view",
          AddSnapshotFlags};
}

}  // namespace gos
