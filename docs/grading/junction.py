#!/usr/bin/python3
"""Where a grading run's damage starts and how the stress outside the fine box grows (docs/grading.md,
"The far-field damage starts at the front face's fixed/free junction"): for each frame of each run,
the live damaged particles near the junction of the fixed lower half and the free upper half of the
front face (x < 6 um, |z - z_j| < 3 um, |y| < 20 um), the damaged particles outside the box, the
von Mises stress outside the box (median, p95) and a strain-energy estimate there
(sum of V (s_vm^2 / 6G + p^2 / 2K), G = 180 GPa, K = 200 GPa) and the kinetic energy there
(sum of V rho |v|^2 / 2), V the volume outside the box over its particle count: indices for comparing
runs, not an energy balance.

    /usr/bin/python3 docs/grading/junction.py results/grading-seeds/uniform-seed1 ... \
        [--box 0 -15.19 -14.75 47.75 19.54 0] [--block 64 56 28]
"""
import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))
import vtu_fields  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("runs", nargs="+")
parser.add_argument("--box", type=float, nargs=6, default=[0, -15.19, -14.75, 47.75, 19.54, 0])
parser.add_argument("--block", type=float, nargs=3, default=[64, 56, 28])
a = parser.parse_args()
lo, hi = np.array(a.box[:3]), np.array(a.box[3:])
L = a.block
z_junction = -L[2] / 2
volume_out = L[0] * L[1] * L[2] - np.prod(hi - lo)
for run in a.runs:
    for frame in sorted(Path(run, "frames").glob("frame_*.vtu")):
        m = vtu_fields.load(str(frame))
        x = m.points * 1e6
        field = {k: np.asarray(m.point_data[k]) for k in ("damage", "failed", "mises", "pressure", "density")}
        v = np.asarray(m.point_data["velocity"])
        d, failed, s, p = (field[k].ravel() for k in ("damage", "failed", "mises", "pressure"))
        in_block = (x[:, 0] >= 0) & (x[:, 0] <= L[0]) & (np.abs(x[:, 1]) <= L[1] / 2) & (x[:, 2] >= -L[2]) & (x[:, 2] <= 0.5)
        live = in_block & (failed == 0)
        out = live & ~np.all((x >= lo) & (x <= hi), axis=1)
        near = live & (x[:, 0] < 6) & (np.abs(x[:, 2] - z_junction) < 3) & (np.abs(x[:, 1]) < 20)
        volume = volume_out / max(out.sum(), 1) * 1e-18
        energy = ((s[out] ** 2 / (6 * 180e9) + p[out] ** 2 / (2 * 200e9))).sum() * volume
        kinetic = 0.5 * (field["density"].ravel()[out] * (v[out] ** 2).sum(axis=1)).sum() * volume
        print(f"{Path(run).name} {frame.name}: junction damaged {(near & (d > 0)).sum()} (max D {d[near].max():.3f}); "
              f"outside the box damaged {(out & (d > 0)).sum()}, von Mises median {np.median(s[out]) / 1e9:.2f} GPa, "
              f"p95 {np.percentile(s[out], 95) / 1e9:.2f} GPa, strain-energy index {energy:.2e} J, kinetic {kinetic:.2e} J")
