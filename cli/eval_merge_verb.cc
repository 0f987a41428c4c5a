// gos eval-merge: joins the shards of a gos eval sweep (eval_verb.cc) into one results JSON and
// recomputes the aggregates (policy/evaluation.h).
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "base/error.h"
#include "cli/eval_summary.h"
#include "cli/output_paths.h"
#include "cli/verbs.h"
#include "policy/evaluation.h"

namespace gos {
namespace {

struct EvalMergeArgs {
  std::vector<std::filesystem::path> inputs;  // results.json files of gos eval (shards)
  std::filesystem::path out;
};

int RunEvalMerge(const EvalMergeArgs& args) {
  if (args.inputs.empty()) throw InputError("eval-merge: no results files given");
  CheckWritableOutputFile(args.out);
  std::vector<EvalResults> parts;
  std::vector<std::string> names;
  for (const std::filesystem::path& input : args.inputs) {
    parts.push_back(ReadEvalResults(input));
    names.push_back(input.string());
  }
  const EvalResults merged = MergeEvalResults(parts, names);
  WriteEvalResults(args.out, merged);
  PrintEvalSummary("eval-merge", merged, args.out);
  return 0;
}

VerbRunner AddEvalMergeFlags(CLI::App* command) {
  const auto args = std::make_shared<EvalMergeArgs>();
  command->add_option("inputs", args->inputs, "results JSON files")->required();
  command->add_option("--out", args->out, "merged results JSON to write")->required();
  return [args] { return RunEvalMerge(*args); };
}

}  // namespace

Verb EvalMergeVerb() {
  return {"eval-merge", "join gos eval shards into one results JSON and recompute the aggregates",
          AddEvalMergeFlags};
}

}  // namespace gos
