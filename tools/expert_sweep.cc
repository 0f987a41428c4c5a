// Runs a task's scripted expert over many seeds without rendering and prints the success
// rate, the keyframe actions per episode and the failure reasons:
//   expert_sweep TASK|all canonical|challenging SEEDS [FIRST_SEED] [--verbose] [--object-frame]
// --verbose prints every action of a failed episode (target, gripper, what the executor did).
// --object-frame prints every episode's action targets in the task object's root frame (m) as
// it stood before the expert ran: a keyframe fixed to the object prints the same in every
// episode, one the expert chooses among several (by reachability) prints a few clusters; and
// the object's pose (m, yaw) with the episode's outcome, to tell which poses fail.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <string>

#include "base/error.h"
#include "scenes/expert.h"
#include "scenes/task.h"
#include "scenes/task_scene.h"

int main(int argc, char** argv) {
  bool verbose = false;
  bool object_frame = false;
  for (; argc > 1; --argc) {
    const std::string last = argv[argc - 1];
    if (last == "--verbose") {
      verbose = true;
    } else if (last == "--object-frame") {
      object_frame = true;
    } else {
      break;
    }
  }
  if (argc < 4) {
    std::fprintf(stderr,
                 "usage: expert_sweep TASK|all canonical|challenging SEEDS [FIRST_SEED] "
                 "[--verbose] [--object-frame]\n");
    return 2;
  }
  try {
    const std::string task_arg = argv[1];
    const gos::Variant variant = gos::ParseVariant(argv[2]);
    const int seeds = std::stoi(argv[3]);
    const uint64_t first = argc > 4 ? std::stoull(argv[4]) : 0;
    std::vector<std::string> tasks;
    if (task_arg == "all") {
      for (const auto& task : gos::AllTasks()) tasks.push_back(task->name());
    } else {
      tasks.push_back(gos::FindTask(task_arg)->name());
    }
    for (const std::string& task : tasks) {
      int successes = 0;
      int with_constraints = 0;        // scenes that got at least one constraint object
      int blocking = 0, flanking = 0;  // constraint objects on the approach, beside it
      int with_blocking = 0;           // scenes with at least one on the approach
      std::map<std::string, int> failures;
      int min_actions = 1 << 30, max_actions = 0, total_actions = 0;
      const auto start = std::chrono::steady_clock::now();
      for (int i = 0; i < seeds; ++i) {
        gos::TaskScene scene = gos::MakeTaskScene(task, variant, first + i);
        with_constraints += scene.episode.constraint_bodies.empty() ? 0 : 1;
        bool any_blocking = false;
        for (const bool blocks : scene.episode.constraint_blocks_approach) {
          ++(blocks ? blocking : flanking);
          any_blocking |= blocks;
        }
        with_blocking += any_blocking ? 1 : 0;
        const Eigen::Isometry3d X_WorldObject =
            scene.scene->world().GetRootPose(scene.episode.task_body);
        const gos::ExpertRun run = gos::RunExpert(scene);
        if (object_frame) {
          const Eigen::Vector3d p_WO = X_WorldObject.translation();
          const Eigen::Vector3d x_WO = X_WorldObject.linear().col(0);
          std::printf("%s seed %llu: object at (%.3f, %.3f, %.3f) m, yaw %.1f deg, %s\n",
                      task.c_str(), static_cast<unsigned long long>(first + i), p_WO.x(), p_WO.y(),
                      p_WO.z(), std::atan2(x_WO.y(), x_WO.x()) * 180 / std::numbers::pi,
                      run.check.success ? "success" : "failure");
        }
        for (size_t a = 0; object_frame && a < run.plan.size(); ++a) {
          const Eigen::Vector3d p_O =
              X_WorldObject.inverse() * run.plan[a].X_WorldTcp.translation();
          std::printf("%s seed %llu action %zu: (%.3f, %.3f, %.3f) in the object's frame\n",
                      task.c_str(), static_cast<unsigned long long>(first + i), a, p_O.x(), p_O.y(),
                      p_O.z());
        }
        const int actions = static_cast<int>(run.plan.size());
        min_actions = std::min(min_actions, actions);
        max_actions = std::max(max_actions, actions);
        total_actions += actions;
        if (run.check.success) {
          ++successes;
        } else {
          ++failures[run.check.reason];
          std::fprintf(stderr, "%s seed %llu: %s\n", task.c_str(),
                       static_cast<unsigned long long>(first + i), run.check.reason.c_str());
          for (size_t a = 0; verbose && a < run.motions.size(); ++a) {
            const gos::MotionResult& m = run.motions[a];
            const Eigen::Vector3d p = run.plan[a].X_WorldTcp.translation();
            std::fprintf(stderr,
                         "  action %zu: (%.3f, %.3f, %.3f) %s%s -> %s, %.1f mm off%s, off path "
                         "%.1f mm, %d steps\n",
                         a, p.x(), p.y(), p.z(), run.plan[a].gripper_open ? "open" : "closed",
                         run.plan[a].ignore_collisions ? " (contact)" : "",
                         m.failure.empty() ? "reached" : m.failure.c_str(),
                         m.position_error_m * 1000, m.followed_held_joint ? ", held joint" : "",
                         m.off_path_m * 1000, m.steps);
          }
        }
      }
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::printf(
          "%s %s: %d/%d successes (%.1f%%), %.2f s per episode, keyframe actions %d-%d (mean "
          "%.1f), %d/%d scenes with constraint objects (%d on the approach in %d scenes, %d "
          "flanking)\n",
          task.c_str(), gos::VariantName(variant), successes, seeds, 100.0 * successes / seeds,
          seconds / seeds, min_actions, max_actions, static_cast<double>(total_actions) / seeds,
          with_constraints, seeds, blocking, with_blocking, flanking);
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "expert_sweep: %s\n", error.what());
    return 1;
  }
  return 0;
}
