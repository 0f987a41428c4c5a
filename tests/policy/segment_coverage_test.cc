// Goal parts visible in the heatmap views own a segment: segmenting at 192 px with border-clear
// parts first keeps the small ones (a cup's handle, a knob) that the old rule (the 20 largest
// regions of a 96 px render) lost.
#include <gtest/gtest.h>

#include "base/error.h"
#include "engine/egl_context.h"
#include "engine/renderer.h"
#include "policy/segments.h"
#include "scenes/task.h"
#include "scenes/task_scene.h"

namespace gos {
namespace {

std::vector<SegmentInfo> PartList(const RenderModel& model) {
  std::vector<SegmentInfo> parts;
  for (const RenderPart& part : model.parts)
    parts.push_back({part.id, part.name, part.object, part.role});
  return parts;
}

TEST(SegmentCoverageTest, SmallGoalPartsOwnASegmentAtFullResolution) {
  const std::shared_ptr<EglContext> context = EglContext::Create();
  GoalPartCoverage now, old;
  for (const char* task : {"turn_oven_on", "get_ice_from_fridge"}) {
    for (uint64_t seed = 600; seed < 603; ++seed) {
      TaskScene task_scene = MakeTaskScene(task, Variant::kCanonical, seed);  // 192 px
      const Scene& scene = *task_scene.scene;
      auto renderer = Renderer::Create(scene.render_model(), context);
      RenderPose pose;
      scene.CalcRenderPose(&pose);
      const std::vector<Camera> cameras = scene.Cameras();
      ASSERT_EQ(cameras[0].width, 192);
      std::vector<RgbdFrame> frames;
      renderer->Render(pose, cameras, &frames);
      const std::vector<SegmentInfo> parts = PartList(*scene.render_model());
      const std::vector<std::string> goals = task_scene.task->GoalPartNames();
      const auto today = ExtractSegments(SegmentSource::kParts, cameras, frames, parts, goals);
      SegmentOptions largest;
      largest.border_clear_first = false;
      largest.min_area_px = 19;  // 0.05% of 192 x 192
      const auto by_area =
          ExtractSegments(SegmentSource::kParts, cameras, frames, parts, goals, largest);
      const GoalPartCoverage a = MeasureGoalPartCoverage(frames, parts, goals, today);
      const GoalPartCoverage b = MeasureGoalPartCoverage(frames, parts, goals, by_area);
      EXPECT_EQ(a.visible, b.visible);
      now.visible += a.visible;
      now.owned += a.owned;
      old.owned += b.owned;
    }
  }
  ASSERT_GT(now.visible, 20);
  EXPECT_GE(now.owned, 0.95 * now.visible) << now.owned << " of " << now.visible;
  EXPECT_GT(now.owned, old.owned);
}

TEST(SegmentCoverageTest, ShrinkingKeepsEverySegmentAndScalesTheCamera) {
  Camera camera;
  camera.name = "front";
  camera.width = camera.height = 4;
  camera.fx = camera.fy = 8;
  camera.cx = camera.cy = 2;
  RgbdFrame frame;
  frame.width = frame.height = 4;
  frame.rgb.assign(4 * 4 * 3, 0);
  frame.depth_m.assign(16, 0.0f);
  frame.depth_m[0] = 1.0f;  // one hit in the top-left block of four
  for (int i = 0; i < 16; ++i) frame.rgb[i * 3] = static_cast<uint8_t>(i * 10);
  Segment dot;  // one pixel at (3, 3)
  dot.mask.assign(16, 0);
  dot.mask[15] = 1;
  dot.area_px = 1;
  dot.bbox_px = {3, 3, 4, 4};
  std::vector<Segment> segments = {dot};
  DownsampleView(2, &camera, &frame, &segments);
  EXPECT_EQ(camera.width, 2);
  EXPECT_DOUBLE_EQ(camera.fx, 4);
  EXPECT_DOUBLE_EQ(camera.cx, 1);
  ASSERT_EQ(frame.rgb.size(), 12u);
  EXPECT_EQ(frame.rgb[0], (0 + 10 + 40 + 50 + 2) / 4);  // the block's mean, rounded
  EXPECT_FLOAT_EQ(frame.depth_m[0], 1.0f);              // the mean over the hits
  EXPECT_FLOAT_EQ(frame.depth_m[1], 0.0f);
  ASSERT_EQ(segments[0].mask.size(), 4u);
  EXPECT_EQ(segments[0].mask[3], 1);  // the one pixel survives
  EXPECT_EQ(segments[0].area_px, 1);
  EXPECT_EQ(segments[0].bbox_px, (std::array<int, 4>{1, 1, 2, 2}));
  EXPECT_THROW(DownsampleView(3, &camera, &frame, &segments), InputError);
  EXPECT_EQ(DownsampleFactor(192, 96), 2);
  EXPECT_EQ(DownsampleFactor(96, 96), 1);
  EXPECT_EQ(DownsampleFactor(100, 96), 1);
}

}  // namespace
}  // namespace gos
