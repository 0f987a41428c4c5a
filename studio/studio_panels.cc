// The ImGui studio's panels, one StudioApp::Impl method each, laid out by studio_app.cc and
// drawn from its caches (studio_app_impl.h).
//
// Sections: toolbar | big view | camera grid | block stepper | token table | heatmaps |
// timeline. The 3D scene is in studio_scene_panel.cc.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "policy/backproject.h"
#include "policy/model_config.h"
#include "studio/studio_app_impl.h"
#include "studio/trace_review.h"
#include "studio/visual_style.h"

namespace gos {

void StudioApp::Impl::DrawToolbar(const PanelRect& rect) {
  // Left alone, ImGui focuses the topmost window after the first frame (its title bar would
  // light up); the toolbar, which has none, takes the focus instead.
  if (first_frame) ImGui::SetNextWindowFocus();
  first_frame = false;
  BeginPanel("GoS Studio###toolbar", rect, ImGuiWindowFlags_NoTitleBar);
  ImGui::AlignTextToFramePadding();
  ImGui::TextUnformatted("trace");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(rect.size.x * 0.35f);
  if (ImGui::InputText("##trace", trace_path, sizeof(trace_path),
                       ImGuiInputTextFlags_EnterReturnsTrue)) {
    LoadTypedPath();
  }
  ImGui::SameLine();
  if (ImGui::Button("Load")) LoadTypedPath();
  ImGui::SameLine(0, 24);
  ImGui::TextUnformatted("overlay");
  for (const OverlayKind kind :
       {OverlayKind::kGroups, OverlayKind::kHeatmap, OverlayKind::kRgb, OverlayKind::kDepth}) {
    ImGui::SameLine();
    if (ImGui::RadioButton(OverlayKindName(kind), selection.overlay == kind)) {
      selection.overlay = kind;
    }
  }
  if (!load_error.empty()) {
    ImGui::SameLine(0, 24);
    ImGui::TextColored(kFailureText, "%s", load_error.c_str());
  }
  if (selection.trace) {
    const Trace& s = step();
    const std::string model =
        s.config.empty() ? s.model : s.model + " " + s.config;  // expert: none
    ImGui::Text("%s %s seed %llu | %s, %s segments | \"%s\"", s.task.c_str(), s.variant.c_str(),
                static_cast<unsigned long long>(s.seed), model.c_str(), s.segment_source.c_str(),
                s.language.c_str());
  } else {
    ImGui::TextDisabled(
        "no trace loaded: type a trace's path (gos infer --trace, gos record) "
        "and Load");
  }
  ImGui::End();
}

void StudioApp::Impl::DrawBigView(const PanelRect& rect) {
  if (!HasView()) {
    BeginPanel("View###view", rect);
    ImGui::TextDisabled("no trace loaded");
    ImGui::End();
    return;
  }
  const TraceView& trace_view = view(selection.view);
  const int block = BlockOf(trace_view);
  const std::string title = trace_view.camera + ": " + OverlayKindName(selection.overlay) +
                            " after block " + std::to_string(block) + "/" +
                            std::to_string(trace_view.blocks.size()) + "###view";
  BeginPanel(title, rect);
  const ImVec2 available = ImGui::GetContentRegionAvail();
  // With a network, two more lines: the counterfactual (click a segment), wrapped.
  const bool counterfactuals = CanRunCounterfactuals();
  const float text_height = (counterfactuals ? 4 : 2) * ImGui::GetTextLineHeightWithSpacing();
  const int longest = std::max(trace_view.width, trace_view.height);
  // Whole multiples of the view's size keep its pixels square.
  const int scale = std::max(
      1, static_cast<int>(std::min(available.x, available.y - text_height)) / std::max(1, longest));
  const DrawnView& drawn = Drawn(selection.view, scale);
  if (!drawn.error.empty()) {
    ImGui::TextColored(kFailureText, "%s", drawn.error.c_str());
  } else {
    const ImVec2 size(static_cast<float>(drawn.texture.width),
                      static_cast<float>(drawn.texture.height));
    // Whole pixels, so that the nearest-neighbour texture lands on the display's pixels.
    ImGui::SetCursorPosX(
        std::floor(ImGui::GetCursorPosX() + std::max(0.0f, (available.x - size.x) / 2)));
    const ImVec2 origin(std::floor(ImGui::GetCursorScreenPos().x),
                        std::floor(ImGui::GetCursorScreenPos().y));
    ImGui::SetCursorScreenPos(origin);
    ImGui::Image(drawn.texture.imgui_id(), size);
    big_view_image = {origin, size};
    DrawTargetsOnView(ImGui::GetWindowDrawList(), step(), trace_view, origin,
                      static_cast<float>(scale));
    const StudioCounterfactualResult* counterfactual =
        counterfactual_result ? &*counterfactual_result : nullptr;
    if (counterfactual && counterfactual->error.empty() &&
        counterfactual->request.step == selection.step &&
        counterfactual->request.view == selection.view) {
      DrawCounterfactualTarget(ImGui::GetWindowDrawList(), trace_view, counterfactual->target_W,
                               origin, static_cast<float>(scale));
    }
    if (ImGui::IsItemHovered()) {
      DrawViewHover(trace_view, block, origin, static_cast<float>(scale));
      // A click asks for the counterfactual of the segment under the mouse: forced back in
      // when the pass pruned it, dropped otherwise; a click off every segment clears it.
      if (counterfactuals && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
        const int segment = SegmentUnderMouse(trace_view, origin, static_cast<float>(scale));
        if (segment < 0) {
          selection.counterfactual.reset();
        } else {
          const bool pruned =
              GroupsAfterBlock(trace_view, static_cast<int>(trace_view.blocks.size()))
                  .pruned_in_block[segment] > 0;
          Apply(pruned ? StudioCommandKind::kKeep : StudioCommandKind::kDrop, segment);
        }
      }
    }
  }
  const SegmentGroups groups = GroupsAfterBlock(trace_view, block);
  const int pruned = static_cast<int>(std::count_if(
      groups.pruned_in_block.begin(), groups.pruned_in_block.end(), [](int b) { return b > 0; }));
  ImGui::Text("%d tokens (of %zu segments) after block %d; %d segments pruned",
              TokensAfterBlock(trace_view, block), trace_view.segments.size(), block, pruned);
  ImGui::TextColored(ImVec4(0, 1, 1, 1), "+ predicted");
  ImGui::SameLine();
  ImGui::TextColored(ImVec4(0.24f, 1, 0.24f, 1), "x reference (expert)");
  ImGui::SameLine();
  ImGui::TextDisabled("hover a segment for its token");
  if (counterfactuals) {
    if (counterfactual_result) {
      ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.24f, 1, 1));
      ImGui::TextWrapped("<> %s (the diamond: its target)",
                         DescribeCounterfactual(*counterfactual_result).c_str());
      ImGui::PopStyleColor();
    } else {
      ImGui::TextDisabled("click a segment: re-run without it (a pruned one: forced back in)");
    }
  }
  ImGui::End();
}

void StudioApp::Impl::DrawCameraGrid(const PanelRect& rect) {
  BeginPanel(selection.compare ? "Cameras: A (above), B " + selection.compare_name + "###cameras"
                               : std::string("Cameras###cameras"),
             rect);
  if (selection.trace) {
    const int num_views = static_cast<int>(step().views.size()) + CompareViewCount();
    const SquareGrid grid = LayOutSquareGrid(num_views);
    const float side = grid.side;
    ImDrawList* draw = ImGui::GetWindowDrawList();
    for (int v = 0; v < num_views; ++v) {
      const ImVec2 cell = grid.Cell(v);
      ImGui::SetCursorScreenPos(cell);
      ImGui::PushID(v);
      if (ImGui::InvisibleButton("##camera", ImVec2(side, side))) {
        Apply(StudioCommandKind::kView, 0, view(v).camera);
      }
      ImGui::PopID();
      if (v >= static_cast<int>(step().views.size())) {  // the compared trace's view
        DrawCompareCell(v - static_cast<int>(step().views.size()), cell, grid);
        continue;
      }
      const DrawnView& drawn = Drawn(v, 1);
      const ImVec2 end(cell.x + side, cell.y + side);
      if (drawn.texture.id != 0) {
        draw->AddImage(drawn.texture.imgui_id(), cell, end);
      } else {
        draw->AddRectFilled(cell, end, IM_COL32(60, 20, 20, 255));
      }
      if (v == selection.view) draw->AddRect(cell, end, kSelectedColour, 0, 0, 2);
      // The caption stays inside its cell when the panel is narrow.
      ImGui::SetCursorScreenPos(ImVec2(cell.x, cell.y + side + 2));
      const TraceView& trace_view = view(v);
      ImGui::PushClipRect(cell, ImVec2(cell.x + grid.cell_width - 4, cell.y + grid.cell_height),
                          true);
      ImGui::Text("%s: %d tok / %zu seg", trace_view.camera.c_str(),
                  TokensAfterBlock(trace_view, BlockOf(trace_view)), trace_view.segments.size());
      ImGui::PopClipRect();
    }
  }
  ImGui::End();
}

void StudioApp::Impl::DrawBlockStepper(const PanelRect& rect) {
  BeginPanel("Blocks###blocks", rect);
  if (HasView()) {
    const int blocks = NumBlocks(selection);
    int block = std::clamp(selection.block, 0, blocks);
    const ImGuiIO& io = ImGui::GetIO();
    if (ImGui::Button("|<")) block = 0;
    ImGui::SameLine();
    if (ImGui::Button("<")) block -= 1;
    ImGui::SameLine();
    const float buttons_width = ImGui::CalcTextSize("> >|").x +
                                4 * ImGui::GetStyle().FramePadding.x +
                                2 * ImGui::GetStyle().ItemSpacing.x;
    ImGui::SetNextItemWidth(std::max(40.0f, ImGui::GetContentRegionAvail().x - buttons_width));
    ImGui::SliderInt("##block", &block, 0, blocks, "block %d");
    ImGui::SameLine();
    if (ImGui::Button(">")) block += 1;
    ImGui::SameLine();
    if (ImGui::Button(">|")) block = blocks;
    // Arrow keys step the blocks too (a window only; a headless frame has no keys).
    if (!io.WantTextInput) {
      if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_LeftArrow))) block -= 1;
      if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_RightArrow))) block += 1;
      // Up and down move the step (the same time cursor as the snapshot's keys).
      const int steps = static_cast<int>(selection.trace->steps.size());
      int step_index = selection.step;
      if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_UpArrow))) step_index -= 1;
      if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_DownArrow))) step_index += 1;
      step_index = std::clamp(step_index, 0, steps - 1);
      if (step_index != selection.step) Apply(StudioCommandKind::kStep, step_index);
    }

    const TraceView& trace_view = view(selection.view);
    ImGui::Text("schedule %s",
                step().schedule.empty() ? "(none: an expert step)" : step().schedule.c_str());
    // One chip per block: its kind (A plain, B merge, C prune) and the tokens after it.
    const float right_edge = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
    for (int k = 0; k <= blocks; ++k) {
      char label[32];
      if (k == 0 || k > static_cast<int>(trace_view.blocks.size())) {
        std::snprintf(label, sizeof(label), "in %zu##%d", trace_view.segments.size(), k);
      } else {
        std::snprintf(label, sizeof(label), "%c%d %d", BlockLetter(trace_view.blocks[k - 1].kind),
                      k, TokensAfterBlock(trace_view, k));
      }
      const float width =
          ImGui::CalcTextSize(label, nullptr, true).x + 2 * ImGui::GetStyle().FramePadding.x;
      if (k > 0) {
        ImGui::SameLine();
        if (ImGui::GetCursorScreenPos().x + width > right_edge) ImGui::NewLine();
      }
      const bool selected = k == block;
      if (selected) ImGui::PushStyleColor(ImGuiCol_Button, kSelectedButton);
      if (ImGui::Button(label)) block = k;
      if (selected) ImGui::PopStyleColor();
    }
    const int shown = BlockOf(trace_view);
    if (shown == 0) {
      ImGui::TextWrapped("before the first block: every segment is its own token (%zu)",
                         trace_view.segments.size());
    } else {
      const TraceBlock& b = trace_view.blocks[shown - 1];
      ImGui::TextWrapped("block %d (%s): %d -> %d tokens in %s, %zu merge groups, %zu pruned",
                         shown, BlockKindName(b.kind), TokensAfterBlock(trace_view, shown - 1),
                         TokensAfterBlock(trace_view, shown), trace_view.camera.c_str(),
                         b.groups.size(), b.pruned.size());
    }
    block = std::clamp(block, 0, blocks);
    if (block != selection.block) Apply(StudioCommandKind::kBlock, block);
  }
  ImGui::End();
}

void StudioApp::Impl::DrawTokenTable(const PanelRect& rect) {
  if (!HasView()) {
    BeginPanel("Tokens###tokens", rect);
    ImGui::End();
    return;
  }
  const TraceView& trace_view = view(selection.view);
  const int block = BlockOf(trace_view);
  const SegmentGroups groups = GroupsAfterBlock(trace_view, block);
  const int num_tokens = static_cast<int>(groups.token_attention.size());
  BeginPanel("Tokens: " + trace_view.camera + ", " + std::to_string(num_tokens) + " tokens of " +
                 std::to_string(trace_view.segments.size()) + " segments after block " +
                 std::to_string(block) + "###tokens",
             rect);
  std::vector<std::vector<int>> members(num_tokens);
  for (int s = 0; s < static_cast<int>(groups.token_of_segment.size()); ++s) {
    const int t = groups.token_of_segment[s];
    if (t >= 0 && t < num_tokens) members[t].push_back(s);
  }
  const TraceBlock* this_block = block > 0 ? &trace_view.blocks[block - 1] : nullptr;
  // The previous block's tokens' members, to name a merge group's inputs.
  const auto input_members = [&](int input) {
    if (block <= 1) return std::vector<int>{input};
    return trace_view.blocks[block - 2].tokens[input].members;
  };

  const ImGuiTableFlags flags = ImGuiTableFlags_ScrollY | ImGuiTableFlags_RowBg |
                                ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_SizingFixedFit;
  if (ImGui::BeginTable("##tokens", 4, flags, ImVec2(0, ImGui::GetContentRegionAvail().y))) {
    ImGui::TableSetupScrollFreeze(0, 1);
    ImGui::TableSetupColumn("token", ImGuiTableColumnFlags_WidthFixed, 44);
    ImGui::TableSetupColumn("members (merge weights in this block)",
                            ImGuiTableColumnFlags_WidthStretch);
    ImGui::TableSetupColumn(
        this_block && this_block->kind == BlockKind::kPrune ? "score" : "goal attn",
        ImGuiTableColumnFlags_WidthFixed, 64);
    ImGui::TableSetupColumn("status", ImGuiTableColumnFlags_WidthFixed, 84);
    ImGui::TableHeadersRow();
    ImDrawList* draw = ImGui::GetWindowDrawList();
    const float swatch = ImGui::GetTextLineHeight();
    const auto swatch_cell = [&](ImU32 colour, const char* text) {
      const ImVec2 p = ImGui::GetCursorScreenPos();
      draw->AddRectFilled(p, ImVec2(p.x + swatch, p.y + swatch), colour);
      ImGui::SetCursorScreenPos(ImVec2(p.x + swatch + 4, p.y));
      ImGui::TextUnformatted(text);
    };
    // One row per token; at a prune block the kept and the pruned tokens of this block are
    // sorted together by score, so the cut shows where it fell.
    struct Row {
      int token = -1;  // alive token, or -1: pruned in this block
      const TracePrunedToken* pruned = nullptr;
      int pruned_block = 0;
      double value = 0;
    };
    std::vector<Row> rows;
    for (int t = 0; t < num_tokens; ++t) rows.push_back({t, nullptr, 0, groups.token_attention[t]});
    if (this_block && this_block->kind == BlockKind::kPrune) {
      for (const TracePrunedToken& pruned : this_block->pruned) {
        rows.push_back({-1, &pruned, block, pruned.score});
      }
      std::stable_sort(rows.begin(), rows.end(),
                       [](const Row& a, const Row& b) { return a.value > b.value; });
    }
    for (int b = 0; b + 1 < block; ++b) {  // pruned earlier: at the end
      for (const TracePrunedToken& pruned : trace_view.blocks[b].pruned) {
        rows.push_back({-1, &pruned, b + 1, pruned.score});
      }
    }
    for (const Row& row : rows) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      if (row.token >= 0) {
        const int t = row.token;
        swatch_cell(ToImColour(GroupColour(groups, t)), std::to_string(t).c_str());
        ImGui::TableNextColumn();
        const TraceMergeGroup* group = nullptr;
        if (this_block) {
          for (const TraceMergeGroup& g : this_block->groups) {
            if (g.token == t) group = &g;
          }
        }
        if (group) {  // every input of the group and its weight
          std::string text;
          for (size_t i = 0; i < group->inputs.size(); ++i) {
            char weight[24];
            std::snprintf(weight, sizeof(weight), "%s%.2f: ", i ? "; " : "", group->weights[i]);
            text += weight + JoinSegmentLabels(trace_view, input_members(group->inputs[i]));
          }
          ImGui::TextWrapped("%s", text.c_str());
        } else {
          ImGui::TextWrapped("%s", JoinSegmentLabels(trace_view, members[t]).c_str());
        }
        ImGui::TableNextColumn();
        if (block == 0) {
          ImGui::TextDisabled("-");  // no attention before the first block
        } else {
          char text[16];
          std::snprintf(text, sizeof(text), "%.3f", groups.token_attention[t]);
          ImGui::ProgressBar(static_cast<float>(groups.token_attention[t]), ImVec2(-FLT_MIN, 0),
                             text);
        }
        ImGui::TableNextColumn();
        if (group) {
          ImGui::Text("merged here (%zu)", group->inputs.size());
        } else if (members[t].size() > 1) {
          ImGui::Text("merged (%zu)", members[t].size());
        } else {
          ImGui::TextUnformatted("kept");
        }
      } else {
        swatch_cell(IM_COL32(90, 90, 90, 255), "-");
        ImGui::TableNextColumn();
        ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
        ImGui::TextWrapped("%s", JoinSegmentLabels(trace_view, row.pruned->members).c_str());
        ImGui::TableNextColumn();
        ImGui::Text("%.3f", row.pruned->score);
        ImGui::TableNextColumn();
        if (row.pruned_block == block) {
          ImGui::TextUnformatted("pruned here");
        } else {
          ImGui::Text("pruned @%d", row.pruned_block);
        }
        ImGui::PopStyleColor();
      }
    }
    ImGui::EndTable();
  }
  ImGui::End();
}

void StudioApp::Impl::DrawHeatmaps(const PanelRect& rect) {
  BeginPanel("Heatmaps (the step's output, (p - min) / max)###heatmaps", rect);
  if (selection.trace) {
    std::vector<int> with_heatmap;
    for (int v = 0; v < static_cast<int>(step().views.size()); ++v) {
      if (view(v).heatmap_size > 0) with_heatmap.push_back(v);
    }
    if (with_heatmap.empty()) {
      ImGui::TextDisabled("no heatmaps in this step (expert steps have none)");
    }
    const SquareGrid grid = LayOutSquareGrid(static_cast<int>(with_heatmap.size()));
    const float side = grid.side;
    ImDrawList* draw = ImGui::GetWindowDrawList();
    for (size_t i = 0; i < with_heatmap.size(); ++i) {
      const int v = with_heatmap[i];
      const TraceView& trace_view = view(v);
      const ImVec2 cell = grid.Cell(static_cast<int>(i));
      const ImVec2 end(cell.x + side, cell.y + side);
      draw->AddImage(Heatmap(v).imgui_id(), cell, end);
      // The predicted target (argmax, image pixels) on the heatmap's square.
      const ImVec2 target(
          cell.x + static_cast<float>(trace_view.argmax_px[0] / trace_view.width) * side,
          cell.y + static_cast<float>(trace_view.argmax_px[1] / trace_view.height) * side);
      draw->AddCircle(target, 5, ToImColour(kPredictedColour), 12, 2);
      DrawTargetsOnView(draw, step(), trace_view, cell, side / trace_view.width,
                        /*predicted=*/false);
      if (v == selection.view) draw->AddRect(cell, end, kSelectedColour, 0, 0, 2);
      ImGui::SetCursorScreenPos(ImVec2(cell.x, cell.y + side + 2));
      ImGui::TextUnformatted(trace_view.camera.c_str());
      ImGui::SetCursorScreenPos(cell);
      ImGui::PushID(v);
      ImGui::InvisibleButton("##heatmap", ImVec2(side, side));
      ImGui::PopID();
      if (ImGui::IsItemHovered()) {
        const auto [low, high] =
            std::minmax_element(trace_view.heatmap.begin(), trace_view.heatmap.end());
        ImGui::SetTooltip("%s: %dx%d, p from %.3g to %.3g, argmax (%.1f, %.1f) px",
                          trace_view.camera.c_str(), trace_view.heatmap_size,
                          trace_view.heatmap_size, *low, *high, trace_view.argmax_px[0],
                          trace_view.argmax_px[1]);
      }
    }
  }
  ImGui::End();
}

void StudioApp::Impl::DrawTimeline(const PanelRect& rect) {
  BeginPanel("Timeline###timeline", rect);
  if (selection.trace) {
    const EpisodeTrace& trace = *selection.trace;
    const float right_edge = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
    for (int s = 0; s < static_cast<int>(trace.steps.size()); ++s) {
      char label[32];
      std::snprintf(label, sizeof(label), "step %d##%d", trace.steps[s].step, s);
      const float width =
          ImGui::CalcTextSize(label, nullptr, true).x + 2 * ImGui::GetStyle().FramePadding.x;
      if (s > 0) {
        ImGui::SameLine();
        if (ImGui::GetCursorScreenPos().x + width > right_edge) ImGui::NewLine();
      }
      const bool selected = s == selection.step;
      // Amber: the step fails against the reference; red: stuck (the same action, nothing moved).
      const Trace& traced = trace.steps[s];
      const bool fails = traced.result && StepFails(*traced.result);
      int colours = 0;
      if (selected) {
        ImGui::PushStyleColor(ImGuiCol_Button, kSelectedButton), ++colours;
      } else if (StepStuck(traced)) {
        ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.65f, 0.15f, 0.15f, 1)), ++colours;
      } else if (fails) {
        ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.55f, 0.40f, 0.05f, 1)), ++colours;
      }
      if (ImGui::Button(label) && !selected) Apply(StudioCommandKind::kStep, s);
      if (ImGui::IsItemHovered() && traced.result) {
        ImGui::SetTooltip("%s", StepResultLine(traced).c_str());
      }
      ImGui::PopStyleColor(colours);
    }
    const int first_failing = FirstFailingStep(trace);
    if (first_failing >= 0) {
      ImGui::TextColored(ImVec4(0.98f, 0.75f, 0.16f, 1), "first failing step: %d",
                         trace.steps[first_failing].step);
    }
    if (trace.outcome) {
      ImGui::PushStyleColor(ImGuiCol_Text, trace.outcome->success ? kSuccessText : kFailureText);
      ImGui::TextWrapped("%s: %s (%d steps)", trace.outcome->success ? "success" : "failed",
                         trace.outcome->reason.c_str(), trace.outcome->steps);
      ImGui::PopStyleColor();
    } else {
      ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
      ImGui::TextWrapped("no outcome: one inference (gos infer), not a closed-loop episode");
      ImGui::PopStyleColor();
    }
    const TraceAction& action = step().action;
    ImGui::TextWrapped(
        "step %d action: target (%.3f, %.3f, %.3f) m, euler (%.0f, %.0f, %.0f) deg, gripper %s, "
        "collisions %s",
        step().step, action.target_W.x(), action.target_W.y(), action.target_W.z(),
        action.euler_xyz_deg.x(), action.euler_xyz_deg.y(), action.euler_xyz_deg.z(),
        action.gripper_open ? "open" : "closed", action.ignore_collisions ? "ignored" : "avoided");
    if (step().anchor) ImGui::TextWrapped("%s", AnchorLine(step()).c_str());
  }
  ImGui::End();
}

}  // namespace gos
