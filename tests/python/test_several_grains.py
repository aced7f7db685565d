#!/usr/bin/python3
"""Several grains in one run ([[tools]], docs/grinding.md "Several grains"), through the real
`scribesph run`:

- two spheres scribing an elastic block side by side at the same speed, far apart across the
  direction of travel, each give their own single-grain run's mean F_n within 3 % (they couple only
  through the block's field), and the totals of forces.csv are the sums of the per-grain columns;
- the energy account closes with two grains as with one (summary.json's drift of the two-grain run
  within twice the larger single-grain drift and below 1 %), and the contact work is the sum of the
  grains';
- a two-grain run stopped part way and restarted from its checkpoint ends with byte-identical
  forces.csv and energy.csv;
- a grain of [[tools]] alone gives the bytes of the same grain in [tool] (the list changes nothing
  for one grain).

Run by ctest as: /usr/bin/python3 test_several_grains.py <path-to-scribesph>
"""
import csv
import json
import os
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

BINARY = None

# An elastic block 24 um wide; spheres of 3 um radius 1 um and 1.3 um deep, at y = -7 um and
# y = +7 um: 14 um apart, each groove about 5 um wide. 2 304 particles and about 2 200 steps a run.
BLOCK = """
[run]
travel = "12 um"
[solver]
viscosity_alpha = 0.5
[workpiece]
size = ["16 um", "24 um", "6 um"]
spacing = "1 um"
material = "ceramic"
fixed = ["bottom"]
[materials.ceramic]
model = "elastic"
density = 3000
youngs_modulus = "300 GPa"
poisson_ratio = 0.2
[output]
force_sample_rate = "1 GHz"
frame_interval = "1 us"
checkpoint_interval = "0.03 us"
"""

SPHERE = """shape = "sphere"
radius = "3 um"
start = ["-0.5 um", "{y} um", "-{depth} um"]
speed = "100 m/s"
friction = 0.2
"""


def grain(y, depth=1.0):
    return SPHERE.format(y=y, depth=depth)


def run(args):
    return subprocess.run([BINARY, "run", *map(str, args), "--quiet", "--no-plot"], capture_output=True, text=True,
                          env={**os.environ, "OMP_NUM_THREADS": "1"}, timeout=600)


def table(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], [[float(x) for x in r] for r in rows[1:]]


class SeveralGrains(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.dir = Path(cls.tmp.name)
        cases = {
            "both": BLOCK + "[[tools]]\n" + grain(-7) + "[[tools]]\n" + grain(7, 1.3),
            "left": BLOCK + "[tool]\n" + grain(-7),
            "right": BLOCK + "[tool]\n" + grain(7, 1.3),
            "left_in_list": BLOCK + "[[tools]]\n" + grain(-7),
        }
        cls.summary = {}
        for name, text in cases.items():
            path = cls.dir / f"{name}.toml"
            path.write_text(text)
            r = run([path, "--out", cls.dir / name])
            if r.returncode != 0:
                raise RuntimeError(f"{name}: exit {r.returncode}\n{r.stderr}")
            cls.summary[name] = json.loads((cls.dir / name / "summary.json").read_text())

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_each_grain_gives_its_own_runs_mean_force(self):
        both = self.summary["both"]
        self.assertEqual(len(both["grains"]), 2)
        for k, alone in enumerate(["left", "right"]):
            own = both["grains"][k]["mean_fn_N"]
            single = self.summary[alone]["mean_fn_N"]
            self.assertGreater(single, 0.0)
            self.assertLess(abs(own - single), 0.03 * single, f"grain {k + 1}: {own} N against {single} N alone")
        # The grains differ (1.3 against 1 um deep): a swapped or merged column would show.
        self.assertNotEqual(both["grains"][0]["mean_fn_N"], both["grains"][1]["mean_fn_N"])

    def test_totals_are_the_sums_of_the_grains_columns(self):
        header, rows = table(self.dir / "both" / "forces.csv")
        self.assertEqual(header[12:], [f"grain{k}_{c}" for k in (1, 2) for c in ("fx_N", "fy_N", "fz_N", "fn_N",
                                                                               "ft_N")])
        col = {name: i for i, name in enumerate(header)}
        touching = 0
        for r in rows:
            for axis in ("fx_N", "fy_N", "fz_N"):
                total, parts = r[col[axis]], r[col["grain1_" + axis]] + r[col["grain2_" + axis]]
                self.assertAlmostEqual(total, parts, delta=1e-12 * (1 + abs(total)))
            self.assertEqual(r[col["fn_N"]], r[col["fz_N"]])
            touching += r[col["grain1_fn_N"]] > 0 and r[col["grain2_fn_N"]] > 0
        self.assertGreater(touching, len(rows) // 2, "both grains cut through most of the run")

    def test_energy_is_accounted_with_two_grains_as_with_one(self):
        drift = {n: self.summary[n]["energy_balance"]["max_relative_drift"] for n in ("both", "left", "right")}
        self.assertTrue(self.summary["both"]["energy_balance"]["valid"])
        self.assertLess(drift["both"], 0.01)
        self.assertLess(drift["both"], 2 * max(drift["left"], drift["right"]) + 1e-6, drift)
        work = self.summary["both"]["contact_work_J"]
        grains = sum(g["contact_work_J"] for g in self.summary["both"]["grains"])
        self.assertAlmostEqual(work, grains, delta=1e-12 * abs(work))
        self.assertGreater(work, 0.0)

    def test_a_two_grain_run_restarts_bit_for_bit(self):
        steps = self.summary["both"]["steps"]
        out = self.dir / "stopped"
        r = run([self.dir / "both.toml", "--out", out, "--stop-after-steps", steps // 2])
        self.assertEqual(r.returncode, 4, r.stderr)
        r = run(["--restart", out])
        self.assertEqual(r.returncode, 0, r.stderr)
        for name in ("forces.csv", "energy.csv"):
            self.assertEqual((out / name).read_bytes(), (self.dir / "both" / name).read_bytes(), name)
        restarted = json.loads((out / "summary.json").read_text())
        self.assertEqual(restarted["grains"], self.summary["both"]["grains"])

    def test_one_grain_in_the_list_is_the_tool_grain(self):
        for name in ("forces.csv", "energy.csv"):
            self.assertEqual((self.dir / "left_in_list" / name).read_bytes(),
                             (self.dir / "left" / name).read_bytes(), name)
        self.assertNotIn("grains", self.summary["left_in_list"])


if __name__ == "__main__":
    BINARY = sys.argv.pop(1)
    unittest.main()
