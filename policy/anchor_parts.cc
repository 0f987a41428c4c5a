#include "policy/anchor_parts.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <nlohmann/json.hpp>

#include "base/bench_support.h"
#include "base/error.h"

namespace gos {

std::string AnchorPartTable::PartOf(const std::string& task, int keyframe) const {
  const auto it = parts.find(task);
  if (it == parts.end() || keyframe < 0 || keyframe >= static_cast<int>(it->second.size()))
    return "";
  return it->second[keyframe];
}

std::string AnchorPartTable::Json() const {
  nlohmann::ordered_json json = nlohmann::ordered_json::object();
  for (const auto& [task, names] : parts) json[task] = names;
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
      entry.offsets[{views[v].camera.name, segment.name}][episode] = label_W - segment.centroid_W;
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

AnchorPartTable AnchorPartChooser::Choose(double min_share) const {
  AnchorPartTable table;
  for (const KeyframeReport& report : Report(min_share)) {
    std::vector<std::string>& names = table.parts[report.task];
    if (static_cast<int>(names.size()) <= report.keyframe) names.resize(report.keyframe + 1);
    if (!report.ranked.empty()) names[report.keyframe] = report.ranked.front().part;
  }
  return table;
}

AnchorPartTable ChooseAnchorParts(TrainingSet* set, int translation_views, int episodes_per_task,
                                  double min_share) {
  std::map<std::string, std::set<int>> chosen_episodes;  // task -> episode indices
  for (size_t e = 0; e < set->episodes().size(); ++e) {
    std::set<int>& episodes = chosen_episodes[set->episodes()[e].task];
    if (static_cast<int>(episodes.size()) < episodes_per_task) episodes.insert(static_cast<int>(e));
  }
  AnchorPartChooser chooser;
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
  return chooser.Choose(min_share);
}

std::vector<float> AnchorAssignment(const PolicySample& input, int translation_views,
                                    int max_segments, const std::string& part) {
  std::vector<float> weights(static_cast<size_t>(translation_views) * max_segments, 0.0f);
  if (part.empty()) return weights;
  for (int v = 0; v < translation_views && v < static_cast<int>(input.views.size()); ++v) {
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
