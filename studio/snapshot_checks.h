// The "checks" section of an HTML snapshot (`gos check --snapshot`): the expectations on the
// trace (policy/trace_checks.h), failures first and highlighted, each with the step, view and
// block where it fails and a link that puts the viewer there (#step=I&block=K, the viewer's
// fragment). When the page is opened without a fragment it opens at the first failure.
// A block of markup and one inline script placed at the top of the page's <body>; it relies on
// nothing of the viewer but its fragment.
#pragma once

#include <string>
#include <vector>

#include "policy/trace.h"
#include "policy/trace_checks.h"

namespace gos {

// `source` names the expectation file in the heading (escaped, as is every text).
std::string SnapshotChecksHtml(const EpisodeTrace& trace,
                               const std::vector<TraceCheckResult>& results,
                               const std::string& source);

}  // namespace gos
