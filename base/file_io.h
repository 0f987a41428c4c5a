// Files written atomically: a temporary file beside the target, then rename, so an
// interrupted run never leaves a half-written file under the final name.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace gos {

// Calls write(temporary_path), then renames it onto `path`. If write throws, the temporary is
// removed and the exception propagates. Throws InputError when the folder is not writable.
void WriteFileAtomically(const std::filesystem::path& path,
                         const std::function<void(const std::filesystem::path&)>& write);

// Writes `size` bytes (or `text`) to `path` atomically.
void WriteBytesAtomically(const std::filesystem::path& path, const void* data, size_t size);
void WriteTextFileAtomically(const std::filesystem::path& path, const std::string& text);

// Creates `dir` (and parents); throws InputError naming it when that fails.
void CreateOutputDirectory(const std::filesystem::path& dir);

}  // namespace gos
