// The snapshot's checks section (studio/snapshot_checks.h).
#include "studio/snapshot_checks.h"

#include <algorithm>

#include "base/html_escape.h"

namespace gos {
namespace {

// The viewer's step index (position in the trace) of episode step `step`; -1 when absent.
int StepIndex(const EpisodeTrace& trace, int step) {
  for (size_t i = 0; i < trace.steps.size(); ++i) {
    if (trace.steps[i].step == step) return static_cast<int>(i);
  }
  return -1;
}

// "step=I&block=K" for the viewer; "" when the violation names no step of the trace.
std::string Fragment(const EpisodeTrace& trace, const TraceViolation& violation) {
  const int index = StepIndex(trace, violation.step);
  if (index < 0) return "";
  return "step=" + std::to_string(index) +
         "&block=" + (violation.block >= 0 ? std::to_string(violation.block) : "last");
}

std::string Cell(const std::string& text) { return "<td>" + EscapeHtml(text) + "</td>"; }

std::string Row(const EpisodeTrace& trace, const TraceCheckResult& result) {
  std::string row = std::string("<tr class=\"") + (result.passed() ? "pass" : "fail") + "\">";
  row += "<td class=\"verdict\">" + std::string(result.passed() ? "pass" : "FAIL") + "</td>";
  row += Cell(result.key) + Cell(result.description);
  if (result.passed()) return row + "<td></td><td></td><td></td><td></td></tr>\n";
  const TraceViolation& first = result.violations.front();
  row += Cell(first.step >= 0 ? std::to_string(first.step) : "") + Cell(first.view) +
         Cell(first.block >= 0 ? std::to_string(first.block) : "");
  std::string text = first.text;
  if (result.violations.size() > 1) {
    text += " (and " + std::to_string(result.violations.size() - 1) + " more)";
  }
  const std::string fragment = Fragment(trace, first);
  row += "<td>" + EscapeHtml(text);
  if (!fragment.empty()) row += " <a href=\"#" + EscapeHtml(fragment) + "\">show</a>";
  return row + "</td></tr>\n";
}

}  // namespace

std::string SnapshotChecksHtml(const EpisodeTrace& trace,
                               const std::vector<TraceCheckResult>& results,
                               const std::string& source) {
  const auto failed = std::count_if(results.begin(), results.end(),
                                    [](const TraceCheckResult& r) { return !r.passed(); });
  std::string html =
      "<section id=\"gos-checks\" data-failed=\"" + std::to_string(failed) +
      "\"><style>#gos-checks{margin:8px 0;padding:8px 12px;border:2px solid " +
      (failed ? "#e5484d" : "#30a46c") +
      ";border-radius:6px}#gos-checks table{border-collapse:collapse}#gos-checks td,"
      "#gos-checks th{padding:2px 8px;text-align:left;vertical-align:top}"
      "#gos-checks tr.fail{background:rgba(229,72,77,.18)}#gos-checks tr.fail .verdict{"
      "color:#e5484d;font-weight:bold}#gos-checks tr.pass .verdict{color:#30a46c}</style>\n"
      "<h2>Checks: " +
      std::to_string(failed) + " of " + std::to_string(results.size()) + " failed (" +
      EscapeHtml(source) +
      ")</h2>\n<table><tr><th></th><th>expectation</th><th>expected</th><th>step</th>"
      "<th>view</th><th>block</th><th>where it fails</th></tr>\n";
  // Failures first, each kind in the file's order.
  for (const bool passed : {false, true}) {
    for (const TraceCheckResult& result : results) {
      if (result.passed() == passed) html += Row(trace, result);
    }
  }
  html += "</table>\n";
  // Open at the first failure unless the address names a state: one in a view (a token
  // expectation) before one about the whole step.
  std::string first;
  for (const bool in_view : {true, false}) {
    for (const TraceCheckResult& result : results) {
      if (!first.empty() || result.passed()) continue;
      if (in_view == result.violations.front().view.empty()) continue;
      first = Fragment(trace, result.violations.front());
    }
  }
  if (!first.empty()) {
    html += "<script>if(!location.hash)history.replaceState(null,'','#" + first + "');</script>\n";
  }
  return html + "</section>\n";
}

}  // namespace gos
