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

#include "policy/trace.h"

namespace gos {

// The compact JSON the viewer reads, already safe to place inside a <script> element.
// Per view: camera, width, height, segments (name, area_px, bbox_px), blocks (as in the trace),
// heatmap_size, heatmap_max and heatmap_u8 (base64 of heatmap_size^2 bytes, value / max * 255
// rounded; "" without a heatmap), argmax_px, labels (the trace's run-length pairs), rgb_png
// (base64, "" when not recorded).
std::string SnapshotTraceJson(const EpisodeTrace& trace, const std::string& title);

// The whole page. `title` (any text; escaped) names it in the tab and the header.
// `checks_html`, when not empty, is a section placed first in the <body>, above the viewer:
// `gos check`'s results (studio/snapshot_checks.h), markup the caller has escaped.
std::string BuildSnapshotHtml(const EpisodeTrace& trace, const std::string& title,
                              const std::string& checks_html = "");

// Writes BuildSnapshotHtml(trace, title, checks_html) to `out` atomically; title "" means one
// made from the task, variant and seed. Throws InputError when the file cannot be written.
void WriteSnapshot(const std::filesystem::path& out, const EpisodeTrace& trace,
                   const std::string& title = "", const std::string& checks_html = "");

// The viewer's sources, generated from studio/snapshot_viewer.* (studio/snapshot.cmake).
std::string_view SnapshotViewerHtml();
std::string_view SnapshotViewerJs();
std::string_view SnapshotViewerCss();

}  // namespace gos
