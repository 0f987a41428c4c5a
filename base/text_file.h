// Whole text files read at once (recipe and results files, demos' meta.json).
#pragma once

#include <filesystem>
#include <string>

namespace gos {

// The file's bytes; throws InputError("<path>: cannot read") when it cannot be opened.
std::string ReadTextFile(const std::filesystem::path& path);

}  // namespace gos
