// Error lines stay readable whatever the input echoed in them.
#include "base/message_text.h"

#include <string>

#include <gtest/gtest.h>

namespace gos {
namespace {

TEST(MessageTextTest, ShortenForMessageElidesOverlongWordsAndJoinsLines) {
  EXPECT_EQ(ShortenForMessage("a.urdf: link 'base': mass is nan"),
            "a.urdf: link 'base': mass is nan");
  EXPECT_EQ(ShortenForMessage("line one\nline two"), "line one line two");
  // A 1 MB name: its first 60 and last 20 characters around the count of what is left out.
  const std::string name =
      "'" + std::string(60, 'a') + std::string(1'000'000, 'x') + std::string(19, 'z') + "'";
  const std::string shortened = ShortenForMessage("unknown task " + name + " (known: a, b)");
  EXPECT_EQ(shortened, "unknown task '" + std::string(59, 'a') + "...[1000001 bytes]..." +
                           std::string(19, 'z') + "' (known: a, b)");
  EXPECT_LT(shortened.size(), 200u);
  // At the limit a word stays whole.
  const std::string exactly(240, 'p');
  EXPECT_EQ(ShortenForMessage(exactly), exactly);
  EXPECT_NE(ShortenForMessage(exactly + "p"), exactly + "p");
}

}  // namespace
}  // namespace gos
