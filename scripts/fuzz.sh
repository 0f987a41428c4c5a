#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz/, clang-14, -fsanitize=fuzzer,address,undefined) in
# build-fuzz/ and runs them, one at a time, at nice 19. docs/RELIABILITY.md explains the targets.
#
#   scripts/fuzz.sh [TARGET|all] [SECONDS]   build, then run each target SECONDS (default 60)
#   scripts/fuzz.sh --build                  only build
#   scripts/fuzz.sh --minimise TARGET        merge what a run found (build-fuzz/corpus/TARGET)
#                                            into the committed corpus tests/fuzz/TARGET/
#   scripts/fuzz.sh --list                   the targets
#
# A run reads the committed corpus tests/fuzz/TARGET/ and writes new inputs to
# build-fuzz/corpus/TARGET/ (not committed), crashes, leaks and timeouts to
# build-fuzz/artifacts/TARGET/, and the log to build-fuzz/logs/TARGET.log; it fails when
# libFuzzer reports anything. Installs clang-14 and libclang-rt-14-dev (libFuzzer and the
# sanitizer runtimes) when missing, with apt as root or through sudo. JOBS=N sets the build's
# parallelism (default 2).
set -euo pipefail

cd "$(dirname "$0")/.."
readonly targets=(urdf mesh png dataset_meta dataset_observation trace checkpoint_meta
                  eval_results studio_script)
readonly build=build-fuzz

install_toolchain() {
  local missing=()
  for package in clang-14 libclang-rt-14-dev; do
    if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$package")
    fi
  done
  [ ${#missing[@]} -eq 0 ] && return
  local as_root=()
  [ "$(id -u)" -ne 0 ] && as_root=(sudo)
  echo "fuzz: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  "${as_root[@]}" apt-get update -qq
  "${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

build_fuzzers() {
  install_toolchain
  scripts/install-deps.sh
  local flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined"
  flags+=" -fno-omit-frame-pointer"
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
    -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" -DGOS_BUILD_FUZZERS=ON >/dev/null
  nice -n 19 cmake --build "$build" -j "${JOBS:-2}" \
    --target "${targets[@]/#/gos_fuzz_}"
}

# The longest input a target may grow to: corpus files stay a few KB.
max_len() {
  case "$1" in
    urdf | dataset_meta | dataset_observation | trace) echo 8192 ;;
    *) echo 4096 ;;
  esac
}

run_target() {
  local target=$1 seconds=$2
  local binary="$build/tests/fuzz/gos_fuzz_$target"
  mkdir -p "$build/corpus/$target" "$build/artifacts/$target" "$build/logs"
  echo "fuzz: $target for ${seconds}s"
  # halt_on_error: the first report ends the run; detect_leaks: LeakSanitizer after each input
  # that allocated more than it freed (third-party leaks: scripts/sanitizers/lsan.supp).
  ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:allocator_may_return_null=1" \
  LSAN_OPTIONS="suppressions=$PWD/scripts/sanitizers/lsan.supp:print_suppressions=0" \
  UBSAN_OPTIONS="suppressions=$PWD/scripts/sanitizers/ubsan.supp:print_stacktrace=1:halt_on_error=1" \
    nice -n 19 "$binary" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=4096 \
      -max_len="$(max_len "$target")" -print_final_stats=1 \
      -artifact_prefix="$build/artifacts/$target/" \
      "$build/corpus/$target" "tests/fuzz/$target" 2>&1 | tee "$build/logs/$target.log" |
    grep -aE "^#[0-9]+[[:space:]]+(INITED|DONE)|ERROR|SUMMARY|Done [0-9]+ runs|stat::" || true
  if grep -qE "ERROR: (AddressSanitizer|LeakSanitizer|UndefinedBehaviorSanitizer|libFuzzer)|runtime error:|Test unit written" \
      "$build/logs/$target.log"; then
    echo "fuzz: $target FAILED (see $build/logs/$target.log, $build/artifacts/$target/)"
    return 1
  fi
}

# The committed corpus of a target: the hand-written seeds, named for what they hold, and at
# most 40 files and 32 KB of what fuzzing found beyond them, named by SHA-1 (the smallest
# inputs first, so each reaches something the seeds do not; the rest stays in build-fuzz/).
minimise() {
  local target=$1
  local binary="$build/tests/fuzz/gos_fuzz_$target"
  local dir="tests/fuzz/$target" merged="$build/merged/$target"
  local found='.*/[0-9a-f]{40}'
  rm -rf "$merged"
  mkdir -p "$merged"
  find "$dir" -maxdepth 1 -type f -regextype posix-extended ! -regex "$found" -exec cp {} "$merged/" \;
  local seeds
  seeds=$(find "$merged" -type f | wc -l)
  # -merge=1 counts what the first directory covers, then copies into it the smallest inputs
  # of the others that reach features it does not (named by their SHA-1).
  nice -n 19 "$binary" -merge=1 -max_len="$(max_len "$target")" "$merged" "$dir" \
    "$build/corpus/$target" 2>&1 | grep -aE "MERGE-OUTER: [0-9]+ new files" || true
  find "$dir" -maxdepth 1 -type f -regextype posix-extended -regex "$found" -delete
  local size path total=0 kept=0
  while read -r size path; do
    ((kept == 40 || total + size > 32768)) && break
    cp "$path" "$dir/"
    total=$((total + size)) kept=$((kept + 1))
  done < <(find "$merged" -maxdepth 1 -type f -regextype posix-extended -regex "$found" -printf '%s %p\n' | sort -n)
  echo "fuzz: $dir holds $seeds seeds and $kept found inputs ($((total / 1024)) KB)"
}

case "${1:-all}" in
  --list) printf '%s\n' "${targets[@]}" ;;
  --build) build_fuzzers ;;
  --minimise) minimise "${2:?target}" ;;
  *)
    selected=("${targets[@]}")
    [ "${1:-all}" != all ] && selected=("$1")
    seconds=${2:-60}
    build_fuzzers
    status=0
    for target in "${selected[@]}"; do run_target "$target" "$seconds" || status=1; done
    exit $status
    ;;
esac
