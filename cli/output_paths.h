// Output paths of the `gos` commands, refused before any work starts when they cannot be
// written (each message is one line naming the flag and the path).
#pragma once

#include <filesystem>

namespace gos {

// --out names a file: its folder must exist and be writable (a file can be created there), and
// it must not be a folder. `flag` names the flag in the message ("--junit").
void CheckWritableOutputFile(const std::filesystem::path& out, const char* flag = "--out");

// --out names a folder: created (with `subfolder` inside, when not empty) if missing; refused
// when it is a file or is not writable.
void PrepareOutputFolder(const std::filesystem::path& out,
                         const std::filesystem::path& subfolder = {});

}  // namespace gos
