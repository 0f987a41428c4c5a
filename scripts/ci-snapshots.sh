#!/usr/bin/env bash
# The studio in CI (docs/CI.md): records a fixed set of episodes, keeps their snapshots and
# frames as artifacts, guards the renders with `gos golden` and the policy's token behaviour
# with `gos check`, writes JUnit files for the CI's test view, and prints where it all is.
#
#   scripts/ci-snapshots.sh CKPT OUT [--policy-episodes LIST] [--expert-episodes LIST]
#       [--expected DIR] [--expect DIR] [--max-steps N] [--golden-frames first-last|all]
#       [--jobs J] [--update-golden]
#
# CKPT: a checkpoint (gos train), or --expert to record every episode with the scripted expert.
# OUT: the artifact folder (created; an earlier run's content there is replaced).
#
# Two kinds of episodes (each LIST: space-separated TASK:VARIANT:SEED):
#   policy episodes -- recorded with CKPT; checked with gos check against
#     EXPECT/policy.json (or EXPECT/policy_TASK.json when present): expectations about token
#     behaviour that any GoS checkpoint satisfies, or your own, stricter ones.
#   expert episodes -- recorded with --expert (deterministic: the same frames on every run of
#     one build); their frames are golden-compared with EXPECTED/<name>/frames and checked
#     against EXPECT/expert.json ({"success": true}).
#
# Every flag has an environment variable (the flag wins):
#   GOS_CI_POLICY_EPISODES  default "open_oven:challenging:4 open_grill:canonical:0 turn_oven_on:canonical:2"
#   GOS_CI_EXPERT_EPISODES  default "open_oven:canonical:0 turn_oven_on:canonical:1"
#   GOS_CI_EXPECTED         default tests/ci/expected   (committed expected frames)
#   GOS_CI_EXPECT           default tests/ci/expect     (committed expectation files)
#   GOS_CI_MAX_STEPS        default 6 (policy episodes; expert episodes run to their end)
#   GOS_CI_GOLDEN_FRAMES    default first-last (the first and last frame of each expert
#                           episode are compared; "all": every frame)
#   GOS_CI_MAX_CHANNEL_DIFF default 24, GOS_CI_MAX_DIFF_FRACTION default 0.01 (gos golden)
#   GOS_CI_JOBS             default 2 (episodes recorded at once, one thread each)
#   GOS                     default build/gos
#   UPDATE_GOLDEN=1         as --update-golden
#
# Layout of OUT: episodes/<name>/{frames/,trace.json}, snapshots/<name>.html (with the checks
# at the top), golden/{actual/,report/report.html}, junit/*.xml, summary.txt. <name> is
# policy_TASK_VARIANT_SEED or expert_TASK_VARIANT_SEED.
#
# Exit: 0 everything held; 1 a golden image differs or an expectation failed; 2 bad input
# (flags, a missing expected image, a malformed expectation file). Artifacts are written in
# every case.
set -uo pipefail
cd "$(dirname "$0")/.."

usage() {
  sed -n '2,/^set -uo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'
  exit 2
}

die() {
  echo "ci-snapshots: $*" >&2
  exit 2
}

[ $# -ge 2 ] || usage
ckpt=$1
out=$2
shift 2
policy_episodes=${GOS_CI_POLICY_EPISODES:-"open_oven:challenging:4 open_grill:canonical:0 turn_oven_on:canonical:2"}
expert_episodes=${GOS_CI_EXPERT_EPISODES:-"open_oven:canonical:0 turn_oven_on:canonical:1"}
expected=${GOS_CI_EXPECTED:-tests/ci/expected}
expect=${GOS_CI_EXPECT:-tests/ci/expect}
max_steps=${GOS_CI_MAX_STEPS:-6}
golden_frames=${GOS_CI_GOLDEN_FRAMES:-first-last}
max_channel_diff=${GOS_CI_MAX_CHANNEL_DIFF:-24}
max_diff_fraction=${GOS_CI_MAX_DIFF_FRACTION:-0.01}
jobs=${GOS_CI_JOBS:-2}
gos=${GOS:-build/gos}
# UPDATE_GOLDEN=1, the project's one command for goldens, works here too.
update_golden=0
if [ -n "${UPDATE_GOLDEN:-}" ] && [ "${UPDATE_GOLDEN}" != 0 ]; then update_golden=1; fi
while [ $# -gt 0 ]; do
  case $1 in
    --policy-episodes) policy_episodes=${2?}; shift 2 ;;
    --expert-episodes) expert_episodes=${2?}; shift 2 ;;
    --expected) expected=${2?}; shift 2 ;;
    --expect) expect=${2?}; shift 2 ;;
    --max-steps) max_steps=${2?}; shift 2 ;;
    --golden-frames) golden_frames=${2?}; shift 2 ;;
    --jobs) jobs=${2?}; shift 2 ;;
    --update-golden) update_golden=1; shift ;;
    -h | --help) usage ;;
    *) die "unknown argument '$1' (see scripts/ci-snapshots.sh --help)" ;;
  esac
done

[ -x "$gos" ] || die "$gos: not an executable (build first: scripts/build.sh, or set GOS)"
if [ "$ckpt" != "--expert" ]; then
  [ -f "$ckpt" ] || die "$ckpt: no such checkpoint"
fi
case $golden_frames in first-last | all) ;; *) die "--golden-frames: '$golden_frames' (first-last or all)" ;; esac
[[ $max_steps =~ ^[1-9][0-9]*$ ]] || die "--max-steps: '$max_steps' is not a positive integer"
[[ $jobs =~ ^[1-9][0-9]*$ ]] || die "--jobs: '$jobs' is not a positive integer"
for spec in $policy_episodes $expert_episodes; do
  [[ $spec =~ ^[a-z_]+:[a-z_]+:[0-9]+$ ]] || die "episode '$spec': expected TASK:VARIANT:SEED"
done
[ -n "$policy_episodes$expert_episodes" ] || die "no episodes (both lists are empty)"
if [ -n "$expert_episodes" ]; then
  [ -f "$expect/expert.json" ] || die "$expect/expert.json: no such expectation file"
fi
if [ -n "$policy_episodes" ]; then
  [ -f "$expect/policy.json" ] || die "$expect/policy.json: no such expectation file"
fi

start=$(date +%s.%N)
rm -rf "$out"
mkdir -p "$out/episodes" "$out/snapshots" "$out/junit" "$out/golden" || die "$out: cannot create"
log=$out/log.txt
: >"$log"

# ---- 1. Record (J at once, one LibTorch thread each) -------------------------------------------
# One line per episode: MODE TASK VARIANT SEED.
plan=$out/plan.txt
: >"$plan"
for spec in $policy_episodes; do
  IFS=: read -r task variant seed <<<"$spec"
  if [ "$ckpt" = "--expert" ]; then mode=expert; else mode=policy; fi
  echo "policy $task $variant $seed $mode" >>"$plan"
done
for spec in $expert_episodes; do
  IFS=: read -r task variant seed <<<"$spec"
  echo "expert $task $variant $seed expert" >>"$plan"
done
episodes=$(wc -l <"$plan")

record_one() {
  local kind=$1 task=$2 variant=$3 seed=$4 mode=$5
  local name=${kind}_${task}_${variant}_${seed}
  local dir=$out/episodes/$name
  local source=(--checkpoint "$ckpt") steps=(--max-steps "$max_steps")
  if [ "$mode" = expert ]; then source=(--expert); fi
  if [ "$kind" = expert ]; then steps=(); fi
  if OMP_NUM_THREADS=1 "$gos" record "${source[@]}" --task "$task" --variant "$variant" \
    --seed "$seed" "${steps[@]}" --frames-only --out "$dir" >"$dir.record.log" 2>&1; then
    echo "ci-snapshots: recorded $name: $(tail -n 1 "$dir.record.log")"
  else
    echo "ci-snapshots: gos record failed for $name: $(tail -n 1 "$dir.record.log")"
    return 1
  fi
}
export -f record_one
export out gos max_steps ckpt
record_status=0
# xargs runs J recordings at once; each line of the plan is one call.
if ! xargs -P "$jobs" -L 1 bash -c 'record_one "$@"' _ <"$plan" | tee -a "$log"; then
  record_status=2
fi
record_end=$(date +%s.%N)

# ---- 2. Golden: the expert episodes' frames ------------------------------------------------
golden_status=0
if [ -n "$expert_episodes" ]; then
  actual=$out/golden/actual
  for spec in $expert_episodes; do
    IFS=: read -r task variant seed <<<"$spec"
    name=expert_${task}_${variant}_${seed}
    mkdir -p "$actual/$name/frames"
    frames=("$out/episodes/$name/frames"/step_*.png)
    [ -e "${frames[0]}" ] || continue
    if [ "$golden_frames" = all ]; then
      cp "${frames[@]}" "$actual/$name/frames/"
    else
      cp "${frames[0]}" "${frames[-1]}" "$actual/$name/frames/"
    fi
  done
  if [ "$update_golden" != 1 ] && [ ! -d "$expected" ]; then
    echo "ci-snapshots: no expected set at $expected (run with --update-golden to make one)" >&2
  fi
  if [ "$update_golden" = 1 ]; then
    "$gos" golden --expected "$expected" --actual "$actual" --update 2>&1 | tee -a "$log"
    golden_status=${PIPESTATUS[0]}
  else
    "$gos" golden --expected "$expected" --actual "$actual" --report "$out/golden/report" \
      --max-channel-diff "$max_channel_diff" --max-diff-fraction "$max_diff_fraction" \
      --junit "$out/junit/golden.xml" 2>&1 | tee -a "$log"
    golden_status=${PIPESTATUS[0]}
  fi
fi

# ---- 3. Check every episode's trace; its snapshot with the results at the top -------------
check_status=0
while read -r kind task variant seed mode; do
  name=${kind}_${task}_${variant}_${seed}
  trace=$out/episodes/$name/trace.json
  [ -f "$trace" ] || continue
  expectation=$expect/$mode.json
  [ -f "$expect/${mode}_$task.json" ] && expectation=$expect/${mode}_$task.json
  "$gos" check --trace "$trace" --expect "$expectation" --junit "$out/junit/check_$name.xml" \
    --snapshot "$out/snapshots/$name.html" 2>&1 | sed "s|^|[$name] |" | tee -a "$log"
  status=${PIPESTATUS[0]}
  if [ "$status" -gt "$check_status" ]; then check_status=$status; fi
done <"$plan"

# ---- 4. Where everything is -----------------------------------------------------------------
end=$(date +%s.%N)
seconds=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }')
record_seconds=$(awk -v a="$start" -v b="$record_end" 'BEGIN { printf "%.1f", b - a }')
cpu=$(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //')
status=0
for s in $record_status $golden_status $check_status; do
  if [ "$s" -eq 2 ]; then status=2; elif [ "$s" -ne 0 ] && [ "$status" -eq 0 ]; then status=1; fi
done
verdict=passed
[ "$status" -eq 1 ] && verdict=FAILED
[ "$status" -eq 2 ] && verdict="FAILED (bad input)"
{
  echo "ci-snapshots: $verdict: $episodes episode(s) in $seconds s (recording $record_seconds s) on $cpu, $(nproc) core(s)"
  echo "ci-snapshots: snapshots   $out/snapshots/*.html"
  echo "ci-snapshots: frames      $out/episodes/*/frames/"
  echo "ci-snapshots: JUnit       $out/junit/*.xml"
  if [ -f "$out/golden/report/report.html" ]; then
    echo "ci-snapshots: golden diff $out/golden/report/report.html"
  fi
  echo "ci-snapshots: log         $out/log.txt"
} | tee "$out/summary.txt"
exit "$status"
