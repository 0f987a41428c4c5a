// The `gos` command line: parses verbs and flags with CLI11 and dispatches to commands.h.
// Every error is one line on stderr and a non-zero exit; --help works on every verb.
#include <cctype>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <iostream>
#include <set>
#include <string>

#include <CLI/CLI.hpp>

#include "base/error.h"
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

// CLI11 2.1 converts integers with strtoull / strtoll in base 0: a seed of -1 became 2^64 - 1,
// 2^64 and beyond saturated there, and "010" was octal. Every integer flag takes decimal digits
// (a sign for signed types) within its type; leading zeros are dropped (so "010" is 10).
// Returns the refusal, or "" with `text` made plain for CLI11.
std::string CheckDecimalInteger(std::string& text, bool is_signed) {
  const std::string shown = "'" + text.substr(0, 40) + (text.size() > 40 ? "...'" : "'");
  const std::string refusal = shown + (is_signed ? " is not a decimal whole number"
                                                 : " is not a whole number from 0 to "
                                                   "18446744073709551615");
  const bool negative = is_signed && !text.empty() && text[0] == '-';
  const size_t first = is_signed && !text.empty() && (text[0] == '-' || text[0] == '+') ? 1 : 0;
  if (first == text.size()) return refusal;
  for (size_t k = first; k < text.size(); ++k) {
    if (!std::isdigit(static_cast<unsigned char>(text[k]))) return refusal;
  }
  const size_t nonzero = std::min(text.find_first_not_of('0', first), text.size() - 1);
  std::string digits = (negative ? "-" : "") + text.substr(nonzero);
  std::errc error;
  if (is_signed) {
    int64_t value = 0;
    error = std::from_chars(digits.data(), digits.data() + digits.size(), value).ec;
  } else {
    uint64_t value = 0;
    error = std::from_chars(digits.data(), digits.data() + digits.size(), value).ec;
  }
  if (error != std::errc()) return is_signed ? shown + " is out of range" : refusal;
  text = std::move(digits);
  return "";
}

// Applies CheckDecimalInteger to every integer option of `app` and its subcommands (a
// transform: it runs before their checks, such as ranges, and may rewrite the text).
void RequireDecimalIntegers(CLI::App* app) {
  for (CLI::Option* option : app->get_options()) {
    const std::string type = option->get_type_name();
    const bool is_unsigned = type.rfind("UINT", 0) == 0;
    if (!is_unsigned && type.rfind("INT", 0) != 0) continue;
    option->transform(CLI::Validator(
        [is_unsigned](std::string& text) { return CheckDecimalInteger(text, !is_unsigned); }, ""));
  }
  for (CLI::App* command : app->get_subcommands([](CLI::App*) { return true; })) {
    RequireDecimalIntegers(command);
  }
}

// Seeds first .. first + count - 1 must not wrap past 2^64 - 1.
void CheckSeedRange(uint64_t first, int count) {
  if (count > 0 && first > UINT64_MAX - static_cast<uint64_t>(count - 1)) {
    throw InputError("--seed " + std::to_string(first) + " with --episodes " +
                     std::to_string(count) + " runs past the last seed, 18446744073709551615");
  }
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
  render_command
      ->add_option("--variant", render.variant,
                   "canonical, challenging or challenging_train (with --task)")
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

  bench_command->add_flag("--policy", bench.policy,
                          "also time the gos and sam forward passes (small config, 6 views x 20 "
                          "segments, 2 threads) and count their FLOPs");
  bench_command->add_flag("--record", bench.record,
                          "also time gos record of a 10-step episode (scripted expert, "
                          "open_oven challenging seed 0: frames, video, trace, HTML)");

  InferArgs infer;
  CLI::App* infer_command = app.add_subcommand(
      "infer", "one policy forward pass on a task scene's first observation, written as a trace");
  infer_command->add_option("--task", infer.task, "task name")->required();
  infer_command
      ->add_option("--variant", infer.variant, "canonical, challenging or challenging_train")
      ->capture_default_str();
  infer_command->add_option("--seed", infer.seed, "scene seed")->capture_default_str();
  CLI::Option* infer_checkpoint =
      infer_command->add_option("--checkpoint", infer.checkpoint, "a trained policy (gos train)");
  infer_command
      ->add_option("--model", infer.model,
                   "without --checkpoint: default, clip, vlm, sam, merge, prune or gos (untrained)")
      ->capture_default_str()
      ->excludes(infer_checkpoint);
  infer_command->add_option("--config", infer.config, "without --checkpoint: small or paper")
      ->capture_default_str()
      ->excludes(infer_checkpoint);
  infer_command
      ->add_option("--init-seed", infer.init_seed,
                   "seed of the parameter initialisation (untrained network)")
      ->capture_default_str()
      ->excludes(infer_checkpoint);
  infer_command->add_option("--segments", infer.segments, "segment source: parts or auto")
      ->capture_default_str();
  infer_command->add_option("--size", infer.size_px, "camera size, px (default: the config's)")
      ->check(CLI::Range(8, 4096));
  infer_command->add_option("--trace", infer.trace, "trace JSON to write")->required();

  FlopsArgs flops;
  CLI::App* flops_command =
      app.add_subcommand("flops", "analytic FLOP count of a model variant and config, per module");
  flops_command->add_option("--model", flops.model, "default, clip, vlm, sam, merge, prune or gos")
      ->capture_default_str();
  flops_command->add_option("--config", flops.config, "small or paper")->capture_default_str();
  flops_command->add_option("--segments", flops.segments, "segments per view")
      ->capture_default_str()
      ->check(CLI::Range(1, 20));
  flops_command->add_flag("--json", flops.json, "print one JSON object");

  DemosArgs demos;
  CLI::App* demos_command = app.add_subcommand(
      "demos", "record scripted expert demonstrations (keyframes + observations) into a dataset");
  demos_command->add_option("--task", demos.task, "task name, or all")->required();
  demos_command
      ->add_option("--variant", demos.variant, "canonical, challenging or challenging_train")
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

  TrainArgs train;
  CLI::App* train_command = app.add_subcommand(
      "train",
      "train a policy by imitation on a dataset folder (every task in it); a checkpoint "
      "every epoch");
  train_command->add_option("--data", train.data, "dataset folder (gos demos)")->required();
  train_command->add_option("--model", train.model, "default, clip, vlm, sam, merge, prune or gos")
      ->capture_default_str();
  train_command
      ->add_option("--config", train.config, "small, paper, or a JSON file of config fields")
      ->capture_default_str();
  train_command->add_option("--out", train.out, "checkpoint to write (every epoch)")->required();
  train_command->add_flag("--resume", train.resume, "continue the checkpoint at --out");
  train_command->add_option("--epochs", train.epochs, "epochs in all (with --resume: the total)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  train_command->add_option("--batch", train.batch, "samples per step (all ranks together)")
      ->capture_default_str()
      ->check(CLI::Range(1, 65536));
  train_command->add_option("--lr", train.lr, "peak learning rate (AdamW)")
      ->capture_default_str()
      ->check(CLI::Range(1e-9, 10.0));
  train_command->add_option("--weight-decay", train.weight_decay, "AdamW weight decay")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10.0));
  train_command
      ->add_option("--warmup", train.warmup,
                   "linear warm-up steps (at most a tenth of all steps), then cosine decay")
      ->capture_default_str()
      ->check(CLI::Range(int64_t{0}, int64_t{1} << 40));
  train_command->add_option("--seed", train.seed, "initialisation, shuffling, augmentation")
      ->capture_default_str();
  train_command->add_option("--threads", train.threads, "LibTorch threads")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  train_command->add_option("--tasks", train.tasks, "only these tasks, comma-separated");
  train_command->add_flag("--no-augment", train.no_augment, "train without augmentation");
  train_command->add_flag("--no-prefetch", train.no_prefetch,
                          "load each batch on the training thread (no loader thread)");
  train_command->add_option("--cache-mb", train.cache_mb, "decoded samples kept in memory, MiB")
      ->capture_default_str()
      ->check(CLI::Range(0, 1 << 24));
  train_command->add_option("--world-size", train.world_size, "data-parallel processes")
      ->capture_default_str()
      ->check(CLI::Range(1, 4096));
  train_command->add_option("--rank", train.rank, "this process's rank, 0 .. world size - 1")
      ->capture_default_str()
      ->check(CLI::Range(0, 4095));
  train_command->add_option("--master", train.master, "HOST:PORT of rank 0's rendezvous")
      ->capture_default_str();

  ReplayArgs replay;
  CLI::App* replay_command = app.add_subcommand(
      "replay", "re-execute a recorded demo's keyframes; prints success and reason as JSON");
  replay_command->add_option("--demo", replay.demo, "episode folder (DIR/TASK/VARIANT/episode_N)")
      ->required();

  EvalArgs eval;
  CLI::App* eval_command = app.add_subcommand(
      "eval",
      "closed-loop evaluation in the simulator (up to --max-steps keyframe steps per episode); "
      "writes per-episode results and success rates with 95% Wilson intervals as JSON");
  CLI::Option* eval_checkpoint =
      eval_command->add_option("--checkpoint", eval.checkpoint, "the policy (gos train)");
  eval_command
      ->add_flag("--expert", eval.expert,
                 "instead of a policy: the scripted expert's plan through the same loop")
      ->excludes(eval_checkpoint);
  eval_command->add_option("--task", eval.task, "task name, or all")->required();
  eval_command->add_option("--variant", eval.variant, "canonical, challenging or challenging_train")
      ->capture_default_str();
  eval_command->add_option("--episodes", eval.episodes, "episodes per task")
      ->required()
      ->check(CLI::Range(1, 1000000));
  eval_command->add_option("--seed", eval.seed, "first seed (seeds S .. S+N-1 per task)")
      ->capture_default_str();
  eval_command
      ->add_option("--shard", eval.shard,
                   "I/N: run only episodes I, I+N, I+2N, ... of the sweep (0 <= I < N); join "
                   "the shards with gos eval-merge")
      ->capture_default_str();
  eval_command->add_option("--out", eval.out, "results JSON to write")->required();
  eval_command->add_option("--size", eval.size_px, "camera width and height, px")
      ->capture_default_str()
      ->check(CLI::Range(8, 4096));
  eval_command->add_option("--max-steps", eval.max_steps, "keyframe steps per episode")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  eval_command->add_option("--segments", eval.segments, "segment source: parts or auto")
      ->capture_default_str();

  EvalMergeArgs eval_merge;
  CLI::App* eval_merge_command = app.add_subcommand(
      "eval-merge", "join gos eval shards into one results JSON and recompute the aggregates");
  eval_merge_command->add_option("inputs", eval_merge.inputs, "results JSON files")->required();
  eval_merge_command->add_option("--out", eval_merge.out, "merged results JSON to write")
      ->required();

  RecordArgs record;
  CLI::App* record_command = app.add_subcommand(
      "record",
      "roll out a policy (or the scripted expert) in a task scene and write debug frames, an "
      "H.264 video, the episode's trace and an HTML snapshot");
  CLI::Option* record_checkpoint =
      record_command->add_option("--checkpoint", record.checkpoint, "the policy (gos train)");
  record_command
      ->add_flag("--expert", record.expert, "roll out the scripted expert instead of a policy")
      ->excludes(record_checkpoint);
  record_command->add_option("--task", record.task, "task name")->required();
  record_command
      ->add_option("--variant", record.variant, "canonical, challenging or challenging_train")
      ->capture_default_str();
  record_command->add_option("--seed", record.seed, "scene seed")->capture_default_str();
  record_command->add_option("--out", record.out, "output folder")->required();
  record_command->add_flag("--frames-only", record.frames_only,
                           "write the frames and the trace only (no video, no HTML)");
  record_command
      ->add_option("--size", record.size_px,
                   "camera width and height, px (default: the checkpoint's image size; 96 with "
                   "--expert)")
      ->check(CLI::Range(8, 4096));
  record_command->add_option("--max-steps", record.max_steps, "keyframe steps at most")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  record_command
      ->add_option("--block", record.block,
                   "block whose token groups the frames show (0 = before the first block; "
                   "default: the last)")
      ->check(CLI::Range(0, 1000));
  record_command->add_option("--fps", record.fps, "video frames per second (one frame per step)")
      ->capture_default_str()
      ->check(CLI::Range(1, 60));
  record_command->add_option("--segments", record.segments, "segment source: parts or auto")
      ->capture_default_str();

  SnapshotArgs snapshot;
  CLI::App* snapshot_command = app.add_subcommand(
      "snapshot",
      "write a self-contained HTML page that steps through a trace's blocks view by view");
  snapshot_command->add_option("--trace", snapshot.trace, "trace JSON (gos infer, gos record)")
      ->required();
  snapshot_command->add_option("--out", snapshot.out, "HTML file to write")->required();

  StudioArgs studio;
  CLI::App* studio_command = app.add_subcommand(
      "studio",
      "the interactive token studio (Dear ImGui): a window when a display exists, or --headless "
      "driven by a script");
  CLI::Option* studio_trace =
      studio_command->add_option("--trace", studio.trace, "trace JSON to open");
  CLI::Option* studio_checkpoint =
      studio_command
          ->add_option("--checkpoint", studio.checkpoint,
                       "instead of --trace: run this policy once on a task scene (gos infer)")
          ->excludes(studio_trace);
  CLI::Option* studio_task =
      studio_command->add_option("--task", studio.task, "with --checkpoint: task name")
          ->needs(studio_checkpoint);
  studio_checkpoint->needs(studio_task);
  studio_command
      ->add_option("--variant", studio.variant,
                   "with --checkpoint: canonical, challenging or "
                   "challenging_train")
      ->capture_default_str()
      ->needs(studio_checkpoint);
  studio_command->add_option("--seed", studio.seed, "with --checkpoint: scene seed")
      ->capture_default_str()
      ->needs(studio_checkpoint);
  CLI::Option* studio_headless = studio_command->add_flag(
      "--headless", studio.headless, "draw offscreen (EGL) and run --script; captures go to --out");
  studio_command
      ->add_option("--script", studio.script,
                   "one command per line: load TRACE, step N, block K, view NAME, overlay "
                   "groups|heatmap|rgb|depth, capture NAME")
      ->needs(studio_headless);
  studio_command->add_option("--out", studio.out, "folder for captures")->needs(studio_headless);
  studio_command->add_option("--width", studio.width, "framebuffer width, px")
      ->capture_default_str()
      ->check(CLI::Range(320, 8192));
  studio_command->add_option("--height", studio.height, "framebuffer height, px")
      ->capture_default_str()
      ->check(CLI::Range(240, 8192));

  RequireDecimalIntegers(&app);

  // A clearer message than CLI11's for a verb we do not have.
  if (argc >= 2 && argv[1][0] != '-') {
    const std::set<std::string> verbs = {"render", "robot",    "bench", "demos", "replay",
                                         "infer",  "flops",    "train", "eval",  "eval-merge",
                                         "record", "snapshot", "studio"};
    if (!verbs.count(argv[1])) {
      std::fprintf(
          stderr,
          "gos: unknown command '%s' (commands: render, robot, bench, demos, replay, infer, "
          "flops, train, eval, eval-merge, record, snapshot, studio; see gos --help)\n",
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
    if (demos_command->parsed()) {
      CheckSeedRange(demos.seed, demos.episodes);
      return RunDemos(demos);
    }
    if (replay_command->parsed()) return RunReplay(replay);
    if (eval_command->parsed()) {
      CheckSeedRange(eval.seed, eval.episodes);
      return RunEval(eval);
    }
    if (eval_merge_command->parsed()) return RunEvalMerge(eval_merge);
    if (fk_command->parsed()) return RunRobotFk(fk);
    if (bench_command->parsed()) return RunBench(bench);
    if (infer_command->parsed()) return RunInfer(infer);
    if (flops_command->parsed()) return RunFlops(flops);
    if (record_command->parsed()) return RunRecord(record);
    if (snapshot_command->parsed()) return RunSnapshot(snapshot);
    if (studio_command->parsed()) return RunStudio(studio);
    if (train_command->parsed()) {
      for (const CLI::Option* option : train_command->get_options()) {
        if (option->count() > 0) train.given.insert(option->get_name());
      }
      return RunTrain(train);
    }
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
