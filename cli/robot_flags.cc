#include "cli/robot_flags.h"

#include <CLI/CLI.hpp>

namespace gos {

void AddRobotModelFlags(CLI::App* command, std::filesystem::path* urdf,
                        std::filesystem::path* root) {
  command->add_option("--robot-urdf", *urdf,
                      "Panda URDF to use instead of the shipped one (e.g. a franka_description "
                      "tree)");
  command->add_option("--robot-root", *root,
                      "asset root for --robot-urdf: package:// and relative paths must stay "
                      "inside it (default: the URDF's folder)");
}

}  // namespace gos
