// gos snapshot: a trace file (gos infer --trace, gos record) -> one self-contained HTML page
// (studio/snapshot.h).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include <CLI/CLI.hpp>

#include "base/error.h"
#include "cli/output_paths.h"
#include "cli/verbs.h"
#include "policy/influence.h"
#include "policy/trace.h"
#include "studio/snapshot.h"

namespace gos {
namespace {

struct SnapshotArgs {
  // One trace file (gos infer --trace, gos record), or two shown side by side.
  std::vector<std::filesystem::path> traces;
  std::filesystem::path influence;  // gos influence's report of the first trace, optional
  std::filesystem::path out;        // the HTML file
};

int RunSnapshot(const SnapshotArgs& args) {
  if (args.traces.size() > 2) throw InputError("--trace: give one trace, or two to compare");
  CheckWritableOutputFile(args.out);
  // --out naming a trace itself (or a link to it) would overwrite the input with the page.
  for (const std::filesystem::path& path : args.traces) {
    std::error_code same_error;
    if (std::filesystem::equivalent(path, args.out, same_error)) {
      throw InputError("--out " + args.out.string() + ": is the trace " + path.string() +
                       " itself (it would be overwritten)");
    }
  }
  const EpisodeTrace trace = ReadTrace(args.traces[0]);
  SnapshotExtras extras;
  EpisodeTrace compare;
  if (args.traces.size() == 2) {
    compare = ReadTrace(args.traces[1]);
    // The paths as given: two recordings' files are often both called trace.json.
    extras.name = args.traces[0].string();
    extras.compare = &compare;
    extras.compare_name = args.traces[1].string();
  }
  InfluenceReport influence;
  if (!args.influence.empty()) {
    influence = ReadInfluenceReport(args.influence);
    extras.influence = &influence;
  }
  WriteSnapshot(args.out, trace, "", extras);
  std::error_code error;
  const auto bytes = std::filesystem::file_size(args.out, error);
  std::printf("gos snapshot: %zu steps, %zu views -> %s (%.2f MB)\n", trace.steps.size(),
              trace.steps.front().views.size(), args.out.c_str(),
              error ? 0.0 : static_cast<double>(bytes) / 1e6);
  return 0;
}

VerbRunner AddSnapshotFlags(CLI::App* command) {
  const auto args = std::make_shared<SnapshotArgs>();
  command
      ->add_option("--trace", args->traces,
                   "trace JSON (gos infer, gos record); twice: two traces side by side with one "
                   "step and block cursor")
      ->required();
  command->add_option("--influence", args->influence,
                      "gos influence's report of the (first) trace: a bar per segment");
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
