#!/usr/bin/env bash
# The rest of this run as one resumable command, from the repository root:
#   nohup runs/gos_recipe_full_v1/chain.sh > "${DATA:-/work/data}/full_chain.log" 2>&1 &
# 1. the recipe (it records demos192 when missing, resumes its training from network.ckpt),
#    seeded on a fresh machine from the committed resume/network.ckpt;
# 2. the tuning evaluations of RULE.txt (canonical 500-519 and 520-549, challenging 500-509),
#    each resumed by gos eval when interrupted.
# DATA (default /work/data) holds demos192 and recipe_full; the recipe.json there names
# /work/data/demos192, so another DATA needs a symlink at that path.
set -euo pipefail
cd "$(dirname "$0")/../.."
DATA=${DATA:-/work/data}
RUN=runs/gos_recipe_full_v1
GOS=${GOS:-$DATA/bin/gos}  # a copy of build/gos, so that builds do not swap the binary under the run
mkdir -p "$DATA/recipe_full" "$DATA/bin"
[ -x "$GOS" ] || cp build/gos "$GOS"
if [ ! -f "$DATA/recipe_full/network.ckpt" ] && [ -f "$RUN/resume/network.ckpt" ]; then
  cp "$RUN/resume/network.ckpt" "$DATA/recipe_full/network.ckpt"
  cp "$RUN/network_runs.json" "$DATA/recipe_full/network_runs.json"
  echo "chain: seeded $DATA/recipe_full/network.ckpt from $RUN/resume/network.ckpt"
fi
export OPENBLAS_THREAD_TIMEOUT=4
nice -n 10 "$GOS" recipe --out "$DATA/recipe_full" --demos "$DATA/demos192" >> "$DATA/recipe_full/recipe.log" 2>&1
policy="$DATA/recipe_full/policy.ckpt"
tune="$DATA/recipe_full/tune"
mkdir -p "$tune"
nice -n 10 "$GOS" eval --checkpoint "$policy" --task all --variant canonical --episodes 20 --seed 500 --out "$tune/canonical_500.json"
nice -n 10 "$GOS" eval --checkpoint "$policy" --task all --variant challenging --episodes 10 --seed 500 --out "$tune/challenging_500.json"
nice -n 10 "$GOS" eval --checkpoint "$policy" --task all --variant canonical --episodes 30 --seed 520 --out "$tune/canonical_520.json"
echo CHAIN_DONE
