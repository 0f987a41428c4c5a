#!/usr/bin/env bash
# Keeps what the recipe has made in the repository as it lands, so that a fresh machine goes on
# where the last one stopped (chain.sh seeds it back):
#   resume/network.ckpt   each epoch's checkpoint, with AdamW's state (9.7 MB: the resumed run is
#                         the same run), committed every EVERY epochs; network_runs.json beside;
#   fit/epoch_NN.txt      each epoch's offline fit (fit_curve.sh);
#   resume/anchor.ckpt, policy.ckpt, eval_*.json, tune/*.json   once the export exists, each
#                         committed when it changes (evaluations resume from a partial file).
#   nohup runs/gos_recipe_v2/keep_checkpoint.sh > "$DATA/keep_v2.log" 2>&1 &
# It stops when chain.sh has printed CHAIN_DONE and everything is committed.
set -uo pipefail
cd "$(dirname "$0")/../.."
DATA=${DATA:-/work/data}
EVERY=${EVERY:-3}
RUN=runs/gos_recipe_v2
recipe="$DATA/recipe_v2"
log="$recipe/recipe.log"

copy_if_changed() {  # $1 source, $2 destination; true when it copied
  [ -f "$1" ] || return 1
  cmp -s "$1" "$2" && return 1
  mkdir -p "$(dirname "$2")"
  cp "$1" "$2.tmp" && mv "$2.tmp" "$2"
}

commit() {  # $1 message; the paths are the kept ones
  local paths=("$RUN/resume" "$RUN/network_runs.json" "$RUN/anchor_runs.json" "$RUN/fit"
               "$RUN/policy.ckpt" "$RUN/eval_canonical.json" "$RUN/eval_challenging.json"
               "$RUN/shipped_eval_challenging.json" "$RUN/tune")
  local present=()
  for p in "${paths[@]}"; do [ ! -e "$p" ] || present+=("$p"); done
  if [ -z "$(git status --porcelain -- "${present[@]}")" ]; then
    echo "$(date -u +%H:%M) keep: nothing new to commit ($1)"
    return
  fi
  for try in 1 2 3 4 5 6; do  # another git command may hold the index for a moment
    git add -- "${present[@]}" && git commit -q --only -m "runs/gos_recipe_v2: $1" -- "${present[@]}" &&
      { echo "$(date -u +%H:%M) keep: committed ($1)"; return; }
    sleep 10
  done
  echo "$(date -u +%H:%M) keep: could not commit ($1)"
}

copied=0
while true; do
  epoch=$(grep -ao "wrote $recipe/network.ckpt (epoch [0-9]*" "$log" 2>/dev/null | tail -1 | grep -o "[0-9]*$")
  if [ -n "$epoch" ] && [ "$epoch" -gt "$copied" ]; then
    copy_if_changed "$recipe/network.ckpt" "$RUN/resume/network.ckpt"
    copy_if_changed "$recipe/network_runs.json" "$RUN/network_runs.json"
    copied=$epoch
    echo "$(date -u +%H:%M) keep: epoch $epoch copied"
    runs/gos_recipe_v2/fit_curve.sh "$RUN/resume/network.ckpt" "epoch_$(printf %02d "$epoch")" > /dev/null ||
      echo "$(date -u +%H:%M) keep: fit_curve.sh failed on epoch $epoch"
    [ $((epoch % EVERY)) -ne 0 ] || commit "resumable checkpoint after epoch $epoch"
  fi
  if [ -f "$recipe/policy.ckpt" ]; then
    changed=0
    copy_if_changed "$recipe/network.ckpt" "$RUN/resume/network.ckpt" && changed=1
    copy_if_changed "$recipe/anchor.ckpt" "$RUN/resume/anchor.ckpt" && changed=1
    copy_if_changed "$recipe/anchor_runs.json" "$RUN/anchor_runs.json" && changed=1
    copy_if_changed "$recipe/policy.ckpt" "$RUN/policy.ckpt" && changed=1
    for f in eval_canonical.json eval_challenging.json shipped_eval_challenging.json; do
      copy_if_changed "$recipe/$f" "$RUN/$f" && changed=1
    done
    for f in "$recipe"/tune/*.json; do
      [ ! -f "$f" ] || { copy_if_changed "$f" "$RUN/tune/$(basename "$f")" && changed=1; }
    done
    [ "$changed" -eq 0 ] || commit "the export and its evaluations so far"
    grep -q CHAIN_DONE "$DATA/v2_chain.log" 2>/dev/null && [ "$changed" -eq 0 ] && exit 0
  fi
  sleep 60
done
