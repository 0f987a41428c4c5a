#!/usr/bin/env bash
# After chain.sh: `gos diagnose` of the recipe's export on the reporting diagnose seeds (canonical
# 0-9 per task, as runs/gos_small_views40_v1 diagnosed the shipped policy), the "after" of the
# issue's before/after breakdown. It waits for chain.sh's CHAIN_DONE, so it can be started beside
# it; resumable (gos diagnose resumes its shards). From the repository root:
#   nohup runs/gos_recipe_v2/after.sh > "${DATA:-/work/data}/v2_after.log" 2>&1 &
# Writes runs/gos_recipe_v2/diagnose_summary.json and diagnose_canonical_0-9.html.
set -Eeuo pipefail
trap 'echo "after: stopped: line $LINENO exited $?" >&2' ERR
cd "$(dirname "$0")/../.."
DATA=${DATA:-/work/data}
RUN=runs/gos_recipe_v2
GOS=${GOS:-$DATA/bin/gos_v2}
chain_log="$DATA/v2_chain.log"
until grep -q '^CHAIN_DONE' "$chain_log" 2>/dev/null; do
  if ! pgrep -f "runs/gos_recipe_v2/chain.sh" > /dev/null; then
    echo "after: chain.sh is not running and $chain_log has no CHAIN_DONE; start chain.sh first" >&2
    exit 1
  fi
  sleep 60
done
out="$DATA/recipe_v2/diagnose"
policy="$DATA/recipe_v2/policy.ckpt"
export OPENBLAS_THREAD_TIMEOUT=4
# Two shards at once: nothing else runs now, and each episode is one thread's work.
for shard in 0 1; do
  nice -n 10 "$GOS" diagnose --checkpoint "$policy" --task all --variant canonical --episodes 10 \
    --seed 0 --shard "$shard/2" --out "$out" > "$DATA/v2_diagnose_$shard.log" 2>&1 &
done
wait
python3 - "$out/diagnosis.json" "$RUN/diagnose_summary.json" << 'EOF'
import json, sys
diagnosis = json.load(open(sys.argv[1]))
summary = {"checkpoint": "runs/gos_recipe_v2 policy.ckpt (the recipe's export)",
           "seeds": "canonical 0-9 (diagnose seeds of the reporting runs)",
           "summary": diagnosis["summary"]}
with open(sys.argv[2] + ".tmp", "w") as f:
    json.dump(summary, f, indent=1)
    f.write("\n")
import os
os.replace(sys.argv[2] + ".tmp", sys.argv[2])
causes = {}
for task in diagnosis["summary"]["tasks"].values():
    for cause, n in task["causes"].items():
        causes[cause] = causes.get(cause, 0) + n
print("after: causes", dict(sorted(causes.items(), key=lambda kv: -kv[1])))
EOF
cp "$out/report.html" "$RUN/diagnose_canonical_0-9.html"
echo AFTER_DONE
