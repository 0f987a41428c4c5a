// LibTorch's OpenMP workers and OpenBLAS's worker busy-wait between calls by default; on two
// cores that spinning takes the CPU from the data loader and the simulator.
#pragma once

namespace gos {

// Call first in main(). Sets OMP_WAIT_POLICY=PASSIVE and OPENBLAS_THREAD_TIMEOUT=4 where they
// are unset and runs the program again with `argv` (both libraries read their setting when
// they load); a value the user set is kept. Returns only when nothing was to be set, or when
// the exec failed (then the program goes on as it is).
void SleepIdleWorkersOrRerun(char** argv);

}  // namespace gos
