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
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "base/error.h"
#include "policy/anchor_parts.h"
#include "policy/checkpoint.h"
#include "policy/training_data.h"
#include "scenes/dataset.h"

int main(int argc, char** argv) {
  gos::AnchorOffsetFrame frame = gos::AnchorOffsetFrame::kWorld;
  int first = 1;
  if (argc > 1 && std::strcmp(argv[1], "--frame") == 0) {
    const std::string name = argc > 2 ? argv[2] : "";
    if (name == "world") {
      frame = gos::AnchorOffsetFrame::kWorld;
    } else if (name == "camera-yaw") {
      frame = gos::AnchorOffsetFrame::kYawCameraSign;
    } else if (name == "fixed-yaw") {
      frame = gos::AnchorOffsetFrame::kYawFixedSign;
    } else {
      std::fprintf(stderr,
                   "anchor_oracle: --frame must be world, camera-yaw or fixed-yaw, not '%s'\n",
                   name.c_str());
      return 2;
    }
    first = 3;
  }
  if (argc < first + 2) {
    std::fprintf(stderr,
                 "usage: anchor_oracle [--frame world|camera-yaw|fixed-yaw] CKPT EPISODE_DIR...\n");
    return 2;
  }
  try {
    const gos::LoadedCheckpoint loaded = gos::LoadCheckpoint(argv[first]);
    const gos::SampleOptions options =
        gos::SampleOptionsFor(loaded.policy.variant(), loaded.policy.config());
    gos::AnchorPartChooser chooser(frame);
    for (int a = first + 1; a < argc; ++a) {
      const gos::DemoEpisode episode = gos::DatasetReader::LoadEpisode(argv[a]);
      for (const gos::ObservationPair& pair : gos::PairObservationsWithKeyframes(episode)) {
        if (pair.labelled) continue;
        const gos::TrainingSample sample = gos::MakeTrainingSample(
            episode, gos::DatasetReader::LoadObservation(episode, pair.observation), pair, options);
        chooser.Add(episode.task, static_cast<uint64_t>(a), pair.keyframe, sample.target.target_W,
                    sample.input.views, loaded.policy.config().translation_views);
      }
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
