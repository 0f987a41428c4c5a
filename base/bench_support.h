// What every benchmark reports: the machine it ran on and robust figures.
#pragma once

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

}  // namespace gos
