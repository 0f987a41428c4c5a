#!/usr/bin/env bash
# Keeps the recipe's resumable checkpoint in the repository, so that a fresh machine resumes the
# training where it stopped (chain.sh seeds it back): after each epoch it copies
# $DATA/recipe_full/network.ckpt to resume/network.ckpt (and network_runs.json beside it), and
# commits them every EVERY epochs (9.7 MB each: AdamW's state is kept, so the resumed run is the
# same run); each epoch's offline fit (fit_curve.sh) goes to fit/epoch_NN.txt.
#   nohup runs/gos_recipe_full_v1/keep_checkpoint.sh > "$DATA/keep.log" 2>&1 &
set -uo pipefail
cd "$(dirname "$0")/../.."
DATA=${DATA:-/work/data}
EVERY=${EVERY:-3}
RUN=runs/gos_recipe_full_v1
log="$DATA/recipe_full/recipe.log"
copied=0
while true; do
  epoch=$(grep -ao "wrote $DATA/recipe_full/network.ckpt (epoch [0-9]*" "$log" 2>/dev/null | tail -1 | grep -o "[0-9]*$")
  if [ -n "$epoch" ] && [ "$epoch" -gt "$copied" ]; then
    cp "$DATA/recipe_full/network.ckpt" "$RUN/resume/network.ckpt.tmp" && mv "$RUN/resume/network.ckpt.tmp" "$RUN/resume/network.ckpt"
    [ ! -f "$DATA/recipe_full/network_runs.json" ] || cp "$DATA/recipe_full/network_runs.json" "$RUN/network_runs.json"
    copied=$epoch
    echo "$(date -u +%H:%M) keep: epoch $epoch copied"
    runs/gos_recipe_full_v1/fit_curve.sh "$RUN/resume/network.ckpt" "epoch_$(printf %02d "$epoch")" > /dev/null ||
      echo "$(date -u +%H:%M) keep: fit_curve.sh failed on epoch $epoch"
    if [ $((epoch % EVERY)) -eq 0 ]; then
      paths=("$RUN/resume/network.ckpt" "$RUN/network_runs.json" "$RUN/fit")
      if [ -z "$(git status --porcelain -- "${paths[@]}")" ]; then
        echo "$(date -u +%H:%M) keep: epoch $epoch already committed"
      else
        for try in 1 2 3 4 5 6; do  # another git command may hold the index for a moment
          git add -- "${paths[@]}" && git commit -q --only -m \
            "runs/gos_recipe_full_v1: resumable checkpoint after epoch $epoch" -- "${paths[@]}" &&
            { echo "$(date -u +%H:%M) keep: epoch $epoch committed"; break; }
          sleep 10
        done
      fi
    fi
  fi
  [ -f "$DATA/recipe_full/policy.ckpt" ] && [ "${epoch:-0}" -ge 24 ] && exit 0
  sleep 60
done
