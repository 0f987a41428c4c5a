// Factories of the five tasks (one file each in scenes/tasks/).
#pragma once

#include <memory>

#include "scenes/task.h"

namespace gos {

std::shared_ptr<const TaskSpec> MakeOpenOvenTask();
std::shared_ptr<const TaskSpec> MakeTurnOvenOnTask();
std::shared_ptr<const TaskSpec> MakeOpenGrillTask();
std::shared_ptr<const TaskSpec> MakeCloseGrillTask();
std::shared_ptr<const TaskSpec> MakeGetIceFromFridgeTask();

}  // namespace gos
