// cli/junit_xml.h: escaping of hostile text, counts, and a real consumer (python3-junitparser)
// that reads back exactly what was written.
#include "cli/junit_xml.h"

#include <string>

#include <gtest/gtest.h>

#include "tests/support/junit_reader.h"
#include "tests/support/temp_dir.h"

namespace gos {
namespace {

TEST(JunitXmlTest, EscapesMarkupQuotesControlsAndBadUtf8) {
  EXPECT_EQ(EscapeXml("a<b>&\"c'", false), "a&lt;b&gt;&amp;\"c'");
  EXPECT_EQ(EscapeXml("a<b>&\"c'", true), "a&lt;b&gt;&amp;&quot;c&apos;");
  EXPECT_EQ(EscapeXml("line 1\nline 2", true), "line 1&#10;line 2");
  EXPECT_EQ(EscapeXml("line 1\nline 2", false), "line 1\nline 2");
  EXPECT_EQ(EscapeXml(std::string("bell\x07 nul", 9) + std::string(1, '\0'), false),
            "bell\xEF\xBF\xBD nul\xEF\xBF\xBD");
  EXPECT_EQ(EscapeXml("caf\xC3\xA9 \xE2\x9C\x93", false), "caf\xC3\xA9 \xE2\x9C\x93")
      << "UTF-8 kept";
  EXPECT_EQ(EscapeXml("bad \xC3 end", false), "bad \xEF\xBF\xBD end");
  EXPECT_EQ(EscapeXml("overlong \xC0\xAF", false), "overlong \xEF\xBF\xBD\xEF\xBF\xBD");
  EXPECT_EQ(EscapeXml("]]> cdata end", false), "]]&gt; cdata end");
}

TEST(JunitXmlTest, CountsAndStructure) {
  JunitSuite suite{"s", {}, 1.5};
  suite.cases.push_back({"c", "passes", 0.25, JunitCase::Status::kPassed, "", "", ""});
  suite.cases.push_back({"c", "fails", 0, JunitCase::Status::kFailed, "mismatch", "m", "d"});
  suite.cases.push_back({"c", "errs", 0, JunitCase::Status::kError, "bad input", "e", ""});
  suite.cases.push_back({"c", "skips", 0, JunitCase::Status::kSkipped, "", "", ""});
  const std::string xml = JunitXml("gos test", {suite, JunitSuite{"empty", {}, 0}});
  EXPECT_EQ(xml.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n", 0), 0u);
  EXPECT_NE(xml.find("<testsuites name=\"gos test\" tests=\"4\" failures=\"1\" errors=\"1\" "
                     "skipped=\"1\" time=\"1.500\">"),
            std::string::npos)
      << xml;
  EXPECT_NE(xml.find("<testcase classname=\"c\" name=\"passes\" time=\"0.250\"/>"),
            std::string::npos);
  EXPECT_NE(xml.find("<failure message=\"m\" type=\"mismatch\">d</failure>"), std::string::npos);
  EXPECT_NE(xml.find("<error message=\"e\" type=\"bad input\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<skipped/>"), std::string::npos);
  EXPECT_NE(xml.find("<testsuite name=\"empty\" tests=\"0\""), std::string::npos);
}

TEST(JunitXmlTest, JunitparserReadsHostileTextBack) {
  gos::testing::TempDir dir;
  const std::string hostile = "<script>&amp; \"quoted\" 'single' ]]> \xC3\xA9";
  JunitSuite suite{"suite " + hostile, {}, 0.5};
  suite.cases.push_back({"gos.x", "case " + hostile, 0.125, JunitCase::Status::kFailed, "type <t>",
                         "message\nsecond line " + hostile, "details\n" + hostile + "\n"});
  suite.cases.push_back({"gos.x", "ok", 0, JunitCase::Status::kPassed, "", "", ""});
  suite.cases.push_back({"gos.x", "control \x01 char", 0, JunitCase::Status::kError, "", "e", ""});
  const auto path = dir.path() / "hostile.xml";
  WriteJunitXml(path, "gos", {suite});
  const nlohmann::json read = gos::testing::ReadJunitWithJunitparser(path);
  ASSERT_TRUE(read.is_object());
  gos::testing::ExpectJunitCountsMatch(read);
  EXPECT_EQ(read["stated"]["tests"], 3);
  const auto& cases = read["suites"][0]["cases"];
  EXPECT_EQ(read["suites"][0]["name"], "suite " + hostile);
  EXPECT_EQ(cases[0]["name"], "case " + hostile);
  EXPECT_EQ(cases[0]["message"], "message\nsecond line " + hostile);
  EXPECT_EQ(cases[0]["type"], "type <t>");
  EXPECT_EQ(cases[0]["text"], "details\n" + hostile + "\n");
  EXPECT_DOUBLE_EQ(cases[0]["time"].get<double>(), 0.125);
  EXPECT_EQ(cases[2]["name"], "control \xEF\xBF\xBD char");
  EXPECT_EQ(cases[2]["kind"], "error");
}

}  // namespace
}  // namespace gos
