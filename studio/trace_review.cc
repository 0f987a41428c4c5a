// Derived facts of a trace for the studio's surfaces (studio/trace_review.h). Sections:
//   1. Targets in the views  2. Step results  3. Goal-part tracking
#include "studio/trace_review.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "base/error.h"
#include "policy/backproject.h"
#include "policy/diagnosis.h"
#include "scenes/task.h"
#include "studio/overlay.h"
#include "studio/studio_scene.h"

namespace gos {

// ---------------------------------------------------------------------------------------------
// 1. Targets in the views

std::optional<std::array<double, 2>> ProjectToView(const TraceView& view,
                                                   const Eigen::Vector3d& p_W) {
  const std::optional<Camera> camera = RigCameraForView(view);
  if (!camera || !p_W.allFinite()) return std::nullopt;
  double u = 0, v = 0;
  // At heatmap size = the image width, ProjectToHeatmap's coordinates are image pixels.
  if (!ProjectToHeatmap(*camera, camera->width, p_W, &u, &v)) return std::nullopt;
  return std::array<double, 2>{u, v * camera->width / camera->height};
}

// ---------------------------------------------------------------------------------------------
// 2. Step results

bool StepFails(const TraceStepResult& result) {
  const bool off =
      result.reference.has_value() &&
      (result.translation_error_mm > kFailingTranslationM * 1000 ||
       result.rotation_error_deg > kFailingRotationRad * 180 / M_PI || !result.gripper_agrees);
  return off || (!result.executor.empty() && result.executor != "reached");
}

int FirstFailingStep(const EpisodeTrace& trace) {
  for (size_t i = 0; i < trace.steps.size(); ++i) {
    if (trace.steps[i].result && StepFails(*trace.steps[i].result)) return static_cast<int>(i);
  }
  return -1;
}

bool StepStuck(const Trace& step) { return step.result && step.result->stuck; }

std::string StepResultLine(const Trace& step) {
  if (!step.result) return "";
  const TraceStepResult& r = *step.result;
  std::string line;
  char text[96];
  if (step.model == kExpertTraceModel) {
    line = "expert's own action";
  } else if (r.reference) {
    std::snprintf(text, sizeof(text), "ref %.0f mm / %.1f deg off", r.translation_error_mm,
                  r.rotation_error_deg);
    line = text;
    if (!r.gripper_agrees) line += ", gripper disagrees";
    if (!r.collision_agrees) line += ", collision flag differs";
  } else {
    line = "no reference" + (r.reference_phase.empty() ? "" : " (" + r.reference_phase + ")");
  }
  if (!r.executor.empty()) line += " | executor: " + r.executor;
  if (r.stuck) line += " | STUCK";
  return line;
}

std::string AnchorLine(const Trace& step) {
  if (!step.anchor) return "";
  const TraceAnchor& a = *step.anchor;
  std::string name = "segment " + std::to_string(a.segment_id);
  for (const TraceView& view : step.views) {
    if (view.camera != a.camera) continue;
    for (const TraceSegment& segment : view.segments) {
      if (segment.id == a.segment_id && !segment.name.empty()) name = "'" + segment.name + "'";
    }
  }
  char text[160];
  const std::string on = a.camera + "'s " + name;
  const double apart_mm = 1000 * (a.mean_W - a.heatmap_target_W).norm();
  if (a.gated) {
    std::snprintf(text, sizeof(text), " (p %.2f) was %.0f mm from it)", a.probability, apart_mm);
    return "translation: the heatmaps' target (gated: the anchor on " + on + text;
  }
  std::snprintf(text, sizeof(text),
                " (p %.2f), centroid + %.0f mm; the heatmaps' target %.0f mm away", a.probability,
                1000 * (a.mean_W - a.centroid_W).norm(), apart_mm);
  return "translation: anchored on " + on + text;
}

// ---------------------------------------------------------------------------------------------
// 3. Goal-part tracking

const char* GoalPartStateName(GoalPartState state) {
  switch (state) {
    case GoalPartState::kNotSeen:
      return "not seen";
    case GoalPartState::kAlone:
      return "alone";
    case GoalPartState::kWithGoalParts:
      return "with goal parts";
    case GoalPartState::kWithBackground:
      return "merged with background";
    case GoalPartState::kPruned:
      return "pruned";
  }
  return "?";
}

namespace {

bool NameIsPart(const std::string& name, const std::string& part) {
  return name == part || (name.size() > part.size() && name.compare(0, part.size(), part) == 0 &&
                          name[part.size()] == '/');
}

bool IsGoalName(const std::string& name, const std::vector<std::string>& goal_parts) {
  return std::any_of(goal_parts.begin(), goal_parts.end(),
                     [&](const std::string& part) { return NameIsPart(name, part); });
}

std::string ShownName(const TraceView& view, int segment) {
  const std::string& name = view.segments[segment].name;
  if (!name.empty()) return name;
  // Appended, not "#" + std::to_string(...): gcc 12 warns (-Wrestrict) on that operator+.
  std::string shown = "#";
  shown += std::to_string(segment);
  return shown;
}

// The members of alive token `token` after block k (k = 0: the segment itself).
std::vector<int> MembersAfter(const TraceView& view, int block, int token) {
  if (block == 0) return {token};
  return view.blocks[block - 1].tokens[token].members;
}

GoalPartCell CellAfterBlock(const TraceView& view, const SegmentGroups& groups,
                            const std::vector<int>& segments, const std::string& part,
                            const std::vector<std::string>& goal_parts) {
  GoalPartCell cell;
  if (segments.empty()) return cell;
  std::map<int, int> count_per_token;
  for (const int segment : segments) {
    const int token = groups.token_of_segment[segment];
    if (token >= 0) ++count_per_token[token];
  }
  if (count_per_token.empty()) {  // all pruned: report the last block that pruned one
    cell.state = GoalPartState::kPruned;
    for (const int segment : segments) {
      cell.pruned_in_block = std::max(cell.pruned_in_block, groups.pruned_in_block[segment]);
    }
    const TraceBlock& pruning = view.blocks[cell.pruned_in_block - 1];
    for (const TracePrunedToken& pruned : pruning.pruned) {
      for (const int segment : segments) {
        if (std::binary_search(pruned.members.begin(), pruned.members.end(), segment)) {
          cell.score = pruned.score;
        }
      }
    }
    return cell;
  }
  int best_count = 0;
  for (const auto& [token, count] : count_per_token) {
    cell.tokens.push_back(token);
    if (count > best_count) best_count = count, cell.token = token;
  }
  cell.score = groups.block == 0 ? 0.0 : groups.token_attention[cell.token];
  std::set<std::string> with;
  bool background = false;
  for (const int token : cell.tokens) {
    for (const int member : MembersAfter(view, groups.block, token)) {
      const std::string name = ShownName(view, member);
      if (NameIsPart(name, part)) continue;
      with.insert(name);
      if (!IsGoalName(name, goal_parts)) background = true;
    }
  }
  cell.with.assign(with.begin(), with.end());
  cell.state = background     ? GoalPartState::kWithBackground
               : with.empty() ? GoalPartState::kAlone
                              : GoalPartState::kWithGoalParts;
  return cell;
}

}  // namespace

std::vector<GoalPartTrack> TrackGoalParts(const Trace& step,
                                          const std::vector<std::string>& goal_parts) {
  std::vector<GoalPartTrack> tracks;
  for (const std::string& part : goal_parts) {
    for (const TraceView& view : step.views) {
      GoalPartTrack track;
      track.part = part;
      track.camera = view.camera;
      for (int s = 0; s < static_cast<int>(view.segments.size()); ++s) {
        if (NameIsPart(view.segments[s].name, part)) track.segments.push_back(s);
      }
      for (int block = 0; block <= static_cast<int>(view.blocks.size()); ++block) {
        const SegmentGroups groups = GroupsAfterBlock(view, block);
        track.blocks.push_back(CellAfterBlock(view, groups, track.segments, part, goal_parts));
        const GoalPartCell& cell = track.blocks.back();
        if (cell.state == GoalPartState::kWithBackground && track.first_background_block == 0 &&
            block > 0) {
          track.first_background_block = block;
        }
        if (cell.state == GoalPartState::kPruned && track.pruned_block == 0) {
          track.pruned_block = cell.pruned_in_block;
        }
      }
      tracks.push_back(std::move(track));
    }
  }
  return tracks;
}

std::vector<std::string> GoalPartsOfTask(const std::string& task) {
  try {
    return FindTask(task)->GoalPartNames();
  } catch (const InputError&) {
    return {};
  }
}

std::string GoalPartSummary(const GoalPartTrack& track) {
  if (track.segments.empty()) return "not seen in this view";
  std::string text;
  if (track.first_background_block > 0) {
    const GoalPartCell& cell = track.blocks[track.first_background_block];
    text = "merged with ";
    for (size_t i = 0; i < cell.with.size() && i < 3; ++i) {
      text += (i ? ", " : "") + cell.with[i];
    }
    if (cell.with.size() > 3) text += " +" + std::to_string(cell.with.size() - 3);
    text += " after block " + std::to_string(track.first_background_block);
  }
  if (track.pruned_block > 0) {
    char pruned[64];
    std::snprintf(pruned, sizeof(pruned), "pruned in block %d (score %.3f)", track.pruned_block,
                  track.blocks[track.pruned_block].score);
    text += (text.empty() ? "" : "; ") + std::string(pruned);
  }
  if (text.empty()) {
    text = track.blocks.back().state == GoalPartState::kAlone ? "alone through every block"
                                                              : "kept, with goal parts only";
  }
  return text;
}

}  // namespace gos
