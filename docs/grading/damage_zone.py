#!/usr/bin/python3
"""Where the damage of a grading study's runs lies at the end (docs/grading.md, "Damage stays fine"):
for each run, the live particles in the block with damage D > 0, how many of them lie outside a box
(the graded runs' fine box by default), and how many fine-box particles near the box's inner faces
are damaged. Reads the last frame of each run with scripts/vtu_fields.py (meshio).

    /usr/bin/python3 docs/grading/damage_zone.py results/grading-seeds \
        [--box 0 -15.19 -14.75 47.75 19.54 0] [--block 64 56 28]
"""
import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))
import vtu_fields  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("study")
parser.add_argument("--box", type=float, nargs=6, default=[0, -15.19, -14.75, 47.75, 19.54, 0],
                    help="lo x y z, hi x y z in um (default: grading-seeds' fine box, margin 6 h)")
parser.add_argument("--block", type=float, nargs=3, default=[64, 56, 28], help="block size in um")
a = parser.parse_args()
lo, hi = np.array(a.box[:3]), np.array(a.box[3:])
for run in sorted(p.parent for p in Path(a.study).glob("*/frames.pvd")):
    frame = sorted((run / "frames").glob("frame_*.vtu"))[-1]
    m = vtu_fields.load(str(frame))
    x = m.points * 1e6
    damage = np.asarray(m.point_data["damage"]).ravel()
    failed = np.asarray(m.point_data["failed"]).ravel()
    in_block = (x[:, 0] >= 0) & (x[:, 0] <= a.block[0]) & (np.abs(x[:, 1]) <= a.block[1] / 2) & \
               (x[:, 2] >= -a.block[2]) & (x[:, 2] <= 0.5)
    live = in_block & (failed == 0)
    inside = np.all((x >= lo) & (x <= hi), axis=1)
    damaged = live & (damage > 0)
    out = damaged & ~inside
    # Distance from the box's faces inside the block (not the top z = 0, not the front x = 0).
    to_face = np.minimum.reduce([hi[0] - x[:, 0], x[:, 1] - lo[1], hi[1] - x[:, 1], x[:, 2] - lo[2]])
    edge = live & inside & (to_face < 2.5)
    text = (f"{run.name}: {frame.name}, {live.sum()} live particles, {(failed != 0).sum()} failed; damaged {damaged.sum()}, "
            f"outside the box {out.sum()} (D > 0.1: {(out & (damage > 0.1)).sum()}); within 2.5 um of the box's inner "
            f"faces {edge.sum()}, damaged {(edge & (damage > 0)).sum()}")
    if out.any():
        xo = x[out]
        text += (f"; the damage outside reaches x {xo[:, 0].min():.1f} .. {xo[:, 0].max():.1f}, "
                 f"y {xo[:, 1].min():.1f} .. {xo[:, 1].max():.1f}, z down to {xo[:, 2].min():.1f} um, mean D {damage[out].mean():.3f}")
    print(text)
