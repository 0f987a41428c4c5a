// Reads a JUnit XML file with a consumer that is not ours: Debian's python3-junitparser, through
// tests/support/read_junit.py, which prints what it saw as JSON:
//   {"stated": {"tests", "failures", "errors", "skipped"},           the <testsuites> counts
//    "suites": [{"name", "stated": {...}, "cases": [{"classname", "name", "time",
//                "kind": "passed" | "failure" | "error" | "skipped", "message", "type",
//                "text"}]}]}
#pragma once

#include <filesystem>

#include <nlohmann/json.hpp>

namespace gos::testing {

// ADD_FAILUREs and returns null when the reader fails (python3-junitparser missing, the XML
// not well-formed).
nlohmann::json ReadJunitWithJunitparser(const std::filesystem::path& file);

// GoogleTest expectations: the stated counts of the document and of every suite equal the
// counts of the cases junitparser found.
void ExpectJunitCountsMatch(const nlohmann::json& junit);

}  // namespace gos::testing
