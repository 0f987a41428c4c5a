#!/usr/bin/env python3
"""Rewrites the epoch table in README.md (between the epochs markers) from the recipe's log,
runs/gos_recipe_full_v1's (the same recipe on revision-1 grill demos) and fit/epoch_NN.txt:

  runs/gos_recipe_v2/update_readme.py [/work/data/recipe_v2/recipe.log]
"""
import re
import statistics
import sys
from pathlib import Path

RUN = Path(__file__).resolve().parent
DONE = re.compile(r"done epoch (\d+)/\d+ step \d+/\d+ loss ([\d.]+) \(heatmap ([\d.]+) rotation ([\d.]+) "
                  r"gripper ([\d.]+) collision ([\d.]+) anchor ([\d.]+)\) lr \S+ ([\d.]+) samples/s")
TOOK = re.compile(r"epoch (\d+) took ([\d.]+) s")


def epochs(log):
    """epoch -> (loss, components, samples/s, seconds); the last of each (a resumed epoch repeats)."""
    out = {}
    seconds = {}
    for line in log.read_text(errors="replace").splitlines():
        for m in DONE.finditer(line):
            out[int(m[1])] = (float(m[2]), [float(m[i]) for i in range(3, 8)], float(m[8]))
        for m in TOOK.finditer(line):
            seconds[int(m[1])] = float(m[2])
    return {e: (*v, seconds.get(e)) for e, v in out.items()}


def fit(name):
    """From fit/NAME.txt, per part (training, held-out): the mean over the tasks of the median
    translation error (mm) and the fridge's first observations' rotation error (deg)."""
    path = RUN / "fit" / f"{name}.txt"
    if not path.exists():
        return None
    part, sums, fridge = None, {"train": [], "held": []}, {}
    for line in path.read_text().splitlines():
        if line.startswith("## training"):
            part = "train"
        elif line.startswith("## held-out"):
            part = "held"
        elif part and (m := re.search(r"translation ([\d.]+) mm", line)):
            sums[part].append(float(m[1]))
            if line.startswith("get_ice_from_fridge") and (
                    f := re.search(r"first observations [\d.]+ mm, ([\d.]+) deg", line)):
                fridge[part] = float(f[1])
    if not sums["train"] or not sums["held"]:
        return None
    return (statistics.mean(sums["train"]), statistics.mean(sums["held"]),
            fridge.get("train"), fridge.get("held"))


def fit_cells(name):
    f = fit(name)
    if not f:
        return "- | -"
    grasp = f"{f[2]:.0f} / {f[3]:.0f}" if f[2] is not None and f[3] is not None else "-"
    return f"{f[0]:.1f} / {f[1]:.1f} | {grasp}"


def main():
    log = Path(sys.argv[1] if len(sys.argv) > 1 else "/work/data/recipe_v2/recipe.log")
    now, before = epochs(log), epochs(RUN.parent / "gos_recipe_full_v1" / "recipe.log")
    rows = ["| epoch | loss (heatmap, rotation, gripper, collision, anchor) | gos_recipe_full_v1 | "
            "wall time | target error, training / held-out (mm) | fridge grasp rotation (deg) |",
            "|---|---|---|---|---|---|",
            f"| shipped policy | | | | {fit_cells('shipped')} |"]
    for e in sorted(now):
        loss, parts, speed, seconds = now[e]
        first = f"{before[e][0]:.2f}" if e in before else "-"
        took = f"{seconds:,.0f} s, {speed:.1f} samples/s" if seconds else f"{speed:.1f} samples/s"
        rows.append(f"| {e} | {loss:.2f} ({', '.join(f'{p:.2f}' for p in parts)}) | {first} | "
                    f"{took} | {fit_cells(f'epoch_{e:02d}')} |")
    readme = RUN / "README.md"
    text = readme.read_text()
    begin, end = "<!-- epochs -->\n", "<!-- /epochs -->\n"
    if begin not in text or end not in text:
        sys.exit(f"update_readme.py: {readme}: no epochs markers")
    head, rest = text.split(begin, 1)
    _, tail = rest.split(end, 1)
    readme.write_text(head + begin + "\n".join(rows) + "\n" + end + tail)
    print(f"update_readme.py: {len(now)} epochs")


if __name__ == "__main__":
    main()
