#!/usr/bin/env python3
"""RULE.txt applied to the tuning results: per-task successes of the recipe's export on the
tuning seeds against the shipped policy's, and whether it replaces assets/policy/gos_small.ckpt.

  runs/gos_recipe_v2/decide.py /work/data/recipe_v2/tune
"""
import json
import sys
from pathlib import Path

TASKS = ["open_oven", "turn_oven_on", "open_grill", "close_grill", "get_ice_from_fridge"]
# RULE.txt's bar, the shipped policy's tuning counts, written with RULE.txt before any
# evaluation of this run: {"canonical": N of 250, "challenging": M of 50 or the file (in the
# tune folder) of the shipped policy's sweep of challenging 500-509, "source": "..."}.
BAR_FILE = Path(__file__).with_name("bar.json")
FILES = {  # sweep: (file in the tune folder, variant, first seed, episodes per task)
    "canonical 500-519": ("canonical_500.json", "canonical", 500, 20),
    "canonical 520-549": ("canonical_520.json", "canonical", 520, 30),
    "challenging 500-509": ("challenging_500.json", "challenging", 500, 10),
}


def counts(path, variant, first_seed, episodes):
    try:
        results = json.loads(path.read_text())
    except (OSError, ValueError) as error:
        sys.exit(f"decide.py: {path}: {error}")
    if not results.get("complete"):
        sys.exit(f"decide.py: {path}: the sweep is not complete (gos eval resumes it)")
    wanted = {(t, s) for t in TASKS for s in range(first_seed, first_seed + episodes)}
    held = {(e["task"], e["seed"]): e for e in results["episodes"] if e["variant"] == variant}
    if set(held) != wanted:
        sys.exit(f"decide.py: {path}: holds {len(held)} episodes, not the {len(wanted)} of the sweep")
    return {t: sum(held[(t, s)]["success"] for s in range(first_seed, first_seed + episodes))
            for t in TASKS}


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__.strip())
    folder = Path(sys.argv[1])
    try:
        bar = json.loads(BAR_FILE.read_text())
        shipped = {"canonical": int(bar["canonical"]), "challenging": bar["challenging"]}
    except (OSError, ValueError, KeyError, TypeError) as error:
        sys.exit(f"decide.py: {BAR_FILE}: {error!r} (RULE.txt's bar, written before any evaluation)")
    if isinstance(shipped["challenging"], str):  # the shipped policy measured on these scenes
        measured = counts(folder / shipped["challenging"], "challenging", 500, 10)
        shipped["challenging"] = sum(measured.values())
        print(f"shipped challenging 500-509: {shipped['challenging']}/50 "
              f"[{' '.join(str(measured[t]) for t in TASKS)}]")
    total = {"canonical": 0, "challenging": 0}
    for name, (file, variant, first_seed, episodes) in FILES.items():
        per_task = counts(folder / file, variant, first_seed, episodes)
        total[variant] += sum(per_task.values())
        print(f"{name}: {sum(per_task.values())}/{5 * episodes} "
              f"[{' '.join(str(per_task[t]) for t in TASKS)}]")
    print(f"canonical {total['canonical']}/250 (shipped {shipped['canonical']}), "
          f"challenging {total['challenging']}/50 (shipped {shipped['challenging']})")
    no_worse = all(total[v] >= shipped[v] for v in shipped)
    better = any(total[v] > shipped[v] for v in shipped)
    print("RULE.txt: replaces assets/policy/gos_small.ckpt" if no_worse and better else
          "RULE.txt: does not replace assets/policy/gos_small.ckpt")


if __name__ == "__main__":
    main()
