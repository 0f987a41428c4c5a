// TEMPORARY placeholder; the real task replaces this file.
#include "scenes/tasks/placeholder_task.h"
#include "scenes/tasks/tasks.h"

namespace gos {
std::shared_ptr<const TaskSpec> MakeOpenGrillTask() { return std::make_shared<PlaceholderTask>("open_grill"); }
}  // namespace gos
