// TEMPORARY while issue 6 lands in parts: a stand-in so the tree links before `gos studio`
// exists. Deleted by the change that adds RunStudio.
#include <stdexcept>

#include "studio/commands.h"

namespace gos {
int RunStudio(const StudioArgs&) { throw std::runtime_error("gos studio is not built yet"); }
}  // namespace gos
