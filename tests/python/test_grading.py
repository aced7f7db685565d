#!/usr/bin/python3
"""A graded block end to end (docs/grading.md): `scribesph run` of a small graded scribing case, its
particles fewer than the uniform block's by the layout `info` reports; a fine box too small for the
cut gives damage on the coarse level, counted in summary.json (damage_outside_fine) with a warning,
and one that covers the cut gives none; a graded run stopped half way and restarted from its
checkpoint (format 4: the smoothing lengths travel with it) ends with the same forces, byte for byte.
(The GPU backend's graded block: tests/gpu/test_device_cli.cpp.)

Run by ctest as: /usr/bin/python3 test_grading.py <path-to-scribesph>.
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

BINARY = None

# A 24 x 16 x 10 um JH-2 block at 1 um, a tetra 2 um deep scribing 8 um; two levels.
CASE = """[run]
travel = "8 um"
[workpiece]
size = ["24 um", "16 um", "10 um"]
spacing = "1 um"
material = "matrix"
[workpiece.grading]
levels = 2
{box}
[materials.matrix]
model = "jh2"
preset = "sic_matrix"
[tool]
preset = "paper_20ms"
depth_of_cut = "2 um"
[output]
frame_interval = "1 us"
"""
# The fine box of the default (the swept cut and 3 h), and one 1 um deep under the 2 um cut.
DEFAULT_BOX = ""
SHALLOW_BOX = 'fine_min = ["0 um", "-8 um", "-1 um"]\nfine_max = ["24 um", "8 um", "0 um"]\nlayers = 2'


def env():
    return {**os.environ, "OMP_NUM_THREADS": "2"}


class Grading(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = Path(self.tmp.name)

    def tearDown(self):
        self.tmp.cleanup()

    def case(self, box, name="case.toml"):
        path = self.dir / name
        path.write_text(CASE.format(box=box))
        return path

    def run_cli(self, *args):
        return subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True, env=env(), timeout=900)

    def test_the_default_box_keeps_the_damage_fine_and_a_shallow_one_does_not(self):
        case = self.case(DEFAULT_BOX)
        info = self.run_cli("info", case, "--json", "--no-sample")
        self.assertEqual(info.returncode, 0, info.stderr)
        info = json.loads(info.stdout)
        self.assertEqual(info["uniform_particles"], 24 * 16 * 10)
        self.assertLess(info["particles"], info["uniform_particles"])
        r = self.run_cli("run", case, "--out", self.dir / "default", "--quiet", "--no-plot")
        self.assertEqual(r.returncode, 0, r.stderr)
        summary = json.loads((self.dir / "default" / "summary.json").read_text())
        self.assertEqual(summary["particles"], info["particles"])
        self.assertEqual(summary["damage_outside_fine"]["damaged_by_level"], [0])
        self.assertEqual(summary["damage_outside_fine"]["max_damage_by_level"], [0.0])
        self.assertIn("damaged_at_fine_edge", summary["damage_outside_fine"])
        self.assertNotIn("coarser levels", r.stderr)
        self.assertGreater(summary["peak_fn_N"], 0.0)

        shallow = self.case(SHALLOW_BOX, "shallow.toml")
        r = self.run_cli("run", shallow, "--out", self.dir / "shallow", "--quiet", "--no-plot")
        self.assertEqual(r.returncode, 0, r.stderr)
        summary = json.loads((self.dir / "shallow" / "summary.json").read_text())
        self.assertGreater(summary["damage_outside_fine"]["damaged_by_level"][0], 0)
        most = summary["damage_outside_fine"]["max_damage_by_level"][0]
        self.assertGreater(most, 0.0)
        self.assertLessEqual(most, 1.0)
        self.assertIn(f"the largest damage {most:.3g}", r.stderr)
        self.assertGreater(summary["damage_outside_fine"]["damaged_at_fine_edge"], 0)
        self.assertIn("coarser levels of the graded block are damaged", r.stderr)
        self.assertIn("workpiece.grading.fine_min", r.stderr)

    def test_a_graded_run_restarts_bit_for_bit(self):
        case = self.case(SHALLOW_BOX)
        whole = self.dir / "whole"
        r = self.run_cli("run", case, "--out", whole, "--quiet", "--no-plot")
        self.assertEqual(r.returncode, 0, r.stderr)
        steps = json.loads((whole / "summary.json").read_text())["steps"]
        part = self.dir / "part"
        r = self.run_cli("run", case, "--out", part, "--quiet", "--no-plot", "--stop-after-steps", steps // 2)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn(f"--restart {part}", r.stderr)
        r = self.run_cli("run", "--restart", part, "--quiet", "--no-plot")
        self.assertEqual(r.returncode, 0, r.stderr)
        for table in ("forces.csv", "energy.csv"):
            self.assertEqual((whole / table).read_bytes(), (part / table).read_bytes(), table)


if __name__ == "__main__":
    BINARY = sys.argv.pop(1)
    unittest.main()
