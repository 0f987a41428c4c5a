// Entry functions of the fuzz targets, one per reader of user files. libFuzzer drives them
// (tests/fuzz/fuzz_main.cc, built and run by scripts/fuzz.sh with clang's
// -fsanitize=fuzzer,address,undefined); the ordinary build replays every committed corpus file
// through the same functions (tests/fuzz/corpus_replay_test.cc), so CI guards what fuzzing
// found.
//
// Contract: an entry returns 0 for every input. An InputError is the expected refusal of bad
// input and is swallowed; anything else -- another exception, a crash, a hang, a leak, a
// sanitizer report, an oracle below failing (an abort with a message) -- is a bug.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace gos::fuzz {

// URDF text -> ParseUrdfString. Oracle: when the text passes CheckXmlText, TinyXML's own tree
// is no deeper than XmlElementDepth says (the depth limit cannot be dodged).
int FuzzUrdf(const uint8_t* data, size_t size);
// First byte picks .obj, .stl or .dae; the rest is the file -> LoadMeshFile.
int FuzzMesh(const uint8_t* data, size_t size);
// PNG bytes -> DecodePngBytes; a decoded image holds width * height * channels samples.
int FuzzPng(const uint8_t* data, size_t size);
// meta.json text -> ParseDemoEpisodeJson.
int FuzzDatasetMeta(const uint8_t* data, size_t size);
// cameras.json, a NUL byte, segments.json -> ReadObservation of a folder holding them.
int FuzzDatasetObservation(const uint8_t* data, size_t size);
// Trace text -> ParseTraceJson and ParseEpisodeTraceJson.
int FuzzTrace(const uint8_t* data, size_t size);
// Checkpoint metadata ("gos_meta") -> ParseCheckpointMetadataJson; when it passes and the
// network is small, the Policy is built as LoadCheckpoint does (no GOS_CHECK may fire).
int FuzzCheckpointMeta(const uint8_t* data, size_t size);
// results.json text -> ParseEvalResultsJson.
int FuzzEvalResults(const uint8_t* data, size_t size);
// A studio script -> ParseStudioScript, CheckStudioScript (`load a.json` and `load b.json` give
// a small two-view episode trace, any other path a loader error), then every command applied.
// Oracle: after each command the selection names a step, view and block of its trace.
int FuzzStudioScript(const uint8_t* data, size_t size);

struct FuzzTarget {
  const char* name;  // the corpus folder, tests/fuzz/<name>/, and the fuzzer gos_fuzz_<name>
  int (*entry)(const uint8_t* data, size_t size);
};
const std::vector<FuzzTarget>& FuzzTargets();

}  // namespace gos::fuzz
