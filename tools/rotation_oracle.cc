// How constant each keyframe's hand orientation is, in the world and relative to a segment's
// yaw frame (SegmentYawFrame, fixed sign), with no network at all (issue 12): for each task's
// keyframe k and each (view, part), the rotation label R expressed as Rz(-yaw) R (yaw the
// segment's principal horizontal axis), and how far the best constant rotation (the other
// demonstrations' medoid, leave-one-out, the gripper's half turn folded) misses it. If a part's
// frame makes the fridge's grasp orientation constant where the world's is not, a rotation head
// predicting in that frame could turn the hand with the cup; if not, the frame is no help.
// Also in the frame of two parts of one object ("cup/body->cup/handle": yaw the horizontal
// direction between their centroids), per view and in the first view that shows both.
//   rotation_oracle CKPT EPISODE_DIR...
// CKPT only fixes how samples are built, as training builds them. On-path samples only.
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "base/bench_support.h"
#include "base/error.h"
#include "engine/held_joint_path.h"
#include "policy/anchor_parts.h"
#include "policy/checkpoint.h"
#include "policy/training_data.h"
#include "scenes/dataset.h"
#include "tools/part_pair_frame.h"

namespace {

// Angle (deg) between two TCP orientations, the gripper's half turn counted as the same grasp.
double GripperAngleDeg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return gos::GripperSymmetricAngle(a.toRotationMatrix(), b.toRotationMatrix()) * 180.0 / M_PI;
}

// Median over demonstrations of the angle to the medoid of the others.
double LeaveOneOutDeg(const std::map<uint64_t, Eigen::Quaterniond>& by_episode) {
  if (by_episode.size() < 3) return std::nan("");
  std::vector<Eigen::Quaterniond> all;
  for (const auto& [episode, q] : by_episode) all.push_back(q);
  std::vector<double> errors;
  for (size_t held = 0; held < all.size(); ++held) {
    double best_cost = 1e300;
    size_t medoid = 0;
    for (size_t i = 0; i < all.size(); ++i) {
      if (i == held) continue;
      double cost = 0;
      for (size_t j = 0; j < all.size(); ++j)
        if (j != held) cost += GripperAngleDeg(all[i], all[j]);
      if (cost < best_cost) best_cost = cost, medoid = i;
    }
    errors.push_back(GripperAngleDeg(all[held], all[medoid]));
  }
  return gos::Median(errors);
}

struct Keyframe {
  std::map<uint64_t, Eigen::Quaterniond> world;
  std::map<std::pair<std::string, std::string>, std::map<uint64_t, Eigen::Quaterniond>> relative;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: rotation_oracle CKPT EPISODE_DIR...\n");
    return 2;
  }
  try {
    const gos::LoadedCheckpoint loaded = gos::LoadCheckpoint(argv[1]);
    const gos::SampleOptions options =
        gos::SampleOptionsFor(loaded.policy.variant(), loaded.policy.config());
    const int translation_views = loaded.policy.config().translation_views;
    std::map<std::pair<std::string, int>, Keyframe> keyframes;
    for (int a = 2; a < argc; ++a) {
      const gos::DemoEpisode episode = gos::DatasetReader::LoadEpisode(argv[a]);
      for (const gos::ObservationPair& pair : gos::PairObservationsWithKeyframes(episode)) {
        if (pair.labelled) continue;
        const gos::TrainingSample sample = gos::MakeTrainingSample(
            episode, gos::DatasetReader::LoadObservation(episode, pair.observation), pair, options);
        Keyframe& entry = keyframes[{episode.task, pair.keyframe}];
        const Eigen::Quaterniond rotation_W = sample.target.rotation_W;
        entry.world[a] = rotation_W;
        for (int v = 0; v < translation_views && v < static_cast<int>(sample.input.views.size());
             ++v) {
          const gos::PolicyView& view = sample.input.views[v];
          std::set<std::string> seen;
          for (const gos::Segment& segment : view.segments) {
            if (segment.name.empty() || !seen.insert(segment.name).second) continue;
            const auto frame_W = gos::SegmentYawFrame(view, segment);
            if (!frame_W) continue;
            const double yaw = std::atan2((*frame_W)(1, 0), (*frame_W)(0, 0));
            entry.relative[{view.camera.name, segment.name}][a] =
                Eigen::Quaterniond(Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ())) * rotation_W;
          }
          // Two parts of one object: the horizontal direction from one's centroid to the other's
          // (the cup's body to its handle) turns with the object without needing either part to
          // be long enough for a principal axis.
          for (const gos::Segment& from : view.segments) {
            for (const gos::Segment& to : view.segments) {
              const std::string pair = gos_tools::PartPairName(from, to);
              if (pair.empty()) continue;
              const auto R_WP = gos_tools::PartPairFrame(from, to);
              if (!R_WP) continue;
              const double yaw = std::atan2((*R_WP)(1, 0), (*R_WP)(0, 0));
              const Eigen::Quaterniond relative_W =
                  Eigen::Quaterniond(Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ())) *
                  rotation_W;
              entry.relative[{view.camera.name, pair}][a] = relative_W;
              // The first translation view that shows both, whichever it is.
              entry.relative[{"any view", pair}].emplace(a, relative_W);
            }
          }
        }
      }
    }
    for (const auto& [key, entry] : keyframes) {
      std::printf("%s keyframe %d (%zu demos): world %.1f deg", key.first.c_str(), key.second,
                  entry.world.size(), LeaveOneOutDeg(entry.world));
      std::vector<std::pair<double, std::string>> ranked;
      for (const auto& [name, by_episode] : entry.relative) {
        if (by_episode.size() < 0.8 * entry.world.size()) continue;
        const double loo = LeaveOneOutDeg(by_episode);
        if (std::isfinite(loo))
          ranked.push_back({loo, name.first + " " + name.second + " (" +
                                     std::to_string(by_episode.size()) + ")"});
      }
      std::sort(ranked.begin(), ranked.end());
      for (size_t i = 0; i < ranked.size() && i < 3; ++i)
        std::printf("; %s %.1f deg", ranked[i].second.c_str(), ranked[i].first);
      std::printf("\n");
    }
  } catch (const gos::InputError& error) {
    std::fprintf(stderr, "rotation_oracle: %s\n", error.what());
    return 2;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "rotation_oracle: %s\n", error.what());
    return 1;
  }
  return 0;
}
