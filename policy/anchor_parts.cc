#include "policy/anchor_parts.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include "base/bench_support.h"
#include "base/error.h"
#include "engine/render_model.h"

namespace gos {

std::string AnchorPartTable::PartOf(const std::string& task, int keyframe) const {
  const auto it = parts.find(task);
  if (it == parts.end() || keyframe < 0 || keyframe >= static_cast<int>(it->second.size()))
    return "";
  return it->second[keyframe];
}

std::vector<std::string> AnchorPartTable::ViewsOf(const std::string& task, int keyframe) const {
  const auto it = views.find(task);
  if (it == views.end() || keyframe < 0 || keyframe >= static_cast<int>(it->second.size()))
    return {};
  return it->second[keyframe];
}

std::string AnchorPartTable::Json() const {
  nlohmann::ordered_json json = nlohmann::ordered_json::object();
  for (const auto& [task, names] : parts) json[task] = names;
  return json.dump();
}

std::string AnchorPartTable::ViewsJson() const {
  nlohmann::ordered_json json = nlohmann::ordered_json::object();
  for (const auto& [task, lists] : views) json[task] = lists;
  return json.dump();
}

double LeaveOneOutMm(const std::map<uint64_t, Eigen::Vector3d>& offset_by_seed) {
  if (offset_by_seed.size() < 3) return std::numeric_limits<double>::quiet_NaN();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& [seed, offset] : offset_by_seed) sum += offset;
  const double n = static_cast<double>(offset_by_seed.size());
  std::vector<double> errors;
  for (const auto& [seed, offset] : offset_by_seed) {
    errors.push_back((offset - (sum - offset) / (n - 1)).norm() * 1000);
  }
  return Median(errors);
}

std::optional<Eigen::Matrix3d> SegmentYawFrame(const PolicyView& view, const Segment& segment,
                                               AnchorOffsetFrame sign, double max_round) {
  GOS_CHECK(sign != AnchorOffsetFrame::kWorld);
  const RgbdFrame& frame = view.frame;
  const size_t pixels = static_cast<size_t>(frame.width) * frame.height;
  if (segment.mask.size() != pixels || frame.depth_m.size() != pixels ||
      !segment.centroid_W.allFinite())
    return std::nullopt;
  // Horizontal (x, y) mean and covariance of the mask's points with depth, one pass.
  const int u0 = std::max(0, segment.bbox_px[0]), v0 = std::max(0, segment.bbox_px[1]);
  const int u1 = std::min(frame.width, segment.bbox_px[2]);
  const int v1 = std::min(frame.height, segment.bbox_px[3]);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  Eigen::Matrix2d sum_outer = Eigen::Matrix2d::Zero();
  int count = 0;
  for (int v = v0; v < v1; ++v) {
    for (int u = u0; u < u1; ++u) {
      const size_t pixel = static_cast<size_t>(v) * frame.width + u;
      if (!segment.mask[pixel] || !(frame.depth_m[pixel] > 0)) continue;
      // Relative to the centroid, so the sums stay well conditioned.
      const Eigen::Vector2d p =
          (BackProjectPixel(view.camera, u + 0.5, v + 0.5, frame.depth_m[pixel]) -
           segment.centroid_W)
              .head<2>();
      sum += p;
      sum_outer += p * p.transpose();
      ++count;
    }
  }
  if (count < 3) return std::nullopt;
  const Eigen::Vector2d mean = sum / count;
  const Eigen::Matrix2d covariance = sum_outer / count - mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(covariance);
  const Eigen::Vector2d eigenvalues = solver.eigenvalues();  // ascending
  if (!(eigenvalues(1) > 0) || eigenvalues(0) > max_round * eigenvalues(1)) return std::nullopt;
  const Eigen::Vector2d axis_xy = solver.eigenvectors().col(1).normalized();
  Eigen::Vector3d u_W(axis_xy.x(), axis_xy.y(), 0);
  const Eigen::Vector3d z_W = Eigen::Vector3d::UnitZ();
  if (sign == AnchorOffsetFrame::kYawCameraSign) {
    const Eigen::Vector3d away_W = segment.centroid_W - view.camera.X_WorldCamera.translation();
    if (z_W.cross(u_W).dot(away_W) < 0) u_W = -u_W;
  } else {
    // A camera almost above a part (the overhead one over the grills' handles) cannot tell the
    // sign stably from episode to episode; a fixed point is the same for every view.
    Eigen::Vector3d away_W = segment.centroid_W - kYawFrameReference_W;
    away_W.z() = 0;
    const double side = z_W.cross(u_W).dot(away_W.normalized());
    if (!(std::abs(side) >= kYawFrameMinSide)) return std::nullopt;
    if (side < 0) u_W = -u_W;
  }
  Eigen::Matrix3d frame_W;
  frame_W.col(0) = u_W;
  frame_W.col(1) = z_W.cross(u_W);
  frame_W.col(2) = z_W;
  return frame_W;
}

void AnchorPartChooser::Add(const std::string& task, uint64_t episode, int keyframe,
                            const Eigen::Vector3d& label_W, const std::vector<PolicyView>& views,
                            int translation_views) {
  Keyframe& entry = keyframes_[{task, keyframe}];
  entry.labels[episode] = label_W;
  double nearest = std::numeric_limits<double>::infinity();
  for (int v = 0; v < translation_views && v < static_cast<int>(views.size()); ++v) {
    std::set<std::string> seen;
    for (const Segment& segment : views[v].segments) {
      if (!segment.centroid_W.allFinite() || segment.name.empty()) continue;
      nearest = std::min(nearest, (segment.centroid_W - label_W).norm() * 1000);
      if (!seen.insert(segment.name).second) continue;  // the part's largest region only
      Eigen::Vector3d offset = label_W - segment.centroid_W;
      if (frame_ != AnchorOffsetFrame::kWorld) {
        const std::optional<Eigen::Matrix3d> frame_W = SegmentYawFrame(views[v], segment, frame_);
        if (!frame_W) continue;
        offset = frame_W->transpose() * offset;
      }
      entry.offsets[{views[v].camera.name, segment.name}][episode] = offset;
    }
  }
  if (std::isfinite(nearest)) entry.nearest_mm.push_back(nearest);
}

std::vector<AnchorPartChooser::KeyframeReport> AnchorPartChooser::Report(double min_share) const {
  std::vector<KeyframeReport> reports;
  for (const auto& [key, entry] : keyframes_) {
    KeyframeReport report;
    report.task = key.first;
    report.keyframe = key.second;
    report.episodes = entry.labels.size();
    report.constant_label_mm = LeaveOneOutMm(entry.labels);
    report.nearest_centroid_mm = entry.nearest_mm.empty() ? std::numeric_limits<double>::quiet_NaN()
                                                          : Median(entry.nearest_mm);
    for (const auto& [name, offsets] : entry.offsets) {
      if (static_cast<double>(offsets.size()) < min_share * static_cast<double>(report.episodes))
        continue;
      const double loo = LeaveOneOutMm(offsets);
      if (std::isfinite(loo))
        report.ranked.push_back({name.first, name.second, loo, offsets.size()});
    }
    std::sort(report.ranked.begin(), report.ranked.end(),
              [](const Candidate& a, const Candidate& b) {
                if (a.leave_one_out_mm != b.leave_one_out_mm)
                  return a.leave_one_out_mm < b.leave_one_out_mm;
                return std::tie(a.view, a.part) < std::tie(b.view, b.part);
              });
    reports.push_back(std::move(report));
  }
  return reports;
}

AnchorPartTable AnchorPartChooser::Choose(double min_share, double view_tolerance_mm) const {
  AnchorPartTable table;
  for (const KeyframeReport& report : Report(min_share)) {
    std::vector<std::string>& names = table.parts[report.task];
    if (static_cast<int>(names.size()) <= report.keyframe) names.resize(report.keyframe + 1);
    if (view_tolerance_mm > 0) table.views[report.task].resize(names.size());
    if (report.ranked.empty()) continue;
    const Candidate& best = report.ranked.front();
    names[report.keyframe] = best.part;
    if (view_tolerance_mm <= 0) continue;
    const double limit_mm = std::max(view_tolerance_mm, kAnchorViewRatio * best.leave_one_out_mm);
    std::vector<std::string>& views = table.views[report.task][report.keyframe];
    for (const Candidate& candidate : report.ranked) {  // best first, so the best view is in
      if (candidate.part == best.part && candidate.leave_one_out_mm <= limit_mm)
        views.push_back(candidate.view);
    }
  }
  return table;
}

AnchorPartTable ChooseAnchorParts(TrainingSet* set, int translation_views, AnchorOffsetFrame frame,
                                  int episodes_per_task, double min_share,
                                  double view_tolerance_mm) {
  std::map<std::string, std::set<int>> chosen_episodes;  // task -> episode indices
  for (size_t e = 0; e < set->episodes().size(); ++e) {
    std::set<int>& episodes = chosen_episodes[set->episodes()[e].task];
    if (static_cast<int>(episodes.size()) < episodes_per_task) episodes.insert(static_cast<int>(e));
  }
  AnchorPartChooser chooser(frame);
  for (size_t i = 0; i < set->size(); ++i) {
    const TrainingSet::Entry& entry = set->entry(i);
    const DemoEpisode& episode = set->episodes()[entry.episode];
    if (entry.pair.labelled || entry.pair.keyframe < 0 ||
        chosen_episodes[episode.task].count(entry.episode) == 0)
      continue;
    std::shared_ptr<const TrainingSample> sample;
    try {
      sample = set->Get(i);
    } catch (const InputError&) {
      continue;
    }
    chooser.Add(episode.task, static_cast<uint64_t>(entry.episode), entry.pair.keyframe,
                sample->target.target_W, sample->input.views, translation_views);
  }
  return chooser.Choose(min_share, view_tolerance_mm);
}

std::vector<float> AnchorAssignment(const PolicySample& input, int translation_views,
                                    int max_segments, const std::string& part,
                                    const std::vector<std::string>& views) {
  std::vector<float> weights(static_cast<size_t>(translation_views) * max_segments, 0.0f);
  if (part.empty()) return weights;
  for (int v = 0; v < translation_views && v < static_cast<int>(input.views.size()); ++v) {
    if (!views.empty() &&
        std::find(views.begin(), views.end(), input.views[v].camera.name) == views.end())
      continue;
    const std::vector<Segment>& segments = input.views[v].segments;
    for (int s = 0; s < max_segments && s < static_cast<int>(segments.size()); ++s) {
      if (segments[s].name != part || !segments[s].centroid_W.allFinite()) continue;
      weights[static_cast<size_t>(v) * max_segments + s] = 1.0f;
      break;  // ranked by area: the first is the largest
    }
  }
  return weights;
}

}  // namespace gos
