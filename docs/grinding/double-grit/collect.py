#!/usr/bin/python3
"""The double-grit study's table and figure (docs/grinding.md, "5. Double grit") from the archived
runs of studies/double-grit-reduced.toml:

    /usr/bin/python3 docs/grinding/double-grit/collect.py [RUNS_DIR]

RUNS_DIR defaults to docs/grinding/double-grit/runs (the study's archive). Writes table.csv and
double-grit.png beside this script: the second pass's peak, 95th percentile and mean F_n and its
mean F_t against the lateral offset (in widths of the first groove), the first pass's as a line.
"""
import csv
import json
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


def main():
    runs = Path(sys.argv[1]) if len(sys.argv) > 1 else HERE / "runs"
    first = json.loads((runs / "first" / "summary.json").read_text())
    width = first["groove"]["width_m"]
    rows = []
    for folder in sorted(runs.glob("second-*")):
        s = json.loads((folder / "summary.json").read_text())
        shift = s["continuation"]["lateral_shift_m"]
        rows.append({"run": folder.name, "offset_widths": shift / width, "offset_um": shift * 1e6,
                     "peak_fn_N": s["peak_fn_N"], "p95_fn_N": s["p95_fn_N"], "mean_fn_N": s["mean_fn_N"],
                     "peak_ft_N": s["peak_ft_N"], "mean_ft_N": s["mean_ft_N"],
                     "mean_fn_over_first": s["mean_fn_N"] / first["mean_fn_N"],
                     "groove_width_um": s["groove"]["width_m"] * 1e6, "groove_depth_um": s["groove"]["depth_m"] * 1e6,
                     "contact_work_J": s["contact_work_J"]})
    rows.sort(key=lambda r: r["offset_widths"])
    rows.insert(0, {"run": "first", "offset_widths": "", "offset_um": "", "peak_fn_N": first["peak_fn_N"],
                    "p95_fn_N": first["p95_fn_N"], "mean_fn_N": first["mean_fn_N"], "peak_ft_N": first["peak_ft_N"],
                    "mean_ft_N": first["mean_ft_N"], "mean_fn_over_first": 1.0,
                    "groove_width_um": width * 1e6, "groove_depth_um": first["groove"]["depth_m"] * 1e6,
                    "contact_work_J": first["contact_work_J"]})
    with open(HERE / "table.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    second = rows[1:]
    x = [r["offset_widths"] for r in second]
    fig, ax = plt.subplots(figsize=(6, 4))
    for key, label, colour in (("peak_fn_N", "peak $F_n$", "C0"), ("p95_fn_N", "95th percentile $F_n$", "C1"),
                               ("mean_fn_N", "mean $F_n$", "C2"), ("mean_ft_N", "mean $F_t$", "C3")):
        ax.plot(x, [r[key] for r in second], "o-", color=colour, label=label + " (second pass)")
        ax.axhline(first[key.replace("_N", "_N")], color=colour, ls="--", lw=0.8)
    ax.set_xlabel("lateral offset of the second pass (widths of the first groove, %.1f µm)" % (width * 1e6))
    ax.set_ylabel("force (N)")
    ax.set_title("Double-grit scribing, transversal SiCf/SiC, 40 m/s, 10 µm, 2.5 µm\n(dashed: the first pass)",
                 fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(HERE / "double-grit.png", dpi=120)
    print(f"wrote {HERE / 'table.csv'} and {HERE / 'double-grit.png'}")


if __name__ == "__main__":
    main()
