// Table 1's markdown: a row still training is listed with "-" for what it has not measured.
#include "policy/table.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/temp_dir.h"

namespace gos {
namespace {

TEST(TableTest, AnUnfinishedRowShowsDashesNotZeros) {
  TableRecipe recipe;
  TableRowResult done;
  done.model = ModelVariant::kGos;
  done.finished = true;
  done.trained_epochs = recipe.epochs;
  done.bench = RowBench{0.68, 32.7, 18.7, 2};
  done.train_samples_per_s = 16.6;
  done.train_wall_s = 648;
  TableRowResult training;  // trained for one epoch so far, nothing benched or evaluated
  training.model = ModelVariant::kSam;
  training.trained_epochs = 1;
  const std::string md = Table1Markdown(recipe, {done, training}, "test machine");
  EXPECT_NE(md.find("| OURS-GOS | 0.680 | 18.7 | 32.7 | 16.6 | 10.8 min | 3/3 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| SAM | - | - | - | - | - | 1/3 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| SAM (`sam`) | - |"), std::string::npos) << md;
}

TEST(TableTest, TrainRunsRoundTripAndEntriesOfAnotherShapeAreSkipped) {
  gos::testing::TempDir dir;
  const auto path = dir.path() / "network_runs.json";
  EXPECT_TRUE(ReadTrainRuns(path).empty());  // missing
  WriteTrainRuns(path, {{0, 3, 6154.5}, {3, 4, 3016.25}});
  const std::vector<TrainRun> runs = ReadTrainRuns(path);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[1].from_epoch, 3);
  EXPECT_EQ(runs[1].to_epoch, 4);
  EXPECT_DOUBLE_EQ(runs[1].seconds, 3016.25);

  // A hand edit: a string epoch, a missing one, a string time are skipped, the good entry kept.
  dir.Write("network_runs.json",
            R"([{"from_epoch": "x", "to_epoch": 1, "seconds": 5},)"
            R"( {"to_epoch": 2, "seconds": 5}, {"from_epoch": 2, "to_epoch": 3, "seconds": "5"},)"
            R"( {"from_epoch": 3, "to_epoch": 5, "seconds": 1800}])");
  const std::vector<TrainRun> kept = ReadTrainRuns(path);
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept[0].to_epoch, 5);
  dir.Write("network_runs.json", "not json");
  EXPECT_TRUE(ReadTrainRuns(path).empty());
}

}  // namespace
}  // namespace gos
