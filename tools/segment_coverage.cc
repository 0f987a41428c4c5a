// Measures, per task, how many goal parts that are visible (>= 16 px at 192 px) in the five
// heatmap views own a `parts` segment, for today's rule (segment at 192 px, border-clear parts
// first, 0.03% minimum area) and for the rule before 2026-12-17 (segment a 96 px render, the 20
// largest regions, 0.05% minimum area):
//   segment_coverage TASK|all canonical|challenging SEEDS [FIRST_SEED]
#include <cstdio>
#include <string>
#include <vector>

#include "engine/egl_context.h"
#include "engine/renderer.h"
#include "policy/segments.h"
#include "scenes/task.h"
#include "scenes/task_scene.h"

namespace {

std::vector<gos::SegmentInfo> PartList(const gos::RenderModel& model) {
  std::vector<gos::SegmentInfo> parts;
  for (const gos::RenderPart& part : model.parts) {
    parts.push_back({part.id, part.name, part.object, part.role});
  }
  return parts;
}

std::vector<gos::Camera> Resized(std::vector<gos::Camera> cameras, double factor) {
  for (gos::Camera& camera : cameras) {
    camera.width = static_cast<int>(camera.width * factor);
    camera.height = static_cast<int>(camera.height * factor);
    camera.fx *= factor;
    camera.fy *= factor;
    camera.cx *= factor;
    camera.cy *= factor;
  }
  return cameras;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr,
                 "usage: segment_coverage TASK|all canonical|challenging SEEDS [FIRST_SEED]\n");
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
    const std::shared_ptr<gos::EglContext> context = gos::EglContext::Create();
    for (const std::string& task : tasks) {
      gos::GoalPartCoverage now, before;
      for (int i = 0; i < seeds; ++i) {
        gos::SceneOptions scene_options;
        scene_options.camera_size_px = 192;
        gos::TaskScene task_scene = gos::MakeTaskScene(task, variant, first + i, scene_options);
        const gos::Scene& scene = *task_scene.scene;
        auto renderer = gos::Renderer::Create(scene.render_model(), context);
        gos::RenderPose pose;
        scene.CalcRenderPose(&pose);
        const std::vector<gos::Camera> cameras = scene.Cameras();
        std::vector<gos::RgbdFrame> frames, small_frames;
        renderer->Render(pose, cameras, &frames);
        const std::vector<gos::Camera> small = Resized(cameras, 0.5);
        renderer->Render(pose, small, &small_frames);
        const std::vector<gos::SegmentInfo> parts = PartList(*scene.render_model());
        const std::vector<std::string> goals = task_scene.task->GoalPartNames();
        const auto today =
            gos::ExtractSegments(gos::SegmentSource::kParts, cameras, frames, parts, goals, {});
        gos::SegmentOptions old_rule;
        old_rule.min_area_px = 5;  // 0.05% of 96 x 96, rounded up
        old_rule.border_clear_first = false;
        const auto old = gos::ExtractSegments(gos::SegmentSource::kParts, small, small_frames,
                                              parts, goals, old_rule);
        const gos::GoalPartCoverage a = gos::MeasureGoalPartCoverage(frames, parts, goals, today);
        const gos::GoalPartCoverage b = gos::MeasureGoalPartCoverage(frames, parts, goals, old);
        now.visible += a.visible;
        now.owned += a.owned;
        before.visible += b.visible;
        before.owned += b.owned;
      }
      std::printf(
          "%s %s: goal parts visible (>= 16 px at 192 px) in the 5 heatmap views: %d; "
          "owning a segment: %d (%.1f%%) now, %d (%.1f%%) with the rule before\n",
          task.c_str(), gos::VariantName(variant), now.visible, now.owned,
          100.0 * now.owned / std::max(1, now.visible), before.owned,
          100.0 * before.owned / std::max(1, before.visible));
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "segment_coverage: %s\n", error.what());
    return 1;
  }
  return 0;
}
