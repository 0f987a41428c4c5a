// The ImGui studio's debugging panels (StudioApp::Impl, studio_app_impl.h): the targets drawn
// over views, the big view's hover, the compared trace's cells, the step review (the result
// against the expert's reference, both traces' when comparing, plots across steps) and the
// goal-part tracking. What they show is computed by studio/trace_review.h, as the frames and
// the snapshot compute it.
//
// Sections: targets on views | hover | compare cells | review | goal parts.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "studio/studio_app_impl.h"
#include "studio/trace_review.h"
#include "studio/visual_style.h"

namespace gos {

// ---------------------------------------------------------------------------------------------
// Targets on views

namespace {

// p_W projected on `view` drawn at `origin` with `pixels_per_view_pixel`; false when it falls
// behind the camera or outside the image.
bool DisplayPixelOf(const TraceView& view, const Eigen::Vector3d& p_W, const ImVec2& origin,
                    float pixels_per_view_pixel, ImVec2* pixel) {
  const std::optional<std::array<double, 2>> uv = ProjectToView(view, p_W);
  if (!uv || (*uv)[0] < 0 || (*uv)[1] < 0 || (*uv)[0] > view.width || (*uv)[1] > view.height) {
    return false;
  }
  *pixel = ImVec2(origin.x + static_cast<float>((*uv)[0]) * pixels_per_view_pixel,
                  origin.y + static_cast<float>((*uv)[1]) * pixels_per_view_pixel);
  return true;
}

}  // namespace

void DrawTargetsOnView(ImDrawList* draw, const Trace& step, const TraceView& view,
                       const ImVec2& origin, float pixels_per_view_pixel, bool predicted) {
  const auto at = [&](const Eigen::Vector3d& p_W, ImVec2* pixel) {
    return DisplayPixelOf(view, p_W, origin, pixels_per_view_pixel, pixel);
  };
  const float arm = std::max(4.0f, 2.5f * pixels_per_view_pixel);
  const bool expert = step.model == kExpertTraceModel;
  ImVec2 p;
  if (predicted && !expert && at(step.action.target_W, &p)) {
    const ImU32 colour = ToImColour(kPredictedColour);
    draw->AddLine(ImVec2(p.x - arm, p.y), ImVec2(p.x + arm, p.y), colour, 2);
    draw->AddLine(ImVec2(p.x, p.y - arm), ImVec2(p.x, p.y + arm), colour, 2);
    draw->AddCircle(p, arm + 3, colour, 16, 2);
  }
  const std::optional<TraceAction> reference =
      expert ? std::optional<TraceAction>(step.action)
             : (step.result ? step.result->reference : std::nullopt);
  if (reference && at(reference->target_W, &p)) {
    const ImU32 colour = ToImColour(kReferenceColour);
    draw->AddLine(ImVec2(p.x - arm, p.y - arm), ImVec2(p.x + arm, p.y + arm), colour, 2);
    draw->AddLine(ImVec2(p.x - arm, p.y + arm), ImVec2(p.x + arm, p.y - arm), colour, 2);
    draw->AddRect(ImVec2(p.x - arm - 2, p.y - arm - 2), ImVec2(p.x + arm + 2, p.y + arm + 2),
                  colour, 0, 0, 2);
  }
}

void DrawCounterfactualTarget(ImDrawList* draw, const TraceView& view, const Eigen::Vector3d& p_W,
                              const ImVec2& origin, float pixels_per_view_pixel) {
  ImVec2 p;
  if (!DisplayPixelOf(view, p_W, origin, pixels_per_view_pixel, &p)) return;
  const float arm = std::max(5.0f, 3.0f * pixels_per_view_pixel);
  const ImU32 colour = ToImColour(kCounterfactualColour);
  draw->AddQuad(ImVec2(p.x, p.y - arm), ImVec2(p.x + arm, p.y), ImVec2(p.x, p.y + arm),
                ImVec2(p.x - arm, p.y), colour, 2);
  draw->AddCircleFilled(p, 2, colour);
}

// ---------------------------------------------------------------------------------------------
// Hover

int StudioApp::Impl::SegmentUnderMouse(const TraceView& trace_view, const ImVec2& origin,
                                       float pixels_per_view_pixel) const {
  if (trace_view.labels.empty()) return -1;
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  const int u = static_cast<int>(std::floor((mouse.x - origin.x) / pixels_per_view_pixel));
  const int v = static_cast<int>(std::floor((mouse.y - origin.y) / pixels_per_view_pixel));
  if (u < 0 || v < 0 || u >= trace_view.width || v >= trace_view.height) return -1;
  const int segment = trace_view.labels[static_cast<size_t>(v) * trace_view.width + u];
  return segment < static_cast<int>(trace_view.segments.size()) ? segment : -1;
}

void StudioApp::Impl::DrawViewHover(const TraceView& trace_view, int block, const ImVec2& origin,
                                    float pixels_per_view_pixel) {
  const int segment = SegmentUnderMouse(trace_view, origin, pixels_per_view_pixel);
  if (segment < 0) return;
  const SegmentGroups groups = GroupsAfterBlock(trace_view, block);
  std::string text = JoinSegmentLabels(trace_view, {segment}) + " (segment " +
                     std::to_string(segment) + ", " +
                     std::to_string(trace_view.segments[segment].area_px) + " px)\n";
  const int token = groups.token_of_segment[segment];
  char line[96];
  if (token < 0) {
    std::snprintf(line, sizeof(line), "pruned in block %d", groups.pruned_in_block[segment]);
    text += line;
  } else {
    const std::vector<int> members =
        block == 0 ? std::vector<int>{segment} : trace_view.blocks[block - 1].tokens[token].members;
    std::snprintf(line, sizeof(line), "token %d of %zu, goal attention %.3f\n", token,
                  groups.token_attention.size(), groups.token_attention[token]);
    text += line;
    text += "members: " + JoinSegmentLabels(trace_view, members);
    if (block > 0) {
      for (const TraceMergeGroup& group : trace_view.blocks[block - 1].groups) {
        if (group.token != token) continue;
        text += "\nmerged in this block, weights:";
        for (size_t i = 0; i < group.inputs.size(); ++i) {
          const std::vector<int> input =
              block == 1 ? std::vector<int>{group.inputs[i]}
                         : trace_view.blocks[block - 2].tokens[group.inputs[i]].members;
          std::snprintf(line, sizeof(line), "\n  %.2f ", group.weights[i]);
          text += line + JoinSegmentLabels(trace_view, input);
        }
      }
    }
  }
  ImGui::SetTooltip("%s", text.c_str());
}

// ---------------------------------------------------------------------------------------------
// Compare cells

void StudioApp::Impl::DrawCompareCell(int view_index, const ImVec2& cell, const SquareGrid& grid) {
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const TraceView& compare_view = CompareStep()->views[view_index];
  const DrawnView& drawn = CompareDrawn(view_index);
  const ImVec2 end(cell.x + grid.side, cell.y + grid.side);
  if (drawn.texture.id != 0) {
    draw->AddImage(drawn.texture.imgui_id(), cell, end);
    DrawTargetsOnView(draw, *CompareStep(), compare_view, cell,
                      grid.side / std::max(1, compare_view.width));
  } else {
    draw->AddRectFilled(cell, end, IM_COL32(60, 20, 20, 255));
  }
  draw->AddRect(cell, end, IM_COL32(150, 120, 255, 255), 0, 0, 1);
  ImGui::SetCursorScreenPos(ImVec2(cell.x, cell.y + grid.side + 2));
  ImGui::PushClipRect(cell, ImVec2(cell.x + grid.cell_width - 4, cell.y + grid.cell_height), true);
  const int block = std::clamp(selection.block, 0, static_cast<int>(compare_view.blocks.size()));
  ImGui::Text("B %s: %d tok", compare_view.camera.c_str(), TokensAfterBlock(compare_view, block));
  ImGui::PopClipRect();
}

// ---------------------------------------------------------------------------------------------
// Review

namespace {

// One trace's step result, in lines; `label` names the trace when comparing.
void StepResultLines(const EpisodeTrace& trace, const Trace& step, const char* label) {
  const TraceAction& a = step.action;
  ImGui::Text("%s%s target (%.3f, %.3f, %.3f) m, gripper %s", label,
              step.model == kExpertTraceModel ? "expert" : "predicted", a.target_W.x(),
              a.target_W.y(), a.target_W.z(), a.gripper_open ? "open" : "closed");
  if (!step.result) {
    ImGui::TextDisabled("%sno step result (gos infer: one forward pass)", label);
    return;
  }
  const TraceStepResult& r = *step.result;
  if (r.reference && step.model != kExpertTraceModel) {
    const TraceAction& ref = *r.reference;
    ImGui::TextColored(ImVec4(0.24f, 1, 0.24f, 1), "%sreference (%.3f, %.3f, %.3f) m, gripper %s",
                       label, ref.target_W.x(), ref.target_W.y(), ref.target_W.z(),
                       ref.gripper_open ? "open" : "closed");
  }
  const bool bad = StepFails(r) || r.stuck;
  ImGui::PushStyleColor(ImGuiCol_Text, bad ? ImVec4(0.98f, 0.75f, 0.16f, 1)
                                           : ImGui::GetStyleColorVec4(ImGuiCol_Text));
  ImGui::TextWrapped("%s%s", label, StepResultLine(step).c_str());
  ImGui::PopStyleColor();
  ImGui::TextDisabled("%scheck: %s", label, r.check.c_str());
  const int first = FirstFailingStep(trace);
  if (first >= 0) ImGui::TextDisabled("%sfirst failing step: %d", label, trace.steps[first].step);
}

// Per step of the trace: its translation error to the reference, mm (0 without one).
std::vector<float> TranslationErrors(const EpisodeTrace& trace) {
  std::vector<float> values;
  for (const Trace& step : trace.steps) {
    values.push_back(step.result && step.result->reference
                         ? static_cast<float>(step.result->translation_error_mm)
                         : 0.0f);
  }
  return values;
}

// Per step: the largest goal attention a token of the selected view holds after the last block
// (how concentrated the goal's attention is; 1 / tokens when spread evenly).
std::vector<float> GoalAttentionPeaks(const EpisodeTrace& trace, int view) {
  std::vector<float> values;
  for (const Trace& step : trace.steps) {
    float peak = 0;
    if (view < static_cast<int>(step.views.size()) && !step.views[view].blocks.empty()) {
      for (const TraceToken& token : step.views[view].blocks.back().tokens) {
        peak = std::max(peak, static_cast<float>(token.goal_attention));
      }
    }
    values.push_back(peak);
  }
  return values;
}

}  // namespace

void StudioApp::Impl::DrawReview(const PanelRect& rect) {
  BeginPanel("Step review: against the expert's reference###review", rect);
  if (selection.trace) {
    const EpisodeTrace& trace = *selection.trace;
    StepResultLines(trace, step(), selection.compare ? "A: " : "");
    if (const Trace* compare = CompareStep()) {
      ImGui::Separator();
      StepResultLines(*selection.compare, *compare, "B: ");
    }
    ImGui::Separator();
    const float width = ImGui::GetContentRegionAvail().x;
    const float plot_height = 52;
    const std::vector<float> errors = TranslationErrors(trace);
    const float max_error = std::max(1.0f, *std::max_element(errors.begin(), errors.end()));
    char overlay[64];
    std::snprintf(overlay, sizeof(overlay), "target error, mm (max %.0f)", max_error);
    ImGui::PlotHistogram("##errors", errors.data(), static_cast<int>(errors.size()), 0, overlay, 0,
                         max_error, ImVec2(width, plot_height));
    if (selection.view < static_cast<int>(step().views.size())) {
      const std::vector<float> peaks = GoalAttentionPeaks(trace, selection.view);
      std::snprintf(overlay, sizeof(overlay), "%s: top goal attention per step",
                    view(selection.view).camera.c_str());
      ImGui::PlotLines("##peaks", peaks.data(), static_cast<int>(peaks.size()), 0, overlay, 0, 1,
                       ImVec2(width, plot_height));
      const TraceView& tv = view(selection.view);
      std::vector<float> tokens;
      for (int k = 0; k <= static_cast<int>(tv.blocks.size()); ++k) {
        tokens.push_back(static_cast<float>(TokensAfterBlock(tv, k)));
      }
      std::snprintf(overlay, sizeof(overlay), "%s: tokens per block (this step)",
                    tv.camera.c_str());
      ImGui::PlotHistogram("##tokens", tokens.data(), static_cast<int>(tokens.size()), 0, overlay,
                           0, static_cast<float>(std::max<size_t>(1, tv.segments.size())),
                           ImVec2(width, plot_height));
    }
  }
  ImGui::End();
}

// ---------------------------------------------------------------------------------------------
// Goal parts

void StudioApp::Impl::DrawGoalParts(const PanelRect& rect) {
  BeginPanel("Goal parts: where they went, block by block###goal_parts", rect);
  if (selection.trace) {
    const std::vector<std::string> parts = GoalPartsOfTask(step().task);
    if (parts.empty()) {
      ImGui::TextDisabled("the task '%s' names no goal parts in this build", step().task.c_str());
    }
    const std::vector<GoalPartTrack> tracks = TrackGoalParts(step(), parts);
    const ImGuiTableFlags flags = ImGuiTableFlags_ScrollY | ImGuiTableFlags_RowBg |
                                  ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_SizingFixedFit;
    if (!tracks.empty() &&
        ImGui::BeginTable("##goal_parts", 3, flags, ImVec2(0, ImGui::GetContentRegionAvail().y))) {
      ImGui::TableSetupScrollFreeze(0, 1);
      ImGui::TableSetupColumn("part / view", ImGuiTableColumnFlags_WidthFixed, 130);
      ImGui::TableSetupColumn("now", ImGuiTableColumnFlags_WidthFixed, 70);
      ImGui::TableSetupColumn("through the blocks", ImGuiTableColumnFlags_WidthStretch);
      ImGui::TableHeadersRow();
      for (const GoalPartTrack& track : tracks) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::Text("%s / %s", track.part.c_str(), track.camera.c_str());
        ImGui::TableNextColumn();
        int block = 0;
        for (const TraceView& tv : step().views) {
          if (tv.camera == track.camera) block = BlockOf(tv);
        }
        const GoalPartCell& cell = track.blocks[std::min<size_t>(block, track.blocks.size() - 1)];
        const ImVec4 colour = cell.state == GoalPartState::kPruned ? kFailureText
                              : cell.state == GoalPartState::kWithBackground
                                  ? ImVec4(0.98f, 0.75f, 0.16f, 1)
                              : cell.state == GoalPartState::kNotSeen ? ImVec4(0.5f, 0.5f, 0.5f, 1)
                                                                      : kSuccessText;
        if (cell.token >= 0) {
          ImGui::TextColored(colour, "token %d", cell.token);
        } else {
          ImGui::TextColored(colour, "%s", GoalPartStateName(cell.state));
        }
        ImGui::TableNextColumn();
        ImGui::TextWrapped("%s", GoalPartSummary(track).c_str());
      }
      ImGui::EndTable();
    }
  }
  ImGui::End();
}

}  // namespace gos
