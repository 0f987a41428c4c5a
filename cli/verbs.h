// Every `gos` verb, listed in one place (verbs.cc); each is defined in its own file,
// cli/<name>_verb.cc.
#pragma once

#include <vector>

#include "cli/verb.h"

namespace gos {

// In the order that gos --help and the unknown-command message list them.
const std::vector<Verb>& AllVerbs();

Verb RenderVerb();     // render_verb.cc
Verb RobotVerb();      // robot_verb.cc
Verb BenchVerb();      // bench_verb.cc
Verb DemosVerb();      // demos_verb.cc
Verb ReplayVerb();     // replay_verb.cc
Verb InferVerb();      // infer_verb.cc
Verb FlopsVerb();      // flops_verb.cc
Verb TrainVerb();      // train_verb.cc
Verb EvalVerb();       // eval_verb.cc
Verb EvalMergeVerb();  // eval_merge_verb.cc
Verb DiagnoseVerb();   // diagnose_verb.cc
Verb RecordVerb();     // record_verb.cc
Verb SnapshotVerb();   // snapshot_verb.cc
Verb StudioVerb();     // studio_verb.cc
Verb GoldenVerb();     // golden_verb.cc
Verb CheckVerb();      // check_verb.cc
Verb InfluenceVerb();  // influence_verb.cc
Verb TableVerb();      // table_verb.cc
Verb RecipeVerb();     // recipe_verb.cc

}  // namespace gos
