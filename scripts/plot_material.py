#!/usr/bin/python3
"""Plot a `scribesph material` CSV: the pressure against the volumetric strain, the von Mises stress
against the pressure (with the JH-2 intact and fractured strength curves when the material is JH-2),
and the damage against the path's strain.

    /usr/bin/python3 scripts/plot_material.py RESULT.csv PLOT.png [--preset sic_matrix]

The strength curves need the JH-2 parameters, which the CSV does not hold: the plot shows the
`strength_Pa` column (the strength the model used at each row) and, when --preset is given, the
intact and fractured surfaces of that Table 1 preset. Writes to a temporary file and renames it, so
no half-written PNG is left behind.
"""
import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# Li et al. (scribing paper) Table 1; the same values as the presets in src/material/jh2.cpp.
PRESETS = {
    "sic_matrix": dict(A=0.96, B=0.35, N=0.65, M=1.0, SFMAX=0.132, HEL=11.7e9, PHEL=7.0e9, T=0.75e9),
    "sic_fiber": dict(A=0.96, B=0.35, N=0.65, M=1.0, SFMAX=0.132, HEL=11.7e9, PHEL=7.0e9, T=3.0e9),
}


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"plot_material.py: {path}: no rows")
    return {key: [float(r[key]) for r in rows] for key in rows[0]}


def surfaces(p, pressures):
    """Quasi-static (R = 1) intact and fractured strengths in Pa at the given pressures."""
    sigma_hel = 1.5 * (p["HEL"] - p["PHEL"])
    intact, fractured = [], []
    for pr in pressures:
        ps, ts = pr / p["PHEL"], p["T"] / p["PHEL"]
        intact.append(sigma_hel * p["A"] * (ps + ts) ** p["N"] if ps + ts > 0 else 0.0)
        fractured.append(sigma_hel * min(p["B"] * ps ** p["M"], p["SFMAX"]) if ps > 0 else 0.0)
    return intact, fractured


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv")
    ap.add_argument("png")
    ap.add_argument("--preset", choices=sorted(PRESETS), help="draw this JH-2 preset's strength surfaces")
    args = ap.parse_args()

    d = read(args.csv)
    rho0 = d["density_kg_m3"][0]
    # Volumetric (logarithmic) strain, negative in compression: ln(rho0 / rho) = tr(d) t.
    volumetric = [math.log(rho0 / r) for r in d["density_kg_m3"]]
    gpa = 1e-9

    fig, ax = plt.subplots(1, 3, figsize=(15, 4.5))
    ax[0].plot(volumetric, [p * gpa for p in d["pressure_Pa"]], "-", lw=1.5)
    ax[0].set_xlabel("volumetric strain ln(ρ0/ρ)")
    ax[0].set_ylabel("pressure P (GPa)")
    ax[0].set_title("pressure")

    pressures = [p * gpa for p in d["pressure_Pa"]]
    ax[1].plot(pressures, [m * gpa for m in d["mises_Pa"]], "-", lw=1.5, label="path (von Mises)")
    finite = [(p, s * gpa) for p, s in zip(pressures, d["strength_Pa"]) if math.isfinite(s)]
    if finite:
        ax[1].plot([f[0] for f in finite], [f[1] for f in finite], ":", lw=1.2, label="strength used σ_y")
    if args.preset:
        pmax = max(max(d["pressure_Pa"]), 1e9)
        grid = [-PRESETS[args.preset]["T"] + i * (pmax + PRESETS[args.preset]["T"]) / 200 for i in range(201)]
        intact, fractured = surfaces(PRESETS[args.preset], grid)
        ax[1].plot([g * gpa for g in grid], [s * gpa for s in intact], "--", label="intact (R = 1)")
        ax[1].plot([g * gpa for g in grid], [s * gpa for s in fractured], "-.", label="fractured (R = 1)")
    ax[1].set_xlabel("pressure P (GPa)")
    ax[1].set_ylabel("von Mises stress (GPa)")
    ax[1].set_title("equivalent stress and strength")
    ax[1].legend(fontsize=8)

    ax[2].plot(d["strain"], d["damage"], "-", lw=1.5, label="damage D")
    ax[2].plot(d["strain"], d["failed"], ":", lw=1.0, label="failed")
    ax[2].set_xlabel("path strain")
    ax[2].set_ylabel("damage")
    ax[2].set_ylim(-0.05, 1.05)
    ax[2].set_title("damage")
    ax[2].legend(fontsize=8)

    fig.suptitle(os.path.basename(args.csv))
    fig.tight_layout()
    tmp = args.png + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, args.png)


if __name__ == "__main__":
    main()
