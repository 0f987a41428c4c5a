// Limits on JSON text read from users (traces, dataset files, eval results, checkpoint
// metadata, model configs), checked on the raw text before a parser sees it, so that a hostile
// file fails with one line naming it: nesting deeper than any of our formats needs (nlohmann's
// copies, comparisons and dump recurse once per level: 100000 '[' overflow the stack), and
// numbers too large for a double (nlohmann's "[json.exception.out_of_range.406] ...").
//
// The parse sites use ParseJsonChecked<Json>(text, source_name) in place of Json::parse(text).
#pragma once

#include <cstdint>
#include <exception>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>

#include "base/error.h"

namespace gos {

// Deepest nesting of arrays and objects accepted. Our deepest format, the trace, nests 7.
inline constexpr int kMaxJsonDepth = 64;

// Scans `text` once, iteratively (strings and their escapes skipped). Throws
// InputError("<source_name>: JSON nested deeper than 64 levels (line L)") or
// InputError("<source_name>: line L: number 1e400 is out of range (beyond +-1.8e308)").
// Text that is not JSON passes: the parser reports it.
void CheckJsonText(std::string_view text, const std::string& source_name,
                   int max_depth = kMaxJsonDepth);

// One line from a JSON parser's exception text, without nlohmann's "[json.exception.x.n]"
// prefix and cut to 200 characters: "not valid JSON (parse error at line 1, column 2: ...)".
std::string DescribeJsonParseError(const char* what);

// CheckJsonText, then JsonT::parse(text) (JsonT: nlohmann::json or nlohmann::ordered_json);
// every failure is an InputError("<source_name>: <problem>").
template <typename JsonT>
JsonT ParseJsonChecked(std::string_view text, const std::string& source_name) {
  CheckJsonText(text, source_name);
  try {
    return JsonT::parse(text);
  } catch (const std::exception& error) {
    throw InputError(source_name + ": " + DescribeJsonParseError(error.what()));
  }
}

// False when `value` (a nlohmann JSON value) is a number that the integer type T cannot hold: a
// fraction or exponent form (1e300), or an integer out of T's range. nlohmann's get<int>() of
// such a value converts out of range (for a double: undefined behaviour). True for every value
// when T is not an integer, and for values that are not numbers (get<T> reports their type).
template <typename T, typename JsonT>
bool JsonNumberFits(const JsonT& value) {
  if constexpr (!std::is_integral_v<T> || std::is_same_v<T, bool>) {
    return true;
  } else {
    if (!value.is_number()) return true;
    if (value.is_number_float()) return false;
    constexpr uint64_t kMax = static_cast<uint64_t>(std::numeric_limits<T>::max());
    if (value.is_number_unsigned()) return value.template get<uint64_t>() <= kMax;
    const int64_t number = value.template get<int64_t>();
    return number >= static_cast<int64_t>(std::numeric_limits<T>::min()) &&
           (number < 0 || static_cast<uint64_t>(number) <= kMax);
  }
}

}  // namespace gos
