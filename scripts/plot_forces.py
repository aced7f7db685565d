#!/usr/bin/python3
"""Plot the force on the grain from one or more forces.csv files.

    plot_forces.py forces.csv [more.csv ...] -o out.png [--labels A B ...] [--x travel|time] [--svg]
                   [--mean-window UM]

Two panels sharing the x axis: the normal force F_n (fn_N, the workpiece pushing the grain up) and the
tangential force F_t (ft_N, along the direction of travel, resisting it). The x axis is the grain's
travel in micrometres (distance of the grain's reference point from where it was in the file's first
row) or the simulated time in microseconds. A file with only its header (a run that has not sampled
yet) is drawn as an empty series and noted in the legend, not refused. A run of several grains
([[tools]]: columns grain<k>_fn_N, grain<k>_ft_N) shows the total and, dashed, each grain's own force
(its running mean, or the samples with `--mean-window 0`).

The sampled force of a brittle cut rises and falls as the material ahead of the grain loads, fails
and is cleared; over it, a thicker line shows its running mean over `--mean-window` micrometres of
travel (default 5 µm; 0 leaves it out): the mean of the samples within half a window either side,
over the part of the window inside the record. It is what a dynamometer, whose bandwidth is far
below the simulation's 100 MHz sampling, would show.

Needs /usr/bin/python3 with numpy and matplotlib (Debian python3-numpy, python3-matplotlib).
"""
import argparse
import sys
from pathlib import Path

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after choosing the backend)

REQUIRED = ("time_s", "tool_x_m", "tool_y_m", "tool_z_m", "fn_N", "ft_N")


def read_forces(path):
    """The columns of a forces.csv as a dict of 1-D float arrays (empty arrays for a header only)."""
    with open(path, newline="") as f:
        header = f.readline().strip().split(",")
        missing = [c for c in REQUIRED if c not in header]
        if missing:
            raise ValueError(f"{path}: not a forces.csv, missing columns {', '.join(missing)}")
        rows = [line.split(",") for line in f if line.strip()]
    # A torn last line (a run killed while writing) has fewer cells; leave it out.
    rows = [r for r in rows if len(r) == len(header)]
    data = np.array(rows, dtype=float).reshape(len(rows), len(header))
    return {name: data[:, i] for i, name in enumerate(header)}


def grain_numbers(columns):
    """The grains k with their own columns (a run of several grains), in order; none for one grain."""
    k, found = 1, []
    while f"grain{k}_fn_N" in columns and f"grain{k}_ft_N" in columns:
        found.append(k)
        k += 1
    return found


def x_values(columns, kind):
    if kind == "time":
        return columns["time_s"] * 1e6, "time (µs)"
    position = np.stack([columns["tool_x_m"], columns["tool_y_m"], columns["tool_z_m"]], axis=1)
    travel = np.linalg.norm(position - position[:1], axis=1) if len(position) else position[:, 0]
    return travel * 1e6, "grain travel (µm)"


def running_mean(travel_um, values, window_um):
    """Mean of `values` over the samples whose travel lies within window_um / 2 of each sample's."""
    if window_um <= 0 or len(values) == 0:
        return None
    cumulative = np.concatenate(([0.0], np.cumsum(values)))
    low = np.searchsorted(travel_um, travel_um - 0.5 * window_um, side="left")
    high = np.searchsorted(travel_um, travel_um + 0.5 * window_um, side="right")
    return (cumulative[high] - cumulative[low]) / (high - low)


def plot(files, output, labels=None, x_kind="travel", svg=False, title=None, mean_window_um=5.0):
    labels = labels or [Path(f).parent.name or Path(f).stem for f in files]
    if len(labels) != len(files):
        raise ValueError(f"{len(labels)} labels for {len(files)} files")
    fig, (ax_n, ax_t) = plt.subplots(2, 1, sharex=True, figsize=(7.5, 6.0), constrained_layout=True)
    x_label = None
    for path, label in zip(files, labels):
        columns = read_forces(path)
        x, x_label = x_values(columns, x_kind)
        if len(x) == 0:
            label += " (no samples yet)"
        else:
            label += f" (peak F_n {columns['fn_N'].max():.3g} N)"
        travel_um = x if x_kind == "travel" else x_values(columns, "travel")[0]
        mean_n = running_mean(travel_um, columns["fn_N"], mean_window_um)
        mean_t = running_mean(travel_um, columns["ft_N"], mean_window_um)
        faint = {"linewidth": 0.8, "alpha": 0.45} if mean_n is not None else {"linewidth": 1.0}
        line, = ax_n.plot(x, columns["fn_N"], label=label, **faint)
        ax_t.plot(x, columns["ft_N"], color=line.get_color(), **faint)
        if mean_n is not None:
            mean_label = f"running mean over {mean_window_um:g} µm of travel" if len(files) == 1 else None
            ax_n.plot(x, mean_n, color=line.get_color(), linewidth=2.0, label=mean_label)
            ax_t.plot(x, mean_t, color=line.get_color(), linewidth=2.0)
        for k in grain_numbers(columns):
            fn, ft = columns[f"grain{k}_fn_N"], columns[f"grain{k}_ft_N"]
            own_n = running_mean(travel_um, fn, mean_window_um)
            own_t = running_mean(travel_um, ft, mean_window_um)
            prefix = f"{label.split(' (')[0]}: " if len(files) > 1 else ""
            own, = ax_n.plot(x, fn if own_n is None else own_n, linestyle="--", linewidth=1.2,
                             label=f"{prefix}grain {k} (peak F_n {fn.max() if len(fn) else 0:.3g} N)")
            ax_t.plot(x, ft if own_t is None else own_t, linestyle="--", linewidth=1.2, color=own.get_color())
    ax_n.set_ylabel("normal force $F_n$ (N)")
    ax_t.set_ylabel("tangential force $F_t$ (N)")
    ax_t.set_xlabel(x_label or ("time (µs)" if x_kind == "time" else "grain travel (µm)"))
    for ax in (ax_n, ax_t):
        ax.grid(True, alpha=0.3)
    ax_n.legend(fontsize="small")
    ax_n.set_title(title or "Force on the grain")
    output = Path(output)
    fig.savefig(output, dpi=150)
    if svg:
        fig.savefig(output.with_suffix(".svg"))
    plt.close(fig)
    return output


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("files", nargs="+", help="forces.csv files")
    parser.add_argument("-o", "--output", required=True, help="output PNG")
    parser.add_argument("--labels", nargs="+", help="one legend label per file (default: folder name)")
    parser.add_argument("--x", choices=("travel", "time"), default="travel", help="x axis")
    parser.add_argument("--svg", action="store_true", help="also write an SVG next to the PNG")
    parser.add_argument("--title", help="plot title")
    parser.add_argument("--mean-window", type=float, default=5.0, metavar="UM",
                        help="running mean over this many micrometres of travel (default 5; 0: none)")
    args = parser.parse_args(argv)
    if not (args.mean_window >= 0.0):
        parser.error("--mean-window must be >= 0")
    try:
        plot(args.files, args.output, args.labels, args.x, args.svg, args.title, args.mean_window)
    except (OSError, ValueError) as e:
        print(f"plot_forces.py: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
