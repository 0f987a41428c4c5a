// The trace's JSON pieces for writers that embed them in another document (the HTML snapshot,
// studio/snapshot.cc), so that a block reads the same everywhere. nlohmann::ordered_json keeps
// the trace file's key order.
#pragma once

#include <nlohmann/json.hpp>

#include "policy/trace.h"

namespace gos {

// {"kind", "tokens": [{"members", "goal_attention"}], "groups": [{"token", "inputs",
// "weights"}], "pruned": [{"input", "members", "score"}]}, every key always present.
nlohmann::ordered_json TraceBlockJson(const TraceBlock& block);

}  // namespace gos
