#include "base/json_limits.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstring>
#include <system_error>

namespace gos {

namespace {

// A JSON number that std::from_chars finds out of range is beyond a double either way: too
// large (an error, as for nlohmann) or too small (it rounds to 0, which parsers accept). The
// decimal exponent of its first significant digit tells which.
bool Overflows(std::string_view number) {
  double value = 0;
  const auto result = std::from_chars(number.data(), number.data() + number.size(), value);
  if (result.ec != std::errc::result_out_of_range) return false;
  size_t at = number[0] == '-' ? 1 : 0;
  long long integer_digits = 0;  // significant digits before the point
  long long fraction_zeros = 0;  // zeros after the point before the first significant digit
  bool significant = false, after_point = false;
  for (; at < number.size() && number[at] != 'e' && number[at] != 'E'; ++at) {
    const char c = number[at];
    if (c == '.') {
      after_point = true;
    } else if (c != '0' || significant) {
      significant = true;
      if (!after_point) ++integer_digits;
    } else if (after_point && integer_digits == 0) {
      ++fraction_zeros;
    }
  }
  if (!significant) return false;  // zero
  long long exponent = 0;
  bool negative = false;
  if (at < number.size()) {  // at 'e'
    ++at;
    if (at < number.size() && (number[at] == '+' || number[at] == '-')) {
      negative = number[at] == '-';
      ++at;
    }
    for (; at < number.size() && std::isdigit(static_cast<unsigned char>(number[at])); ++at) {
      exponent = std::min<long long>(exponent * 10 + (number[at] - '0'), 1'000'000'000);
    }
  }
  const long long leading = integer_digits > 0 ? integer_digits - 1 : -(fraction_zeros + 1);
  return leading + (negative ? -exponent : exponent) > 0;
}

}  // namespace

void CheckJsonText(std::string_view text, const std::string& source_name, int max_depth) {
  int depth = 0;
  long long line = 1;
  for (size_t at = 0; at < text.size(); ++at) {
    const char c = text[at];
    if (c == '\n') {
      ++line;
    } else if (c == '"') {
      for (++at; at < text.size() && text[at] != '"'; ++at) {
        if (text[at] == '\\') ++at;  // the escaped character, a quote included
        if (at < text.size() && text[at] == '\n') ++line;
      }
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) {
        throw InputError(source_name + ": JSON nested deeper than " + std::to_string(max_depth) +
                         " levels (line " + std::to_string(line) + ")");
      }
    } else if (c == ']' || c == '}') {
      if (depth > 0) --depth;
    } else if (c == '-' || std::isdigit(static_cast<unsigned char>(c))) {
      size_t end = at;
      while (end < text.size() && (std::isdigit(static_cast<unsigned char>(text[end])) ||
                                   std::strchr("+-.eE", text[end]) != nullptr)) {
        ++end;
      }
      const std::string_view number = text.substr(at, end - at);
      if (Overflows(number)) {
        const std::string shown =
            number.size() > 40 ? std::string(number.substr(0, 40)) + "..." : std::string(number);
        throw InputError(source_name + ": line " + std::to_string(line) + ": number " + shown +
                         " is out of range (beyond +-1.8e308)");
      }
      at = end - 1;
    }
  }
}

std::string DescribeJsonParseError(const char* what) {
  std::string detail = what;
  // nlohmann: "[json.exception.parse_error.101] parse error at line 1, column 2: ...".
  if (detail.rfind("[json.exception.", 0) == 0) {
    const size_t close = detail.find("] ");
    if (close != std::string::npos) detail = detail.substr(close + 2);
  }
  for (char& c : detail) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  if (detail.size() > 200) detail = detail.substr(0, 200) + "...";
  return "not valid JSON (" + detail + ")";
}

}  // namespace gos
