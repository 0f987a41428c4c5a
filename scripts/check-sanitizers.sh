#!/usr/bin/env bash
# Builds GoS Studio with AddressSanitizer + UndefinedBehaviorSanitizer (gcc) in build-asan/ and
# runs the whole ctest suite there; exits non-zero on any sanitizer report or failing test.
#
#   scripts/check-sanitizers.sh [ctest arguments...]   e.g. -R UrdfLoader to run a subset
#
# Installs what it needs like scripts/install-deps.sh (apt as root, sudo otherwise). Builds at
# nice 19; JOBS=N sets the build's and the suite's parallelism (default 2). The suppressions
# for third-party internals are in scripts/sanitizers/ (each entry explained there);
# docs/RELIABILITY.md gives the run's duration.
set -euo pipefail

cd "$(dirname "$0")/.."
scripts/install-deps.sh

readonly build=build-asan
readonly jobs=${JOBS:-2}
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
# -O1 -g1: a quicker build than -O2 -g, still readable stacks; NDEBUG as in Release
# (GOS_CHECK stays on).
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DCMAKE_C_COMPILER=gcc -DCMAKE_CXX_COMPILER=g++ \
  -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
start=$(date +%s)
nice -n 19 cmake --build "$build" -j "$jobs"
built=$(date +%s)

supp="$PWD/scripts/sanitizers"
# halt_on_error / -fno-sanitize-recover: the first report fails the test that caused it.
# detect_leaks: LeakSanitizer at every process exit (the test binaries and every `gos` child).
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:abort_on_error=0:detect_stack_use_after_return=0:strict_string_checks=1:check_initialization_order=1"
export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="suppressions=$supp/ubsan.supp:print_stacktrace=1:halt_on_error=1"
status=0
nice -n 10 ctest --test-dir "$build" -j "$jobs" --output-on-failure --timeout 1800 "$@" ||
  status=$?
done_at=$(date +%s)
echo "check-sanitizers: build $(((built - start) / 60)) min, tests $(((done_at - built) / 60)) min;" \
  "$([ $status -eq 0 ] && echo clean || echo FAILED)"
exit $status
