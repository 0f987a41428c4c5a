#!/usr/bin/env python3
"""The run's results as Markdown: per task, both variants, with 95% Wilson intervals, next to
the shipped policy's; the diagnose causes before and after. Reads only committed files:
    runs/gos_recipe_v2/report.py            (from the repository root)
"""
import json
import os
import sys

RUN = "runs/gos_recipe_v2"
SHIPPED = {
    "canonical": "assets/policy/gos_small_eval_canonical.json",
    # revision 2's challenging scenes (the grills' constraint objects moved): chain.sh measured it
    "challenging": f"{RUN}/shipped_eval_challenging.json",
}
CANDIDATE = {"canonical": f"{RUN}/eval_canonical.json",
             "challenging": f"{RUN}/eval_challenging.json"}
TASKS = ["open_oven", "turn_oven_on", "open_grill", "close_grill", "get_ice_from_fridge"]


def load(path):
    if not os.path.exists(path):
        return None
    with open(path) as f:
        results = json.load(f)
    if not results.get("complete"):
        sys.exit(f"{path}: not complete (gos eval resumes it)")
    return results["aggregates"]


def cell(aggregate):
    if aggregate is None:
        return "-"
    low, high = aggregate["ci95"]
    return (f"{aggregate['successes']}/{aggregate['episodes']} = "
            f"{100 * aggregate['success_rate']:.1f}% ({100 * low:.1f}-{100 * high:.1f})")


def main():
    candidate = {v: load(p) for v, p in CANDIDATE.items()}
    shipped = {v: load(p) for v, p in SHIPPED.items()}
    if all(a is None for a in candidate.values()):
        sys.exit(f"{RUN}: no evaluation of the export yet (eval_canonical.json, eval_challenging.json)")
    print("| task | canonical (seeds 0-29) | challenging (seeds 0-19) | shipped: canonical | shipped: challenging |")
    print("|---|---|---|---|---|")
    for task in TASKS + ["all"]:
        row = []
        for table in (candidate, shipped):
            for variant in ("canonical", "challenging"):
                aggregates = table[variant]
                if aggregates is None:
                    row.append("-")
                else:
                    row.append(cell(aggregates["overall"] if task == "all" else aggregates["tasks"].get(task)))
        name = f"**{task}**" if task == "all" else task
        print(f"| {name} | " + " | ".join(row) + " |")
    means = []
    for table in (candidate, shipped):
        for variant in ("canonical", "challenging"):
            aggregates = table[variant]
            means.append("-" if aggregates is None else f"{100 * aggregates['mean_task_success_rate']:.1f}%")
    print("| mean over tasks | " + " | ".join(means) + " |")

    for name, path in (("before (shipped)", "runs/gos_small_views40_v1/diagnose_summary.json"),
                       ("after (this run)", f"{RUN}/diagnose_summary.json")):
        if not os.path.exists(path):
            print(f"\ndiagnose {name}: {path} missing")
            continue
        with open(path) as f:
            tasks = json.load(f)["summary"]["tasks"]
        causes = {}
        for summary in tasks.values():
            for cause, count in summary["causes"].items():
                causes[cause] = causes.get(cause, 0) + count
        failures = sum(n for c, n in causes.items() if c != "success")
        listed = ", ".join(f"{c} {n}" for c, n in sorted(causes.items(), key=lambda kv: -kv[1])
                           if c != "success")
        step0 = ", ".join(f"{t} {tasks[t]['median_step0_translation_error_mm']:.1f}" for t in TASKS
                          if t in tasks)
        print(f"\ndiagnose {name}, canonical 0-9: {failures} failures = {listed}; "
              f"step-0 target median (mm): {step0}")
        for task in TASKS:
            if task in tasks:
                c = tasks[task]["causes"]
                print(f"  {task}: " + ", ".join(f"{k} {v}" for k, v in sorted(c.items(), key=lambda kv: -kv[1])))


if __name__ == "__main__":
    main()
