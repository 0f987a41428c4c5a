// Checkpoints: a round trip gives the same outputs; bad files are refused with clear errors.
#include "policy/checkpoint.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include <torch/csrc/jit/serialization/import.h>
#include <torch/serialize/input-archive.h>
#include <torch/serialize/output-archive.h>

#include "base/error.h"
#include "policy/torch_network.h"
#include "tests/support/temp_dir.h"

namespace gos {
namespace {

void ExpectInputError(const std::function<void()>& load, const std::string& fragment) {
  try {
    load();
    ADD_FAILURE() << "no error; expected one containing '" << fragment << "'";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(fragment), std::string::npos) << error.what();
    EXPECT_EQ(std::string(error.what()).find('\n'), std::string::npos) << error.what();
  }
}

class CheckpointTest : public ::testing::Test {
 protected:
  CheckpointTest() : policy_(ModelVariant::kGos, SmallConfig(), /*seed=*/7) {
    CheckpointMeta meta;
    meta.training_json = R"({"epoch":3})";
    SaveCheckpoint(path(), policy_, meta);
  }
  std::filesystem::path path() const { return dir_.path() / "gos.ckpt"; }

  gos::testing::TempDir dir_;
  Policy policy_;
};

TEST_F(CheckpointTest, RoundTripGivesTheSameOutputs) {
  const LoadedCheckpoint loaded = LoadCheckpoint(path(), ModelVariant::kGos);
  EXPECT_EQ(loaded.policy.variant(), ModelVariant::kGos);
  EXPECT_EQ(loaded.policy.schedule(), "B10,C8,B6,C5,A5,B4,A4");
  EXPECT_EQ(loaded.policy.tokenizer().words(), policy_.tokenizer().words());
  EXPECT_EQ(loaded.policy.num_parameters(), policy_.num_parameters());
  EXPECT_EQ(loaded.meta.training_json, R"({"epoch":3})");
  EXPECT_EQ(ModelConfigToJson(loaded.policy.config()), ModelConfigToJson(policy_.config()));

  const PolicySample sample = MakeSyntheticSample(SmallConfig(), 20, 96, /*seed=*/3);
  const PolicyOutput a = policy_.Infer({sample});
  const PolicyOutput b = loaded.policy.Infer({sample});
  ASSERT_EQ(a.samples.size(), 1u);
  EXPECT_EQ(a.samples[0].rotation_logits, b.samples[0].rotation_logits);
  EXPECT_EQ(a.samples[0].heatmaps, b.samples[0].heatmaps);
  EXPECT_EQ(a.samples[0].action.target_W, b.samples[0].action.target_W);
  // A differently initialised network really differs (the comparison above can fail).
  const Policy other(ModelVariant::kGos, SmallConfig(), /*seed=*/8);
  EXPECT_NE(other.Infer({sample}).samples[0].rotation_logits, a.samples[0].rotation_logits);
}

TEST_F(CheckpointTest, WrongVariantIsRefused) {
  ExpectInputError([&] { LoadCheckpoint(path(), ModelVariant::kSam); },
                   "holds a 'gos' network, not 'sam'");
}

TEST_F(CheckpointTest, TruncatedMissingAndForeignFilesAreRefused) {
  const std::filesystem::path truncated = dir_.path() / "truncated.ckpt";
  {
    std::ifstream in(path(), std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(truncated, std::ios::binary).write(bytes.data(), bytes.size() / 2);
  }
  ExpectInputError([&] { LoadCheckpoint(truncated); }, "truncated.ckpt: not a GoS checkpoint");
  const std::filesystem::path text = dir_.Write("notes.ckpt", "hello\n");
  ExpectInputError([&] { LoadCheckpoint(text); }, "notes.ckpt: not a GoS checkpoint");
  ExpectInputError([&] { LoadCheckpoint(dir_.path() / "absent.ckpt"); },
                   "absent.ckpt: no such checkpoint file");
}

TEST_F(CheckpointTest, ConfigJsonRefusesUnknownAndBadFields) {
  EXPECT_EQ(ModelConfigToJson(ModelConfigFromJson(ModelConfigToJson(PaperConfig()), "x")),
            ModelConfigToJson(PaperConfig()));
  ExpectInputError([] { ModelConfigFromJson(R"({"name":"small","depth":3})", "c.json"); },
                   "c.json: config has an unknown field 'depth'");
  ExpectInputError([] { ModelConfigFromJson(R"({"dim":"wide"})", "c.json"); },
                   "config.dim is not a valid size");
  // A checkpoint written before the box decoder has no decoder_boxes: the per-token decoder.
  EXPECT_EQ(ModelConfigFromJson(R"({"name":"small"})", "old.json").decoder_boxes, 0);
  EXPECT_EQ(ModelConfigFromJson(ModelConfigToJson(SmallBoxesConfig()), "x").decoder_boxes, 1);
  // Nor fine_zoom (before the second pass): one pass.
  EXPECT_EQ(ModelConfigFromJson(R"({"name":"small"})", "old.json").fine_zoom, 0);
  EXPECT_EQ(ModelConfigFromJson(ModelConfigToJson(SmallFineConfig()), "x").fine_zoom, 2);
  ExpectInputError([] { ModelConfigFromJson(R"({"name":"small","fine_zoom":9})", "c.json"); },
                   "fine_zoom is 9 (expected 0 to 8)");
}

TEST_F(CheckpointTest, OptimizerStateRoundTripsAndIsLeftOutOfTheParameters) {
  EXPECT_TRUE(LoadCheckpoint(path()).meta.optimizer_state.empty());
  CheckpointMeta meta;
  meta.training_json = R"({"epoch":1,"step":7})";
  meta.optimizer_state = std::string("PK\0\x01\xff binary", 12);
  const std::filesystem::path with_optimizer = dir_.path() / "with_optimizer.ckpt";
  SaveCheckpoint(with_optimizer, policy_, meta);
  const LoadedCheckpoint loaded = LoadCheckpoint(with_optimizer);
  EXPECT_EQ(loaded.meta.optimizer_state, meta.optimizer_state);
  EXPECT_FALSE(std::filesystem::exists(dir_.path() / "with_optimizer.ckpt.partial"));

  // What PyTorch's torch.jit.load(path).state_dict() reads: the TorchScript module's parameters
  // and buffers, recursively, under the network's own names -- and nothing else.
  const torch::jit::Module module = torch::jit::load(with_optimizer.string());
  std::set<std::string> names;
  for (const auto& parameter : module.named_parameters(/*recurse=*/true))
    names.insert(parameter.name);
  for (const auto& buffer : module.named_buffers(/*recurse=*/true)) names.insert(buffer.name);
  std::set<std::string> expected;
  for (const auto& parameter : policy_.net().named_parameters(/*recurse=*/true)) {
    expected.insert(parameter.key());
  }
  for (const auto& buffer : policy_.net().named_buffers(/*recurse=*/true))
    expected.insert(buffer.key());
  EXPECT_EQ(names, expected);
  EXPECT_TRUE(names.count("mask_encoder.stem.weight"));
  EXPECT_TRUE(module.hasattr("gos_meta"));
  EXPECT_TRUE(module.hasattr("gos_optimizer"));
}

TEST_F(CheckpointTest, ArchivesWithoutOrWithBadMetadataAreRefused) {
  const auto write = [&](const std::string& name, const std::string* meta) {
    torch::serialize::OutputArchive archive;
    archive.write("weight", at::ones({2, 2}));
    if (meta != nullptr) archive.write("gos_meta", c10::IValue(*meta));
    const std::filesystem::path file = dir_.path() / name;
    archive.save_to(file.string());
    return file;
  };
  ExpectInputError([&] { LoadCheckpoint(write("plain.ckpt", nullptr)); },
                   "plain.ckpt: not a GoS checkpoint (no metadata)");
  const std::string not_json = "{oops";
  ExpectInputError([&] { LoadCheckpoint(write("text.ckpt", &not_json)); },
                   "text.ckpt: checkpoint metadata: not valid JSON (parse error");
  const std::string other_format = R"({"format":"gos-checkpoint-0"})";
  ExpectInputError([&] { LoadCheckpoint(write("old.ckpt", &other_format)); },
                   "old.ckpt: checkpoint format \"gos-checkpoint-0\" is not supported");
  const std::string unknown_model =
      R"({"format":"gos-checkpoint-1","model":"nonsense","config":{},"schedule":"","vocabulary":[]})";
  ExpectInputError([&] { LoadCheckpoint(write("model.ckpt", &unknown_model)); },
                   "model.ckpt: unknown model 'nonsense'");
  // Metadata that fits, parameters that do not.
  torch::serialize::InputArchive original;
  original.load_from(path().string());
  c10::IValue meta;
  ASSERT_TRUE(original.try_read("gos_meta", meta));
  const std::string good_meta = meta.toStringRef();
  ExpectInputError([&] { LoadCheckpoint(write("weights.ckpt", &good_meta)); },
                   "weights.ckpt: parameters do not fit the stored network");
}

// Tensors holding NaN, infinities or random bytes load "normally" unless checked; the error
// names the checkpoint and the tensor (not, later, the trace the network writes).
TEST_F(CheckpointTest, NonFiniteOrCorruptTensorsAreRefusedNamingTheCheckpoint) {
  for (const float bad : {std::nanf(""), std::numeric_limits<float>::infinity(), 3e27f}) {
    Policy broken(ModelVariant::kGos, SmallConfig(), /*seed=*/7);
    {
      torch::NoGradGuard no_grad;
      broken.net().named_parameters()["blocks.0.layers.0.attention.qkv.weight"][0][1].fill_(bad);
    }
    const std::filesystem::path file = dir_.path() / "broken.ckpt";
    SaveCheckpoint(file, broken);
    ExpectInputError([&] { LoadCheckpoint(file); },
                     "broken.ckpt: parameter 'blocks.0.layers.0.attention.qkv.weight' holds ");
  }
  // Random bytes over the middle of the file: whatever they hit (tensor data, the archive's
  // structure), the load fails naming the checkpoint, never "normally".
  std::ifstream in(path(), std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::mt19937 random(5);
  for (const double where : {0.2, 0.4, 0.5, 0.6, 0.8}) {
    std::string corrupt = bytes;
    const size_t start = static_cast<size_t>(where * corrupt.size());
    for (size_t i = start; i < std::min(corrupt.size(), start + 4096); ++i) {
      corrupt[i] = static_cast<char>(random());
    }
    const std::filesystem::path file = dir_.path() / "random.ckpt";
    std::ofstream(file, std::ios::binary).write(corrupt.data(), corrupt.size());
    ExpectInputError([&] { LoadCheckpoint(file); }, "random.ckpt: ");
  }
  // Cut short anywhere.
  for (const double fraction : {0.05, 0.3, 0.7, 0.95, 0.999}) {
    const std::filesystem::path file = dir_.path() / "short.ckpt";
    std::ofstream(file, std::ios::binary)
        .write(bytes.data(), static_cast<std::streamsize>(fraction * bytes.size()));
    ExpectInputError([&] { LoadCheckpoint(file); }, "short.ckpt: not a GoS checkpoint");
  }
}

// A --config with absurd sizes is refused before LibTorch allocates anything (it printed a
// 26-line backtrace after failing to allocate).
TEST_F(CheckpointTest, AbsurdConfigsAreRefusedBeforeAllocation) {
  ExpectInputError([] { ModelConfigFromJson(R"({"dim":1000000000})", "c.json"); },
                   "c.json: config.dim is not a valid size (1000000000)");
  ExpectInputError([] { ModelConfigFromJson(R"({"dim":1e9})", "c.json"); },
                   "c.json: config.dim is not a valid size");
  ExpectInputError([] { ModelConfigFromJson(R"({"dim":65536,"heads":1})", "c.json"); },
                   "c.json: config: dim is 65536 (expected 1 to 2048)");
  ExpectInputError([] { ModelConfigFromJson(R"({"workspace_grid":100000})", "c.json"); },
                   "c.json: config: workspace_grid is 100000 (expected 1 to 128)");
  ExpectInputError([] { ModelConfigFromJson(R"({"dim":1e400})", "c.json"); },
                   "c.json: line 1: number 1e400 is out of range");
  // Every field in range, together too large.
  ExpectInputError(
      [] {
        ModelConfigFromJson(
            R"({"image_size_px":1024,"grid_patch_px":8,"heatmap_size_px":128,"dim":2048,)"
            R"("heads":64,"mlp_ratio":16,)"
            R"("per_view_layers":16,"cross_view_layers":16,"layers_per_block":16})",
            "c.json");
      },
      "GFLOPs per sample (at most 600)");
  // Head counts derived from the width must divide it (GosNetImpl aborted otherwise).
  ExpectInputError([] { ModelConfigFromJson(R"({"text_dim":100})", "c.json"); },
                   "c.json: config: text_dim is not a multiple of its head count");
  ExpectInputError([] { ModelConfigFromJson(R"({"mask_encoder_dim":65})", "c.json"); },
                   "c.json: config: mask_encoder_dim is not a multiple of its head count");
  // Both shipped configs pass, with room.
  EXPECT_NO_THROW(ValidateModelConfig(SmallConfig(), "small"));
  EXPECT_NO_THROW(ValidateModelConfig(PaperConfig(), "paper"));
}

TEST_F(CheckpointTest, DeeplyNestedMetadataIsRefused) {
  ExpectInputError(
      [] {
        ParseCheckpointMetadataJson(
            R"({"format":"gos-checkpoint-1","training":)" + std::string(100000, '['), "deep.ckpt");
      },
      "deep.ckpt: checkpoint metadata: JSON nested deeper than 64 levels");
  ExpectInputError([] { ModelConfigFromJson(std::string(100000, '{') + "\"a\":", "deep.json"); },
                   "deep.json: JSON nested deeper than 64 levels");
}

TEST_F(CheckpointTest, ConfigsTheNetworkCannotBeBuiltWithAreRefused) {
  ExpectInputError(
      [] { ModelConfigFromJson(R"({"mask_crop_px":10,"mask_patch_px":4})", "c.json"); },
      "c.json: config: mask_crop_px is not a multiple of mask_patch_px");
  ExpectInputError(
      [] { ModelConfigFromJson(R"({"heatmap_size_px":20,"decoder_stages":3})", "c.json"); },
      "heatmap_size_px is not a multiple of 2^decoder_stages");
  ExpectInputError([] { ModelConfigFromJson(R"({"dim":0})", "c.json"); },
                   "c.json: config: dim is 0");
  ExpectInputError([] { ModelConfigFromJson(R"({"heads":3})", "c.json"); },
                   "dim is not a multiple of heads");
}

// default and clip decode with the grid decoder since issue 13; a checkpoint of their earlier
// network held the per-token decoder, i.e. exactly sam's parameters (5 input channels, seven
// plain blocks, decoder.up.N) under the name "default". Such a file is refused in one line.
TEST_F(CheckpointTest, DefaultCheckpointsOfThePerTokenDecoderAreRefused) {
  const Policy sam(ModelVariant::kSam, SmallConfig(), /*seed=*/3);
  const std::filesystem::path sam_path = dir_.path() / "sam.ckpt";
  SaveCheckpoint(sam_path, sam);
  torch::serialize::InputArchive original;
  original.load_from(sam_path.string());
  c10::IValue meta;
  ASSERT_TRUE(original.try_read("gos_meta", meta));
  std::string old_meta = meta.toStringRef();
  const size_t model = old_meta.find(R"("model":"sam")");
  ASSERT_NE(model, std::string::npos);
  old_meta.replace(model, 13, R"("model":"default")");
  torch::serialize::OutputArchive archive;
  sam.net().save(archive);
  archive.write("gos_meta", c10::IValue(old_meta));
  const std::filesystem::path old_path = dir_.path() / "old_default.ckpt";
  archive.save_to(old_path.string());
  ExpectInputError([&] { LoadCheckpoint(old_path); },
                   "old_default.ckpt: parameters do not fit the stored network");
  ExpectInputError([&] { LoadCheckpoint(old_path); },
                   "a default checkpoint from before the grid decoder (issue 13) cannot be "
                   "loaded: retrain it");
  // Today's default checkpoints load.
  const Policy fresh(ModelVariant::kDefault, SmallConfig(), /*seed=*/3);
  SaveCheckpoint(dir_.path() / "default.ckpt", fresh);
  EXPECT_EQ(LoadCheckpoint(dir_.path() / "default.ckpt").policy.variant(), ModelVariant::kDefault);
}

// A parameter whose shape differs is refused (the archive alone would replace it silently).
TEST_F(CheckpointTest, AParameterOfAnotherShapeIsRefused) {
  torch::serialize::InputArchive original;
  original.load_from(path().string());
  c10::IValue meta;
  ASSERT_TRUE(original.try_read("gos_meta", meta));
  const Policy bigger(
      ModelVariant::kGos,
      [] {
        ModelConfig config = SmallConfig();
        config.head_hidden = 64;
        return config;
      }(),
      /*seed=*/1);
  torch::serialize::OutputArchive archive;
  bigger.net().save(archive);
  archive.write("gos_meta", meta);
  const std::filesystem::path file = dir_.path() / "shape.ckpt";
  archive.save_to(file.string());
  ExpectInputError(
      [&] { LoadCheckpoint(file); },
      "shape.ckpt: parameters do not fit the stored network (head.fc1.weight is [64, ");
}

}  // namespace
}  // namespace gos
