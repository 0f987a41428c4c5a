// gos recipe's stages as gos command lines (the arguments after "gos"): policy/recipe.h says
// what the recipe is, this file how each stage asks gos demos / train / eval for it.
#pragma once

#include <string>
#include <vector>

#include "policy/recipe.h"

namespace gos {

// What the machine lends the stages; not part of the recipe (not in recipe.json).
struct RecipeMachine {
  int jobs = 2;          // gos demos --jobs
  int threads = 2;       // gos train --threads
  int cache_mb = 14000;  // gos train --cache-mb (the default recipe's samples fit in 14 GB)
};

// Stage 1: one gos demos per DefaultRecipeDemoSets set.
std::vector<std::vector<std::string>> RecipeDemoCommands(const PolicyRecipe& recipe,
                                                         const RecipeMachine& machine);
// Stage 2. `resume`: network.ckpt exists and is continued.
std::vector<std::string> RecipeNetworkCommand(const PolicyRecipe& recipe,
                                              const PolicyRecipePaths& paths,
                                              const RecipeMachine& machine, bool has_anchor_head,
                                              bool resume);
// Stage 3: --init network.ckpt, or --resume anchor.ckpt (gos train refuses both at once).
std::vector<std::string> RecipeAnchorCommand(const PolicyRecipe& recipe,
                                             const PolicyRecipePaths& paths,
                                             const RecipeMachine& machine, bool resume);
// Stage 5, one variant.
std::vector<std::string> RecipeEvalCommand(const PolicyRecipe& recipe,
                                           const PolicyRecipePaths& paths, Variant variant);

}  // namespace gos
