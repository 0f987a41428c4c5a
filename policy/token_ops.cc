#include "policy/token_ops.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <tuple>

#include "base/error.h"

namespace gos {

namespace {

// The identity plan over the valid tokens (nothing to reduce).
TokenPlan KeepAll(const std::vector<int>& valid, const float* attention) {
  TokenPlan plan;
  plan.num_valid_inputs = static_cast<int>(valid.size());
  for (const int i : valid) {
    plan.inputs.push_back({i});
    plan.weights.push_back({1.0});
    plan.mapped.push_back(false);
    plan.goal_attention.push_back(attention[i]);
  }
  return plan;
}

std::vector<int> ValidIndices(const bool* valid, int n) {
  std::vector<int> indices;
  for (int i = 0; i < n; ++i) {
    if (valid[i]) indices.push_back(i);
  }
  return indices;
}

int Find(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

// One row: attention [n], valid [n].
TokenPlan PruneRow(const float* attention, const bool* valid, int n, int target) {
  const std::vector<int> indices = ValidIndices(valid, n);
  const int keep = TokensKept(static_cast<int>(indices.size()), target);
  if (keep == static_cast<int>(indices.size())) return KeepAll(indices, attention);

  // Lowest score first; among equal scores the higher index first.
  std::vector<int> order = indices;
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    if (attention[a] != attention[b]) return attention[a] < attention[b];
    return a > b;
  });
  std::vector<int> dropped(order.begin(), order.begin() + (indices.size() - keep));
  std::sort(dropped.begin(), dropped.end());
  std::vector<bool> is_dropped(n, false);
  for (const int i : dropped) is_dropped[i] = true;

  std::vector<int> survivors;
  for (const int i : indices) {
    if (!is_dropped[i]) survivors.push_back(i);
  }
  TokenPlan plan = KeepAll(survivors, attention);
  plan.num_valid_inputs = static_cast<int>(indices.size());
  plan.pruned = dropped;
  for (const int i : dropped) plan.pruned_scores.push_back(attention[i]);
  return plan;
}

// One row: similarity [n, n] (cosine; only valid entries are read), attention [n], valid [n].
TokenPlan MergeRow(const float* similarity, const float* attention, const bool* valid, int n,
                   int target) {
  const std::vector<int> indices = ValidIndices(valid, n);
  const int count_in = static_cast<int>(indices.size());
  const int keep = TokensKept(count_in, target);
  if (keep == count_in) return KeepAll(indices, attention);

  struct Pair {
    float similarity;
    int a, b;  // positions in `indices`, a < b
  };
  std::vector<Pair> pairs;
  pairs.reserve(static_cast<size_t>(count_in) * (count_in - 1) / 2);
  for (int a = 0; a < count_in; ++a) {
    for (int b = a + 1; b < count_in; ++b) {
      pairs.push_back({similarity[indices[a] * n + indices[b]], a, b});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& x, const Pair& y) {
    if (x.similarity != y.similarity) return x.similarity > y.similarity;
    return std::tie(x.a, x.b) < std::tie(y.a, y.b);
  });

  std::vector<int> parent(count_in);
  std::iota(parent.begin(), parent.end(), 0);
  int count = count_in;
  for (const Pair& pair : pairs) {
    if (count == keep) break;
    const int root_a = Find(parent, pair.a);
    const int root_b = Find(parent, pair.b);
    if (root_a == root_b) continue;  // already in one group
    parent[std::max(root_a, root_b)] = std::min(root_a, root_b);
    --count;
  }

  // Groups in order of their lowest member (a root is its group's lowest position).
  std::vector<std::vector<int>> groups(count_in);
  for (int a = 0; a < count_in; ++a) groups[Find(parent, a)].push_back(indices[a]);

  TokenPlan plan;
  plan.num_valid_inputs = count_in;
  for (int pass = 0; pass < 2; ++pass) {  // merged groups first, then untouched tokens
    for (const std::vector<int>& group : groups) {
      if (group.empty() || (group.size() > 1) != (pass == 0)) continue;
      double max_attention = -INFINITY;
      for (const int i : group) max_attention = std::max<double>(max_attention, attention[i]);
      std::vector<double> weights;
      double total = 0, attention_sum = 0;
      for (const int i : group) {
        weights.push_back(std::exp(attention[i] - max_attention));
        total += weights.back();
        attention_sum += attention[i];
      }
      for (double& weight : weights) weight /= total;
      plan.inputs.push_back(group);
      plan.weights.push_back(weights);
      plan.mapped.push_back(group.size() > 1);
      plan.goal_attention.push_back(attention_sum);
    }
  }
  return plan;
}

at::Tensor CpuFloat(const at::Tensor& t) {
  return t.detach().to(at::kCPU, at::kFloat).contiguous();
}
at::Tensor CpuBool(const at::Tensor& t) { return t.to(at::kCPU, at::kBool).contiguous(); }

// Cosine similarity between the tokens of each row: [R, N, D] -> [R, N, N].
at::Tensor CosineSimilarity(const at::Tensor& tokens) {
  const at::Tensor unit = tokens / tokens.norm(2, {-1}, true).clamp_min(1e-12);
  return at::matmul(unit, unit.transpose(-2, -1)).contiguous();
}

}  // namespace

int TokensKept(int num_valid, int target) {
  if (num_valid <= 0) return 0;
  return std::max(1, std::min(num_valid, target));
}

TokenPlan PlanPrune(const at::Tensor& goal_attention, const at::Tensor& valid, int target) {
  GOS_CHECK(goal_attention.dim() == 1 && valid.dim() == 1 &&
            goal_attention.size(0) == valid.size(0));
  const at::Tensor attention = CpuFloat(goal_attention), mask = CpuBool(valid);
  return PruneRow(attention.data_ptr<float>(), mask.data_ptr<bool>(),
                  static_cast<int>(valid.size(0)), target);
}

TokenPlan PlanMerge(const at::Tensor& tokens, const at::Tensor& goal_attention,
                    const at::Tensor& valid, int target) {
  GOS_CHECK(tokens.dim() == 2 && goal_attention.dim() == 1 && valid.dim() == 1 &&
            tokens.size(0) == valid.size(0) && goal_attention.size(0) == valid.size(0));
  const at::Tensor similarity = CosineSimilarity(CpuFloat(tokens));
  const at::Tensor attention = CpuFloat(goal_attention), mask = CpuBool(valid);
  return MergeRow(similarity.data_ptr<float>(), attention.data_ptr<float>(), mask.data_ptr<bool>(),
                  static_cast<int>(valid.size(0)), target);
}

std::vector<TokenPlan> PlanPruneRows(const at::Tensor& goal_attention, const at::Tensor& valid,
                                     int target) {
  GOS_CHECK(goal_attention.dim() == 2 && valid.sizes() == goal_attention.sizes());
  const at::Tensor attention = CpuFloat(goal_attention), mask = CpuBool(valid);
  const int64_t rows = valid.size(0), n = valid.size(1);
  std::vector<TokenPlan> plans;
  for (int64_t row = 0; row < rows; ++row) {
    plans.push_back(PruneRow(attention.data_ptr<float>() + row * n, mask.data_ptr<bool>() + row * n,
                             static_cast<int>(n), target));
  }
  return plans;
}

std::vector<TokenPlan> PlanMergeRows(const at::Tensor& tokens, const at::Tensor& goal_attention,
                                     const at::Tensor& valid, int target) {
  GOS_CHECK(tokens.dim() == 3 && goal_attention.dim() == 2 &&
            valid.sizes() == goal_attention.sizes() && tokens.size(0) == valid.size(0) &&
            tokens.size(1) == valid.size(1));
  const at::Tensor similarity = CosineSimilarity(CpuFloat(tokens));
  const at::Tensor attention = CpuFloat(goal_attention), mask = CpuBool(valid);
  const int64_t rows = valid.size(0), n = valid.size(1);
  std::vector<TokenPlan> plans;
  for (int64_t row = 0; row < rows; ++row) {
    plans.push_back(MergeRow(similarity.data_ptr<float>() + row * n * n,
                             attention.data_ptr<float>() + row * n, mask.data_ptr<bool>() + row * n,
                             static_cast<int>(n), target));
  }
  return plans;
}

ReducedTokens ApplyTokenPlans(const at::Tensor& tokens, const at::Tensor& source,
                              const std::vector<TokenPlan>& plans,
                              const std::function<at::Tensor(const at::Tensor&)>& merge_map) {
  GOS_CHECK(tokens.dim() == 3 && source.dim() == 3 && tokens.size(0) == source.size(0) &&
            tokens.size(1) == source.size(1) &&
            static_cast<int64_t>(plans.size()) == tokens.size(0));
  const int64_t rows = tokens.size(0), num_in = tokens.size(1), dim = tokens.size(2);
  int64_t num_out = 0;
  for (const TokenPlan& plan : plans) num_out = std::max<int64_t>(num_out, plan.num_outputs());

  // The plan as a combination matrix [R, N_out, N] (weights) and the mapped outputs.
  at::Tensor combination = at::zeros({rows, num_out, num_in}, at::kFloat);
  at::Tensor valid = at::zeros({rows, num_out}, at::kBool);
  float* weights = combination.data_ptr<float>();
  bool* valid_data = valid.data_ptr<bool>();
  std::vector<int64_t> mapped_rows;
  for (int64_t row = 0; row < rows; ++row) {
    const TokenPlan& plan = plans[row];
    for (int j = 0; j < plan.num_outputs(); ++j) {
      GOS_CHECK(plan.inputs[j].size() == plan.weights[j].size());
      for (size_t k = 0; k < plan.inputs[j].size(); ++k) {
        GOS_CHECK(plan.inputs[j][k] >= 0 && plan.inputs[j][k] < num_in);
        weights[(row * num_out + j) * num_in + plan.inputs[j][k]] =
            static_cast<float>(plan.weights[j][k]);
      }
      valid_data[row * num_out + j] = true;
      if (plan.mapped[j]) mapped_rows.push_back(row * num_out + j);
    }
  }
  combination = combination.to(tokens.device(), tokens.scalar_type());

  ReducedTokens reduced;
  reduced.tokens = at::bmm(combination, tokens);  // [R, N_out, D]
  if (!mapped_rows.empty()) {
    GOS_CHECK(merge_map);
    const at::Tensor index = at::tensor(mapped_rows, at::kLong).to(tokens.device());
    const at::Tensor flat = reduced.tokens.reshape({rows * num_out, dim});
    const at::Tensor mapped = merge_map(flat.index_select(0, index));
    reduced.tokens = flat.index_copy(0, index, mapped).reshape({rows, num_out, dim});
  }
  reduced.valid = valid.to(tokens.device());
  const at::Tensor membership = (combination > 0).to(source.scalar_type());
  reduced.source = at::bmm(membership, source).clamp_max(1.0);
  return reduced;
}

}  // namespace gos
