#include "cli/flag_checks.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>

#include <CLI/CLI.hpp>

#include "base/error.h"
#include "policy/checkpoint.h"
#include "scenes/task.h"

namespace gos {

void CheckSegmentsFlag(const std::string& segments) {
  if (segments != "parts" && segments != "auto") {
    throw InputError("--segments: unknown source '" + segments + "' (known: parts, auto)");
  }
}

void CheckCheckpointOrExpert(const std::filesystem::path& checkpoint, bool expert) {
  if (checkpoint.empty() == !expert) {
    throw InputError("give exactly one of --checkpoint and --expert");
  }
}

std::vector<std::string> TaskNamesOf(const std::string& task_or_all) {
  std::vector<std::string> tasks;
  if (task_or_all == "all") {
    for (const auto& task : AllTasks()) tasks.push_back(task->name());
  } else {
    tasks.push_back(FindTask(task_or_all)->name());
  }
  return tasks;
}

namespace {

// CLI11 2.1 converts integers with strtoull / strtoll in base 0: a seed of -1 became 2^64 - 1,
// 2^64 and beyond saturated there, and "010" was octal. Every integer flag takes decimal digits
// (a sign for signed types) within its type; leading zeros are dropped (so "010" is 10).
// Returns the refusal, or "" with `text` made plain for CLI11.
std::string CheckDecimalInteger(std::string& text, bool is_signed) {
  const std::string shown = "'" + text.substr(0, 40) + (text.size() > 40 ? "...'" : "'");
  const std::string refusal = shown + (is_signed ? " is not a decimal whole number"
                                                 : " is not a whole number from 0 to "
                                                   "18446744073709551615");
  const bool negative = is_signed && !text.empty() && text[0] == '-';
  const size_t first = is_signed && !text.empty() && (text[0] == '-' || text[0] == '+') ? 1 : 0;
  if (first == text.size()) return refusal;
  for (size_t k = first; k < text.size(); ++k) {
    if (!std::isdigit(static_cast<unsigned char>(text[k]))) return refusal;
  }
  const size_t nonzero = std::min(text.find_first_not_of('0', first), text.size() - 1);
  std::string digits = (negative ? "-" : "") + text.substr(nonzero);
  std::errc error;
  if (is_signed) {
    int64_t value = 0;
    error = std::from_chars(digits.data(), digits.data() + digits.size(), value).ec;
  } else {
    uint64_t value = 0;
    error = std::from_chars(digits.data(), digits.data() + digits.size(), value).ec;
  }
  if (error != std::errc()) return is_signed ? shown + " is out of range" : refusal;
  text = std::move(digits);
  return "";
}

}  // namespace

// Applies CheckDecimalInteger to every integer option of `app` and its subcommands (a
// transform: it runs before their checks, such as ranges, and may rewrite the text).
void RequireDecimalIntegers(CLI::App* app) {
  for (CLI::Option* option : app->get_options()) {
    const std::string type = option->get_type_name();
    const bool is_unsigned = type.rfind("UINT", 0) == 0;
    if (!is_unsigned && type.rfind("INT", 0) != 0) continue;
    option->transform(CLI::Validator(
        [is_unsigned](std::string& text) { return CheckDecimalInteger(text, !is_unsigned); }, ""));
  }
  for (CLI::App* command : app->get_subcommands([](CLI::App*) { return true; })) {
    RequireDecimalIntegers(command);
  }
}

// Seeds first .. first + count - 1 must not wrap past 2^64 - 1.
void CheckSeedRange(uint64_t first, int count) {
  if (count > 0 && first > UINT64_MAX - static_cast<uint64_t>(count - 1)) {
    throw InputError("--seed " + std::to_string(first) + " with --episodes " +
                     std::to_string(count) + " runs past the last seed, 18446744073709551615");
  }
}

ModelConfig LoadModelConfigFlag(const std::string& config_flag) {
  if (IsNamedModelConfig(config_flag)) return ParseModelConfig(config_flag);
  if (!std::filesystem::is_regular_file(config_flag)) {
    throw InputError("--config: '" + config_flag + "' is neither a named config (" +
                     NamedModelConfigList() + ") nor a JSON file");
  }
  std::ifstream in(config_flag);
  const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ModelConfig config = ModelConfigFromJson(json, config_flag);
  if (config.name.empty()) config.name = std::filesystem::path(config_flag).stem().string();
  return config;
}

}  // namespace gos
