// The CLIP stand-in: the relevance channel of the `clip` variant (DESIGN.md, "Model variants").
//
// The paper's CLIP row feeds the network a relevance map of the language goal over the image
// (CLIP ViT-B/32 patch features against the text embedding). No CLIP weights are available
// offline, so the map is made from what CLIP would be asked to find: the task's goal parts
// (TaskSpec::GoalPartNames(), e.g. "oven/door", "oven/handle"), found through the renderer's
// part ids. To be as coarse as CLIP's own map, the goal pixels are pooled to ViT-B/32's 7 x 7
// patch grid (224 px / 32 px) and blurred there, then upsampled to the image:
//   1. cell score = min(1, kRelevanceCellSaturation x the fraction of the cell's pixels that
//      lie on a goal part) -- a cell a quarter covered counts fully, so a thin handle shows;
//   2. a 3 x 3 binomial blur ([1 2 1] / 4 per axis, renormalised at the border);
//   3. divided by the largest cell (the map's maximum is 1; all zeros when no goal part is
//      visible);
//   4. bilinear upsampling to the image, cell centres at (i + 0.5) x size / 7, edges clamped.
// It is a stand-in: oracle part ids instead of a vision-language model, so it never fires on a
// distractor and never misses the goal; it is likely stronger than a real CLIP map
// (docs/POLICY.md).
//
// A map given by the caller (PolicyView::relevance not empty) is kept; the stand-in only fills
// empty ones (policy/training_data.cc, policy/observation.cc).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "engine/render_model.h"
#include "scenes/dataset.h"

namespace gos {

inline constexpr int kClipPatchGrid = 7;  // CLIP ViT-B/32: 224 px in 32 px patches
inline constexpr double kRelevanceCellSaturation = 4.0;

// Steps 1-3: [kClipPatchGrid * kClipPatchGrid] row-major, in [0, 1]. Part ids of `frame` are
// named by `parts` (segments.json); a pixel is on a goal part when its part's name is in
// `goal_part_names`. Empty when the frame has no part ids.
std::vector<float> CoarseGoalRelevance(const RgbdFrame& frame,
                                       const std::vector<SegmentInfo>& parts,
                                       const std::vector<std::string>& goal_part_names);

// Step 4: a grid x grid map [grid * grid] to [height * width], bilinear.
std::vector<float> UpsampleRelevance(const std::vector<float>& coarse, int grid, int width,
                                     int height);

// Both: the stand-in's map [frame.height * frame.width] in [0, 1]; empty when the frame has no
// part ids (the network then reports the missing map and reads zeros).
std::vector<float> GoalRelevanceMap(const RgbdFrame& frame, const std::vector<SegmentInfo>& parts,
                                    const std::vector<std::string>& goal_part_names);

// A map given by the user (`gos infer --relevance DIR`: DIR/<camera>.png): a 1-channel PNG,
// 8- or 16-bit, values / the depth's maximum in [0, 1]; the view's size or a whole multiple of
// it (averaged down in k x k boxes). Returns [height * width]. Throws InputError naming the file
// (missing, not gray, a size that is not the view's).
std::vector<float> ReadRelevanceMap(const std::filesystem::path& png, int width, int height);

}  // namespace gos
