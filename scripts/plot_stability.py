#!/usr/bin/python3
"""Plot the time-step stability study (bench/stability_study, docs/stability.md).

    /usr/bin/python3 scripts/plot_stability.py docs/stability/stability.csv -o docs/figures/stability.png \
        [--threshold 0.1] [--default 0.5] [--table]

One panel per group of configurations (free blocks, JH-2 impacts, grain in contact): the largest
energy gain of each run, max_t (E(t) - E(0)) / E_scale, against the CFL number; a circle for a run
that passed, a cross for one that failed (blew up, or gained more than the threshold). Gains are
clipped below at 1e-6 so that runs that only lost energy still show.

--table also prints, per configuration, a Markdown row: the measured limit (the largest CFL that
passed with every smaller one tried), the smallest failing CFL, the smallest CFL that blew up or
more than doubled its energy, and the gain of the first run at or above the default.
"""
import argparse
import csv
import collections

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FLOOR = 1e-6


def group_of(config):
    if ("press" in config or "scribe" in config) and not config.endswith("_k1"):
        return "stiffer contact (tool.stiffness_scale 4-64), 10 x 10 x 6"
    if "press" in config or "scribe" in config:
        return "grain in contact, default stiffness (10 x 10 x 6 particles)"
    if config.startswith("jh2"):
        return "JH-2 impact at 1000 m/s (8 x 8 x 8)"
    return "elastic free block, random velocities (8 x 8 x 8)"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("csv")
    parser.add_argument("-o", "--output", required=True)
    parser.add_argument("--threshold", type=float, default=0.1)
    parser.add_argument("--default", type=float, default=None, help="the default CFL number, drawn as a line")
    parser.add_argument("--table", action="store_true", help="print the per-configuration limits as Markdown")
    args = parser.parse_args()

    runs = collections.defaultdict(list)
    with open(args.csv, newline="") as f:
        for row in csv.DictReader(f):
            runs[row["config"]].append(row)

    groups = collections.OrderedDict()
    for config in runs:
        groups.setdefault(group_of(config), []).append(config)

    columns = 2 if len(groups) > 1 else 1
    rows_of_panels = (len(groups) + columns - 1) // columns
    fig, axes = plt.subplots(rows_of_panels, columns, figsize=(7.0 * columns, 4.6 * rows_of_panels), sharey=True,
                             squeeze=False)
    axes = list(axes.flat)
    for ax in axes[len(groups):]:
        ax.set_visible(False)
    for ax, (title, configs) in zip(axes, groups.items()):
        for config in configs:
            rows = sorted(runs[config], key=lambda r: float(r["cfl"]))
            cfl = [float(r["cfl"]) for r in rows]
            gain = [max(min(float(r["max_growth"]), 1.0), FLOOR) for r in rows]
            (line,) = ax.plot(cfl, gain, "-", lw=1.0, label=config)
            passed = [(c, g) for c, g, r in zip(cfl, gain, rows) if r["verdict"] == "pass"]
            failed = [(c, g) for c, g, r in zip(cfl, gain, rows) if r["verdict"] != "pass"]
            if passed:
                ax.plot(*zip(*passed), "o", color=line.get_color(), ms=4)
            if failed:
                ax.plot(*zip(*failed), "x", color=line.get_color(), ms=7, mew=1.5)
        ax.axhline(args.threshold, color="k", ls="--", lw=0.8)
        if args.default is not None:
            ax.axvline(args.default, color="grey", ls=":", lw=1.2)
        ax.set_yscale("log")
        ax.set_ylim(FLOOR * 0.7, 1.5)
        ax.set_xlabel("CFL number (dt = CFL h / (c + |v|), h = 1.3 dp)")
        ax.set_title(title, fontsize=10)
        ax.grid(True, which="major", alpha=0.3)
        ax.legend(fontsize=6, loc="lower right")
    for ax in axes[::columns]:
        ax.set_ylabel("largest energy gain / energy scale")
    fig.suptitle(
        f"10^4 steps per run; o passed, x failed (blow-up or gain > {args.threshold:g}, dashed); gains clipped to [1e-6, 1]"
        + (f"; dotted: default CFL {args.default:g}" if args.default is not None else ""),
        fontsize=10,
    )
    fig.tight_layout()
    fig.savefig(args.output, dpi=130)
    if args.table:
        print_table(runs, args.default)


def print_table(runs, default):
    print("| configuration | limit | first failing | blow-up / doubling from | gain just above the default |")
    print("|---|---|---|---|---|")
    for config, rows in runs.items():
        rows = sorted(rows, key=lambda r: float(r["cfl"]))
        limit, first_fail, hard = None, None, None
        for r in rows:
            cfl = float(r["cfl"])
            if first_fail is None:
                if r["verdict"] == "pass":
                    limit = cfl
                else:
                    first_fail = cfl
            if hard is None and (r["blew_up"] == "1" or float(r["max_growth"]) >= 0.99):
                hard = cfl
        # The sweep starts at 0.3: the gain of the first run at or above the default.
        at_default = ""
        if default is not None:
            above = [r for r in rows if float(r["cfl"]) >= default - 1e-9]
            if above:
                at_default = f'{float(above[0]["max_growth"]):.2g} (at {float(above[0]["cfl"]):g})'

        fmt = lambda x: "—" if x is None else f"{x:.4g}"  # noqa: E731
        print(f"| `{config}` | {fmt(limit)} | {fmt(first_fail)} | {fmt(hard)} | {at_default} |")


if __name__ == "__main__":
    main()
