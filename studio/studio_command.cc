// gos studio: the ImGui studio (studio/studio_session.h) in a window, or --headless driven by
// a script. The script is read and checked whole, its traces loaded, before a GL context
// exists or a file is written.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "base/error.h"
#include "policy/trace.h"
#include "studio/commands.h"
#include "studio/studio_script.h"
#include "studio/studio_session.h"

namespace gos {
namespace {

std::shared_ptr<const EpisodeTrace> LoadTrace(const std::filesystem::path& path) {
  return std::make_shared<const EpisodeTrace>(ReadTrace(path));
}

}  // namespace

int RunStudio(const StudioArgs& args) {
  if (args.headless && (args.script.empty() || args.out.empty())) {
    throw InputError("--headless needs --script FILE and --out DIR");
  }
  // The whole script is read and checked, its traces loaded, before a GL context exists or a
  // file is written: a bad line fails fast and leaves nothing behind.
  StudioScript script;
  if (args.headless) script = ReadStudioScript(args.script);
  StudioSelection selection;
  if (!args.trace.empty()) SelectTrace(LoadTrace(args.trace), args.trace.string(), &selection);
  if (!args.checkpoint.empty()) {
    if (!args.trace.empty()) throw InputError("give --trace or --checkpoint, not both");
    if (args.task.empty()) throw InputError("--checkpoint needs --task");
    InferArgs infer;
    infer.checkpoint = args.checkpoint;
    infer.task = args.task;
    infer.variant = args.variant;
    infer.seed = args.seed;
    const std::string name = args.checkpoint.filename().string() + " on " + args.task + " " +
                             args.variant + " seed " + std::to_string(args.seed);
    SelectTrace(std::make_shared<const EpisodeTrace>(InferEpisodeTrace(infer)), name, &selection);
  }
  if (!args.headless) {
    RunStudioWindow(selection, args.width, args.height);
    return 0;
  }
  CheckStudioScript(selection, LoadTrace, &script);
  const HeadlessStudioRun run =
      RunStudioHeadless(script, selection, args.width, args.height, args.out,
                        [&](const StudioCommand& capture, const std::filesystem::path& png) {
                          std::fprintf(stderr, "gos studio: %s:%d: wrote %s\n",
                                       script.source_name.c_str(), capture.line, png.c_str());
                        });
  std::printf("gos studio: %d capture%s of %dx%d px in %s (%s)\n", run.captures,
              run.captures == 1 ? "" : "s", args.width, args.height, args.out.c_str(),
              run.gl_renderer.c_str());
  return 0;
}

}  // namespace gos
