#include "base/duration_text.h"

#include <gtest/gtest.h>

namespace gos {
namespace {

TEST(DurationTextTest, MinutesBelowAnHourAndHoursAbove) {
  EXPECT_EQ(FormatDuration(0), "0:00");
  EXPECT_EQ(FormatDuration(59.4), "0:59");
  EXPECT_EQ(FormatDuration(59.6), "1:00");
  EXPECT_EQ(FormatDuration(187), "3:07");
  EXPECT_EQ(FormatDuration(3599.4), "59:59");
  EXPECT_EQ(FormatDuration(3765), "1:02:45");
  EXPECT_EQ(FormatDuration(-5), "0:00");
}

}  // namespace
}  // namespace gos
