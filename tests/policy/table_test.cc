// Table 1's markdown: a row still training is listed with "-" for what it has not measured.
#include "policy/table.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace gos
