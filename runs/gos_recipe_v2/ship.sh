#!/usr/bin/env bash
# RULE.txt's "replaces", applied only when decide.py says so, from the committed run files:
#   runs/gos_recipe_v2/ship.sh
# copies the export and its reporting evaluations into assets/policy/, runs the shipped
# checkpoint's tests and the README's main job (its step count goes into the README by hand).
set -Eeuo pipefail
cd "$(dirname "$0")/../.."
RUN=runs/gos_recipe_v2
decision=$("$RUN/decide.py" "$RUN/tune")
echo "$decision"
if ! grep -q "^RULE.txt: replaces" <<< "$decision"; then
  echo "ship: RULE.txt keeps the shipped policy; nothing copied" >&2
  exit 1
fi
for f in policy.ckpt eval_canonical.json eval_challenging.json; do
  [ -f "$RUN/$f" ] || { echo "ship: $RUN/$f missing" >&2; exit 1; }
done
python3 -c 'import json, sys
for p in sys.argv[1:]:
    assert json.load(open(p)).get("complete"), p + ": not complete"' "$RUN/eval_canonical.json" "$RUN/eval_challenging.json"
cp "$RUN/policy.ckpt" assets/policy/gos_small.ckpt
cp "$RUN/eval_canonical.json" assets/policy/gos_small_eval_canonical.json
cp "$RUN/eval_challenging.json" assets/policy/gos_small_eval_challenging.json
build/tests/gos_policy_tests --gtest_filter='ShippedCheckpointTest.*'
rm -rf /tmp/ship_record
build/gos record --checkpoint assets/policy/gos_small.ckpt --task open_oven --variant challenging \
  --seed 4 --out /tmp/ship_record
echo "ship: copied; now the README table, docs/TRAINING.md and the main job's step count"
