// Error types for every layer. Bad user input (a file, a flag) throws InputError whose message
// names the file and the problem on one line; broken invariants abort via GOS_CHECK.
#pragma once

#include <stdexcept>
#include <string>

namespace gos {

// Thrown for bad input handed to us by a user: a URDF, a mesh, a PNG, a flag value.
// what() is one line: "<file>: <problem>".
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Thrown when the GL/EGL stack is missing or unusable.
class RenderSystemError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

[[noreturn]] void AbortWithMessage(const char* condition, const char* file, int line);

}  // namespace gos

// Invariant check that stays on in release builds: aborts with the condition text.
#define GOS_CHECK(condition) \
  ((condition) ? static_cast<void>(0) : ::gos::AbortWithMessage(#condition, __FILE__, __LINE__))
