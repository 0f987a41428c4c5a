// The verb registry (cli/verbs.h) against the `gos` binary: gos --help lists every registered verb,
// every verb answers --help, and an unknown verb's one-line error names them all.
#include "cli/verbs.h"

#include <set>
#include <string>

#include <gtest/gtest.h>

#include "tests/cli/run_gos.h"
#include "tests/support/subprocess.h"

namespace gos {
namespace {

using gos::testing::ExpectOneLineError;
using gos::testing::RunGos;
using gos::testing::RunResult;

TEST(VerbsTest, NamesAreUniqueAndHelpIsOneLine) {
  std::set<std::string> names;
  for (const Verb& verb : AllVerbs()) {
    EXPECT_TRUE(names.insert(verb.name).second) << verb.name;
    EXPECT_NE(std::string(verb.help), "") << verb.name;
    EXPECT_EQ(std::string(verb.help).find('\n'), std::string::npos) << verb.name;
    EXPECT_NE(verb.add_flags, nullptr) << verb.name;
  }
  EXPECT_EQ(names.size(), AllVerbs().size());
}

TEST(VerbsTest, HelpListsEveryRegisteredVerb) {
  const RunResult result = RunGos("--help");
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  for (const Verb& verb : AllVerbs()) {
    // CLI11 lists each subcommand on its own line, the name indented and followed by blanks.
    EXPECT_NE(result.stdout_text.find("\n  " + std::string(verb.name) + " "), std::string::npos)
        << verb.name << "\n"
        << result.stdout_text;
  }
}

TEST(VerbsTest, EveryVerbAnswersHelp) {
  for (const Verb& verb : AllVerbs()) {
    const RunResult result = RunGos(std::string(verb.name) + " --help");
    EXPECT_EQ(result.exit_code, 0) << verb.name << ": " << result.stderr_text;
    EXPECT_NE(result.stdout_text.find("Usage"), std::string::npos) << verb.name << "\n"
                                                                   << result.stdout_text;
  }
}

TEST(VerbsTest, UnknownVerbErrorListsEveryRegisteredVerb) {
  const RunResult result = RunGos("fly");
  ExpectOneLineError(result, "gos: unknown command 'fly'");
  EXPECT_EQ(result.exit_code, 2);
  std::string names;
  for (const Verb& verb : AllVerbs()) names += (names.empty() ? "" : ", ") + std::string(verb.name);
  EXPECT_NE(result.stderr_text.find("(commands: " + names + "; see gos --help)"), std::string::npos)
      << result.stderr_text;
}

}  // namespace
}  // namespace gos
