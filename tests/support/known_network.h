// A traced step and a stand-in network of known behaviour, for the counterfactual tests
// (tests/policy/influence_test.cc, tests/studio/counterfactual_test.cc): every number they
// compute is known.
//
// The step: one 16 x 16 "front" view. Segment 0 "oven/handle": columns 0-3, bright red (the
// heatmap's peak); segment 1 "room/floor": columns 8-15, dim; segment 2 "room/wall": columns
// 4-7, black (empty background). The traced pass pruned segment 0 in block 1 (what a bad
// pruning looks like).
#pragma once

#include "policy/influence.h"
#include "policy/network.h"
#include "policy/trace.h"

namespace gos::testing {

inline constexpr int kKnownViewSide = 16;
inline constexpr int kKnownHeatmapSide = 4;  // one cell per 4 x 4 pixels

Trace MakeKnownStep();       // step number 4, model "prune"
StepInput MakeKnownInput();  // its camera (fx 20, cx 8) and proprio

// Target = (u, v, 0) / 100 of the centroid of the segment with the highest mean red; heatmap =
// one-hot at that centroid's cell.
PolicySampleOutput KnownNetwork(const PolicySample& sample);
// "Prunes" the handle unless it is forced kept, then aims as KnownNetwork does at what is left:
// the handle only matters when forced back in.
PolicySampleOutput PruningNetwork(const PolicySample& sample);

}  // namespace gos::testing
