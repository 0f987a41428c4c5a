#!/usr/bin/env bash
# The rest of this run as one resumable command, from the repository root:
#   nohup runs/gos_recipe_v2/chain.sh > "${DATA:-/work/data}/v2_chain.log" 2>&1 &
# 1. the recipe (it records demos_v2 when missing, resumes its training from network.ckpt),
#    seeded on a fresh machine from what keep_checkpoint.sh committed (resume/, the export, the
#    evaluations so far), once demos_v2 recorded again is shown to be the same data;
# 2. the tuning evaluations of RULE.txt (canonical 500-519 and 520-549, challenging 500-509),
#    each resumed by gos eval when interrupted, and RULE.txt's decision (decide.py).
# DATA (default /work/data) holds demos_v2 and recipe_v2; the recipe.json there names
# /work/data/demos_v2, so another DATA needs a symlink at that path.
set -Eeuo pipefail
exec 3>&2  # the console, also inside a stage whose output goes to a log
trap 'echo "chain: stopped: line $LINENO exited $? (the logs: $DATA/recipe_v2/recipe.log, $DATA/demos_v2_again.log)" >&3' ERR
cd "$(dirname "$0")/../.."
DATA=${DATA:-/work/data}
RUN=runs/gos_recipe_v2
GOS=${GOS:-$DATA/bin/gos_v2}  # a copy of build/gos, so that builds do not swap the binary under the run
mkdir -p "$DATA/recipe_v2" "$DATA/bin"
[ -x "$GOS" ] || cp build/gos "$GOS"  # (gos_recipe_full_v1 ran $DATA/bin/gos, the revision-1 experts)
export OPENBLAS_THREAD_TIMEOUT=4
# The labels and segments of every episode, hashed: demos_v2 recorded again on a fresh machine
# must be the data the committed checkpoint was trained on (the code that records it may have
# changed since), or the resumed training would mix two datasets.
demos_digest() {
  (cd "$DATA/demos_v2" && find . -name meta.json -o -name segments.json | LC_ALL=C sort |
    xargs -d '\n' sha256sum | sha256sum | cut -d' ' -f1)
}
record_demos() {  # the recipe's own stage 1 (recipe.log prints these four commands)
  local d="--every 240 --size 192 --jobs 2 --out $DATA/demos_v2"
  nice -n 10 "$GOS" demos --task all --variant canonical --episodes 100 --seed 1000 $d
  nice -n 10 "$GOS" demos --task all --variant challenging_train --episodes 30 --seed 2000 $d
  nice -n 10 "$GOS" demos --task all --variant canonical --episodes 60 --seed 3000 $d --perturb 0.3
  nice -n 10 "$GOS" demos --task all --variant canonical --episodes 200 --seed 4000 $d
}
if [ ! -f "$DATA/recipe_v2/network.ckpt" ] && [ -f "$RUN/resume/network.ckpt" ]; then
  record_demos > "$DATA/demos_v2_again.log" 2>&1
  digest=$(demos_digest)
  if [ "$digest" != "$(cat "$RUN/demos_v2.sha256")" ]; then
    echo "chain: $DATA/demos_v2 recorded again differs from the data of $RUN/resume/network.ckpt" \
      "(digest $digest, $RUN/demos_v2.sha256 has $(cat "$RUN/demos_v2.sha256")); not resuming" >&2
    exit 1
  fi
  # What keep_checkpoint.sh kept, in the order the recipe made it: a later stage's file must not
  # be older than the one it came from (gos recipe redoes it), so the copies are touched in turn.
  stamp=$(date +%s)
  seed() {  # $1 kept file, $2 recipe file
    [ -f "$1" ] || return 0
    mkdir -p "$(dirname "$2")"
    cp "$1" "$2"
    touch -d "@$stamp" "$2"
    stamp=$((stamp + 1))
    echo "chain: seeded $2 from $1"
  }
  seed "$RUN/network_runs.json" "$DATA/recipe_v2/network_runs.json"
  seed "$RUN/resume/network.ckpt" "$DATA/recipe_v2/network.ckpt"
  seed "$RUN/anchor_runs.json" "$DATA/recipe_v2/anchor_runs.json"
  seed "$RUN/resume/anchor.ckpt" "$DATA/recipe_v2/anchor.ckpt"
  seed "$RUN/policy.ckpt" "$DATA/recipe_v2/policy.ckpt"
  for f in eval_canonical.json eval_challenging.json shipped_eval_challenging.json; do seed "$RUN/$f" "$DATA/recipe_v2/$f"; done
  for f in "$RUN"/tune/*.json; do [ ! -f "$f" ] || seed "$f" "$DATA/recipe_v2/tune/$(basename "$f")"; done
  echo "chain: demos_v2's digest matches $RUN/demos_v2.sha256"
fi
if [ ! -f "$RUN/demos_v2.sha256" ] && [ -f "$DATA/recipe_v2/network.ckpt" ]; then
  demos_digest > "$RUN/demos_v2.sha256"  # the first machine: its demos are the run's data
fi
# The shipped policy on the challenging scenes as revision 2 places them (constraint objects keep
# off the expert's swept poses, so the grills' scenes moved): RULE.txt's challenging bar
# (tuning 500-509) and the reporting comparison (0-19), measured before the candidate exists.
tune="$DATA/recipe_v2/tune"
mkdir -p "$tune"
shipped=assets/policy/gos_small.ckpt
shipped_eval() {  # $1 episodes per task, $2 first seed, $3 out; a complete file is kept as it is
  python3 -c 'import json, sys; sys.exit(0 if json.load(open(sys.argv[1])).get("complete") else 1)' "$3" 2>/dev/null ||
    nice -n 10 "$GOS" eval --checkpoint "$shipped" --task all --variant challenging --episodes "$1" --seed "$2" --out "$3"
}
shipped_eval 10 500 "$tune/shipped_challenging_500.json"
shipped_eval 20 0 "$DATA/recipe_v2/shipped_eval_challenging.json"
nice -n 10 "$GOS" recipe --out "$DATA/recipe_v2" --demos "$DATA/demos_v2" >> "$DATA/recipe_v2/recipe.log" 2>&1
policy="$DATA/recipe_v2/policy.ckpt"
nice -n 10 "$GOS" eval --checkpoint "$policy" --task all --variant canonical --episodes 20 --seed 500 --out "$tune/canonical_500.json"
nice -n 10 "$GOS" eval --checkpoint "$policy" --task all --variant challenging --episodes 10 --seed 500 --out "$tune/challenging_500.json"
nice -n 10 "$GOS" eval --checkpoint "$policy" --task all --variant canonical --episodes 30 --seed 520 --out "$tune/canonical_520.json"
runs/gos_recipe_v2/decide.py "$tune"
echo CHAIN_DONE
