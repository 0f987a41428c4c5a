// The training recipe as one command (issue 12, `gos recipe`), torch-free: the rules; the verb
// (cli/recipe_verb.cc) runs each stage as its own `gos` child process, whose command lines are
// cli/recipe_commands.h's.
//
//   1. The recipe: the demonstrations (four `gos demos` sets, as the shipped policy's chain
//      recorded them), the whole-network training, the anchor head alone, the evaluation sweep;
//      recipe.json in the output folder, compared on every run.
//   2. The folder and its state: what is done, what is left (the resume rule).
//
// The recipe folder:
//   OUT/recipe.json            the recipe (section 1)
//   OUT/network.ckpt           stage 2, gos train --out (every epoch, atomically)
//   OUT/network_runs.json      wall time of each training process of stage 2 (policy/table.h)
//   OUT/anchor.ckpt            stage 3 (configs with an anchor head), the anchor head alone
//   OUT/anchor_runs.json
//   OUT/policy.ckpt            stage 4: the last stage's weights without the optimizer state
//   OUT/eval_canonical.json    stage 5, gos eval results (policy/evaluation.h)
//   OUT/eval_challenging.json
// The demos (stage 1) go to --demos (default OUT/demos); gos demos skips the episodes a folder
// already holds, so a folder recorded by the same commands costs nothing.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "policy/evaluation.h"
#include "scenes/task.h"

namespace gos {

// ---- 1. The recipe ----------------------------------------------------------------------------

// One `gos demos` call: episodes per task from `seed` on.
struct RecipeDemoSet {
  Variant variant = Variant::kCanonical;
  int episodes = 1;
  uint64_t seed = 0;
  double perturb = 0;  // gos demos --perturb (DART-style, relabelled by the expert's reference)
  bool operator==(const RecipeDemoSet&) const = default;
};

// The shipped policy's demonstrations (runs/gos_small_v2 and runs/gos_small_more_demos_v1):
// canonical 100 from seed 1000, challenging_train 30 from 2000, canonical 60 perturbed (0.3) from
// 3000, canonical 200 from 4000 -- each count times `scale`, rounded, at least 1.
std::vector<RecipeDemoSet> DefaultRecipeDemoSets(double scale);

struct PolicyRecipe {
  std::filesystem::path demos;  // absolute
  std::string task = "all";     // demos, training and evaluation: one task or all
  int camera_size_px = 192;
  int every = 240;          // gos demos --every: an observation every K physics steps
  double demo_scale = 1.0;  // the demo sets: DefaultRecipeDemoSets(demo_scale)
  std::string model = "gos";
  std::string config = "small_anchor_yaw";  // a named config or a JSON file (absolute)
  // Stage 2: every parameter, from scratch, gos train's default schedule (lr 5e-4, warm-up
  // 200 steps, cosine), task-balanced epochs, augmentation on.
  int epochs = 24;
  int batch = 16;
  uint64_t seed = 0;
  // Stage 3 (configs with an anchor head): the anchor head alone on the frozen network, its
  // labels assigned per view (--anchor-assign part-views, 40 mm floor), as runs/
  // gos_small_views40_v1; 0 skips it. Seed seed + 1.
  int anchor_epochs = 2;
  // Stage 5.
  bool evaluate = true;
  int canonical_episodes = 30;    // per task
  int challenging_episodes = 20;  // per task
  uint64_t eval_seed = 0;         // held out: no demo set may hold these seeds
  int max_steps = 25;
  bool operator==(const PolicyRecipe&) const = default;
};

// Stage 3's fixed settings (runs/gos_small_views40_v1).
inline constexpr double kRecipeAnchorLr = 5e-4;
inline constexpr int kRecipeAnchorWarmup = 100;
inline constexpr int kRecipeAnchorViewToleranceMm = 40;

std::string PolicyRecipeJson(const PolicyRecipe& recipe);
// Throws InputError("<source_name>: ...") for bad JSON or a missing or mistyped field.
PolicyRecipe ParsePolicyRecipe(const std::string& text, const std::string& source_name);
// The first field in which two recipes differ, as "--epochs 8, not 2"; "" when equal.
std::string PolicyRecipeDifference(const PolicyRecipe& stored, const PolicyRecipe& requested);

// Throws InputError when an evaluation seed of a variant is one of that variant's demo seeds
// (the evaluation must run on scenes the policy was not trained on).
void CheckRecipeEvaluationIsHeldOut(const PolicyRecipe& recipe);

// ---- 2. The folder ----------------------------------------------------------------------------

struct PolicyRecipePaths {
  std::filesystem::path recipe, network, network_runs, anchor, anchor_runs, policy, canonical,
      challenging;
};
PolicyRecipePaths RecipePaths(const std::filesystem::path& out);

// Where a recipe folder stands. A later stage's file older than the one it was made from is
// stale (a stage was redone under it) and is made again; `problem` says which file was not
// accepted and why.
struct PolicyRecipeState {
  int network_epochs = 0;     // from network.ckpt; 0 when there is none
  int anchor_epochs = 0;      // from anchor.ckpt
  bool anchor_stale = false;  // anchor.ckpt is older than network.ckpt: made again
  bool network_done = false;
  bool anchor_done = false;  // also when the recipe has no anchor stage
  bool exported = false;
  bool canonical_done = false;
  bool challenging_done = false;
  // Episodes a sweep interrupted part-way holds (gos eval resumes it); 0 otherwise.
  int canonical_held = 0;
  int challenging_held = 0;
  std::string problem;
  bool finished(const PolicyRecipe& recipe) const {
    return network_done && anchor_done && exported &&
           (!recipe.evaluate || (canonical_done && challenging_done));
  }
};

// `has_anchor_stage`: the config has an anchor head and recipe.anchor_epochs > 0. A
// checkpoint that does not load, or holds another model, throws its InputError (the user moves
// it aside or chooses another folder).
PolicyRecipeState InspectRecipe(const std::filesystem::path& out, const PolicyRecipe& recipe,
                                bool has_anchor_stage);

// The checkpoint stage 4 exports: anchor.ckpt with an anchor stage, else network.ckpt.
const std::filesystem::path& ExportedFrom(const PolicyRecipePaths& paths, bool has_anchor_stage);

}  // namespace gos
