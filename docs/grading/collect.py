#!/usr/bin/python3
"""The small results of a grading study (studies/grading-*.toml) into docs/grading/ (docs/grading.md,
"Evidence that it pays"): one row per variant (levels, particles, steps, wall time, rate, F_n and F_t
figures over the second half of the travel through the block, as summary.json defines them, and the
95th percentile of F_n there) in docs/grading/<study>.csv, and each run's force history decimated to
at most 400 rows in docs/grading/forces-<variant>.csv (forces-<prefix><variant>.csv with --prefix, for a
study whose variant names another study already used).

    /usr/bin/python3 docs/grading/collect.py [results/grading-reduced] [--prefix=free-front-]
"""
import csv
import json
import sys
from pathlib import Path

import numpy as np

args = [a for a in sys.argv[1:] if not a.startswith("--prefix")]
prefix = next((a.split("=", 1)[1] for a in sys.argv[1:] if a.startswith("--prefix=")), "")
root = Path(args[0] if args else "results/grading-reduced")
here = Path(__file__).resolve().parent
rows = []
for run in sorted(p.parent for p in root.glob("*/summary.json")):
    variant = run.name
    s = json.loads((run / "summary.json").read_text())
    data = np.genfromtxt(run / "forces.csv", delimiter=",", names=True)
    travel = data["tool_x_m"] - data["tool_x_m"][0]
    half = travel >= 0.5 * travel[-1]
    levels = len(s["damage_outside_fine"]["damaged_by_level"]) + 1 if "damage_outside_fine" in s else 1
    rows.append({
        "variant": variant, "levels": levels, "particles": s["particles"], "steps": s["steps"],
        "wall_s": round(s["wall_s"], 1), "particle_steps_per_s": f"{s['particle_steps_per_s']:.4g}",
        "peak_fn_N": f"{s['peak_fn_N']:.5g}", "mean_fn_N": f"{s['mean_fn_N']:.5g}",
        "p95_fn_second_half_N": f"{np.percentile(data['fn_N'][half], 95):.5g}",
        "peak_ft_N": f"{s['peak_ft_N']:.5g}", "mean_ft_N": f"{s['mean_ft_N']:.5g}",
        "damaged_outside_fine": sum(s["damage_outside_fine"]["damaged_by_level"]),
    })
    stride = max(1, len(data) // 400)
    with open(here / f"forces-{prefix}{variant}.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time_s", "travel_m", "fn_N", "ft_N"])
        for k in range(0, len(data), stride):
            w.writerow([f"{data['time_s'][k]:.6g}", f"{travel[k]:.6g}", f"{data['fn_N'][k]:.5g}", f"{data['ft_N'][k]:.5g}"])
with open(here / f"{root.name}.csv", "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
    w.writeheader()
    w.writerows(rows)
for r in rows:
    print(r)
