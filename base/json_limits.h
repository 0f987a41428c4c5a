// Limits on JSON text read from users (traces, dataset files, eval results, checkpoint
// metadata, model configs), checked on the raw text before a parser sees it, so that a hostile
// file fails with one line naming it: nesting deeper than any of our formats needs (nlohmann's
// copies, comparisons and dump recurse once per level: 100000 '[' overflow the stack), and
// numbers too large for a double (nlohmann's "[json.exception.out_of_range.406] ...").
//
// The parse sites use ParseJsonChecked<Json>(text, source_name) in place of Json::parse(text).
#pragma once

#include <exception>
#include <string>
#include <string_view>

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

}  // namespace gos
