// The studio script: parse (syntax), check (against the traces it loads), apply.
#include "studio/studio_script.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "base/error.h"

namespace gos {
namespace {

constexpr const char* kCommandList = "load, step, block, view, overlay, capture, drop, keep";

struct CommandName {
  const char* word;
  StudioCommandKind kind;
  const char* argument;  // what the argument is, for messages
};
constexpr CommandName kCommands[] = {
    {"load", StudioCommandKind::kLoad, "a trace file"},
    {"step", StudioCommandKind::kStep, "a step index"},
    {"block", StudioCommandKind::kBlock, "a block number"},
    {"view", StudioCommandKind::kView, "a camera name"},
    {"overlay", StudioCommandKind::kOverlay, "groups, heatmap, rgb or depth"},
    {"capture", StudioCommandKind::kCapture, "a file name"},
    {"drop", StudioCommandKind::kDrop, "a segment index"},
    {"keep", StudioCommandKind::kKeep, "a segment index"},
};

// A line's words, split at spaces and tabs; a word in double quotes may hold spaces ("my
// trace.json"). Throws InputError (prefixed by `where`) for a control character (a NUL in a
// name used to cut it silently) or an unclosed quote.
std::vector<std::string> SplitWords(const std::string& line, const std::string& where) {
  std::vector<std::string> words;
  size_t i = 0;
  for (const char c : line) {
    const auto byte = static_cast<unsigned char>(c);
    if ((byte < 0x20 && c != '\t') || byte == 0x7f) {
      char code[8];
      std::snprintf(code, sizeof(code), "0x%02x", byte);
      throw InputError(where + "a control character (byte " + code + ") in the line");
    }
  }
  while (i < line.size()) {
    if (line[i] == ' ' || line[i] == '\t') {
      ++i;
      continue;
    }
    std::string word;
    if (line[i] == '"') {
      const size_t close = line.find('"', i + 1);
      if (close == std::string::npos) throw InputError(where + "a quote that is not closed");
      word = line.substr(i + 1, close - i - 1);
      i = close + 1;
      if (i < line.size() && line[i] != ' ' && line[i] != '\t') {
        throw InputError(where + "text right after a closing quote");
      }
      if (word.empty()) throw InputError(where + "an empty quoted argument");
    } else {
      const size_t end = line.find_first_of(" \t", i);
      word = line.substr(i, end == std::string::npos ? std::string::npos : end - i);
      i = end == std::string::npos ? line.size() : end;
    }
    words.push_back(std::move(word));
  }
  return words;
}

// An argument shown in an error, at most 80 characters.
std::string Shown(const std::string& text) {
  return text.size() <= 80 ? text : text.substr(0, 80) + "...";
}

// A non-negative decimal integer that fits an int, all of `text`.
bool ParseIndex(const std::string& text, int* value) {
  const char* end = text.data() + text.size();
  const auto [rest, error] = std::from_chars(text.data(), end, *value);
  return error == std::errc() && rest == end && *value >= 0;
}

// A capture's name becomes DIR/NAME.png: it must stay inside DIR.
bool IsPlainFileName(const std::string& name) {
  return !name.empty() && name != "." && name.find('/') == std::string::npos &&
         name.find('\\') == std::string::npos && name.find("..") == std::string::npos;
}

std::string Where(const std::string& source_name, int line) {
  return source_name + ":" + std::to_string(line) + ": ";
}

}  // namespace

void SelectTrace(std::shared_ptr<const EpisodeTrace> trace, const std::string& trace_name,
                 StudioSelection* selection) {
  selection->trace = std::move(trace);
  selection->trace_name = trace_name;
  selection->step = 0;
  selection->view = 0;
  selection->block = NumBlocks(*selection);
  selection->counterfactual.reset();
}

int NumBlocks(const StudioSelection& selection) {
  if (!selection.trace || selection.step < 0 ||
      selection.step >= static_cast<int>(selection.trace->steps.size())) {
    return 0;
  }
  int blocks = 0;
  for (const TraceView& view : selection.trace->steps[selection.step].views) {
    blocks = std::max(blocks, static_cast<int>(view.blocks.size()));
  }
  return blocks;
}

StudioScript ParseStudioScript(const std::string& text, const std::string& source_name) {
  StudioScript script;
  script.source_name = source_name;
  std::istringstream stream(text);
  int line_number = 0;
  for (std::string line; std::getline(stream, line);) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();  // a script saved on Windows
    const std::string where = Where(source_name, line_number);
    const size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;  // blank, or a comment
    const std::vector<std::string> words = SplitWords(line, where);

    const CommandName* name = nullptr;
    for (const CommandName& candidate : kCommands) {
      if (words[0] == candidate.word) name = &candidate;
    }
    if (name == nullptr) {
      throw InputError(where + "unknown command '" + Shown(words[0]) +
                       "' (commands: " + kCommandList + ")");
    }
    if (words.size() != 2) {
      throw InputError(where + "'" + name->word + "' takes one argument, " + name->argument +
                       " (got " + std::to_string(words.size() - 1) + ")");
    }
    StudioCommand command;
    command.kind = name->kind;
    command.line = line_number;
    command.argument = words[1];
    switch (command.kind) {
      case StudioCommandKind::kStep:
      case StudioCommandKind::kBlock:
      case StudioCommandKind::kDrop:
      case StudioCommandKind::kKeep:
        if (!ParseIndex(command.argument, &command.index)) {
          throw InputError(where + "'" + name->word + "' needs a non-negative integer, got '" +
                           Shown(command.argument) + "'");
        }
        break;
      case StudioCommandKind::kOverlay:
        try {
          command.overlay = ParseOverlayKind(command.argument);
        } catch (const InputError&) {
          throw InputError(where + "unknown overlay '" + Shown(command.argument) +
                           "' (overlays: groups, heatmap, rgb, depth)");
        }
        break;
      case StudioCommandKind::kCapture:
        if (!IsPlainFileName(command.argument)) {
          throw InputError(where + "capture name '" + Shown(command.argument) +
                           "' must be a plain file name (no '/', no '..')");
        }
        break;
      case StudioCommandKind::kLoad:
      case StudioCommandKind::kView:
        break;
    }
    script.commands.push_back(std::move(command));
  }
  return script;
}

StudioScript ReadStudioScript(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file || std::filesystem::is_directory(path)) {
    throw InputError(path.string() + ": cannot read the studio script");
  }
  std::ostringstream text;
  text << file.rdbuf();
  return ParseStudioScript(text.str(), path.string());
}

void CheckStudioScript(const StudioSelection& initial, const StudioTraceLoader& load,
                       StudioScript* script) {
  StudioSelection selection = initial;
  std::map<std::string, int> capture_lines;  // name -> line
  // One copy per path: a script that goes back and forth between two traces holds two, not
  // one per `load` line (every load's trace stays in memory until the run ends).
  std::map<std::string, std::shared_ptr<const EpisodeTrace>> loaded;
  for (StudioCommand& command : script->commands) {
    const std::string where = Where(script->source_name, command.line);
    const bool counterfactual =
        command.kind == StudioCommandKind::kDrop || command.kind == StudioCommandKind::kKeep;
    const bool needs_trace = command.kind == StudioCommandKind::kStep ||
                             command.kind == StudioCommandKind::kBlock ||
                             command.kind == StudioCommandKind::kView || counterfactual;
    if (needs_trace && !selection.trace) {
      throw InputError(where + "no trace loaded yet ('load TRACE' first, or --trace)");
    }
    switch (command.kind) {
      case StudioCommandKind::kLoad: {
        std::shared_ptr<const EpisodeTrace>& trace = loaded[command.argument];
        if (!trace) {
          try {
            trace = load(command.argument);
          } catch (const InputError& error) {
            loaded.erase(command.argument);
            throw InputError(where + error.what());
          }
        }
        command.trace = trace;
        break;
      }
      case StudioCommandKind::kStep: {
        const int steps = static_cast<int>(selection.trace->steps.size());
        if (command.index >= steps) {
          throw InputError(where + "step " + std::to_string(command.index) + " is out of range: " +
                           selection.trace_name + " has " + std::to_string(steps) + " step" +
                           (steps == 1 ? "" : "s") + " (0.." + std::to_string(steps - 1) + ")");
        }
        break;
      }
      case StudioCommandKind::kBlock: {
        const int blocks = NumBlocks(selection);
        if (command.index > blocks) {
          throw InputError(where + "block " + std::to_string(command.index) +
                           " is out of range: the step has " + std::to_string(blocks) +
                           (blocks == 1 ? " block" : " blocks") + " (0.." + std::to_string(blocks) +
                           ")");
        }
        break;
      }
      case StudioCommandKind::kView: {
        const std::vector<TraceView>& views = selection.trace->steps[selection.step].views;
        std::string cameras;
        bool found = false;
        for (const TraceView& view : views) {
          found |= view.camera == command.argument;
          cameras += (cameras.empty() ? "" : ", ") + view.camera;
        }
        if (!found) {
          throw InputError(where + "no view '" + Shown(command.argument) + "' in " +
                           selection.trace_name + " (views: " + cameras + ")");
        }
        break;
      }
      case StudioCommandKind::kCapture: {
        const auto [it, inserted] = capture_lines.emplace(command.argument, command.line);
        if (!inserted) {
          throw InputError(where + "capture '" + Shown(command.argument) +
                           "' was already written at line " + std::to_string(it->second));
        }
        break;
      }
      case StudioCommandKind::kDrop:
      case StudioCommandKind::kKeep: {
        if (!selection.counterfactuals) {
          throw InputError(where + "'" +
                           (command.kind == StudioCommandKind::kDrop ? "drop" : "keep") +
                           "' re-runs the network: give gos studio --checkpoint with --trace");
        }
        if (selection.counterfactuals->trace() != selection.trace.get()) {
          throw InputError(where +
                           "counterfactuals run on the --trace trace only (its inputs "
                           "are the ones read), not on " +
                           selection.trace_name);
        }
        const TraceView& view = selection.trace->steps[selection.step].views[selection.view];
        const int segments = static_cast<int>(view.segments.size());
        if (command.index >= segments) {
          throw InputError(where + "segment " + std::to_string(command.index) +
                           " is out of range: view '" + view.camera + "' has " +
                           std::to_string(segments) + " segments");
        }
        if (command.kind == StudioCommandKind::kKeep &&
            GroupsAfterBlock(view, static_cast<int>(view.blocks.size()))
                    .pruned_in_block[command.index] == 0) {
          throw InputError(where + "segment " + std::to_string(command.index) + " of view '" +
                           view.camera +
                           "' was not pruned: forcing it kept changes nothing "
                           "('drop' removes it)");
        }
        break;
      }
      case StudioCommandKind::kOverlay:
        break;
    }
    ApplyStudioCommand(command, &selection);
  }
}

void ApplyStudioCommand(const StudioCommand& command, StudioSelection* selection) {
  switch (command.kind) {
    case StudioCommandKind::kLoad:
      GOS_CHECK(command.trace != nullptr);  // CheckStudioScript loads it
      SelectTrace(command.trace, command.argument, selection);
      break;
    case StudioCommandKind::kStep: {
      GOS_CHECK(selection->trace != nullptr);
      if (selection->step != command.index) selection->counterfactual.reset();
      selection->step = command.index;
      // Steps of one episode share their model and cameras, so their blocks and views agree;
      // clamp anyway.
      const int views = static_cast<int>(selection->trace->steps[command.index].views.size());
      selection->view = std::max(0, std::min(selection->view, views - 1));
      selection->block = std::min(selection->block, NumBlocks(*selection));
      break;
    }
    case StudioCommandKind::kBlock:
      selection->block = command.index;
      break;
    case StudioCommandKind::kView: {
      GOS_CHECK(selection->trace != nullptr);
      const std::vector<TraceView>& views = selection->trace->steps[selection->step].views;
      for (size_t i = 0; i < views.size(); ++i) {
        if (views[i].camera != command.argument) continue;
        if (selection->view != static_cast<int>(i)) selection->counterfactual.reset();
        selection->view = static_cast<int>(i);
      }
      break;
    }
    case StudioCommandKind::kOverlay:
      selection->overlay = command.overlay;
      break;
    case StudioCommandKind::kCapture:
      break;
    case StudioCommandKind::kDrop:
    case StudioCommandKind::kKeep:
      selection->counterfactual = StudioCounterfactualRequest{
          command.kind == StudioCommandKind::kDrop ? Counterfactual::kDrop : Counterfactual::kKeep,
          selection->step, selection->view, command.index};
      break;
  }
}

}  // namespace gos
