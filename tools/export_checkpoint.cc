// Writes a checkpoint without its optimizer state (a third of the size): what we ship under
// assets/ for inference. The parameters and metadata (config, schedule, vocabulary, training
// record) are kept; `gos train --resume` refuses the result, everything else loads it.
//   export_checkpoint IN.ckpt OUT.ckpt
#include <cstdio>
#include <exception>

#include "policy/checkpoint.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: export_checkpoint IN.ckpt OUT.ckpt\n");
    return 2;
  }
  try {
    const gos::LoadedCheckpoint loaded = gos::LoadCheckpoint(argv[1]);
    gos::CheckpointMeta meta;
    meta.training_json = loaded.meta.training_json;
    gos::SaveCheckpoint(argv[2], loaded.policy, meta);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "export_checkpoint: %s\n", error.what());
    return 2;
  }
  return 0;
}
