#include "scenes/keyframes.h"

namespace gos {

std::vector<KeyframeIndex> ExtractKeyframes(const std::vector<TrajectoryStep>& trajectory,
                                            const KeyframeOptions& options) {
  std::vector<KeyframeIndex> keyframes;
  const int n = static_cast<int>(trajectory.size());
  bool moved = false;  // since the previous keyframe
  for (int i = 0; i < n; ++i) {
    const TrajectoryStep& step = trajectory[i];
    const double speed = step.arm_speeds.cwiseAbs().maxCoeff();
    if (speed > options.moving_speed_radps) moved = true;
    const bool last = i == n - 1;
    const bool gripper = i > 0 && step.gripper_open != trajectory[i - 1].gripper_open;
    const bool stopped = i > 0 && moved && speed < options.stopped_speed_radps;
    if (!gripper && !stopped && !last) continue;
    const KeyframeReason reason = gripper   ? KeyframeReason::kGripper
                                  : stopped ? KeyframeReason::kStopped
                                            : KeyframeReason::kLast;
    if (!keyframes.empty()) {
      const KeyframeIndex& previous = keyframes.back();
      // A stop with no motion since is the same waypoint as this keyframe: keep the later one,
      // which carries the new gripper state (or the final state).
      const bool same_waypoint = previous.reason == KeyframeReason::kStopped && !moved;
      // PerAct drops the keyframe right before the last one.
      const bool adjacent_to_last = last && previous.step == i - 1;
      if (same_waypoint || adjacent_to_last) keyframes.pop_back();
    }
    keyframes.push_back({i, reason});
    moved = false;
  }
  return keyframes;
}

}  // namespace gos
