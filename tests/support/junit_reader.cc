#include "tests/support/junit_reader.h"

#include <string>

#include <gtest/gtest.h>

#include "tests/support/subprocess.h"

namespace gos::testing {

nlohmann::json ReadJunitWithJunitparser(const std::filesystem::path& file) {
  const std::string script = std::string(GOS_SOURCE_DIR) + "/tests/support/read_junit.py";
  // Debian's interpreter, where apt puts python3-junitparser (scripts/install-deps.sh).
  const RunResult result = RunCommand("/usr/bin/python3 '" + script + "' '" + file.string() + "'");
  if (result.exit_code != 0) {
    ADD_FAILURE() << "junitparser could not read " << file << ": " << result.stderr_text;
    return nullptr;
  }
  try {
    return nlohmann::json::parse(result.stdout_text);
  } catch (const nlohmann::json::exception& error) {
    ADD_FAILURE() << "read_junit.py printed no JSON: " << error.what() << "\n"
                  << result.stdout_text;
    return nullptr;
  }
}

void ExpectJunitCountsMatch(const nlohmann::json& junit) {
  ASSERT_TRUE(junit.is_object());
  int tests = 0, failures = 0, errors = 0, skipped = 0;
  for (const auto& suite : junit["suites"]) {
    int suite_failures = 0, suite_errors = 0, suite_skipped = 0;
    for (const auto& test_case : suite["cases"]) {
      const std::string kind = test_case["kind"];
      suite_failures += kind == "failure";
      suite_errors += kind == "error";
      suite_skipped += kind == "skipped";
    }
    const int suite_tests = static_cast<int>(suite["cases"].size());
    EXPECT_EQ(suite["stated"]["tests"], suite_tests) << suite["name"];
    EXPECT_EQ(suite["stated"]["failures"], suite_failures) << suite["name"];
    EXPECT_EQ(suite["stated"]["errors"], suite_errors) << suite["name"];
    EXPECT_EQ(suite["stated"]["skipped"], suite_skipped) << suite["name"];
    tests += suite_tests, failures += suite_failures, errors += suite_errors;
    skipped += suite_skipped;
  }
  EXPECT_EQ(junit["stated"]["tests"], tests);
  EXPECT_EQ(junit["stated"]["failures"], failures);
  EXPECT_EQ(junit["stated"]["errors"], errors);
  EXPECT_EQ(junit["stated"]["skipped"], skipped);
}

}  // namespace gos::testing
