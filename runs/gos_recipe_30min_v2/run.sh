#!/usr/bin/env bash
# What 30 minutes of the one-command recipe reach on revision 2's demonstrations (demos_v2, the
# data of runs/gos_recipe_v2), as runs/gos_recipe_30min_v1 measured it on revision 1's: 2 epochs
# of the whole network from scratch, no anchor stage, the recipe's own evaluation on the
# reporting seeds (canonical 0-29, challenging 0-19). Nothing is tuned or chosen on them.
# It waits for runs/gos_recipe_v2/after.sh (AFTER_DONE) so that it does not share the cores with
# that run; resumable (gos recipe is). From the repository root:
#   nohup runs/gos_recipe_30min_v2/run.sh > "${DATA:-/work/data}/30min_v2.log" 2>&1 &
set -Eeuo pipefail
trap 'echo "30min_v2: stopped: line $LINENO exited $?" >&2' ERR
cd "$(dirname "$0")/../.."
DATA=${DATA:-/work/data}
RUN=runs/gos_recipe_30min_v2
GOS=${GOS:-$DATA/bin/gos_v2}  # the binary that recorded demos_v2 and trained gos_recipe_v2
until grep -q '^AFTER_DONE' "$DATA/v2_after.log" 2>/dev/null; do
  if ! pgrep -f "runs/gos_recipe_v2/after.sh" > /dev/null; then
    echo "30min_v2: after.sh is not running and $DATA/v2_after.log has no AFTER_DONE" >&2
    exit 1
  fi
  sleep 60
done
[ -d "$DATA/demos_v2" ] || { echo "30min_v2: no $DATA/demos_v2 (chain.sh records it)" >&2; exit 1; }
out="$DATA/recipe30_v2"
mkdir -p "$out"
export OPENBLAS_THREAD_TIMEOUT=4
nice -n 10 "$GOS" recipe --out "$out" --demos "$DATA/demos_v2" --epochs 2 --anchor-epochs 0 \
  >> "$out/recipe.log" 2>&1
for f in recipe.json network_runs.json policy.ckpt eval_canonical.json eval_challenging.json; do
  cp "$out/$f" "$RUN/$f.tmp" && mv "$RUN/$f.tmp" "$RUN/$f"
done
grep -v "gos train:" "$out/recipe.log" > "$RUN/recipe.log"
"$GOS" recipe --out "$out" --status
echo DONE_30MIN_V2
