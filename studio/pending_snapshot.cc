// TEMPORARY while issue 6 lands in parts: a stand-in so the tree links before `gos snapshot`
// exists. Deleted by the change that adds RunSnapshot.
#include <stdexcept>

#include "studio/commands.h"

namespace gos {
int RunSnapshot(const SnapshotArgs&) { throw std::runtime_error("gos snapshot is not built yet"); }
}  // namespace gos
