#include "base/bench_support.h"

#include <gtest/gtest.h>

namespace gos {
namespace {

TEST(BenchSupportTest, MedianOfOddAndEvenCounts) {
  EXPECT_DOUBLE_EQ(Median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_DOUBLE_EQ(Median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_DOUBLE_EQ(Median({7.0}), 7.0);
}

TEST(BenchSupportTest, PositiveCountsAreWholeNumbersFromOneTo2To20) {
  EXPECT_EQ(ParsePositiveCount("1"), 1);
  EXPECT_EQ(ParsePositiveCount("16"), 16);
  EXPECT_EQ(ParsePositiveCount("1048576"), 1 << 20);
  for (const char* bad : {"", "0", "-2", "3x", "1e3", "2.5", "1048577", "99999999999999999999"}) {
    EXPECT_FALSE(ParsePositiveCount(bad).has_value()) << "'" << bad << "'";
  }
  EXPECT_FALSE(ParsePositiveCount(nullptr).has_value());
}

TEST(BenchSupportTest, ABadCountFlagExitsWithStatus2NamingTheProgramAndFlag) {
  // The test binary has helper threads (LibTorch's, through gos_test_support): re-execute for
  // the death statement instead of forking a process with threads in it.
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EQ(PositiveCountFlag("bench", "--batch", "8"), 8);
  EXPECT_EXIT(PositiveCountFlag("bench", "--batch", "eight"), testing::ExitedWithCode(2),
              "bench: --batch must be a positive number, not 'eight'");
  EXPECT_EXIT(RefuseCommandLine("bench", "unknown flag --fast"), testing::ExitedWithCode(2),
              "bench: unknown flag --fast");
}

}  // namespace
}  // namespace gos
