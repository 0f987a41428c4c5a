#include "cli/sweep_flags.h"

#include <CLI/CLI.hpp>

namespace gos {

void AddEpisodeSweepFlags(CLI::App* command, EpisodeSweepFlags* flags) {
  command->add_option("--task", flags->task, "task name, or all")->required();
  command->add_option("--variant", flags->variant, "canonical, challenging or challenging_train")
      ->capture_default_str();
  command->add_option("--episodes", flags->episodes, "episodes per task")
      ->required()
      ->check(CLI::Range(1, 1000000));
  command->add_option("--seed", flags->seed, "first seed (seeds S .. S+N-1 per task)")
      ->capture_default_str();
  command->add_option("--max-steps", flags->max_steps, "keyframe steps per episode")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  command->add_option("--segments", flags->segments, "segment source: parts or auto")
      ->capture_default_str();
}

}  // namespace gos
