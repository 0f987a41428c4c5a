// Merge and prune of object tokens as pure functions (after ToMe): compute a plan once, with
// no gradient, from goal attention and token similarity; then apply it to a batch of token
// rows. A source map [rows, tokens, original segments] (0/1) tracks which original segments
// each current token holds; both merge and prune update it.
//
// Internal header (LibTorch types): included only by policy/*.cc and tests.
//
// Rows are views; each row has its own number of valid tokens (padding comes last in a row's
// valid mask or anywhere: only the mask is read). Padded tokens never merge, are never kept
// over valid ones by a prune, and come out as padding again. A row with fewer valid tokens than
// a block's target keeps what it has (TokenCountsAfterBlocks in model_config.h).
#pragma once

#include <functional>
#include <vector>

#include <ATen/ATen.h>

namespace gos {

// What one row (view) does in one merge or prune block. Output token j combines the input
// tokens inputs[j] (ascending indices into the row's tokens) with weights[j] (sum 1); a
// `mapped` output is a merged group and goes through the block's linear map, the others pass
// through unchanged.
struct TokenPlan {
  int num_valid_inputs = 0;
  std::vector<std::vector<int>> inputs;
  std::vector<std::vector<double>> weights;
  std::vector<bool> mapped;
  std::vector<double> goal_attention;  // per output token: the sum of its inputs' attention
  std::vector<int> pruned;             // prune only: dropped input indices, ascending
  std::vector<double> pruned_scores;   // their goal attention

  int num_outputs() const { return static_cast<int>(inputs.size()); }
};

// Tokens a row keeps in a block with `target` tokens after it, from `num_valid` valid ones:
// min(num_valid, target), never below 1 while there is a token (0 stays 0).
int TokensKept(int num_valid, int target);

// Prune: keeps the TokensKept() valid tokens with the highest goal attention and drops the
// others, in their original order. Ties: among equal scores the later token (higher index) is
// dropped first, so the larger segments (they come first) survive.
//   goal_attention [N] float, valid [N] bool.
TokenPlan PlanPrune(const at::Tensor& goal_attention, const at::Tensor& valid, int target);

// Merge: cosine similarity between the valid tokens; pairs are taken greedily from the most
// similar (ties: lower first index, then lower second index) and their tokens joined into
// connected groups; a pair whose tokens already share a group is skipped; stops when the count
// has dropped to TokensKept(). Each group's weights are the softmax of its members' goal
// attention. Outputs: the merged groups first (ordered by their lowest member), then the
// untouched tokens in their original order.
//   tokens [N, D] float, goal_attention [N] float, valid [N] bool.
TokenPlan PlanMerge(const at::Tensor& tokens, const at::Tensor& goal_attention,
                    const at::Tensor& valid, int target);

// Row-wise versions: tokens [R, N, D], goal_attention [R, N], valid [R, N] -> one plan per row.
std::vector<TokenPlan> PlanPruneRows(const at::Tensor& goal_attention, const at::Tensor& valid,
                                     int target);
std::vector<TokenPlan> PlanMergeRows(const at::Tensor& tokens, const at::Tensor& goal_attention,
                                     const at::Tensor& valid, int target);

struct ReducedTokens {
  at::Tensor tokens;  // [R, N_out, D], N_out = the largest plan's output count; padding is 0
  at::Tensor valid;   // [R, N_out] bool
  at::Tensor source;  // [R, N_out, S] float 0/1: the original segments each token holds
};

// Applies one plan per row: output j = sum_i weights[j][i] * tokens[inputs[j][i]], then
// `merge_map` ([K, D] -> [K, D]) on the mapped outputs only (it may be empty when no plan maps
// anything, e.g. a prune). Differentiable in `tokens` and through `merge_map`; the weights are
// constants of the plan.
//   tokens [R, N, D], source [R, N, S].
ReducedTokens ApplyTokenPlans(const at::Tensor& tokens, const at::Tensor& source,
                              const std::vector<TokenPlan>& plans,
                              const std::function<at::Tensor(const at::Tensor&)>& merge_map);

}  // namespace gos
