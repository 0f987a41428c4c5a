// TEMPORARY while issue 6 lands in parts: a stand-in so the tree links before `gos record`
// exists. Deleted by the change that adds RunRecord.
#include <stdexcept>

#include "studio/commands.h"

namespace gos {
int RunRecord(const RecordArgs&) { throw std::runtime_error("gos record is not built yet"); }
}  // namespace gos
