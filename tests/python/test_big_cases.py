#!/usr/bin/python3
"""Memory first (issue 17): cases too big for the machine are refused by `scribesph run` at once and
described by `scribesph info` in seconds, without building them; the run's memory estimate against
the peak resident memory of a run that fits.

The big case is the built-in demo at 0.02 um: 2000 x 1500 x 1000 = 3e9 particles, about 3.8 TB.
The counts info reports are checked against closed forms (the lattice, the fibre share of
transversal 15 um fibres at 17 um pitch, the faces), not against the program's own output.

Run by ctest as: /usr/bin/python3 test_big_cases.py <path-to-scribesph>.
"""
import json
import math
import resource
import subprocess
import sys
import tempfile
import time
import unittest
from pathlib import Path

BINARY = None
BIG = ["--set", 'workpiece.spacing="0.02 um"']


def child_peak_rss_bytes(before):
    """Peak resident memory of the children waited for since `before` (ru_maxrss is in kB on Linux)."""
    after = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    return max(after, before) * 1024


class BigCases(unittest.TestCase):
    def test_run_refuses_a_case_beyond_the_memory_within_5_s(self):
        with tempfile.TemporaryDirectory() as tmp:
            out = Path(tmp) / "out"
            start = time.monotonic()
            r = subprocess.run([BINARY, "run", *BIG, "--out", str(out)], capture_output=True, text=True, timeout=60)
            elapsed = time.monotonic() - start
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertLess(elapsed, 5.0)
            lines = r.stderr.strip().splitlines()
            self.assertEqual(len(lines), 1, r.stderr)
            self.assertIn("workpiece.spacing", lines[0])
            self.assertIn("3e+09 particles", lines[0])
            self.assertIn("available", lines[0])
            self.assertIn("--force", lines[0])
            self.assertFalse(out.exists(), "a refused run wrote its output folder")

    def test_info_describes_it_within_30_s_in_200_MB(self):
        before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
        start = time.monotonic()
        r = subprocess.run([BINARY, "info", *BIG, "--json"], capture_output=True, text=True, timeout=120)
        elapsed = time.monotonic() - start
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertLess(elapsed, 30.0)
        # RUSAGE_CHILDREN keeps the largest child of this process: unittest runs this test first.
        self.assertLess(child_peak_rss_bytes(before), 200e6)
        info = json.loads(r.stdout)
        self.assertEqual(info["lattice"], [2000, 1500, 1000])
        self.assertEqual(info["particles"], 3_000_000_000)
        self.assertTrue(info["counts_exact"])
        # Transversal fibres: the cross-section (x, z) is 2000 x 1000 points; 15 um fibres at 17 um
        # pitch cover pi 7.5^2 / 17^2 = 61.1 % of whole cells, and the 40 x 20 um section holds whole
        # cells only in part, so the share is between 55 % and 65 %.
        fiber = info["particles_per_material"]["fiber"]
        self.assertGreater(fiber / 3e9, 0.55)
        self.assertLess(fiber / 3e9, 0.65)
        self.assertEqual(fiber + info["particles_per_material"]["matrix"], 3_000_000_000)
        self.assertEqual(info["face_groups"]["top"], 2000 * 1500)
        self.assertEqual(info["face_groups"]["front_lower_half"], 1500 * 500)  # 2k + 1 < 1000: k = 0 .. 499
        # Fixed: bottom, back, left, right, front_lower_half. Not fixed: i in 1..nx-2, j in 1..ny-2,
        # k in 1..nz-1, and on the front (i = 0) the upper half k >= 500.
        nx, ny, nz = 2000, 1500, 1000
        fixed = nx * ny * nz - (nx - 2) * (ny - 2) * (nz - 1) - (ny - 2) * 500
        self.assertEqual(info["fixed_particles"], fixed)
        self.assertFalse(info["memory"]["fits"])
        self.assertGreater(info["estimated_memory_bytes"], 3e9 * 500)

    def test_the_estimate_bounds_the_peak_memory_of_a_run(self):
        with tempfile.TemporaryDirectory() as tmp:
            case = ["--set", 'workpiece.spacing="0.7 um"', "--set", 'run.end_time="0.5 ns"']
            info = json.loads(subprocess.run([BINARY, "info", *case, "--json", "--no-sample"], capture_output=True,
                                             text=True, check=True).stdout)
            self.assertEqual(info["particles"], 57 * 42 * 28)
            before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
            r = subprocess.run([BINARY, "run", *case, "--out", str(Path(tmp) / "out"), "--quiet", "--no-plot",
                                "--threads", "2"], capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            peak = child_peak_rss_bytes(before)
            estimate = info["estimated_memory_bytes"]
            self.assertGreaterEqual(estimate, peak, f"estimate {estimate:.4g} B below the run's peak {peak:.4g} B")
            self.assertLess(estimate, 1.35 * peak, f"estimate {estimate:.4g} B far above the run's peak {peak:.4g} B")


class GradedInfo(unittest.TestCase):
    """`info` of a graded block (docs/grading.md): the particles by level, finest first, add up to
    the model's; levels = 1 is the uniform block; the uniform count is the lattice's closed form."""

    def info(self, *sets):
        args = [BINARY, "info", "cases/paper/normal_20ms_10um.toml", "--no-sample", "--json"]
        for s in sets:
            args += ["--set", s]
        r = subprocess.run(args, capture_output=True, text=True, timeout=120, cwd=Path(__file__).resolve().parents[2])
        self.assertEqual(r.returncode, 0, r.stderr)
        return json.loads(r.stdout)

    def test_particles_by_level(self):
        uniform = self.info("workpiece.grading.levels=1")
        self.assertEqual(uniform["levels"], 1)
        self.assertEqual(uniform["particles_by_level"], [119 * 120 * 68])
        graded = self.info()  # the paper cases are graded: 3 levels, an 8 um margin
        self.assertEqual(graded["levels"], 3)
        self.assertEqual(len(graded["particles_by_level"]), 3)
        self.assertEqual(sum(graded["particles_by_level"]), graded["particles"])
        self.assertEqual(graded["uniform_particles"], 119 * 120 * 68)
        self.assertLess(graded["particles"], uniform["particles"] / 8)
        # The fine box covers the cut: 2 um before the block to 60 um of travel, 10 um deep.
        (lo, hi) = graded["fine_box_m"]
        self.assertEqual(lo[0], 0.0)
        self.assertGreater(hi[0], 58e-6)
        self.assertLess(lo[2], -10e-6)
        self.assertEqual(hi[2], 0.0)
        # The fine level holds at least the fine box's lattice points.
        cells = [round((h - l) / 1e-6) for l, h in zip(lo, hi)]
        self.assertGreaterEqual(graded["particles_by_level"][0], 0.9 * cells[0] * cells[1] * cells[2])
        # The counts are the graded block's: the 2 um level resolves the 15 um fibres at 17 um pitch
        # (2 um of matrix between them), the 4 um level carries the homogenised material.
        materials = graded["particles_per_material"]
        self.assertEqual(sum(materials.values()), graded["particles"])
        self.assertEqual(graded["resolved_levels"], 2)
        self.assertEqual(materials["matrix+fiber"], graded["particles_by_level"][2])
        self.assertGreater(materials["fiber"], 0.5 * (graded["particles_by_level"][0] + graded["particles_by_level"][1]))
        self.assertLess(graded["memory"]["solver_bytes"], uniform["memory"]["solver_bytes"] / 8)


if __name__ == "__main__":
    BINARY = sys.argv.pop(1)
    unittest.main()
