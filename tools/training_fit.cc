// How well a checkpoint fits its own training samples, offline: each observation of the given
// episodes is built exactly as training builds it (no augmentation), run through Infer, and its
// predicted action compared with the label. Separates "the network does not fit its data" from
// "closed-loop inputs differ from the training samples" (compare with gos diagnose's step 0 on
// the same seeds):
//   training_fit CKPT EPISODE_DIR...
// One line per sample (task, seed, observation, keyframe, translation error mm, rotation error
// deg, gripper agreement, the median over the views of the heatmap peak's distance to the
// label's projection in cells, and the error of a log-probability fusion), then per task the
// medians. The peak distance separates "the views' heatmaps are off" from "the views agree
// but their sum over the 3D grid picks another point"; the log fusion (log1p(p / eps) summed
// over the views, i.e. the product of the views' probabilities with a floor eps) is the
// alternative to Infer's sum of probabilities (policy/backproject.h). A coarse-to-fine config
// (fine_zoom) runs its second pass around the first pass's target, as evaluation does; the
// first pass's error is printed too. An anchor-head config (anchor_head) also prints the
// heatmaps' own target, the best proposed component and the one nearest the heatmaps' target.
#include <array>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <string>
#include <vector>

#include "base/bench_support.h"
#include "base/error.h"
#include "engine/held_joint_path.h"
#include "policy/backproject.h"
#include "policy/checkpoint.h"
#include "policy/evaluation.h"
#include "policy/fine_pass.h"
#include "policy/training.h"
#include "policy/training_data.h"
#include "scenes/dataset.h"

namespace {

// The distance (cells) from a heatmap's highest cell's centre to (x, y) in cells.
double PeakDistanceCells(const std::vector<float>& heatmap, int size, const gos::Camera& camera,
                         double x, double y) {
  const std::array<double, 2> peak_px = gos::HeatmapArgmaxPixel(heatmap, size, camera);
  return std::hypot(peak_px[0] * size / camera.width - x, peak_px[1] * size / camera.height - y);
}

// The target of fusing the views' log-probabilities (floor eps) over the same grid and refinement.
Eigen::Vector3d LogFusedTarget(const std::vector<gos::Camera>& cameras,
                               const std::vector<std::vector<float>>& heatmaps, int size, int grid,
                               double eps) {
  std::vector<std::vector<float>> logs = heatmaps;
  for (std::vector<float>& heatmap : logs)
    for (float& value : heatmap) value = static_cast<float>(std::log1p(value / eps));
  const gos::WorkspaceBox box;
  return gos::RefineBackProjection(cameras, logs, size, box, grid,
                                   gos::BackProjectHeatmaps(cameras, logs, size, box, grid))
      .target_W;
}

// The fine pass's input of a training sample: its translation views replaced by their windows
// around coarse_W, made from the observation's full-resolution frames.
gos::PolicySample FineInput(const gos::DemoObservation& observation,
                            const gos::TrainingSample& sample, const Eigen::Vector3d& coarse_W,
                            const gos::Policy& policy, const std::string& task) {
  const gos::ModelConfig& config = policy.config();
  const gos::ViewSegmenter segmenter = gos::TrainingSegmenter(
      gos::SampleOptionsFor(policy.variant(), config), task, observation.segments);
  gos::PolicySample input = sample.input;
  for (int v = 0; v < config.translation_views; ++v) {
    const std::string& name = input.views[v].camera.name;
    for (size_t c = 0; c < observation.cameras.size(); ++c) {
      if (observation.cameras[c].name != name) continue;
      input.views[v] = gos::MakeFineView(observation.cameras[c], observation.frames[c], coarse_W,
                                         config.fine_zoom, config.image_size_px, segmenter);
    }
  }
  input.fine_pass = true;
  return input;
}

// The anchor head (policy/anchor_head.h) against the label: the heatmaps' own target, the
// component mean nearest the label among those with probability >= 1% (is a right answer
// proposed at all?), and the one of those nearest the heatmaps' target (snapping).
struct AnchorFit {
  double heatmap_mm = NAN, best_mm = NAN, best_probability = 0, snapped_mm = NAN;
  // The component whose centroid is nearest the label (what training assigns most weight):
  // that distance, and its mean's error (how well its offset was learnt).
  double nearest_centroid_mm = NAN, nearest_mean_mm = NAN;
};

AnchorFit FitAnchors(const gos::PolicySampleOutput& out, const Eigen::Vector3d& label_W) {
  AnchorFit fit;
  fit.heatmap_mm = (out.heatmap_target_W - label_W).norm() * 1000;
  double snap_distance = INFINITY;
  for (const gos::AnchorCandidate& candidate : out.anchors) {
    const double centroid_mm = (candidate.centroid_W - label_W).norm() * 1000;
    if (std::isnan(fit.nearest_centroid_mm) || centroid_mm < fit.nearest_centroid_mm) {
      fit.nearest_centroid_mm = centroid_mm;
      fit.nearest_mean_mm = (candidate.mean_W - label_W).norm() * 1000;
    }
  }
  for (const gos::AnchorCandidate& candidate : out.anchors) {
    if (candidate.probability < 0.01) continue;
    const double error_mm = (candidate.mean_W - label_W).norm() * 1000;
    if (std::isnan(fit.best_mm) || error_mm < fit.best_mm) {
      fit.best_mm = error_mm;
      fit.best_probability = candidate.probability;
    }
    const double to_heatmap = (candidate.mean_W - out.heatmap_target_W).norm();
    if (to_heatmap < snap_distance) {
      snap_distance = to_heatmap;
      fit.snapped_mm = error_mm;
    }
  }
  return fit;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: training_fit CKPT EPISODE_DIR...\n");
    return 2;
  }
  try {
    const gos::LoadedCheckpoint loaded = gos::LoadCheckpoint(argv[1]);
    const gos::Policy& policy = loaded.policy;
    const gos::SampleOptions options = gos::SampleOptionsFor(policy.variant(), policy.config());
    std::map<std::string, std::vector<double>> errors_mm;  // task -> start-sample errors
    std::map<std::string, std::vector<double>> all_mm;
    std::map<std::string, std::vector<double>> peak_cells;  // task -> per-sample view medians
    std::map<std::string, std::vector<double>> log_fused_mm;
    std::map<std::string, std::vector<double>> coarse_all_mm;        // fine_zoom: the first pass
    std::map<std::string, std::vector<double>> label_window_all_mm;  // training's windows
    std::map<std::string, std::vector<AnchorFit>> anchor_fits;       // anchor_head
    // The samples as the checkpoint's run paired them (TrainingSetOptions::advance_achieved).
    gos::TrainerOptions trained;
    try {
      gos::ParseTrainingState(loaded.meta.training_json, argv[1], &trained);
    } catch (const gos::InputError&) {
      trained.advance_achieved = false;  // no training state: the rule before it was recorded
    }
    for (int a = 2; a < argc; ++a) {
      const gos::DemoEpisode episode = gos::DatasetReader::LoadEpisode(argv[a]);
      for (const gos::ObservationPair& pair :
           gos::PairTrainingObservations(episode, trained.advance_achieved)) {
        const gos::DemoObservation observation =
            gos::DatasetReader::LoadObservation(episode, pair.observation);
        const gos::TrainingSample sample =
            gos::MakeTrainingSample(episode, observation, pair, options);
        gos::PolicyOutput output = policy.Infer({sample.input});
        gos::PolicySample input = sample.input;
        double coarse_mm = NAN, label_window_mm = NAN;
        if (policy.config().fine_zoom > 0) {
          // The second pass as closed-loop evaluation runs it: windows around the first pass's
          // target (policy/evaluation.h), from the full-resolution frames.
          const Eigen::Vector3d coarse_W = output.samples[0].action.target_W;
          coarse_mm = (coarse_W - sample.target.target_W).norm() * 1000;
          // The windows training shows it (around the label moved by FineWindowJitter).
          gos::PolicySample around_label = sample.input;
          for (size_t v = 0; v < sample.fine_views.size(); ++v) {
            around_label.views[v] = sample.fine_views[v];
          }
          around_label.fine_pass = true;
          label_window_mm =
              (policy.Infer({around_label}).samples[0].action.target_W - sample.target.target_W)
                  .norm() *
              1000;
          label_window_all_mm[episode.task].push_back(label_window_mm);
          input = FineInput(observation, sample, coarse_W, policy, episode.task);
          output = policy.Infer({input});
        }
        const gos::PolicySampleOutput& out = output.samples[0];
        const gos::PolicyAction& action = out.action;
        const double error_mm = (action.target_W - sample.target.target_W).norm() * 1000;
        const double rotation_deg =
            gos::GripperSymmetricAngle(gos::KeyframeActionFromPolicy(action).X_WorldTcp.linear(),
                                       sample.target.rotation_W.toRotationMatrix()) *
            180 / M_PI;
        std::vector<gos::Camera> cameras;
        std::vector<double> view_cells;
        for (size_t v = 0; v < out.heatmaps.size(); ++v) {
          cameras.push_back(input.views[v].camera);
          const auto xy = gos::HeatmapTargetCoordinates(cameras.back(), out.heatmap_size,
                                                        sample.target.target_W);
          if (xy)
            view_cells.push_back(PeakDistanceCells(out.heatmaps[v], out.heatmap_size,
                                                   cameras.back(), (*xy)[0], (*xy)[1]));
        }
        const double peak = view_cells.empty() ? NAN : gos::Median(view_cells);
        const double log_mm = (LogFusedTarget(cameras, out.heatmaps, out.heatmap_size,
                                              policy.config().workspace_grid, 1e-3) -
                               sample.target.target_W)
                                  .norm() *
                              1000;
        std::printf(
            "%s seed %llu obs %d keyframe %d: %.1f mm, %.1f deg, gripper %s, "
            "peak %.2f cells, log fusion %.1f mm",
            episode.task.c_str(), static_cast<unsigned long long>(episode.seed), pair.observation,
            pair.keyframe, error_mm, rotation_deg,
            action.gripper_open == sample.target.gripper_open ? "agrees" : "differs", peak, log_mm);
        if (!std::isnan(coarse_mm)) std::printf(", first pass %.1f mm", coarse_mm);
        if (!out.anchors.empty()) {
          const AnchorFit fit = FitAnchors(out, sample.target.target_W);
          std::printf(
              ", heatmaps %.1f mm, best component %.1f mm (p %.2f), nearest the heatmaps' %.1f mm, "
              "nearest centroid %.1f mm (its mean %.1f mm)",
              fit.heatmap_mm, fit.best_mm, fit.best_probability, fit.snapped_mm,
              fit.nearest_centroid_mm, fit.nearest_mean_mm);
          anchor_fits[episode.task].push_back(fit);
        }
        std::printf("\n");
        if (!std::isnan(coarse_mm)) coarse_all_mm[episode.task].push_back(coarse_mm);
        if (!std::isnan(peak)) peak_cells[episode.task].push_back(peak);
        log_fused_mm[episode.task].push_back(log_mm);
        if (pair.observation == 0) errors_mm[episode.task].push_back(error_mm);
        all_mm[episode.task].push_back(error_mm);
      }
    }
    for (const auto& [task, errors] : all_mm) {
      const std::vector<double>& start = errors_mm[task];
      std::printf(
          "%s: median translation error %.1f mm over %zu samples, %.1f mm at the start; "
          "heatmap peak %.2f cells off; log fusion %.1f mm",
          task.c_str(), gos::Median(errors), errors.size(),
          start.empty() ? NAN : gos::Median(start), gos::Median(peak_cells[task]),
          gos::Median(log_fused_mm[task]));
      if (!coarse_all_mm[task].empty()) {
        std::printf("; first pass %.1f mm; second pass on training's windows %.1f mm",
                    gos::Median(coarse_all_mm[task]), gos::Median(label_window_all_mm[task]));
      }
      if (!anchor_fits[task].empty()) {
        std::vector<double> heatmap, best, snapped, centroid, mean;
        for (const AnchorFit& fit : anchor_fits[task]) {
          heatmap.push_back(fit.heatmap_mm);
          best.push_back(fit.best_mm);
          snapped.push_back(fit.snapped_mm);
          centroid.push_back(fit.nearest_centroid_mm);
          mean.push_back(fit.nearest_mean_mm);
        }
        std::printf(
            "; heatmaps %.1f mm; best component %.1f mm; nearest the heatmaps' %.1f mm; "
            "nearest centroid %.1f mm, its mean %.1f mm",
            gos::Median(heatmap), gos::Median(best), gos::Median(snapped), gos::Median(centroid),
            gos::Median(mean));
      }
      std::printf("\n");
    }
  } catch (const gos::InputError& error) {
    std::fprintf(stderr, "training_fit: %s\n", error.what());
    return 2;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "training_fit: %s\n", error.what());
    return 1;
  }
  return 0;
}
