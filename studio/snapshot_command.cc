// gos snapshot: a trace file (gos infer --trace, gos record) -> one self-contained HTML page
// (studio/snapshot.h).
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>

#include "engine/error.h"
#include "policy/trace.h"
#include "studio/commands.h"
#include "studio/snapshot.h"

namespace gos {

namespace {

// Refuses an --out that cannot be written before the trace is read: its folder must exist and
// be writable, and it must not be a folder itself.
void CheckWritableOutput(const std::filesystem::path& out) {
  if (out.empty()) throw InputError("--out: no file given");
  std::error_code error;
  if (std::filesystem::is_directory(out, error)) {
    throw InputError(out.string() + ": is a folder, not a file (--out)");
  }
  const std::filesystem::path parent =
      out.parent_path().empty() ? std::filesystem::path(".") : out.parent_path();
  if (!std::filesystem::is_directory(parent, error)) {
    throw InputError(out.string() + ": folder " + parent.string() + " does not exist (--out)");
  }
  if (::access(parent.c_str(), W_OK) != 0) {
    throw InputError(out.string() + ": folder " + parent.string() + " is not writable (--out)");
  }
}

}  // namespace

int RunSnapshot(const SnapshotArgs& args) {
  CheckWritableOutput(args.out);
  const EpisodeTrace trace = ReadTrace(args.trace);
  WriteSnapshot(args.out, trace);
  std::error_code error;
  const auto bytes = std::filesystem::file_size(args.out, error);
  std::printf("gos snapshot: %zu steps, %zu views -> %s (%.2f MB)\n", trace.steps.size(),
              trace.steps.front().views.size(), args.out.c_str(),
              error ? 0.0 : static_cast<double>(bytes) / 1e6);
  return 0;
}

}  // namespace gos
