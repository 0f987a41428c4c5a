// The `gos` verbs. Each Run* returns the process exit code; bad input throws InputError (or
// std::invalid_argument), which the CLI turns into a one-line message and exit code 2.
#pragma once

#include <cstdint>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace gos {

struct RenderArgs {
  std::string scene = "panda_table";
  std::string task;                   // set: render this task's scene instead of `scene`
  std::string variant = "canonical";  // with `task`
  uint64_t seed = 0;
  std::filesystem::path out;
  int size_px = 192;
  std::filesystem::path robot_urdf;
  std::filesystem::path robot_root;
};
int RunRender(const RenderArgs& args);
// gos render --task: the task scene's first observation (what a demo's obs_0000 holds).
int RunRenderTask(const RenderArgs& args);

struct RobotFkArgs {
  std::string q_csv;  // "Q1,...,Q7", rad
  std::filesystem::path robot_urdf;
  std::filesystem::path robot_root;
};
int RunRobotFk(const RobotFkArgs& args);

struct BenchArgs {
  int observations = 60;     // rendered observations; the median is reported
  int physics_steps = 4800;  // 20 s of simulated time at 240 Hz
  int size_px = 192;
  bool policy = false;  // also time the gos and sam forward passes (small config)
  bool record = false;  // also time `gos record` of a 10-step episode (expert, open_oven)
};
int RunBench(const BenchArgs& args);

struct DemosArgs {
  std::string task;  // a task name or "all"
  std::string variant = "canonical";
  int episodes = 0;  // per task, seeds seed .. seed + episodes - 1
  uint64_t seed = 0;
  std::filesystem::path out;
  int every = 0;  // also an observation every K physics steps; 0 = keyframes only
  int jobs = 1;   // worker processes
  int size_px = 192;
};
int RunDemos(const DemosArgs& args);

struct ReplayArgs {
  std::filesystem::path demo;  // an episode folder
};
int RunReplay(const ReplayArgs& args);

struct InferArgs {
  std::string task;
  std::string variant = "canonical";
  uint64_t seed = 0;
  std::filesystem::path checkpoint;  // set: its network; else --model/--config, untrained
  std::string model = "gos";
  std::string config = "small";
  uint64_t init_seed = 0;          // parameter initialisation when no checkpoint is given
  std::string segments = "parts";  // parts | auto (vlm always filters parts)
  int size_px = 0;                 // 0: the config's image size
  std::filesystem::path trace;
};
int RunInfer(const InferArgs& args);
// What RunInfer writes (args.trace unused): one step, no outcome.
struct EpisodeTrace;
EpisodeTrace InferEpisodeTrace(const InferArgs& args);

struct FlopsArgs {
  std::string model = "gos";
  std::string config = "small";
  int segments = 20;  // per view
  bool json = false;
};
int RunFlops(const FlopsArgs& args);

struct TrainArgs {
  std::filesystem::path data;    // a dataset folder (gos demos); every task in it
  std::string model = "gos";     // default, clip, vlm, sam, merge, prune or gos
  std::string config = "small";  // small, paper, or a JSON file of ModelConfig fields
  std::filesystem::path out;     // the checkpoint, rewritten at the end of every epoch
  bool resume = false;           // continue `out`
  int epochs = 10;
  int batch = 8;
  double lr = 5e-4;
  double weight_decay = 0.01;
  int64_t warmup = 200;  // steps
  uint64_t seed = 0;
  int threads = 2;
  std::string tasks;  // "a,b": only these; empty: all
  bool no_augment = false;
  bool no_prefetch = false;  // load batches on the training thread
  int cache_mb = 1024;       // decoded samples kept in memory
  int world_size = 1;
  int rank = 0;
  std::string master = "127.0.0.1:29500";  // HOST:PORT of rank 0's rendezvous
  // The flags given on the command line ("--lr"), for --resume.
  std::set<std::string> given;
};
int RunTrain(const TrainArgs& args);

struct EvalArgs {
  std::filesystem::path checkpoint;  // the policy; or --expert
  bool expert = false;               // the scripted expert's plan through the same loop
  std::string task;                  // a task name or "all"
  std::string variant = "canonical";
  int episodes = 0;  // per task, seeds seed .. seed + episodes - 1
  uint64_t seed = 0;
  std::string shard = "0/1";       // I/N: every N-th episode from the I-th (policy/evaluation.h)
  std::filesystem::path out;       // results.json
  int size_px = 192;               // camera size (the demos' default)
  int max_steps = 25;              // keyframe steps per episode
  std::string segments = "parts";  // parts | auto
};
int RunEval(const EvalArgs& args);

struct EvalMergeArgs {
  std::vector<std::filesystem::path> inputs;  // results.json files of gos eval (shards)
  std::filesystem::path out;
};
int RunEvalMerge(const EvalMergeArgs& args);

struct RecordArgs {
  std::filesystem::path checkpoint;  // the policy; or --expert
  bool expert = false;               // roll out the scripted expert instead
  std::string task;
  std::string variant = "canonical";
  uint64_t seed = 0;
  std::filesystem::path out;  // DIR/frames/*.png, episode.mp4, trace.json, snapshot.html
  bool frames_only = false;   // skip the video and the HTML
  int size_px = 0;            // camera size; 0: the checkpoint's image size (96 for expert)
  int max_steps = 25;
  int block = -1;  // block whose groups the frames show; -1: the last
  int fps = 2;     // video frames per second (one frame per step)
  std::string segments = "parts";
  bool quiet = false;  // no progress or summary lines (gos bench --record)
};
int RunRecord(const RecordArgs& args);

struct SnapshotArgs {
  std::filesystem::path trace;  // a trace file (gos infer --trace, gos record)
  std::filesystem::path out;    // the HTML file
};
int RunSnapshot(const SnapshotArgs& args);

struct StudioArgs {
  std::filesystem::path trace;  // load this trace at start
  // Or: one forward pass of this checkpoint on a task scene's first observation (gos infer).
  std::filesystem::path checkpoint;
  std::string task;
  std::string variant = "canonical";
  uint64_t seed = 0;
  bool headless = false;  // draw offscreen (EGL); needs --script and --out
  std::filesystem::path script;
  std::filesystem::path out;
  int width = 1280, height = 800;  // the UI's framebuffer, px
};
int RunStudio(const StudioArgs& args);

}  // namespace gos
