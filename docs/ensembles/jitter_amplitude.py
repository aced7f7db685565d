#!/usr/bin/python3
"""The jitter amplitude's effect on a run that does not erode (docs/studies.md, "The jitter
amplitude"): for each amplitude of studies/jitter-amplitude.toml's study.csv, the mean over the seeds
of the peak, p95 and mean F_n and the mean F_t, their change from the lattice (amplitude 0), and the
seeds' spread (max - min) relative to the mean.

    /usr/bin/python3 docs/ensembles/jitter_amplitude.py results/jitter-amplitude/study.csv
"""
import csv
import sys
from collections import defaultdict

rows = list(csv.DictReader(open(sys.argv[1])))
by = defaultdict(list)
for r in rows:
    by[float(r["workpiece.jitter.amplitude"])].append(r)
keys = ["peak_fn_N", "p95_fn_N", "mean_fn_N", "mean_ft_N"]
ref = {k: sum(float(r[k]) for r in by[0.0]) / len(by[0.0]) for k in keys}
print("| amplitude | runs | " + " | ".join(f"{k} (change; seeds' spread)" for k in keys) + " |")
print("|---|---|" + "---|" * len(keys))
for a in sorted(by):
    cells = []
    for k in keys:
        v = [float(r[k]) for r in by[a]]
        m = sum(v) / len(v)
        cells.append(f"{m:.4g} ({(m / ref[k] - 1) * 100:+.2f} %; {(max(v) - min(v)) / m * 100:.2f} %)")
    print(f"| {a:g} | {len(by[a])} | " + " | ".join(cells) + " |")
