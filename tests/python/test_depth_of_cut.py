#!/usr/bin/python3
"""Deeper cut, more force: studies/depth-check-quick.toml scribes the paper's 40 m/s grain 6 and 10 um
deep (three and five particles at 2 um, on a 30 um block) in each fibre orientation with failed material eroded (the
full studies/depth-check.toml, for releases, adds the fluid pairs); in each of the three pairs the
mean F_n (over the second half of the travel through the block, summary.json) of the 10 um cut must
exceed that of the 6 um cut. The paper's Fig. 5 has F_n
about linear in d_c, so the expected ratio is near 10/6; the test asks only for a rise, which a
coarse model that loses material ahead of the grain (issue 12: 0.71 N at 3 um, 0.41 N at 6 um)
fails. docs/robustness.md has the measured ratios.

Release builds only (6 runs of 3450 particles).

Run by ctest as: /usr/bin/python3 test_depth_of_cut.py <path-to-scribesph>.
"""
import sys
import tempfile
import unittest
from collections import defaultdict
from pathlib import Path

from test_robustness import SOURCE, is_release, run_study
import test_robustness


class DepthOfCut(unittest.TestCase):
    def test_mean_normal_force_rises_with_depth(self):
        if not is_release(test_robustness.BINARY):
            self.skipTest("the depth check runs in Release builds only")
        with tempfile.TemporaryDirectory() as tmp:
            code, log, rows = run_study("depth-check-quick.toml", Path(tmp) / "depth")
            self.assertEqual(code, 0, log)
            self.assertEqual(len(rows), 6)
            mean = defaultdict(dict)
            for r in rows:
                depth = round(float(r["depth_of_cut_m"]) * 1e6)
                mean[(r["orientation"], "erode")][depth] = float(r["mean_fn_N"])
            self.assertEqual(len(mean), 3)
            for (orientation, failure), f in sorted(mean.items()):
                print(f"{orientation}, {failure}: mean F_n {f[6]:.3f} N at 6 um, {f[10]:.3f} N at 10 um "
                      f"(ratio {f[10] / f[6]:.2f})", file=sys.stderr)
                self.assertGreater(f[10], f[6], f"{orientation}, {failure}")


if __name__ == "__main__":
    test_robustness.BINARY = str(Path(sys.argv[1]).resolve()) if len(sys.argv) > 1 else str(SOURCE / "build" / "scribesph")
    unittest.main(argv=sys.argv[:1] + sys.argv[2:], verbosity=2)
