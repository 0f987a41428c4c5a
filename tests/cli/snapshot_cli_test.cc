// `gos snapshot` as a user runs it (the page itself: tests/studio/snapshot_test.cc): the page it
// writes from a trace, atomically, and one-line errors for bad input.
#include <unistd.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "policy/trace.h"
#include "studio/snapshot.h"
#include "tests/cli/run_gos.h"
#include "tests/support/files.h"
#include "tests/support/subprocess.h"
#include "tests/support/temp_dir.h"

namespace gos {
namespace {

namespace fs = std::filesystem;
using gos::testing::ExpectOneLineError;
using gos::testing::ReadFile;
using gos::testing::RunGos;
using gos::testing::RunResult;
using gos::testing::TempDir;

// The snapshot tests' frozen trace (tests/studio/snapshot_test.cc says how it is made).
const fs::path kFrozenTrace =
    fs::path(GOS_SOURCE_DIR) / "tests/studio/testdata/snapshot_open_oven.trace.json";

TEST(SnapshotCliTest, WritesAPageFromAnInferTrace) {
  TempDir dir;
  const fs::path trace = dir.path() / "trace.json";
  const RunResult infer = RunGos(
      "infer --task open_oven --variant challenging --seed 0 --model gos --config small --trace " +
      trace.string());
  ASSERT_EQ(infer.exit_code, 0) << infer.stderr_text;
  const fs::path out = dir.path() / "snapshot.html";
  const RunResult result = RunGos("snapshot --trace " + trace.string() + " --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.stderr_text;
  EXPECT_NE(result.stdout_text.find("gos snapshot: 1 steps, 6 views -> " + out.string()),
            std::string::npos)
      << result.stdout_text;
  const std::string html = ReadFile(out);
  EXPECT_EQ(html,
            BuildSnapshotHtml(ReadTrace(trace), "GoS snapshot: open_oven (challenging, seed 0)"));
  // Written atomically: nothing else is left in the folder.
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir.path())) files += entry.is_regular_file();
  EXPECT_EQ(files, 2);
}

void ExpectBadInput(const std::string& args, const std::string& fragment) {
  const RunResult result = RunGos("snapshot " + args);
  EXPECT_EQ(result.exit_code, 2) << result.stderr_text;
  ExpectOneLineError(result, fragment);
}

TEST(SnapshotCliTest, MissingTraceIsAOneLineError) {
  TempDir dir;
  const std::string missing = (dir.path() / "no_such_trace.json").string();
  ExpectBadInput("--trace " + missing + " --out " + (dir.path() / "o.html").string(), missing);
  EXPECT_FALSE(fs::exists(dir.path() / "o.html"));
}

TEST(SnapshotCliTest, MalformedTraceIsAOneLineError) {
  TempDir dir;
  const fs::path bad = dir.Write("bad.json", "{\"schema\": 2, \"steps\": [");
  ExpectBadInput("--trace " + bad.string() + " --out " + (dir.path() / "o.html").string(),
                 bad.string());
  EXPECT_FALSE(fs::exists(dir.path() / "o.html"));
}

TEST(SnapshotCliTest, SchemaOneTraceIsAOneLineError) {
  TempDir dir;
  nlohmann::json json = nlohmann::json::parse(ReadFile(kFrozenTrace));
  json["schema"] = 1;
  const fs::path old = dir.Write("old.json", json.dump());
  const RunResult result =
      RunGos("snapshot --trace " + old.string() + " --out " + (dir.path() / "o.html").string());
  EXPECT_EQ(result.exit_code, 2);
  ExpectOneLineError(result, "trace schema 1 is not supported");
  EXPECT_NE(result.stderr_text.find(old.string()), std::string::npos) << result.stderr_text;
}

TEST(SnapshotCliTest, TwoTracesShareAPageAndAThirdOrABadInfluenceReportIsRefused) {
  TempDir dir;
  const std::string trace = " --trace " + kFrozenTrace.string();
  const fs::path out = dir.path() / "o.html";
  const RunResult two = RunGos("snapshot" + trace + trace + " --out " + out.string());
  ASSERT_EQ(two.exit_code, 0) << two.stderr_text;
  const EpisodeTrace frozen = ReadTrace(kFrozenTrace);
  const std::string name = kFrozenTrace.string();  // the path as given names each pane
  EXPECT_EQ(ReadFile(out),
            BuildSnapshotHtml(frozen, "GoS snapshot: open_oven (challenging, seed 0)",
                              SnapshotExtras{name, &frozen, name, nullptr, ""}));
  fs::remove(out);
  ExpectBadInput(trace + trace + trace + " --out " + out.string(), "--trace");
  const fs::path bad = dir.Write("influence.json", "{\"format\": \"something else\"}");
  ExpectBadInput(trace + " --influence " + bad.string() + " --out " + out.string(), bad.string());
  EXPECT_FALSE(fs::exists(out));
}

TEST(SnapshotCliTest, UnwritableOutputIsAOneLineError) {
  TempDir dir;
  const std::string trace = kFrozenTrace.string();
  // A folder that does not exist, a file where the folder should be, --out naming a folder.
  const fs::path missing_folder = dir.path() / "no_such_folder" / "o.html";
  ExpectBadInput("--trace " + trace + " --out " + missing_folder.string(), missing_folder.string());
  const fs::path file = dir.Write("plain_file", "x");
  ExpectBadInput("--trace " + trace + " --out " + (file / "o.html").string(), file.string());
  ExpectBadInput("--trace " + trace + " --out " + dir.path().string(), dir.path().string());
  // The trace itself, by its name or through a link: refused, the trace left as it was.
  const fs::path own = dir.path() / "own.json";
  fs::copy_file(kFrozenTrace, own);
  ExpectBadInput("--trace " + own.string() + " --out " + own.string(),
                 "--out " + own.string() + ": is the trace " + own.string() +
                     " itself (it would be overwritten)");
  const fs::path link = dir.path() / "link.json";
  fs::create_symlink(own, link);
  ExpectBadInput("--trace " + own.string() + " --out " + link.string(), "is the trace");
  EXPECT_EQ(fs::file_size(own), fs::file_size(kFrozenTrace));
  // A read-only folder (root may write anywhere, so only checked for other users).
  if (::geteuid() != 0) {
    const fs::path locked = dir.path() / "locked";
    fs::create_directories(locked);
    fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
    ExpectBadInput("--trace " + trace + " --out " + (locked / "o.html").string(), "not writable");
    fs::permissions(locked, fs::perms::owner_all);
  }
}

}  // namespace
}  // namespace gos
