#!/usr/bin/env bash
# The studio as a debugger, on one episode (docs/STUDIO.md "A tour"): records a policy episode
# and the expert on the same scene, computes the first step's influence, and writes what every
# surface shows -- debug frames and video, the HTML snapshot (policy beside the expert, the
# influence bars) with a Chromium screenshot, and ImGui studio captures (the step, a
# counterfactual of the most influential pruned segment).
#
#   scripts/debugger-tour.sh CKPT TASK VARIANT SEED OUT [MAX_STEPS]
#
# e.g. scripts/debugger-tour.sh assets/policy/gos_small.ckpt get_ice_from_fridge canonical 3 \
#        build/screenshots/tour/failure 10
# GOS_RECORD_FLAGS (e.g. "--size 96") go to both recordings. Needs build/gos and Debian's
# chromium. Exits non-zero on the first failing command.
set -euo pipefail
if [ $# -lt 5 ]; then
  sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
ckpt=$1 task=$2 variant=$3 seed=$4 out=$5 max_steps=${6:-10}
gos=${GOS:-build/gos}
mkdir -p "$out"
common=(--task "$task" --variant "$variant" --seed "$seed" --max-steps "$max_steps")
read -r -a extra <<< "${GOS_RECORD_FLAGS:-}"
common+=("${extra[@]}")

"$gos" record --checkpoint "$ckpt" "${common[@]}" --out "$out/policy"
"$gos" record --expert "${common[@]}" --out "$out/expert"
"$gos" influence --trace "$out/policy/trace.json" --checkpoint "$ckpt" --max-steps 1 \
  --out "$out/influence.json"
"$gos" snapshot --trace "$out/policy/trace.json" --trace "$out/expert/trace.json" \
  --influence "$out/influence.json" --out "$out/snapshot.html"
page="file://$(realpath "$out/snapshot.html")#step=0&block=last"
timeout 120 chromium --headless --disable-gpu --no-sandbox --no-first-run --hide-scrollbars \
  --window-size=1600,2600 --screenshot="$(realpath "$out")/snapshot.png" "$page" 2>/dev/null

# The ImGui studio: step 0 of the policy beside the expert, then the counterfactual of the
# pruned segment that moved the target most (or, when none was pruned, of the first segment).
read -r camera segment kind < <(python3 - "$out/influence.json" <<'EOF'
import json, sys
step = json.load(open(sys.argv[1]))["steps"][0]
pruned = [s for s in step["segments"] if s["kept"]]
if pruned:
    best = max(pruned, key=lambda s: s["kept"]["target_shift_mm"])
    print(best["camera"], best["segment"], "keep")
else:
    best = max(step["segments"], key=lambda s: s["target_shift_mm"])
    print(best["camera"], best["segment"], "drop")
EOF
)
cat > "$out/studio_script.txt" <<EOF
view $camera
capture step0
$kind $segment
capture step0_${kind}_${segment}
EOF
"$gos" studio --headless --trace "$out/policy/trace.json" --compare "$out/expert/trace.json" \
  --checkpoint "$ckpt" --script "$out/studio_script.txt" --out "$out/studio"
echo "debugger-tour: $out: policy/frames/, policy/episode.mp4, snapshot.html, snapshot.png," \
  "studio/step0.png, studio/step0_${kind}_${segment}.png"
