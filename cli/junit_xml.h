// JUnit XML for CI systems (`--junit FILE` on gos golden, gos check and gos eval): the format
// that GitHub Actions' test reporters, GitLab's `artifacts:reports:junit` and Jenkins' junit
// step read, so they list each failure without custom parsing.
//
//   <?xml version="1.0" encoding="UTF-8"?>
//   <testsuites name="gos golden" tests="3" failures="1" errors="1" skipped="0" time="0.125">
//     <testsuite name="..." tests="3" failures="1" errors="1" skipped="0" time="0.125">
//       <testcase classname="..." name="..." time="0.010"/>
//       <testcase ...><failure message="one line" type="mismatch">details</failure></testcase>
//       <testcase ...><error message="one line" type="bad input">details</error></testcase>
//     </testsuite>
//   </testsuites>
//
// Escaping: text and attribute values have & < > (and " ' in attributes) as entities, line
// breaks in attributes as &#10;; characters XML 1.0 forbids (controls other than tab, line
// feed and carriage return) and invalid UTF-8 bytes become U+FFFD.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace gos {

struct JunitCase {
  enum class Status { kPassed, kFailed, kError, kSkipped };
  std::string classname;  // e.g. "gos.golden", "gos.check.open_oven"
  std::string name;       // the image, the expectation, the episode
  double time_s = 0;
  Status status = Status::kPassed;
  std::string type;     // the failure's or error's type attribute ("mismatch", "bad input")
  std::string message;  // one line: the failure's message attribute
  std::string details;  // the element's text (may span lines)
};

struct JunitSuite {
  std::string name;
  std::vector<JunitCase> cases;
  double time_s = 0;
  int Count(JunitCase::Status status) const;
};

// Text made safe for XML element content (quote = false) or a quoted attribute (quote = true).
std::string EscapeXml(std::string_view text, bool quote);

// The document: one <testsuites> named `name` holding the suites, counts summed.
std::string JunitXml(const std::string& name, const std::vector<JunitSuite>& suites);

// Written atomically; InputError naming the file when it cannot be.
void WriteJunitXml(const std::filesystem::path& path, const std::string& name,
                   const std::vector<JunitSuite>& suites);

}  // namespace gos
