#include "policy/token_ops.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace gos {
namespace {

at::Tensor AllValid(int64_t n) { return at::ones({n}, at::kBool); }

// The original segments each token holds, read from a source map [N, S].
std::vector<std::vector<int>> Members(const at::Tensor& source) {
  std::vector<std::vector<int>> members;
  const at::Tensor cpu = source.to(at::kFloat).contiguous();
  for (int64_t j = 0; j < cpu.size(0); ++j) {
    std::vector<int> row;
    for (int64_t s = 0; s < cpu.size(1); ++s) {
      const float value = cpu[j][s].item<float>();
      EXPECT_TRUE(value == 0.0f || value == 1.0f);
      if (value == 1.0f) row.push_back(static_cast<int>(s));
    }
    members.push_back(row);
  }
  return members;
}

// Expects the rows of `members` (valid ones) to be disjoint and to cover `expected` exactly.
void ExpectPartition(const std::vector<std::vector<int>>& members, const std::set<int>& expected) {
  std::set<int> seen;
  for (const std::vector<int>& row : members) {
    EXPECT_FALSE(row.empty());
    for (const int s : row) EXPECT_TRUE(seen.insert(s).second) << "segment " << s << " twice";
  }
  EXPECT_EQ(seen, expected);
}

TEST(TokenOpsTest, PruneRemovesExactlyTheLowestGoalAttention) {
  const at::Tensor attention = at::tensor({0.30f, 0.05f, 0.20f, 0.01f, 0.15f, 0.10f});
  const TokenPlan plan = PlanPrune(attention, AllValid(6), 4);
  EXPECT_EQ(plan.pruned, (std::vector<int>{1, 3}));
  EXPECT_NEAR(plan.pruned_scores[0], 0.05, 1e-6);
  EXPECT_NEAR(plan.pruned_scores[1], 0.01, 1e-6);
  ASSERT_EQ(plan.num_outputs(), 4);
  std::vector<int> kept;
  for (int j = 0; j < plan.num_outputs(); ++j) {
    ASSERT_EQ(plan.inputs[j].size(), 1u);
    kept.push_back(plan.inputs[j][0]);
    EXPECT_FALSE(plan.mapped[j]);
  }
  EXPECT_EQ(kept, (std::vector<int>{0, 2, 4, 5}));  // original order

  // Applying it keeps those rows exactly.
  const at::Tensor tokens = at::randn({1, 6, 5});
  const at::Tensor source = at::eye(6).unsqueeze(0);
  const ReducedTokens reduced = ApplyTokenPlans(tokens, source, {plan}, nullptr);
  ASSERT_EQ(reduced.tokens.size(1), 4);
  EXPECT_TRUE(at::allclose(reduced.tokens[0], tokens[0].index_select(0, at::tensor({0, 2, 4, 5}))));
  EXPECT_EQ(Members(reduced.source[0]), (std::vector<std::vector<int>>{{0}, {2}, {4}, {5}}));
}

TEST(TokenOpsTest, PruneTiesAreDeterministicAndPaddingIsNeverKept) {
  // Equal scores: the later token goes first.
  const TokenPlan ties = PlanPrune(at::tensor({0.1f, 0.1f, 0.1f, 0.1f}), AllValid(4), 2);
  EXPECT_EQ(ties.pruned, (std::vector<int>{2, 3}));
  // A padded token with a high score is not kept over valid ones, nor reported as pruned.
  const at::Tensor valid = at::tensor({1, 1, 0, 1, 1}).to(at::kBool);
  const TokenPlan plan = PlanPrune(at::tensor({0.1f, 0.2f, 0.9f, 0.3f, 0.05f}), valid, 3);
  EXPECT_EQ(plan.pruned, (std::vector<int>{4}));
  EXPECT_EQ(plan.num_outputs(), 3);
  for (const std::vector<int>& inputs : plan.inputs) EXPECT_NE(inputs[0], 2);
  // Fewer valid tokens than the target: keeps them all.
  EXPECT_EQ(PlanPrune(at::tensor({0.1f, 0.2f, 0.9f, 0.3f, 0.05f}), valid, 8).num_outputs(), 4);
}

TEST(TokenOpsTest, MergeReducesTheCountExactly) {
  at::manual_seed(3);
  for (const int n : {2, 5, 10, 20}) {
    for (const int target : {1, 2, 4, 6, 10}) {
      const at::Tensor tokens = at::randn({n, 8});
      const TokenPlan plan = PlanMerge(tokens, at::rand({n}), AllValid(n), target);
      EXPECT_EQ(plan.num_outputs(), std::min(n, target)) << n << " -> " << target;
      // Every valid input is used exactly once.
      std::multiset<int> used;
      for (const std::vector<int>& inputs : plan.inputs) used.insert(inputs.begin(), inputs.end());
      EXPECT_EQ(used.size(), static_cast<size_t>(n));
      EXPECT_EQ(std::set<int>(used.begin(), used.end()).size(), static_cast<size_t>(n));
    }
  }
}

TEST(TokenOpsTest, MergeJoinsTheMostSimilarPairsIntoGroupsMergedFirst) {
  // Tokens 1 and 3 are parallel, 3 and 4 nearly so; 0 and 2 point elsewhere.
  const at::Tensor tokens = at::tensor({1.0f, 0.0f, 0.0f,  //
                                        0.0f, 1.0f, 0.0f,  //
                                        0.0f, 0.0f, 1.0f,  //
                                        0.0f, 2.0f, 0.0f,  //
                                        0.0f, 1.0f, 0.1f})
                                .reshape({5, 3});
  const at::Tensor attention = at::tensor({0.1f, 0.2f, 0.3f, 0.4f, 0.0f});
  const TokenPlan plan = PlanMerge(tokens, attention, AllValid(5), 3);
  ASSERT_EQ(plan.num_outputs(), 3);
  EXPECT_EQ(plan.inputs[0], (std::vector<int>{1, 3, 4}));  // pairs (1,3) then (1,4)
  EXPECT_TRUE(plan.mapped[0]);
  EXPECT_EQ(plan.inputs[1], (std::vector<int>{0}));
  EXPECT_EQ(plan.inputs[2], (std::vector<int>{2}));
  EXPECT_FALSE(plan.mapped[1]);
  // Softmax of the group's goal attention.
  const double denominator = std::exp(0.2) + std::exp(0.4) + std::exp(0.0);
  EXPECT_NEAR(plan.weights[0][0], std::exp(0.2) / denominator, 1e-6);
  EXPECT_NEAR(plan.weights[0][1], std::exp(0.4) / denominator, 1e-6);
  EXPECT_NEAR(plan.weights[0][2], std::exp(0.0) / denominator, 1e-6);
  EXPECT_NEAR(plan.goal_attention[0], 0.6, 1e-6);
}

TEST(TokenOpsTest, MergedTokenIsTheWeightedSumThroughTheLinearMap) {
  at::manual_seed(5);
  const int64_t n = 6, dim = 4;
  const at::Tensor tokens = at::randn({1, n, dim});
  const at::Tensor attention = at::rand({n});
  const TokenPlan plan = PlanMerge(tokens[0], attention, AllValid(n), 3);
  const at::Tensor weight = at::randn({dim, dim});
  const at::Tensor bias = at::randn({dim});
  const auto map = [&](const at::Tensor& x) { return at::linear(x, weight, bias); };
  const ReducedTokens reduced = ApplyTokenPlans(tokens, at::eye(n).unsqueeze(0), {plan}, map);
  ASSERT_EQ(reduced.tokens.size(1), 3);
  for (int j = 0; j < plan.num_outputs(); ++j) {
    at::Tensor expected = at::zeros({dim});
    for (size_t k = 0; k < plan.inputs[j].size(); ++k) {
      expected += plan.weights[j][k] * tokens[0][plan.inputs[j][k]];
    }
    if (plan.mapped[j]) expected = at::linear(expected, weight, bias);
    EXPECT_TRUE(at::allclose(reduced.tokens[0][j], expected, 1e-5, 1e-6)) << "token " << j;
  }
}

TEST(TokenOpsTest, SourceMapPartitionsSegmentsAfterEveryMergeAndPrune) {
  at::manual_seed(7);
  // Two rows: 20 valid tokens, and 7 valid followed by padding. Schedule of the gos variant.
  const int64_t n = 20, dim = 6;
  at::Tensor tokens = at::randn({2, n, dim});
  at::Tensor valid = at::ones({2, n}, at::kBool);
  valid[1].slice(0, 7).fill_(false);
  at::Tensor source = at::eye(n).unsqueeze(0).repeat({2, 1, 1});
  source[1].slice(0, 7).zero_();
  const std::vector<std::pair<char, int>> schedule = {
      {'B', 10}, {'C', 8}, {'B', 6}, {'C', 5}, {'B', 4}};
  const std::vector<std::vector<int>> expected_counts = {{10, 7}, {8, 7}, {6, 6}, {5, 5}, {4, 4}};
  std::set<int> alive_row0;
  for (int s = 0; s < n; ++s) alive_row0.insert(s);
  std::set<int> alive_row1 = {0, 1, 2, 3, 4, 5, 6};
  const auto map = [](const at::Tensor& x) { return x * 2.0; };
  for (size_t b = 0; b < schedule.size(); ++b) {
    const at::Tensor attention = at::rand({2, tokens.size(1)});
    const std::vector<TokenPlan> plans =
        schedule[b].first == 'B' ? PlanMergeRows(tokens, attention, valid, schedule[b].second)
                                 : PlanPruneRows(attention, valid, schedule[b].second);
    for (int row = 0; row < 2; ++row) {
      for (const int dropped : plans[row].pruned) {
        const std::vector<int> members = Members(source[row][dropped].unsqueeze(0))[0];
        for (const int s : members) (row == 0 ? alive_row0 : alive_row1).erase(s);
      }
    }
    const ReducedTokens reduced = ApplyTokenPlans(tokens, source, plans, map);
    tokens = reduced.tokens;
    valid = reduced.valid;
    source = reduced.source;
    for (int row = 0; row < 2; ++row) {
      const int64_t count = valid[row].sum().item<int64_t>();
      EXPECT_EQ(count, expected_counts[b][row]) << "block " << b << " row " << row;
      ExpectPartition(Members(source[row].slice(0, 0, count)), row == 0 ? alive_row0 : alive_row1);
      // Padding holds nothing.
      EXPECT_EQ(source[row].slice(0, count).sum().item<float>(), 0.0f);
    }
  }
}

TEST(TokenOpsTest, GradientFlowsThroughApplyIntoTokensAndTheMap) {
  const at::Tensor tokens = at::randn({1, 5, 3}).set_requires_grad(true);
  const at::Tensor weight = at::randn({3, 3}).set_requires_grad(true);
  const TokenPlan plan = PlanMerge(tokens[0], at::rand({5}), AllValid(5), 2);
  const ReducedTokens reduced = ApplyTokenPlans(tokens, at::eye(5).unsqueeze(0), {plan},
                                                [&](const at::Tensor& x) { return x.mm(weight); });
  reduced.tokens.sum().backward();
  EXPECT_GT(tokens.grad().abs().sum().item<float>(), 0.0f);
  EXPECT_GT(weight.grad().abs().sum().item<float>(), 0.0f);
}

}  // namespace
}  // namespace gos
