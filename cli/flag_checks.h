// Checks of flag values that several verbs share; each throws InputError with a one-line message
// naming the flag.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "policy/model_config.h"

namespace CLI {
class App;
}  // namespace CLI

namespace gos {

// --segments: parts or auto.
void CheckSegmentsFlag(const std::string& segments);

// --checkpoint or --expert: exactly one of them.
void CheckCheckpointOrExpert(const std::filesystem::path& checkpoint, bool expert);

// --task: one task's name, or "all" for every task in the paper's order (AllTasks()).
std::vector<std::string> TaskNamesOf(const std::string& task_or_all);

// CLI11 2.1 converts integers with strtoull / strtoll in base 0: a seed of -1 became 2^64 - 1,
// 2^64 and beyond saturated there, and "010" was octal. Makes every integer flag of `app` and its
// subcommands take decimal digits (a sign for signed types) within its type.
void RequireDecimalIntegers(CLI::App* app);

// --seed S with --episodes N: seeds S .. S + N - 1 must not wrap past 2^64 - 1.
void CheckSeedRange(uint64_t first, int count);
// --config: "small", "paper", or a JSON file of ModelConfig fields (missing fields: the small
// config's; the name, when not given, the file's stem).
ModelConfig LoadModelConfigFlag(const std::string& config);

}  // namespace gos
