// How well a segment's centroid could anchor the label, with no network at all: for each task's
// keyframe k, over the given demonstrations, the offset label - centroid of every (view, part)
// segment, and how far a constant offset (the other demonstrations' mean, leave-one-out) misses
// the label. If the best (view, part) misses by ~1 cm, an anchor head that picks that segment
// and learns that offset would place the grasps; if it misses by 3-5 cm, centroids are the wrong
// anchor and no training of the offsets fixes it (issue 12). The label's own spread about its
// mean (a constant target, the objects ignored) is printed beside it for scale.
//   anchor_oracle CKPT EPISODE_DIR...
// CKPT only fixes how samples are built (segment source, image size), as training builds them.
// On-path samples only (an observation paired with the next scripted keyframe). gos train's
// part assignment (policy/anchor_parts.h) picks each keyframe's first-ranked part.
// --frame part-pair (this tool only, not a gos train option): the offset from part A's centroid
// in the horizontal frame of the direction from A's centroid to B's, B another part of A's
// object (the grill's handle to one of its legs), which turns with the object however small or
// round either part is.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "base/error.h"
#include "policy/anchor_parts.h"
#include "policy/checkpoint.h"
#include "policy/training_data.h"
#include "scenes/dataset.h"
#include "tools/part_pair_frame.h"

namespace {

// (task, keyframe) -> (view, "A->B") -> demonstration -> offset label - A in the pair's frame.
using PairOffsets =
    std::map<std::pair<std::string, int>,
             std::map<std::pair<std::string, std::string>, std::map<uint64_t, Eigen::Vector3d>>>;

void AddPairOffsets(const std::string& task, uint64_t demo, int keyframe,
                    const Eigen::Vector3d& label_W, const std::vector<gos::PolicyView>& views,
                    int translation_views, PairOffsets* offsets) {
  for (int v = 0; v < translation_views && v < static_cast<int>(views.size()); ++v) {
    for (const gos::Segment& a : views[v].segments) {
      for (const gos::Segment& b : views[v].segments) {
        const std::string pair = gos_tools::PartPairName(a, b);
        if (pair.empty()) continue;
        const auto R_WP = gos_tools::PartPairFrame(a, b);
        if (!R_WP) continue;
        (*offsets)[{task, keyframe}][{views[v].camera.name, pair}][demo] =
            R_WP->transpose() * (label_W - a.centroid_W);
      }
    }
  }
}

void PrintPairOffsets(const PairOffsets& offsets) {
  for (const auto& [key, candidates] : offsets) {
    size_t demos = 0;
    for (const auto& [name, by_demo] : candidates) demos = std::max(demos, by_demo.size());
    std::vector<std::pair<double, std::string>> ranked;
    for (const auto& [name, by_demo] : candidates) {
      if (by_demo.size() < 0.8 * demos) continue;
      const double miss = gos::LeaveOneOutMm(by_demo);
      if (std::isfinite(miss))
        ranked.push_back(
            {miss, name.first + " " + name.second + " (" + std::to_string(by_demo.size()) + ")"});
    }
    std::sort(ranked.begin(), ranked.end());
    std::printf("%s keyframe %d (%zu demos), part-pair frames", key.first.c_str(), key.second,
                demos);
    for (size_t i = 0; i < ranked.size() && i < 3; ++i)
      std::printf("; %s %.1f mm", ranked[i].second.c_str(), ranked[i].first);
    std::printf("\n");
  }
}

}  // namespace

int main(int argc, char** argv) {
  gos::AnchorOffsetFrame frame = gos::AnchorOffsetFrame::kWorld;
  bool part_pair = false;
  int first = 1;
  if (argc > 1 && std::strcmp(argv[1], "--frame") == 0) {
    const std::string name = argc > 2 ? argv[2] : "";
    if (name == "world") {
      frame = gos::AnchorOffsetFrame::kWorld;
    } else if (name == "camera-yaw") {
      frame = gos::AnchorOffsetFrame::kYawCameraSign;
    } else if (name == "fixed-yaw") {
      frame = gos::AnchorOffsetFrame::kYawFixedSign;
    } else if (name == "part-pair") {
      part_pair = true;
    } else {
      std::fprintf(stderr,
                   "anchor_oracle: --frame must be world, camera-yaw, fixed-yaw or part-pair, not "
                   "'%s'\n",
                   name.c_str());
      return 2;
    }
    first = 3;
  }
  if (argc < first + 2) {
    std::fprintf(stderr,
                 "usage: anchor_oracle [--frame world|camera-yaw|fixed-yaw|part-pair] CKPT "
                 "EPISODE_DIR...\n");
    return 2;
  }
  try {
    const gos::LoadedCheckpoint loaded = gos::LoadCheckpoint(argv[first]);
    const gos::SampleOptions options =
        gos::SampleOptionsFor(loaded.policy.variant(), loaded.policy.config());
    gos::AnchorPartChooser chooser(frame);
    PairOffsets pair_offsets;
    for (int a = first + 1; a < argc; ++a) {
      const gos::DemoEpisode episode = gos::DatasetReader::LoadEpisode(argv[a]);
      for (const gos::ObservationPair& pair : gos::PairObservationsWithKeyframes(episode)) {
        if (pair.labelled) continue;
        const gos::TrainingSample sample = gos::MakeTrainingSample(
            episode, gos::DatasetReader::LoadObservation(episode, pair.observation), pair, options);
        const int views = loaded.policy.config().translation_views;
        if (part_pair) {
          AddPairOffsets(episode.task, static_cast<uint64_t>(a), pair.keyframe,
                         sample.target.target_W, sample.input.views, views, &pair_offsets);
        } else {
          chooser.Add(episode.task, static_cast<uint64_t>(a), pair.keyframe, sample.target.target_W,
                      sample.input.views, views);
        }
      }
    }
    if (part_pair) {
      PrintPairOffsets(pair_offsets);
      return 0;
    }
    for (const gos::AnchorPartChooser::KeyframeReport& report : chooser.Report()) {
      std::printf("%s keyframe %d (%zu demos): constant label %.1f mm, nearest centroid %.1f mm",
                  report.task.c_str(), report.keyframe, report.episodes, report.constant_label_mm,
                  report.nearest_centroid_mm);
      for (size_t i = 0; i < report.ranked.size() && i < 3; ++i) {
        const gos::AnchorPartChooser::Candidate& candidate = report.ranked[i];
        std::printf("; %s %s %.1f mm (%zu)", candidate.view.c_str(), candidate.part.c_str(),
                    candidate.leave_one_out_mm, candidate.episodes);
      }
      std::printf("\n");
    }
  } catch (const gos::InputError& error) {
    std::fprintf(stderr, "anchor_oracle: %s\n", error.what());
    return 2;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "anchor_oracle: %s\n", error.what());
    return 1;
  }
  return 0;
}
