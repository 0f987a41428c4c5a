// The HTML snapshot (`gos snapshot`, and `gos record`'s DIR/snapshot.html): one self-contained
// page that steps through a trace's blocks view by view. The page needs no network: the viewer
// (studio/snapshot_viewer.{html,js,css}, embedded at build time) draws the overlays in the
// browser from the label maps and the blocks, so the file holds only a compact copy of the
// trace (no depth images; heatmaps quantised to 8 bits) and each view's RGB image as base64.
//
// Escaping: the trace goes into <script type="application/json" id="trace"> with every '<',
// '>', '&', U+2028 and U+2029 written as a \uXXXX escape (so no "</script" or "<!--" can occur
// in it); the title goes into the markup HTML-escaped; the viewer builds every other text node
// with textContent.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "policy/influence.h"
#include "policy/trace.h"

namespace gos {

// What a page may show besides its trace: a second trace side by side (`gos snapshot --trace A
// --trace B`, one shared step and block cursor) and the counterfactual influence of the first
// trace's segments (`gos influence`, policy/influence.h).
struct SnapshotExtras {
  std::string name;  // the first trace's label ("" for one trace)
  const EpisodeTrace* compare = nullptr;
  std::string compare_name;
  const InfluenceReport* influence = nullptr;
  // When not empty, a section placed first in the <body>, above the viewer: `gos check`'s
  // results (studio/snapshot_checks.h), markup the caller has escaped.
  std::string checks_html;
};

// The compact JSON the viewer reads, already safe to place inside a <script> element:
// {"name", "goal_parts", "steps", "outcome", "first_failing_step", "title", "compare": the same
// for the second trace, or null}. Per step: its fields, "action", "result" (the trace's step
// result plus "fails" and "line", studio/trace_review.h; or null), "goal_parts"
// (TrackGoalParts: per part and view, a cell per block), "influence" (or null) and the views.
// Per view: camera, width, height, segments (name, area_px, bbox_px), blocks (as in the
// trace), heatmap_size, heatmap_min, heatmap_max and heatmap_u8 (base64 of heatmap_size^2
// bytes: the visual style's heat level times 255, rounded; "" without a heatmap), argmax_px,
// predicted_px and reference_px (the targets projected into the view, or null), labels (the
// trace's run-length pairs), rgb_png (base64, "" when not recorded).
std::string SnapshotTraceJson(const EpisodeTrace& trace, const std::string& title,
                              const SnapshotExtras& extras = {});

// The whole page. `title` (any text; escaped) names it in the tab and the header.
std::string BuildSnapshotHtml(const EpisodeTrace& trace, const std::string& title,
                              const SnapshotExtras& extras = {});

// Writes BuildSnapshotHtml(trace, title, extras) to `out` atomically; title "" means one
// made from the task, variant and seed. Throws InputError when the file cannot be written.
void WriteSnapshot(const std::filesystem::path& out, const EpisodeTrace& trace,
                   const std::string& title = "", const SnapshotExtras& extras = {});

// The viewer's sources, generated from studio/snapshot_viewer.* (studio/snapshot.cmake).
std::string_view SnapshotViewerHtml();
std::string_view SnapshotViewerJs();
std::string_view SnapshotViewerCss();

}  // namespace gos
