#include "base/idle_workers.h"

#include <unistd.h>

#include <cstdlib>

namespace gos {

void SleepIdleWorkersOrRerun(char** argv) {
  // libgomp's default spins between parallel regions: training's first epoch ran 3.3x slower
  // (3.5 vs 11.5 samples/s). OpenBLAS's worker calls sched_yield for 2^28 cycles after each
  // matrix product (about 80% of its time, a third of a core, in a profile of training); 2^4
  // makes it sleep at once: 27.1-28.0 -> 30.0-31.5 samples/s, the same losses
  // (docs/TRAINING.md).
  const bool set_omp = std::getenv("OMP_WAIT_POLICY") == nullptr;
  const bool set_blas = std::getenv("OPENBLAS_THREAD_TIMEOUT") == nullptr;
  if (set_omp) ::setenv("OMP_WAIT_POLICY", "PASSIVE", 1);
  if (set_blas) ::setenv("OPENBLAS_THREAD_TIMEOUT", "4", 1);
  if (set_omp || set_blas) ::execv("/proc/self/exe", argv);  // returns only on failure
}

}  // namespace gos
