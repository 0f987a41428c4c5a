#include "base/error.h"

#include <cstdio>
#include <cstdlib>

namespace gos {

void AbortWithMessage(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "gos: internal error: check failed: %s (%s:%d)\n", condition, file, line);
  std::abort();
}

}  // namespace gos
