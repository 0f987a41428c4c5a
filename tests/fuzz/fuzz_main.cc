// libFuzzer's entry point for one target; GOS_FUZZ_ENTRY names its function in
// tests/fuzz/fuzz_entries.h (set per executable in tests/fuzz/CMakeLists.txt).
#include <cstddef>
#include <cstdint>

#include "tests/fuzz/fuzz_entries.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return gos::fuzz::GOS_FUZZ_ENTRY(data, size);
}
