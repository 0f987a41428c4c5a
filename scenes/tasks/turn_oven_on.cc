// TEMPORARY placeholder; the real task replaces this file.
#include "scenes/tasks/placeholder_task.h"
#include "scenes/tasks/tasks.h"

namespace gos {
std::shared_ptr<const TaskSpec> MakeTurnOvenOnTask() { return std::make_shared<PlaceholderTask>("turn_oven_on"); }
}  // namespace gos
