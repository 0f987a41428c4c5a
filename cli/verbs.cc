#include "cli/verbs.h"

namespace gos {

const std::vector<Verb>& AllVerbs() {
  static const std::vector<Verb> verbs = {
      RenderVerb(),   RobotVerb(),  BenchVerb(),    DemosVerb(),  ReplayVerb(),
      InferVerb(),    FlopsVerb(),  TrainVerb(),    EvalVerb(),   EvalMergeVerb(),
      DiagnoseVerb(), RecordVerb(), SnapshotVerb(), StudioVerb(), InfluenceVerb(),
      GoldenVerb(),   CheckVerb(),  TableVerb(),    RecipeVerb()};
  return verbs;
}

}  // namespace gos
