// The flags that pick a sweep of closed-loop episodes, shared by gos eval and gos diagnose:
// --task, --variant, --episodes, --seed, --max-steps, --segments.
#pragma once

#include <cstdint>
#include <string>

namespace CLI {
class App;
}  // namespace CLI

namespace gos {

struct EpisodeSweepFlags {
  std::string task;  // a task name or "all"
  std::string variant = "canonical";
  int episodes = 0;  // per task, seeds seed .. seed + episodes - 1
  uint64_t seed = 0;
  int max_steps = 25;              // keyframe steps per episode
  std::string segments = "parts";  // parts | auto
};

// Adds the six flags to `command`, parsed into *flags (which must outlive the parse).
void AddEpisodeSweepFlags(CLI::App* command, EpisodeSweepFlags* flags);

}  // namespace gos
