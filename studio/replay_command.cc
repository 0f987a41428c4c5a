// gos replay: re-executes a recorded demo's keyframe actions in a fresh scene of the same task,
// variant and seed, and prints the check as JSON. A replay that fails the task is a result,
// not an error: the exit code is 0 and "success" is false.
#include <cstdio>

#include <nlohmann/json.hpp>

#include "scenes/dataset.h"
#include "studio/commands.h"

namespace gos {

int RunReplay(const ReplayArgs& args) {
  const DemoEpisode episode = DatasetReader::LoadMeta(args.demo);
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

}  // namespace gos
