// TEMPORARY placeholder; the real task replaces this file.
#include "scenes/tasks/placeholder_task.h"
#include "scenes/tasks/tasks.h"

namespace gos {
std::shared_ptr<const TaskSpec> MakeGetIceFromFridgeTask() { return std::make_shared<PlaceholderTask>("get_ice_from_fridge"); }
}  // namespace gos
