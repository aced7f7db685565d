#!/usr/bin/python3
"""The groove a run left, as a cross-section (the paper's Fig. 4 view): from a run's groove.csv
(docs/outputs.md), the free surface across the path at each station (solid) and how deep the damage
reaches below it (dashed), against the distance across the path, z = 0 the original surface.

    plot_groove.py RUN/groove.csv -o groove.png [--svg] [--title T]

Prints "series: N lines: M panels: 1" (N surfaces, M damage lines), which the tests read; every
surface carries an SVG id "series-station-<k>", every damage line "fit-damage-<k>".

Needs /usr/bin/python3 with numpy and matplotlib (Debian python3-numpy, python3-matplotlib).
"""
import argparse
import sys
from pathlib import Path

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def plot(path, output, svg=False, title=None):
    rows = np.genfromtxt(path, delimiter=",", names=True, ndmin=1)
    if rows.size == 0:
        raise ValueError(f"{path}: no rows")
    fig, ax = plt.subplots(figsize=(6.5, 3.6), constrained_layout=True)
    series = lines = 0
    for k, colour in zip(sorted(set(rows["station"].astype(int))), ("tab:blue", "tab:orange", "tab:green")):
        r = rows[rows["station"] == k]
        r = r[np.argsort(r["across_m"])]
        w = r["across_m"] * 1e6
        x = r["x_m"][0] * 1e6
        surface, = ax.step(w, -r["surface_depth_m"] * 1e6, where="mid", color=colour, label=f"surface, x = {x:.1f} µm")
        surface.set_gid(f"series-station-{k}")
        series += 1
        damaged = r["damaged_depth_m"]
        if np.any(np.isfinite(damaged)):
            line, = ax.step(w, -damaged * 1e6, where="mid", color=colour, linestyle="--", linewidth=0.9,
                            label=f"damage D ≥ 0.5, x = {x:.1f} µm")
            line.set_gid(f"fit-damage-{k}")
            lines += 1
    ax.axhline(0.0, color="0.6", linewidth=0.6)
    ax.set_xlabel("across the groove (µm)")
    ax.set_ylabel("z (µm)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="x-small")
    if title:
        ax.set_title(title)
    output = Path(output)
    fig.savefig(output, dpi=150)
    if svg:
        fig.savefig(output.with_suffix(".svg"))
    plt.close(fig)
    print(f"series: {series} lines: {lines} panels: 1")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("groove", help="a run's groove.csv")
    parser.add_argument("-o", "--output", required=True, help="output PNG")
    parser.add_argument("--svg", action="store_true", help="also write an SVG next to the PNG")
    parser.add_argument("--title", help="figure title")
    args = parser.parse_args(argv)
    try:
        plot(args.groove, args.output, args.svg, args.title)
    except (OSError, ValueError) as e:
        print(f"plot_groove.py: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
