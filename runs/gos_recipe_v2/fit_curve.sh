#!/usr/bin/env bash
# Offline fit of a checkpoint (build/tools/training_fit: each observation built as training
# builds it, no augmentation, decoded as evaluation decodes it) on 10 training episodes per task
# (demos_v2 canonical 4000-4009) and on 10 held-out ones (canonical 6000-6009, recorded with the
# same flags, seeds no training set uses): the gap tells memorising from underfitting. A monitor,
# not a selection: nothing is chosen by it (RULE.txt).
#   runs/gos_recipe_v2/fit_curve.sh CKPT LABEL   -> fit/LABEL.txt
set -euo pipefail
cd "$(dirname "$0")/../.."
DATA=${DATA:-/work/data}
ckpt=$1
label=$2
heldout="$DATA/heldout6000_v2"
[ -d "$heldout" ] || nice -n 15 build/gos demos --task all --variant canonical --episodes 10 --seed 6000 \
  --every 240 --size 192 --jobs 1 --out "$heldout" > /dev/null
tasks="open_oven turn_oven_on open_grill close_grill get_ice_from_fridge"
episodes() {  # $1 folder, $2 first seed
  for t in $tasks; do for s in $(seq "$2" $(($2 + 9))); do
    d="$1/$t/canonical/episode_$s"; [ ! -d "$d" ] || echo "$d"
  done; done
}
out=runs/gos_recipe_v2/fit/$label.txt
mkdir -p "$(dirname "$out")"
summarise() {  # per task: median translation (mm) and rotation (deg) error, gripper agreement
  python3 -c '
import re, statistics, sys
rows, first = {}, {}
for line in sys.stdin:
    m = re.match(r"(\w+) seed \d+ obs (\d+) keyframe \d+: ([\d.]+) mm, ([\d.]+) deg, gripper (\w+)", line)
    if m:
        sample = (float(m[3]), float(m[4]), m[5] == "agrees")
        rows.setdefault(m[1], []).append(sample)
        if m[2] == "0":
            first.setdefault(m[1], []).append(sample)
for task, r in sorted(rows.items()):
    f = first.get(task, [(float("nan"), float("nan"), False)])
    print(f"{task}: {len(r)} samples, translation {statistics.median(x[0] for x in r):.1f} mm, "
          f"rotation {statistics.median(x[1] for x in r):.1f} deg, "
          f"gripper agrees {100 * sum(x[2] for x in r) / len(r):.0f}%; "
          f"first observations {statistics.median(x[0] for x in f):.1f} mm, "
          f"{statistics.median(x[1] for x in f):.1f} deg")
'
}
{
  echo "# training_fit $ckpt (medians per task)"
  echo "## training episodes: demos_v2 canonical 4000-4009"
  nice -n 15 build/tools/training_fit "$ckpt" $(episodes "$DATA/demos_v2" 4000) | summarise
  echo "## held-out episodes: canonical 6000-6009"
  nice -n 15 build/tools/training_fit "$ckpt" $(episodes "$heldout" 6000) | summarise
} > "$out.tmp"
mv "$out.tmp" "$out"
cat "$out"
