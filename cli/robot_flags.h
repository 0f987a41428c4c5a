// --robot-urdf and --robot-root, shared by gos render and gos robot fk.
#pragma once

#include <filesystem>

namespace CLI {
class App;
}  // namespace CLI

namespace gos {

void AddRobotModelFlags(CLI::App* command, std::filesystem::path* urdf,
                        std::filesystem::path* root);

}  // namespace gos
