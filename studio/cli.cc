// The `gos` command line: parses verbs and flags with CLI11 and dispatches to commands.h.
// Every error is one line on stderr and a non-zero exit; --help works on every verb.
#include <cstdio>
#include <exception>
#include <iostream>
#include <set>
#include <string>

#include <CLI/CLI.hpp>

#include "engine/error.h"
#include "studio/commands.h"

namespace gos {

namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitFailure = 1;

void AddRobotFlags(CLI::App* command, std::filesystem::path* urdf, std::filesystem::path* root) {
  command->add_option("--robot-urdf", *urdf,
                      "Panda URDF to use instead of the shipped one (e.g. a franka_description "
                      "tree)");
  command->add_option("--robot-root", *root,
                      "asset root for --robot-urdf: package:// and relative paths must stay "
                      "inside it (default: the URDF's folder)");
}

int Main(int argc, char** argv) {
  CLI::App app{"GoS Studio: Panda manipulation scenes, the GoS policy, and its token views", "gos"};
  app.require_subcommand(1);
  app.fallthrough(false);

  RenderArgs render;
  CLI::App* render_command =
      app.add_subcommand("render", "render a scene's six cameras (RGB, depth, part ids)");
  CLI::Option* render_scene = render_command->add_option("--scene", render.scene, "scene name")
                                  ->capture_default_str()
                                  ->check(CLI::IsMember({"panda_table"}));
  CLI::Option* render_task =
      render_command->add_option("--task", render.task, "render a task's scene instead of --scene");
  render_scene->excludes(render_task);
  render_command->add_option("--variant", render.variant, "canonical or challenging (with --task)")
      ->capture_default_str()
      ->needs(render_task);
  render_command->add_option("--seed", render.seed, "randomisation seed")->capture_default_str();
  render_command->add_option("--out", render.out, "output folder")->required();
  render_command->add_option("--size", render.size_px, "image width and height, px")
      ->capture_default_str()
      ->check(CLI::Range(8, 4096));
  AddRobotFlags(render_command, &render.robot_urdf, &render.robot_root);

  CLI::App* robot_command = app.add_subcommand("robot", "robot kinematics tools");
  robot_command->require_subcommand(1);
  RobotFkArgs fk;
  CLI::App* fk_command =
      robot_command->add_subcommand("fk", "forward kinematics of the Panda TCP, as JSON");
  fk_command->add_option("--q", fk.q_csv, "seven joint positions Q1,...,Q7 in rad")->required();
  AddRobotFlags(fk_command, &fk.robot_urdf, &fk.robot_root);

  BenchArgs bench;
  CLI::App* bench_command =
      app.add_subcommand("bench", "measure rendering and physics speed; prints one JSON object");
  bench_command
      ->add_option("--observations", bench.observations, "observations rendered (median reported)")
      ->capture_default_str()
      ->check(CLI::Range(30, 100000));
  bench_command->add_option("--physics-steps", bench.physics_steps, "physics steps timed")
      ->capture_default_str()
      ->check(CLI::Range(240, 10000000));
  bench_command->add_option("--size", bench.size_px, "camera size, px")
      ->capture_default_str()
      ->check(CLI::Range(8, 4096));

  DemosArgs demos;
  CLI::App* demos_command = app.add_subcommand(
      "demos", "record scripted expert demonstrations (keyframes + observations) into a dataset");
  demos_command->add_option("--task", demos.task, "task name, or all")->required();
  demos_command->add_option("--variant", demos.variant, "canonical or challenging")
      ->capture_default_str();
  demos_command->add_option("--episodes", demos.episodes, "episodes per task")
      ->required()
      ->check(CLI::Range(1, 1000000));
  demos_command->add_option("--seed", demos.seed, "first seed (seeds S .. S+N-1)")
      ->capture_default_str();
  demos_command->add_option("--out", demos.out, "dataset folder")->required();
  demos_command
      ->add_option("--every", demos.every,
                   "also an observation every K physics steps (240 Hz); 0 = keyframes only")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000000));
  demos_command->add_option("--jobs", demos.jobs, "worker processes")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  demos_command->add_option("--size", demos.size_px, "camera width and height, px")
      ->capture_default_str()
      ->check(CLI::Range(8, 4096));

  ReplayArgs replay;
  CLI::App* replay_command = app.add_subcommand(
      "replay", "re-execute a recorded demo's keyframes; prints success and reason as JSON");
  replay_command->add_option("--demo", replay.demo, "episode folder (DIR/TASK/VARIANT/episode_N)")
      ->required();

  // A clearer message than CLI11's for a verb we do not have.
  if (argc >= 2 && argv[1][0] != '-') {
    const std::set<std::string> verbs = {"render", "robot", "bench", "demos", "replay"};
    if (!verbs.count(argv[1])) {
      std::fprintf(stderr,
                   "gos: unknown command '%s' (commands: render, robot, bench, demos, replay; see "
                   "gos --help)\n",
                   argv[1]);
      return kExitBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    std::cout << app.help("", CLI::AppFormatMode::All);
    return 0;
  } catch (const CLI::ParseError& error) {
    // CLI11 raises help for a subcommand as CallForHelp too; anything else is bad usage.
    std::string message = error.what();
    for (char& c : message) {
      if (c == '\n') c = ' ';
    }
    std::fprintf(stderr, "gos: %s (see gos --help)\n", message.c_str());
    return kExitBadInput;
  }

  try {
    if (render_command->parsed())
      return render.task.empty() ? RunRender(render) : RunRenderTask(render);
    if (demos_command->parsed()) return RunDemos(demos);
    if (replay_command->parsed()) return RunReplay(replay);
    if (fk_command->parsed()) return RunRobotFk(fk);
    if (bench_command->parsed()) return RunBench(bench);
  } catch (const std::exception& error) {
    // Bad input (a file, a value) exits 2; a failing system (EGL, disk) exits 1.
    std::fprintf(stderr, "gos: error: %s\n", error.what());
    const bool bad_input = dynamic_cast<const InputError*>(&error) != nullptr ||
                           dynamic_cast<const std::invalid_argument*>(&error) != nullptr;
    return bad_input ? kExitBadInput : kExitFailure;
  }
  return kExitBadInput;
}

}  // namespace
}  // namespace gos

int GosMain(int argc, char** argv) { return gos::Main(argc, argv); }
