// gos replay: re-executes a recorded demo's keyframe actions in a fresh scene of the same task,
// variant and seed, and prints the check as JSON. A replay that fails the task is a result,
// not an error: the exit code is 0 and "success" is false.
#include <cstdio>
#include <filesystem>
#include <memory>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli/verbs.h"
#include "scenes/dataset.h"

namespace gos {
namespace {

struct ReplayArgs {
  std::filesystem::path demo;  // an episode folder
};

int RunReplay(const ReplayArgs& args) {
  // Every observation's files must be there: a demo without its images is broken, whatever
  // its keyframes replay to.
  const DemoEpisode episode = DatasetReader::LoadEpisode(args.demo);
  const ReplayResult replay = ReplayEpisode(episode);
  nlohmann::ordered_json json;
  json["demo"] = episode.dir.string();
  json["task"] = episode.task;
  json["variant"] = VariantName(episode.variant);
  json["seed"] = episode.seed;
  json["success"] = replay.check.success;
  json["reason"] = replay.check.reason;
  json["steps"] = replay.steps;
  json["keyframes"] = episode.keyframes.size();
  json["keyframes_executed"] = replay.actions_executed;
  json["motion_failure"] = replay.failure;
  json["recorded_success"] = episode.success;
  json["recorded_steps"] = episode.steps;
  std::printf("%s\n", json.dump(2).c_str());
  return 0;
}

VerbRunner AddReplayFlags(CLI::App* command) {
  const auto args = std::make_shared<ReplayArgs>();
  command->add_option("--demo", args->demo, "episode folder (DIR/TASK/VARIANT/episode_N)")
      ->required();
  return [args] { return RunReplay(*args); };
}

}  // namespace

Verb ReplayVerb() {
  return {"replay", "re-execute a recorded demo's keyframes; prints success and reason as JSON",
          AddReplayFlags};
}

}  // namespace gos
