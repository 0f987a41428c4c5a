// What every benchmark reports: the machine it ran on and robust figures.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace gos {

// The CPU's "model name" from /proc/cpuinfo, or "unknown".
std::string CpuModelName();

// "1.52 1.40 1.31": the 1, 5 and 15 minute load averages from /proc/loadavg, or "unknown". On a
// shared machine a benchmark quotes it beside its figures.
std::string LoadAverage();

// The median of `values` (the mean of the middle two for an even count); GOS_CHECKs that
// there is at least one value. On a shared machine the mean follows whoever else ran.
double Median(std::vector<double> values);

// `text` as a whole number in [1, 2^20], or nullopt for anything else ("", "3x", "0", "-2",
// "1e3"): the counts a benchmark's flags take (threads, batch, samples).
std::optional<int> ParsePositiveCount(const char* text);

// Writes "<program>: <problem>" to stderr and exits with status 2, a bad command line.
[[noreturn]] void RefuseCommandLine(const char* program, const std::string& problem);

// `text` read by ParsePositiveCount, or RefuseCommandLine naming `flag` and the text.
int PositiveCountFlag(const char* program, const std::string& flag, const char* text);

}  // namespace gos
