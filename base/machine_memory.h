// How much memory the machine has free for a new allocation, as Linux reports it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace gos {

// MemAvailable of a /proc/meminfo text, in MiB; nullopt when the line is missing or malformed.
std::optional<int64_t> ParseMemAvailableMiB(const std::string& meminfo_text);

// MemAvailable of this machine now (/proc/meminfo), in MiB; nullopt where it cannot be read.
std::optional<int64_t> AvailableMemoryMiB();

}  // namespace gos
