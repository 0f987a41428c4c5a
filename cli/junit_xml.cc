// JUnit XML (cli/junit_xml.h).
#include "cli/junit_xml.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>

#include "base/file_io.h"

namespace gos {
namespace {

constexpr std::string_view kReplacement = "\xEF\xBF\xBD";  // U+FFFD in UTF-8

// The length of the valid UTF-8 sequence at text[i] (1-4), or 0 when it is not one (overlong
// forms, surrogates and code points past U+10FFFF included).
size_t Utf8SequenceLength(std::string_view text, size_t i) {
  const auto byte = [&](size_t k) { return static_cast<uint8_t>(text[k]); };
  const uint8_t lead = byte(i);
  size_t length = 0;
  uint32_t code = 0;
  if (lead < 0x80) return 1;
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2, code = lead & 0x1F;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3, code = lead & 0x0F;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4, code = lead & 0x07;
  } else {
    return 0;
  }
  if (i + length > text.size()) return 0;
  for (size_t k = 1; k < length; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80) return 0;
    code = (code << 6) | (byte(i + k) & 0x3F);
  }
  if ((length == 3 && code < 0x800) || (length == 4 && (code < 0x10000 || code > 0x10FFFF)) ||
      (code >= 0xD800 && code <= 0xDFFF) || code == 0xFFFE || code == 0xFFFF) {
    return 0;
  }
  return length;
}

std::string Seconds(double seconds) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3f", std::max(0.0, seconds));
  return text;
}

const char* ElementOf(JunitCase::Status status) {
  switch (status) {
    case JunitCase::Status::kFailed:
      return "failure";
    case JunitCase::Status::kError:
      return "error";
    case JunitCase::Status::kSkipped:
      return "skipped";
    case JunitCase::Status::kPassed:
      break;
  }
  return nullptr;
}

void AppendCounts(std::string* xml, int tests, int failures, int errors, int skipped,
                  double time_s) {
  *xml += " tests=\"" + std::to_string(tests) + "\" failures=\"" + std::to_string(failures) +
          "\" errors=\"" + std::to_string(errors) + "\" skipped=\"" + std::to_string(skipped) +
          "\" time=\"" + Seconds(time_s) + "\"";
}

// Built by appending: GCC 12 warns falsely (-Wrestrict) on a chain of string '+'.
void AppendCase(std::string* xml, const JunitCase& test_case) {
  xml->append("    <testcase classname=\"")
      .append(EscapeXml(test_case.classname, true))
      .append("\" name=\"")
      .append(EscapeXml(test_case.name, true))
      .append("\" time=\"")
      .append(Seconds(test_case.time_s))
      .append("\"");
  const char* element = ElementOf(test_case.status);
  if (element == nullptr) {
    xml->append("/>\n");
    return;
  }
  xml->append(">\n      <").append(element);
  if (!test_case.message.empty()) {
    xml->append(" message=\"").append(EscapeXml(test_case.message, true)).append("\"");
  }
  if (!test_case.type.empty()) {
    xml->append(" type=\"").append(EscapeXml(test_case.type, true)).append("\"");
  }
  if (test_case.details.empty()) {
    xml->append("/>\n");
  } else {
    xml->append(">").append(EscapeXml(test_case.details, false)).append("</").append(element);
    xml->append(">\n");
  }
  xml->append("    </testcase>\n");
}

}  // namespace

int JunitSuite::Count(JunitCase::Status status) const {
  return static_cast<int>(std::count_if(cases.begin(), cases.end(),
                                        [&](const JunitCase& c) { return c.status == status; }));
}

std::string EscapeXml(std::string_view text, bool quote) {
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size();) {
    const char c = text[i];
    const size_t length = Utf8SequenceLength(text, i);
    if (length == 0) {
      out += kReplacement;
      ++i;
      continue;
    }
    if (length > 1) {
      out.append(text.substr(i, length));
      i += length;
      continue;
    }
    ++i;
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += quote ? "&quot;" : "\"";
        break;
      case '\'':
        out += quote ? "&apos;" : "'";
        break;
      case '\n':
        out += quote ? "&#10;" : "\n";
        break;
      case '\r':
        out += quote ? "&#13;" : "\r";
        break;
      case '\t':
        out += quote ? "&#9;" : "\t";
        break;
      default:
        if (static_cast<uint8_t>(c) < 0x20 || c == 0x7F) {
          out += kReplacement;
        } else {
          out += c;
        }
    }
  }
  return out;
}

std::string JunitXml(const std::string& name, const std::vector<JunitSuite>& suites) {
  int tests = 0, failures = 0, errors = 0, skipped = 0;
  double time_s = 0;
  for (const JunitSuite& suite : suites) {
    tests += static_cast<int>(suite.cases.size());
    failures += suite.Count(JunitCase::Status::kFailed);
    errors += suite.Count(JunitCase::Status::kError);
    skipped += suite.Count(JunitCase::Status::kSkipped);
    time_s += suite.time_s;
  }
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"" +
                    EscapeXml(name, true) + "\"";
  AppendCounts(&xml, tests, failures, errors, skipped, time_s);
  xml += ">\n";
  for (const JunitSuite& suite : suites) {
    xml += "  <testsuite name=\"" + EscapeXml(suite.name, true) + "\"";
    AppendCounts(&xml, static_cast<int>(suite.cases.size()),
                 suite.Count(JunitCase::Status::kFailed), suite.Count(JunitCase::Status::kError),
                 suite.Count(JunitCase::Status::kSkipped), suite.time_s);
    xml += ">\n";
    for (const JunitCase& test_case : suite.cases) AppendCase(&xml, test_case);
    xml += "  </testsuite>\n";
  }
  xml += "</testsuites>\n";
  return xml;
}

void WriteJunitXml(const std::filesystem::path& path, const std::string& name,
                   const std::vector<JunitSuite>& suites) {
  WriteTextFileAtomically(path, JunitXml(name, suites));
}

}  // namespace gos
