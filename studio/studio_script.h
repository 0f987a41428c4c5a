// The headless studio's script (`gos studio --headless --script FILE --out DIR`): one command
// per line, checked in full against the traces it loads before anything is drawn or written.
// Pure (no GL, no ImGui), so the parser and the checks are tested on their own.
//
//   load TRACE        read a trace file (gos infer --trace, gos record); a relative path is
//                     relative to the working folder, like --trace; selects its step 0, the
//                     first view and the last block
//   step N            the N-th step of the loaded trace (0-based index into its steps)
//   block K           the token groups after block K (0 = before the first block)
//   view NAME         the camera shown big ("front", ..., as the trace names them)
//   overlay KIND      groups | heatmap | rgb | depth
//   capture NAME      write the frame to DIR/NAME.png (NAME: a plain file name)
//   drop N            re-run the step's pass without segment N of the selected view and show
//                     how the target and heatmap move (needs --checkpoint: the network)
//   keep N            the same with segment N, one the pass pruned, forced back in
//
// Blank lines and lines starting with '#' are ignored; words are separated by blanks, and a
// word in double quotes may hold them (load "my runs/trace.json").
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "policy/trace.h"
#include "studio/counterfactual.h"
#include "studio/overlay.h"

namespace gos {

// What the studio shows: the trace and, within it, a step, a view, a block and an overlay.
// The window's widgets and the script's commands both change this; the UI draws from it.
struct StudioSelection {
  std::shared_ptr<const EpisodeTrace> trace;  // null: nothing loaded
  std::string trace_name;                     // the path as given, for titles
  int step = 0;                               // index into trace->steps
  int view = 0;                               // index into the step's views
  int block = 0;                              // 0 .. the step's views' blocks
  OverlayKind overlay = OverlayKind::kGroups;
  // `gos studio --compare B`: a second trace shown beside the first at the same step index
  // and block (the camera grid and the review panel); null when not comparing.
  std::shared_ptr<const EpisodeTrace> compare;
  std::string compare_name;
  // `gos studio --trace T --checkpoint C`: re-runs T's passes; null without a network.
  std::shared_ptr<const StudioCounterfactuals> counterfactuals;
  // The counterfactual shown (a `drop N` / `keep N` line, or a click in the big view); a new
  // step, view or trace clears it.
  std::optional<StudioCounterfactualRequest> counterfactual;
};

// Selects a freshly loaded trace: step 0, view 0, the last block.
void SelectTrace(std::shared_ptr<const EpisodeTrace> trace, const std::string& trace_name,
                 StudioSelection* selection);
// The number of blocks of the selected step (the most of its views'; 0 with no trace).
int NumBlocks(const StudioSelection& selection);

enum class StudioCommandKind { kLoad, kStep, kBlock, kView, kOverlay, kCapture, kDrop, kKeep };

struct StudioCommand {
  StudioCommandKind kind = StudioCommandKind::kLoad;
  int line = 0;          // 1-based line in the script
  std::string argument;  // load: the path; view: the camera; capture: the file stem
  int index = 0;         // step N, block K, drop / keep N
  OverlayKind overlay = OverlayKind::kGroups;
  // load: the trace, read by CheckStudioScript.
  std::shared_ptr<const EpisodeTrace> trace;
};

struct StudioScript {
  std::string source_name;  // the script's path, for messages
  std::vector<StudioCommand> commands;
};

// The syntax: known commands with exactly one well-formed argument each. Throws
// InputError("<source_name>:<line>: <problem>") on the first bad line.
StudioScript ParseStudioScript(const std::string& text, const std::string& source_name);
// Reads and parses a script file (InputError naming the file when it cannot be read).
StudioScript ReadStudioScript(const std::filesystem::path& path);

// Reads a trace for a `load` line; gos studio passes ReadTrace.
using StudioTraceLoader =
    std::function<std::shared_ptr<const EpisodeTrace>(const std::filesystem::path&)>;

// Runs the script against `initial` without drawing: loads every trace (stored in the load
// commands; each path once, its lines sharing the copy) and checks that each step, block and view
// exists in the trace selected at that line, that no command that needs a trace comes before one is
// loaded, that no capture name repeats, and that a drop / keep names a segment of the selected view
// (for keep, one the pass pruned) of the trace the counterfactuals serve. Throws
// InputError("<source_name>:<line>: <problem>"); a trace that does not load gives
// "<source_name>:<line>: <the loader's message>".
void CheckStudioScript(const StudioSelection& initial, const StudioTraceLoader& load,
                       StudioScript* script);

// Applies one checked command to the selection (a capture changes nothing).
void ApplyStudioCommand(const StudioCommand& command, StudioSelection* selection);

}  // namespace gos
