#include "base/machine_memory.h"

#include <gtest/gtest.h>

namespace gos {
namespace {

TEST(MachineMemoryTest, ReadsMemAvailableInMiB) {
  EXPECT_EQ(ParseMemAvailableMiB("MemTotal:       24567812 kB\n"
                                 "MemFree:         1000000 kB\n"
                                 "MemAvailable:   15728640 kB\n"
                                 "Buffers:           10000 kB\n"),
            15360);
}

TEST(MachineMemoryTest, AMissingOrMalformedLineIsUnknown) {
  EXPECT_FALSE(ParseMemAvailableMiB("MemTotal: 24567812 kB\n").has_value());
  EXPECT_FALSE(ParseMemAvailableMiB("MemAvailable: lots\n").has_value());
  EXPECT_FALSE(ParseMemAvailableMiB("MemAvailable: 1024 MB\n").has_value());
  EXPECT_FALSE(ParseMemAvailableMiB("MemAvailable: -5 kB\n").has_value());
  EXPECT_FALSE(ParseMemAvailableMiB("").has_value());
}

TEST(MachineMemoryTest, ThisLinuxMachineReportsSomeMemory) {
  const std::optional<int64_t> available = AvailableMemoryMiB();
  ASSERT_TRUE(available.has_value());
  EXPECT_GT(*available, 0);
}

}  // namespace
}  // namespace gos
