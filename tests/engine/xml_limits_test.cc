#include "engine/xml_limits.h"

#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <tinyxml.h>

#include "base/error.h"

namespace gos {
namespace {

// The deepest element nesting TinyXML itself builds from `text` (an error leaves the part it
// parsed), walked iteratively.
int TinyXmlDepth(const std::string& text) {
  TiXmlDocument document;
  document.Parse(text.c_str());
  int deepest = 0;
  std::vector<std::pair<const TiXmlNode*, int>> stack{{&document, 0}};
  while (!stack.empty()) {
    const auto [node, depth] = stack.back();
    stack.pop_back();
    for (const TiXmlNode* child = node->FirstChild(); child != nullptr;
         child = child->NextSibling()) {
      if (child->Type() != TiXmlNode::TINYXML_ELEMENT) continue;
      deepest = std::max(deepest, depth + 1);
      stack.push_back({child, depth + 1});
    }
  }
  return deepest;
}

std::string CheckError(const std::string& text) {
  try {
    CheckXmlText(text, "robot.urdf");
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(XmlLimitsTest, TextThatIsNotXmlSaysSo) {
  EXPECT_EQ(CheckError(""), "robot.urdf: file is empty (expected XML)");
  EXPECT_EQ(CheckError(" \n\t"), "robot.urdf: file is empty (expected XML)");
  EXPECT_EQ(CheckError("{\"robot\": 1}"),
            "robot.urdf: not an XML file (it starts with '{', not '<')");
  EXPECT_EQ(CheckError(std::string("<robot>\0</robot>", 16)),
            "robot.urdf: not a text file (NUL byte at offset 7)");
  EXPECT_EQ(CheckError("<robot name=\"\xff\"/>"),
            "robot.urdf: not UTF-8 text (bad byte at offset 13); not an XML file?");
  EXPECT_EQ(CheckError("\xef\xbb\xbf <robot name=\"caf\xc3\xa9\"/>"), "");  // BOM, UTF-8
}

TEST(XmlLimitsTest, DeepNestingIsRefusedBeforeTinyXmlRecurses) {
  std::string deep = "<robot>";
  for (int i = 0; i < 200000; ++i) deep += "<a>";
  EXPECT_EQ(CheckError(deep), "robot.urdf: XML nested deeper than 100 levels");
  std::string fine = "<?xml version=\"1.0\"?><robot>";
  for (int i = 0; i < 99; ++i) fine += "<a x='1'>";
  EXPECT_EQ(XmlElementDepth(fine), 100);
  EXPECT_EQ(CheckError(fine), "");
}

// The count follows TinyXML through everything that can hide a tag from a naive scanner:
// it is never below the depth TinyXML builds.
TEST(XmlLimitsTest, DepthIsNeverBelowTinyXmlsOwn) {
  const std::vector<std::string> cases = {
      "<a><b><c/></b></a>",
      "<a><!-- </a> --><b><c></c></b></a>",
      "<a><![CDATA[ </a></a> ]]><b><c/></b></a>",
      "<a x=\"</a>\" y='/>'><b/></a>",
      "<a x=1/><b><c/></b>",
      "<?xml version=\"1.0\" encoding='</a>'?><a><b/></a>",
      "<a>&#x</a>x1;<a>&#</a>#1;<a></a></a></a>",  // character references run to the ';'
      "<a t=\"&#x\"x1;\"><a t='&#'#2;'><a/></a></a>",
      "<a \xef\xbb\xbf><a \xef\xbf\xbe><a/></a></a>",  // BOM and U+FFFE count as white space
      "<!DOCTYPE robot [ <!ELEMENT a ANY> ]><a><b/></a>",
      "<a><?php </a> ?><b><c/></b></a>",
      "<a></b><c><d/></c></a>",
      "<a><b></a>",
      "<a x=\"1\" x=\"2\"><b/></a>",
      "<a>text & more <b>&amp;</b></a>",
      "<a><b c=\"unterminated><d><e/></d></b></a>",
  };
  for (const std::string& text : cases) {
    EXPECT_GE(XmlElementDepth(text), TinyXmlDepth(text)) << text;
  }
  // The tricky ones: a naive count would close what TinyXML keeps open.
  EXPECT_EQ(XmlElementDepth("<a>&#x</a>x1;<a>&#</a>#1;<a></a></a></a>"), 3);
  EXPECT_EQ(TinyXmlDepth("<a>&#x</a>x1;<a>&#</a>#1;<a></a></a></a>"), 3);
  EXPECT_EQ(XmlElementDepth("<a \xef\xbb\xbf><a \xef\xbf\xbe><a/></a></a>"), 3);
}

}  // namespace
}  // namespace gos
