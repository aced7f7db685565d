#!/usr/bin/python3
"""Fig. 5-style comparison: peak normal force F_n against depth of cut d_c.

    plot_study.py study.csv|ensemble.csv [more ...] [--measured peaks.csv ...] -o fig5.png [--svg]
                  [--quantity peak_fn|p95_fn|peak_fn_1mhz]

One panel per grinding speed, one marker per fibre orientation; simulated points solid, measured
points open, each group with its least-squares line (solid for simulation, dashed for measurement),
as in the paper's Fig. 5. `study.csv` is what `scribesph study` writes (columns speed_m_per_s,
orientation, depth_of_cut_m, peak_fn_N); `peaks.csv` is the measured-peaks table that
`scribesph experiment` writes and `calibrate` reads (speed_m_per_s, orientation, depth_of_cut_um or
depth_of_cut_m, fn_N, optional fn_scatter_N, drawn as error bars). Rows without a peak (a run that
failed, or a case without a grain) are left out. An `ensemble.csv` (a study with [ensemble]) gives each
variant's mean peak over its realisations (peak_fn_mean_N) with its 95 % interval (peak_fn_ci95_N)
as error bars. `--quantity` plots another figure of the runs than the peak: `p95_fn` (the 95th
percentile of F_n over the second half of the travel) or `peak_fn_1mhz` (the peak seen through the
paper's 1 MHz dynamometer, docs/outputs.md).

Prints one line "series: N lines: M panels: P" (the plotted point series and regression lines), which
the tests read; every series and line also carries an SVG id starting "series-" or "fit-".

Needs /usr/bin/python3 with numpy and matplotlib (Debian python3-numpy, python3-matplotlib).
"""
import argparse
import csv
import sys
from pathlib import Path

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MARKERS = {"transversal": "o", "normal": "s", "longitudinal": "^", "": "D"}
COLOURS = {"transversal": "tab:blue", "normal": "tab:red", "longitudinal": "tab:green", "": "tab:gray"}


def read_rows(path):
    with open(path, newline="") as f:
        lines = [line for line in f if line.strip() and not line.lstrip().startswith("#")]
    return list(csv.DictReader(lines))


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return None


QUANTITIES = {"peak_fn": "peak normal force $F_n$", "p95_fn": "95th percentile of $F_n$",
              "peak_fn_1mhz": "peak $F_n$ at 1 MHz"}


def simulated_points(path, quantity="peak_fn"):
    points = []
    for row in read_rows(path):
        ensemble = f"{quantity}_mean_N" in row or "peak_fn_mean_N" in row
        speed, depth = number(row.get("speed_m_per_s")), number(row.get("depth_of_cut_m"))
        fn = number(row.get(f"{quantity}_mean_N" if ensemble else f"{quantity}_N"))
        if speed is None or depth is None or fn is None:
            continue
        scatter = number(row.get(f"{quantity}_ci95_N")) if ensemble else None
        points.append((speed, row.get("orientation", "") or "", depth * 1e6, fn, scatter))
    return points


def measured_points(path):
    points = []
    for row in read_rows(path):
        speed, fn = number(row.get("speed_m_per_s")), number(row.get("fn_N"))
        depth = number(row.get("depth_of_cut_um"))
        if depth is None and number(row.get("depth_of_cut_m")) is not None:
            depth = number(row.get("depth_of_cut_m")) * 1e6
        if speed is None or depth is None or fn is None:
            raise ValueError(f"{path}: not a measured-peaks table (speed_m_per_s, depth_of_cut_um, fn_N)")
        points.append((speed, row.get("orientation", "") or "", depth, fn, number(row.get("fn_scatter_N"))))
    return points


def group(points):
    groups = {}
    for speed, orientation, depth, fn, scatter in points:
        groups.setdefault((round(speed, 9), orientation), []).append((depth, fn, scatter))
    return groups


def plot(studies, measured, output, svg=False, title=None, quantity="peak_fn"):
    sim = [p for s in studies for p in simulated_points(s, quantity)]
    meas = [p for m in measured for p in measured_points(m)]
    speeds = sorted({round(p[0], 9) for p in sim + meas}) or [0.0]
    fig, axes = plt.subplots(1, len(speeds), figsize=(5.0 * len(speeds), 4.2), squeeze=False,
                             constrained_layout=True)
    series = lines = 0
    for kind, points in (("sim", sim), ("meas", meas)):
        for (speed, orientation), rows in sorted(group(points).items()):
            ax = axes[0][speeds.index(speed)]
            rows.sort()
            d = np.array([r[0] for r in rows])
            f = np.array([r[1] for r in rows])
            colour, marker = COLOURS.get(orientation, "tab:purple"), MARKERS.get(orientation, "v")
            name = orientation or "no fibres"
            label = f"{name}, {'simulated' if kind == 'sim' else 'measured'}"
            face = colour if kind == "sim" else "none"
            errors = [r[2] if r[2] is not None else 0.0 for r in rows]
            if any(errors):
                artist = ax.errorbar(d, f, yerr=errors, fmt=marker, mfc=face, mec=colour, ecolor=colour,
                                     ms=7, label=label, capsize=2)
                artist[0].set_gid(f"series-{kind}-{speed:g}-{name}")
            else:
                artist = ax.scatter(d, f, marker=marker, facecolors=face, edgecolors=colour, s=45, label=label,
                                    zorder=3)
                artist.set_gid(f"series-{kind}-{speed:g}-{name}")
            series += 1
            if len(set(d)) >= 2:
                slope, intercept = np.polyfit(d, f, 1)
                xs = np.array([0.0, d.max() * 1.1])
                line, = ax.plot(xs, slope * xs + intercept, color=colour, linewidth=1.0,
                                linestyle="-" if kind == "sim" else "--")
                line.set_gid(f"fit-{kind}-{speed:g}-{name}")
                lines += 1
    for speed, ax in zip(speeds, axes[0]):
        ax.set_title(f"$v_s$ = {speed:g} m/s" if speed else "")
        ax.set_xlabel("depth of cut $d_c$ (µm)")
        ax.set_ylabel(f"{QUANTITIES[quantity]} (N)")
        ax.set_xlim(left=0)
        ax.set_ylim(bottom=0)
        ax.grid(True, alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize="small")
    if title:
        fig.suptitle(title)
    output = Path(output)
    fig.savefig(output, dpi=150)
    if svg:
        fig.savefig(output.with_suffix(".svg"))
    plt.close(fig)
    print(f"series: {series} lines: {lines} panels: {len(speeds)}")
    return series, lines


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("studies", nargs="*", help="study.csv files (simulated)")
    parser.add_argument("--measured", nargs="+", default=[], help="measured-peaks tables")
    parser.add_argument("-o", "--output", required=True, help="output PNG")
    parser.add_argument("--svg", action="store_true", help="also write an SVG next to the PNG")
    parser.add_argument("--title", help="figure title")
    parser.add_argument("--quantity", choices=sorted(QUANTITIES), default="peak_fn",
                        help="the simulated figure to plot (default: the peak F_n)")
    args = parser.parse_args(argv)
    if not args.studies and not args.measured:
        parser.error("give a study.csv or --measured")
    try:
        plot(args.studies, args.measured, args.output, args.svg, args.title, args.quantity)
    except (OSError, ValueError) as e:
        print(f"plot_study.py: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
