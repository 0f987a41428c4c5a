// File helpers for tests: whole-file reads and byte-for-byte folder comparison.
#pragma once

#include <filesystem>
#include <map>
#include <string>

namespace gos::testing {

std::string ReadFile(const std::filesystem::path& path);
// Relative path -> bytes of every regular file under `root`.
std::map<std::string, std::string> ReadTree(const std::filesystem::path& root);
// GoogleTest expectations: both trees hold the same files with the same bytes.
void ExpectSameTree(const std::filesystem::path& a, const std::filesystem::path& b);

}  // namespace gos::testing
