// Small valid episode traces for the tests of trace expectations (policy/trace_checks.h,
// gos check), each built so that a known expectation holds or fails.
#pragma once

#include "policy/trace.h"

namespace gos::testing {

// Task open_oven (goal parts oven/door and oven/handle), schedule "B3,C2,A", two steps (0 and
// 1) of the same views, outcome: failure after 2 steps.
//   front: 5 segments (0 table/top, 1 oven/door, 2 oven/handle, 3 "", 4 panda/hand).
//          Block 1 (B3) merges {0, 3} and {1, 4}, keeps {2}; block 2 (C2) prunes {1, 4}, so
//          oven/door is lost at block 2; block 3 (A) keeps {0, 3} and {2}.
//   wrist: 3 segments (0 oven/handle, 1 oven/door, 2 ""). Block 1 keeps all three; block 2
//          prunes {2}; block 3 keeps {0} and {1}.
// Tokens after blocks 1, 2, 3: 3, 2, 2 in both views. Step results: translation error 12.5 mm
// (step 0) and 40 mm (step 1) from the expert's reference.
EpisodeTrace MakeCheckTestTrace();

// The same views as a `gos record --expert` trace: model "expert", no blocks; success.
EpisodeTrace MakeExpertCheckTestTrace();

}  // namespace gos::testing
