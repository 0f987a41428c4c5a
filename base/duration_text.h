// Durations for progress lines ("ETA 3:07", "1:02:45").
#pragma once

#include <string>

namespace gos {

// "m:ss" below an hour, "h:mm:ss" from one; negative durations print as 0:00.
std::string FormatDuration(double seconds);

}  // namespace gos
