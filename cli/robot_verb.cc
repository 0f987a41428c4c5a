// gos robot fk: TCP pose of the Panda for given joint positions, as JSON.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli/robot_flags.h"
#include "cli/verbs.h"
#include "engine/kinematics.h"
#include "engine/panda.h"
#include "engine/robot_model.h"
#include "scenes/scene.h"

namespace gos {
namespace {

struct RobotFkArgs {
  std::string q_csv;  // "Q1,...,Q7", rad
  std::filesystem::path robot_urdf;
  std::filesystem::path robot_root;
};

using Json = nlohmann::ordered_json;

Eigen::VectorXd ParseJointList(const std::string& csv, int expected) {
  std::vector<double> values;
  std::stringstream stream(csv);
  std::string item;
  while (std::getline(stream, item, ',')) {
    size_t used = 0;
    double value = 0;
    try {
      value = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    while (used < item.size() && std::isspace(static_cast<unsigned char>(item[used]))) ++used;
    if (item.empty() || used != item.size()) {
      throw std::invalid_argument("--q: '" + item + "' is not a number");
    }
    if (!std::isfinite(value)) throw std::invalid_argument("--q: '" + item + "' is not finite");
    values.push_back(value);
  }
  if (static_cast<int>(values.size()) != expected) {
    throw std::invalid_argument("--q: expected " + std::to_string(expected) +
                                " comma-separated joint positions, got " +
                                std::to_string(values.size()));
  }
  return Eigen::Map<Eigen::VectorXd>(values.data(), expected);
}

Json Rows(const Eigen::Matrix4d& m) {
  Json rows = Json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

int RunRobotFk(const RobotFkArgs& args) {
  const Eigen::VectorXd q = ParseJointList(args.q_csv, kPandaArmJoints);
  const std::filesystem::path urdf =
      args.robot_urdf.empty() ? DefaultPandaUrdfPath() : args.robot_urdf;
  const RobotModel model = LoadUrdfFile(urdf, args.robot_root);
  const SerialChain arm = MakePandaArmChain(model);
  const Eigen::Isometry3d X_BaseTcp = arm.CalcToolPose(q);
  const Eigen::Isometry3d X_WorldTcp = PandaBasePoseInWorld() * X_BaseTcp;
  Json json;
  json["q"] = std::vector<double>(q.data(), q.data() + q.size());
  json["within_limits"] = arm.WithinLimits(q);
  json["base_from_tcp"] = Rows(X_BaseTcp.matrix());
  json["world_from_tcp"] = Rows(X_WorldTcp.matrix());
  std::printf("%s\n", json.dump(2).c_str());
  return 0;
}

VerbRunner AddRobotFlags(CLI::App* command) {
  command->require_subcommand(1);
  const auto fk = std::make_shared<RobotFkArgs>();
  CLI::App* fk_command =
      command->add_subcommand("fk", "forward kinematics of the Panda TCP, as JSON");
  fk_command->add_option("--q", fk->q_csv, "seven joint positions Q1,...,Q7 in rad")->required();
  AddRobotModelFlags(fk_command, &fk->robot_urdf, &fk->robot_root);
  return [fk, fk_command] { return fk_command->parsed() ? RunRobotFk(*fk) : kExitBadInput; };
}

}  // namespace

Verb RobotVerb() { return {"robot", "robot kinematics tools", AddRobotFlags}; }

}  // namespace gos
