// The torch-free Policy API over GosNet: inference, the trace, synthetic samples, the bench.
#include "policy/network.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <random>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <ATen/ATen.h>
#include <ATen/Parallel.h>
#include <Eigen/Geometry>

#include "base/bench_support.h"
#include "base/error.h"
#include "engine/image_io.h"
#include "policy/backproject.h"
#include "policy/torch_network.h"
#include "scenes/camera_rig.h"

// OpenBLAS's thread controls, when the process has it (weak: absent with another BLAS).
extern "C" void openblas_set_num_threads(int num_threads) __attribute__((weak));
extern "C" int openblas_get_num_threads() __attribute__((weak));

namespace gos {

namespace {

template <typename T>
std::vector<T> ToVector(const at::Tensor& tensor) {
  const at::Tensor cpu =
      tensor.detach().to(at::kCPU, c10::CppTypeToScalarType<T>::value).contiguous();
  return std::vector<T>(cpu.data_ptr<T>(), cpu.data_ptr<T>() + cpu.numel());
}

// The sorted segment ids held by row `row` of a source map [N, S] (float, contiguous CPU).
std::vector<int> SourceMembers(const float* source_row, int slots, const std::vector<int>& ids) {
  std::vector<int> members;
  for (int s = 0; s < slots; ++s) {
    if (source_row[s] > 0.5f) members.push_back(ids[s]);
  }
  std::sort(members.begin(), members.end());
  return members;
}

// One view's TraceBlocks from the forward's records.
std::vector<TraceBlock> ViewTraceBlocks(const std::vector<BlockRecord>& records, int row,
                                        const std::vector<int>& segment_ids) {
  std::vector<TraceBlock> blocks;
  for (const BlockRecord& record : records) {
    TraceBlock block;
    block.kind = record.kind;
    const int slots = static_cast<int>(record.source_in.size(2));
    const at::Tensor source_in = record.source_in[row].to(at::kFloat).contiguous();
    const at::Tensor source_out = record.source_out[row].to(at::kFloat).contiguous();
    const std::vector<float> attention = ToVector<float>(record.goal_attention[row]);
    const int alive_out = static_cast<int>(record.valid_out[row].sum().item<int64_t>());
    const TokenPlan* plan = record.plans.empty() ? nullptr : &record.plans[row];
    for (int j = 0; j < alive_out; ++j) {
      TraceToken token;
      token.members = SourceMembers(source_out.data_ptr<float>() + j * slots, slots, segment_ids);
      token.goal_attention = plan ? plan->goal_attention[j] : attention[j];
      block.tokens.push_back(std::move(token));
      if (plan && plan->mapped[j]) {
        block.groups.push_back({j, plan->inputs[j], plan->weights[j]});
      }
    }
    if (plan) {
      for (size_t k = 0; k < plan->pruned.size(); ++k) {
        const int input = plan->pruned[k];
        block.pruned.push_back(
            {input, SourceMembers(source_in.data_ptr<float>() + input * slots, slots, segment_ids),
             plan->pruned_scores[k]});
      }
    }
    blocks.push_back(std::move(block));
  }
  return blocks;
}

// BackProjectHeatmaps with its grid split into slabs over ATen's threads.
BackProjection BackProjectInParallel(const std::vector<Camera>& cameras,
                                     const std::vector<std::vector<float>>& heatmaps, int size,
                                     const WorkspaceBox& box, int grid) {
  const int slabs = std::max(1, std::min(at::get_num_threads(), grid));
  const int per_slab = (grid + slabs - 1) / slabs;
  std::vector<BackProjection> results(slabs);
  at::parallel_for(0, slabs, 1, [&](int64_t begin, int64_t end) {
    for (int64_t slab = begin; slab < end; ++slab) {
      const int ix_begin = static_cast<int>(slab) * per_slab;
      const int ix_end = std::min(grid, ix_begin + per_slab);
      if (ix_begin < ix_end) {
        results[slab] =
            BackProjectHeatmapsSlab(cameras, heatmaps, size, box, grid, ix_begin, ix_end);
      } else {
        results[slab].score = -1;
      }
    }
  });
  BackProjection best = results[0];
  for (const BackProjection& result : results) {
    if (result.score > best.score) best = result;
  }
  return best;
}

Eigen::Vector4d QuaternionFromEulerXyzDeg(const Eigen::Vector3d& euler_deg) {
  const Eigen::Vector3d rad = euler_deg * M_PI / 180.0;
  // Extrinsic x, then y, then z (scipy's "xyz"): R = Rz Ry Rx.
  const Eigen::Quaterniond q = Eigen::AngleAxisd(rad.z(), Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(rad.y(), Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(rad.x(), Eigen::Vector3d::UnitX());
  return Eigen::Vector4d(q.x(), q.y(), q.z(), q.w());
}

}  // namespace

// ---- Policy ------------------------------------------------------------------------------

void PreparePolicyRuntime() {
  static std::once_flag once;
  std::call_once(once, [] {
#if defined(__GLIBC__)
    // glibc serves blocks above a dynamic threshold (from 128 KiB) with fresh mmap()s and
    // returns freed heap tops to the system: every forward pass would then page-fault its
    // activations in anew (measured: sam small 100 ms instead of 25 ms). Keep every block on
    // the heap (no mmap at all: a training batch's decoder maps exceed mmap's largest
    // threshold of 32 MiB, and their page faults and munmaps took a third of the training
    // thread) and never trim it.
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_MMAP_MAX, 0);
    mallopt(M_TRIM_THRESHOLD, -1);
#endif
  });
}

Policy::Policy(ModelVariant variant, const ModelConfig& config, uint64_t seed)
    : Policy(variant, config, TextTokenizer::FromAllTasks(), seed) {}

Policy::Policy(ModelVariant variant, const ModelConfig& config, const TextTokenizer& tokenizer,
               uint64_t seed)
    : variant_(variant), config_(config), tokenizer_(tokenizer) {
  PreparePolicyRuntime();
  at::manual_seed(seed);
  net_ = std::make_shared<GosNetImpl>(variant, config, tokenizer_.vocabulary_size());
  net_->eval();
}

Policy::~Policy() = default;
Policy::Policy(Policy&&) noexcept = default;
Policy& Policy::operator=(Policy&&) noexcept = default;

std::string Policy::schedule() const { return BlockScheduleString(net_->blocks()); }

int64_t Policy::num_parameters() const {
  int64_t count = 0;
  for (const at::Tensor& parameter : net_->parameters()) count += parameter.numel();
  return count;
}

GosNetImpl& Policy::net() const { return *net_; }

namespace {

// LibTorch's and OpenBLAS's thread counts for one forward pass, restored when it ends (also when
// it throws on bad input); 0 leaves both as they are. OpenBLAS keeps its own pool (sized from
// OMP_NUM_THREADS at load), set when it is the BLAS LibTorch was linked to.
class ScopedForwardThreads {
 public:
  explicit ScopedForwardThreads(int threads)
      : torch_before_(at::get_num_threads()),
        blas_before_(HasOpenBlas() ? openblas_get_num_threads() : 0),
        set_torch_(threads > 0 && threads != torch_before_),
        set_blas_(threads > 0 && HasOpenBlas() && threads != blas_before_) {
    if (set_torch_) at::set_num_threads(threads);
    if (set_blas_) openblas_set_num_threads(threads);
  }
  ~ScopedForwardThreads() {
    if (set_torch_) at::set_num_threads(torch_before_);
    if (set_blas_) openblas_set_num_threads(blas_before_);
  }
  ScopedForwardThreads(const ScopedForwardThreads&) = delete;
  ScopedForwardThreads& operator=(const ScopedForwardThreads&) = delete;

 private:
  static bool HasOpenBlas() {
    return openblas_get_num_threads != nullptr && openblas_set_num_threads != nullptr;
  }
  const int torch_before_, blas_before_;
  const bool set_torch_, set_blas_;
};

}  // namespace

namespace {

// The anchor head's outputs of a batch, on the host (K = Vt * S components per sample).
struct AnchorArrays {
  int64_t slots = 0, count = 0;
  std::vector<float> probabilities;  // [B, K]
  std::vector<float> means;          // [B, K, 3]
  std::vector<bool> valid;           // [B, K]
  std::vector<float> centroids;      // [B, K, 3]
};

// Sample b's components, its target the mixture's mode (inside the workspace); keeps the
// heatmaps' target (sample->heatmap_target_W) when no segment proposed one, or when gate_m > 0
// and the mode lies farther than gate_m from it.
// With `cameras` (the translation views'), the mode is the product with the heatmaps.
void DecodeAnchorTarget(const AnchorArrays& anchors, int b, const PolicyBatch& batch,
                        const WorkspaceBox& workspace, double gate_m,
                        const std::vector<Camera>* cameras, PolicySampleOutput* sample) {
  const int64_t S = anchors.slots, K = anchors.count;
  std::vector<AnchorCandidate> candidates;
  for (int64_t k = 0; k < K; ++k) {
    const size_t flat = static_cast<size_t>(b * K + k);
    if (!anchors.valid[flat]) continue;
    AnchorCandidate candidate;
    candidate.view = static_cast<int>(k / S);
    candidate.segment_id = batch.segment_ids[b][candidate.view][k % S];
    candidate.probability = anchors.probabilities[flat];
    for (int axis = 0; axis < 3; ++axis) {
      candidate.mean_W[axis] = anchors.means[flat * 3 + axis];
      candidate.centroid_W[axis] = anchors.centroids[flat * 3 + axis];
    }
    candidates.push_back(candidate);
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const AnchorCandidate& a, const AnchorCandidate& c) {
                     return a.probability > c.probability;
                   });
  std::vector<double> weights;
  if (cameras != nullptr) {
    const double at_target =
        HeatmapScoreAt(*cameras, sample->heatmaps, sample->heatmap_size, sample->heatmap_target_W);
    for (const AnchorCandidate& candidate : candidates) {
      weights.push_back(AnchorHeatmapWeight(
          HeatmapScoreAt(*cameras, sample->heatmaps, sample->heatmap_size, candidate.mean_W),
          at_target));
    }
  }
  const AnchorDecision decision = DecodeAnchors(candidates, 1e-3, weights);
  if (decision.best >= 0) {
    const Eigen::Vector3d mode_W =
        decision.target_W.cwiseMax(workspace.min_W).cwiseMin(workspace.max_W);
    sample->anchor_best = decision.best;
    sample->anchor_gated = gate_m > 0 && (mode_W - sample->heatmap_target_W).norm() > gate_m;
    if (!sample->anchor_gated) {
      sample->action.target_W = mode_W;
      sample->translation_score = decision.density;
    }
  }
  sample->anchors = std::move(candidates);
}

}  // namespace

bool DecodeGripperOpen(const std::array<float, 2>& gripper_logits, int margin_tenths) {
  return gripper_logits[1] - gripper_logits[0] > 0.1f * static_cast<float>(margin_tenths);
}

PolicyOutput Policy::Infer(const std::vector<PolicySample>& samples,
                           const PolicyForwardOptions& options) const {
  at::NoGradGuard no_grad;
  const ScopedForwardThreads threads(options.threads);
  const bool was_training = net_->is_training();
  net_->eval();
  const PolicyBatch batch = BuildPolicyBatch(samples, variant_, config_, tokenizer_);
  const PolicyTensors tensors = net_->forward(batch, options.record_blocks);
  if (was_training) net_->train();

  PolicyOutput output;
  if (batch.relevance_missing) {
    output.warnings.push_back(
        "clip: no relevance map given (PolicyView::relevance); zeros were used");
  }
  const int B = batch.num_samples, V = batch.num_views;
  const int Vt = config_.translation_views, H = config_.heatmap_size_px;
  const int bins = config_.rotation_bins;
  const std::vector<float> heatmaps =
      ToVector<float>(at::softmax(tensors.heatmap_logits.reshape({B, Vt, H * H}), -1));
  const std::vector<float> rotation = ToVector<float>(tensors.rotation_logits);
  const std::vector<float> gripper = ToVector<float>(tensors.gripper_logits);
  const std::vector<float> collision = ToVector<float>(tensors.collision_logits);
  const std::vector<int64_t> alive = ToVector<int64_t>(tensors.final_valid.sum(1));
  AnchorArrays anchors;
  if (tensors.anchor_logits.defined()) {
    anchors.slots = batch.slots;
    anchors.count = tensors.anchor_logits.size(1);
    anchors.probabilities = ToVector<float>(at::softmax(tensors.anchor_logits, -1));
    anchors.means = ToVector<float>(tensors.anchor_means);
    anchors.valid = ToVector<bool>(tensors.anchor_valid);
    anchors.centroids = ToVector<float>(tensors.anchor_centroids);
  }
  const WorkspaceBox workspace;
  for (int b = 0; b < B; ++b) {
    PolicySampleOutput sample;
    sample.heatmap_size = H;
    std::vector<Camera> cameras;
    for (int v = 0; v < Vt; ++v) {
      const size_t offset = (static_cast<size_t>(b) * Vt + v) * H * H;
      sample.heatmaps.emplace_back(heatmaps.begin() + offset, heatmaps.begin() + offset + H * H);
      cameras.push_back(samples[b].views[v].camera);
      sample.argmax_px.push_back(HeatmapArgmaxPixel(sample.heatmaps.back(), H, cameras.back()));
    }
    const BackProjection target = RefineBackProjection(
        cameras, sample.heatmaps, H, workspace, config_.workspace_grid,
        BackProjectInParallel(cameras, sample.heatmaps, H, workspace, config_.workspace_grid));
    sample.action.target_W = sample.heatmap_target_W = target.target_W;
    sample.translation_score = target.score;
    if (tensors.anchor_logits.defined()) {
      DecodeAnchorTarget(anchors, b, batch, workspace, 1e-3 * config_.anchor_gate_mm,
                         config_.anchor_heatmap_product != 0 ? &cameras : nullptr, &sample);
    }

    sample.rotation_logits.assign(rotation.begin() + static_cast<size_t>(b) * 3 * bins,
                                  rotation.begin() + static_cast<size_t>(b + 1) * 3 * bins);
    for (int axis = 0; axis < 3; ++axis) {
      const auto first = sample.rotation_logits.begin() + axis * bins;
      const int bin = static_cast<int>(std::max_element(first, first + bins) - first);
      sample.action.rotation_bins[axis] = bin;
      sample.action.euler_xyz_deg[axis] = bin * 360.0 / bins - 180.0;
    }
    sample.action.quaternion_xyzw = QuaternionFromEulerXyzDeg(sample.action.euler_xyz_deg);
    sample.gripper_logits = {gripper[b * 2], gripper[b * 2 + 1]};
    sample.collision_logits = {collision[b * 2], collision[b * 2 + 1]};
    sample.action.gripper_open =
        DecodeGripperOpen(sample.gripper_logits, config_.gripper_open_margin_tenths);
    sample.action.ignore_collisions = sample.collision_logits[1] > sample.collision_logits[0];
    for (int v = 0; v < V; ++v) {
      sample.final_tokens_per_view.push_back(static_cast<int>(alive[b * V + v]));
    }
    if (options.record_blocks) {
      for (int v = 0; v < V; ++v) {
        sample.blocks.push_back(
            ViewTraceBlocks(tensors.blocks, b * V + v, batch.segment_ids[b][v]));
      }
    }
    output.samples.push_back(std::move(sample));
  }
  return output;
}

// ---- Trace -----------------------------------------------------------------------------------

namespace {

std::string TraceCameraName(const PolicyView& view, size_t index) {
  if (!view.camera.name.empty()) return view.camera.name;
  return index < kCameraNames.size() ? std::string(kCameraNames[index])
                                     : "view" + std::to_string(index);
}

// The view's segments (the first max_segments), their label map and the images.
TraceView SegmentTraceView(const PolicyView& view, size_t index, int max_segments,
                           const TraceFillOptions& options) {
  TraceView trace_view;
  trace_view.camera = TraceCameraName(view, index);
  trace_view.width = view.frame.width;
  trace_view.height = view.frame.height;
  const size_t pixels = static_cast<size_t>(view.frame.width) * view.frame.height;
  trace_view.labels.assign(pixels, -1);
  const size_t count = std::min<size_t>(view.segments.size(), std::max(0, max_segments));
  for (size_t s = 0; s < count; ++s) {
    const Segment& segment = view.segments[s];
    // Trace segment ids are their index (ValidateTrace), whatever the source numbered them.
    trace_view.segments.push_back(
        {static_cast<int>(s), segment.name, segment.area_px, segment.bbox_px});
    if (segment.mask.size() != pixels) continue;
    for (size_t i = 0; i < pixels; ++i) {
      if (segment.mask[i] != 0 && trace_view.labels[i] == -1) {
        trace_view.labels[i] = static_cast<int>(s);
      }
    }
  }
  if (options.images) {
    trace_view.rgb_png = EncodePngBytes(MakeRgbPngImage(view.frame), trace_view.camera + " rgb");
    trace_view.depth_png =
        EncodePngBytes(MakeDepthPngImage(view.frame), trace_view.camera + " depth");
  }
  return trace_view;
}

}  // namespace

std::vector<TraceView> TraceViewsOfSample(const PolicySample& sample, int max_segments,
                                          const TraceFillOptions& options) {
  std::vector<TraceView> views;
  for (size_t v = 0; v < sample.views.size(); ++v) {
    views.push_back(SegmentTraceView(sample.views[v], v, max_segments, options));
  }
  return views;
}

void FillTrace(const Policy& policy, const PolicySample& sample, const PolicySampleOutput& output,
               Trace* trace, const TraceFillOptions& options) {
  GOS_CHECK(trace != nullptr);
  const ModelConfig& config = policy.config();
  if (output.blocks.size() != sample.views.size()) {
    throw InputError("FillTrace: the forward pass did not record blocks (record_blocks)");
  }
  trace->model = ModelVariantName(policy.variant());
  trace->config = config.name;
  trace->schedule = policy.schedule();
  trace->language = sample.language;
  trace->views.clear();
  const bool grid = !UsesSegments(policy.variant());
  for (size_t v = 0; v < sample.views.size(); ++v) {
    const PolicyView& view = sample.views[v];
    TraceView trace_view;
    if (grid) {
      trace_view = SegmentTraceView(view, v, /*max_segments=*/0, options);
      const int side = std::max(1, config.image_size_px / config.grid_patch_px);
      const int width = view.frame.width;
      for (int row = 0; row < side; ++row) {
        for (int col = 0; col < side; ++col) {
          TraceSegment cell;
          cell.id = row * side + col;
          cell.name = "cell_" + std::to_string(row) + "_" + std::to_string(col);
          cell.bbox_px = {col * width / side, row * view.frame.height / side,
                          (col + 1) * width / side, (row + 1) * view.frame.height / side};
          cell.area_px = (cell.bbox_px[2] - cell.bbox_px[0]) * (cell.bbox_px[3] - cell.bbox_px[1]);
          for (int y = cell.bbox_px[1]; y < cell.bbox_px[3]; ++y) {
            for (int x = cell.bbox_px[0]; x < cell.bbox_px[2]; ++x) {
              trace_view.labels[static_cast<size_t>(y) * width + x] = cell.id;
            }
          }
          trace_view.segments.push_back(cell);
        }
      }
    } else {
      trace_view = SegmentTraceView(view, v, config.max_segments, options);
    }
    trace_view.blocks = output.blocks[v];
    if (v < output.heatmaps.size()) {
      trace_view.heatmap_size = output.heatmap_size;
      trace_view.heatmap.assign(output.heatmaps[v].begin(), output.heatmaps[v].end());
      trace_view.argmax_px = output.argmax_px[v];
    }
    trace->views.push_back(std::move(trace_view));
  }
  trace->anchor.reset();
  if (output.anchor_best >= 0 && output.anchor_best < static_cast<int>(output.anchors.size())) {
    const AnchorCandidate& best = output.anchors[output.anchor_best];
    TraceAnchor anchor;
    anchor.camera = trace->views.at(best.view).camera;
    anchor.segment_id = best.segment_id;
    anchor.probability = best.probability;
    anchor.centroid_W = best.centroid_W;
    anchor.mean_W = best.mean_W;
    anchor.heatmap_target_W = output.heatmap_target_W;
    anchor.gated = output.anchor_gated;
    trace->anchor = anchor;
  }
  trace->action.target_W = output.action.target_W;
  trace->action.euler_xyz_deg = output.action.euler_xyz_deg;
  trace->action.quaternion_xyzw = output.action.quaternion_xyzw;
  trace->action.gripper_open = output.action.gripper_open;
  trace->action.ignore_collisions = output.action.ignore_collisions;
}

// ---- Synthetic samples and the bench -------------------------------------------------------

PolicySample MakeSyntheticSample(const ModelConfig& config, int segments_per_view, int image_px,
                                 uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::Isometry3d X_WorldHand = Eigen::Isometry3d::Identity();
  X_WorldHand.translation() = Eigen::Vector3d(0.3, 0.0, 1.3);
  X_WorldHand.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const std::vector<Camera> cameras = MakeCameraRig(image_px, X_WorldHand);
  PolicySample sample;
  const size_t pixels = static_cast<size_t>(image_px) * image_px;
  for (int v = 0; v < config.num_views; ++v) {
    PolicyView view;
    view.camera = cameras[v % cameras.size()];
    view.frame.width = view.frame.height = image_px;
    view.frame.rgb.resize(pixels * 3);
    view.frame.depth_m.resize(pixels);
    for (uint8_t& c : view.frame.rgb) c = static_cast<uint8_t>(unit(rng) * 255);
    for (float& d : view.frame.depth_m) d = static_cast<float>(0.8 + unit(rng));
    for (int s = 0; s < segments_per_view; ++s) {
      Segment segment;
      const int w = 4 + static_cast<int>(unit(rng) * image_px / 3);
      const int h = 4 + static_cast<int>(unit(rng) * image_px / 3);
      const int x0 = static_cast<int>(unit(rng) * (image_px - w));
      const int y0 = static_cast<int>(unit(rng) * (image_px - h));
      segment.bbox_px = {x0, y0, x0 + w, y0 + h};
      segment.mask.assign(pixels, 0);
      for (int y = y0; y < y0 + h; ++y) {
        for (int x = x0; x < x0 + w; ++x) segment.mask[static_cast<size_t>(y) * image_px + x] = 1;
      }
      segment.area_px = w * h;
      // The box centre at the frames' mean depth (the anchor head reads centroids).
      segment.centroid_W = BackProjectPixel(view.camera, x0 + 0.5 * w, y0 + 0.5 * h, 1.3);
      view.segments.push_back(std::move(segment));
    }
    std::sort(view.segments.begin(), view.segments.end(),
              [](const Segment& a, const Segment& b) { return a.area_px > b.area_px; });
    for (int s = 0; s < segments_per_view; ++s) {
      view.segments[s].id = s;
      view.segments[s].part_id = static_cast<uint32_t>(s + 1);
      view.segments[s].name = "synthetic/part_" + std::to_string(s);
    }
    sample.views.push_back(std::move(view));
  }
  sample.proprio.resize(config.proprio_dim);
  for (double& value : sample.proprio) value = unit(rng) - 0.5;
  sample.language = "open the oven";
  return sample;
}

PolicyBenchResult BenchPolicyForward(ModelVariant variant, const ModelConfig& config, int repeats,
                                     int threads, int segments_per_view) {
  GOS_CHECK(repeats > 0 && threads > 0);
  const int threads_before = at::get_num_threads();
  at::set_num_threads(threads);
  const Policy policy(variant, config, 0);
  const std::vector<PolicySample> samples = {
      MakeSyntheticSample(config, segments_per_view, config.image_size_px, 1)};
  PolicyForwardOptions options;
  options.threads = threads;
  policy.Infer(samples, options);  // warm-up
  PolicyBenchResult result;
  result.model = ModelVariantName(variant);
  result.config = config.name;
  result.threads = threads;
  result.repeats = repeats;
  result.segments_per_view = segments_per_view;
  std::vector<double> times_ms;
  for (int i = 0; i < repeats; ++i) {
    const auto start = std::chrono::steady_clock::now();
    policy.Infer(samples, options);
    times_ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count());
  }
  double total_ms = 0;
  for (const double ms : times_ms) total_ms += ms;
  result.mean_ms = total_ms / repeats;
  result.min_ms = *std::min_element(times_ms.begin(), times_ms.end());
  result.median_ms = Median(times_ms);
  at::set_num_threads(threads_before);
  return result;
}

}  // namespace gos
