// Text for HTML: the snapshot page (studio/snapshot.cc) and the golden-image report
// (tests/support/golden.cc) put scene and trace text into markup.
#pragma once

#include <string>
#include <string_view>

namespace gos {

// Escaped for element content and quoted attribute values: & < > " '.
std::string EscapeHtml(std::string_view text);

}  // namespace gos
