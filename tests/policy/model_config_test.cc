#include "policy/model_config.h"

#include <set>
#include <string>

#include <gtest/gtest.h>

#include "base/error.h"

namespace gos {
namespace {

TEST(ModelConfigTest, GosScheduleGivesThePapersTokenCounts) {
  const std::vector<BlockSpec> blocks =
      ParseBlockSchedule(DefaultBlockSchedule(ModelVariant::kGos));
  ASSERT_EQ(blocks.size(), 7u);
  EXPECT_EQ(TokenCountsAfterBlocks(blocks, 20), (std::vector<int>{10, 8, 6, 5, 5, 4, 4}));
  // A view with fewer segments keeps what it has and still ends at most at 4.
  EXPECT_EQ(TokenCountsAfterBlocks(blocks, 7), (std::vector<int>{7, 7, 6, 5, 5, 4, 4}));
  EXPECT_EQ(TokenCountsAfterBlocks(blocks, 1), (std::vector<int>{1, 1, 1, 1, 1, 1, 1}));
  // A view with no segments stays empty (the network's valid mask keeps it at 0 tokens).
  EXPECT_EQ(TokenCountsAfterBlocks(blocks, 0), std::vector<int>(7, 0));
  EXPECT_EQ(BlockScheduleString(blocks), "B10,C8,B6,C5,A5,B4,A4");
}

TEST(ModelConfigTest, MergeAndPruneOnlyReachTheSameEndCount) {
  for (const ModelVariant variant : {ModelVariant::kMerge, ModelVariant::kPrune}) {
    const std::vector<BlockSpec> blocks = ParseBlockSchedule(DefaultBlockSchedule(variant));
    EXPECT_EQ(TokenCountsAfterBlocks(blocks, 20).back(), 4) << ModelVariantName(variant);
    for (const BlockSpec& block : blocks) {
      EXPECT_NE(block.kind,
                variant == ModelVariant::kMerge ? BlockKind::kPrune : BlockKind::kMerge);
    }
  }
  const std::vector<BlockSpec> plain = ParseBlockSchedule(DefaultBlockSchedule(ModelVariant::kSam));
  EXPECT_EQ(TokenCountsAfterBlocks(plain, 20), std::vector<int>(7, 20));
}

TEST(ModelConfigTest, BadSchedulesAreRefused) {
  for (const char* bad : {"", "B10,", "X4", "B", "B0", "B10,C12", "B10,A9", "C-3", "A5x"}) {
    EXPECT_THROW(ParseBlockSchedule(bad), InputError) << bad;
  }
  try {
    ParseBlockSchedule("B10,C12");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()),
              "block schedule 'B10,C12': 'C12' does not reduce the count 10");
  }
}

TEST(ModelConfigTest, NamesRoundTripAndUnknownOnesAreRefused) {
  for (const ModelVariant variant : kAllModelVariants) {
    EXPECT_EQ(ParseModelVariant(ModelVariantName(variant)), variant);
  }
  EXPECT_THROW(ParseModelVariant("tome"), InputError);
  EXPECT_EQ(ParseModelConfig("paper").dim, 256);
  EXPECT_EQ(ParseModelConfig("paper").image_size_px, 192);
  EXPECT_THROW(ParseModelConfig("huge"), InputError);
  const ModelConfig boxes = ParseModelConfig("small_boxes");
  EXPECT_EQ(boxes.decoder_boxes, 1);
  EXPECT_EQ(boxes.dim, SmallConfig().dim);
  EXPECT_EQ(SmallConfig().decoder_boxes, 0);
  EXPECT_TRUE(IsNamedModelConfig("small_boxes"));
  EXPECT_FALSE(IsNamedModelConfig("small.json"));
  EXPECT_EQ(ParseModelConfig("small_fine").fine_zoom, 2);
  EXPECT_EQ(ParseModelConfig("small_fine").image_size_px, SmallConfig().image_size_px);
  EXPECT_EQ(SmallConfig().fine_zoom, 0);
  EXPECT_EQ(ParseModelConfig("small_anchor").anchor_head, 1);
  EXPECT_EQ(ParseModelConfig("small_anchor").dim, SmallConfig().dim);
  EXPECT_EQ(SmallConfig().anchor_head, 0);
  ModelConfig two_anchors = SmallAnchorConfig();
  two_anchors.anchor_head = 2;
  EXPECT_THROW(ValidateModelConfig(two_anchors, "x.json"), InputError);
  ModelConfig wrong = boxes;
  wrong.decoder_boxes = 2;
  EXPECT_THROW(ValidateModelConfig(wrong, "x.json"), InputError);
}

TEST(ModelConfigTest, EveryIntFieldIsListedForCheckpoints) {
  // sizeof counts the name string too, and up to one int of tail padding (8-byte alignment);
  // every other member is an int.
  const size_t ints = (sizeof(ModelConfig) - sizeof(std::string)) / sizeof(int);
  const size_t listed = ModelConfigIntFields().size();
  EXPECT_TRUE(listed == ints || listed + 1 == ints) << listed << " listed, " << ints << " ints";
  std::set<std::string> names;
  for (const ModelConfigField& field : ModelConfigIntFields()) names.insert(field.name);
  EXPECT_EQ(names.size(), ModelConfigIntFields().size());
}

}  // namespace
}  // namespace gos
