#!/usr/bin/python3
"""The wheel-segment generator (scripts/wheel_segment.py, docs/grinding.md "A wheel segment"):

- from an arc-path base case it writes n [[tools]] grains: the most protruding one cuts the base
  depth, the others as much less as their seeded random heights say, on circles about the same wheel
  centre (radius and depth lowered together); grain k's start_gap is the base's plus (k - 1) spacings;
  the feed's sign follows --mode; run.travel grows by (n - 1) spacings; the same seed gives the same
  file, another seed other heights;
- `scribesph info --json` reads the result as that many grains;
- in a short run of the shipped case (at 2.5 um) the second grain, the deepest, first touches the
  block after its start_gap of travel, one grain spacing more than the first grain's;
- the shipped cases/grinding/wheel-segment.toml is what its documented command writes;
- a base that is not on the arc, or heights that lift a grain off the block, exit 2 naming the key or
  the option, writing nothing.

Run by ctest as: /usr/bin/python3 test_wheel_segment.py <path-to-scribesph>
"""
import csv
import json
import os
import subprocess
import sys
import tempfile
import tomllib
import unittest
from pathlib import Path

BINARY = None
ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "scripts" / "wheel_segment.py"
BASE = ROOT / "cases" / "grinding" / "wheel-segment-base.toml"
SHIPPED = ROOT / "cases" / "grinding" / "wheel-segment.toml"
DOCUMENTED = ["--grains", "3", "--spacing", "20 um", "--protrusion", "3 um", "--seed", "1", "--mode", "up"]


def generate(out, *options, base=BASE):
    return subprocess.run(["/usr/bin/python3", SCRIPT, base, out, *options], capture_output=True, text=True,
                          timeout=60)


class WheelSegment(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.dir = Path(cls.tmp.name)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_grains_follow_on_one_wheel_at_seeded_heights(self):
        out = self.dir / "four.toml"
        r = generate(out, "--grains", "4", "--spacing", "30 um", "--protrusion", "2 um", "--seed", "7",
                     "--mode", "down")
        self.assertEqual(r.returncode, 0, r.stderr)
        case = tomllib.loads(out.read_text())
        base = tomllib.loads(BASE.read_text())
        tools = case["tools"]
        self.assertEqual(len(tools), 4)
        self.assertNotIn("tool", case)
        depth, radius = 4e-6, 0.05
        self.assertAlmostEqual(max(t["depth_of_cut"] for t in tools), depth, delta=1e-18)
        for k, t in enumerate(tools):
            below = depth - t["depth_of_cut"]
            self.assertGreaterEqual(below, 0.0)
            self.assertLessEqual(below, 2e-6)
            self.assertAlmostEqual(radius - t["wheel_radius"], below, delta=1e-15)  # the same centre
            self.assertAlmostEqual(t["start_gap"], 2e-6 + k * 30e-6, delta=1e-18)
            self.assertEqual(t["feed"], 0.064)  # down-grinding: with the grain
            self.assertEqual(t["preset"], base["tool"]["preset"])
        self.assertEqual(len({t["depth_of_cut"] for t in tools}), 4)
        self.assertAlmostEqual(case["run"]["travel"], 40e-6 + 3 * 30e-6, delta=1e-18)
        again = self.dir / "again.toml"
        generate(again, "--grains", "4", "--spacing", "30 um", "--protrusion", "2 um", "--seed", "7", "--mode",
                 "down")
        self.assertEqual(again.read_text(), out.read_text())
        other = self.dir / "other.toml"
        generate(other, "--grains", "4", "--spacing", "30 um", "--protrusion", "2 um", "--seed", "8")
        other_case = tomllib.loads(other.read_text())
        self.assertNotEqual([t["depth_of_cut"] for t in other_case["tools"]], [t["depth_of_cut"] for t in tools])
        self.assertEqual(other_case["tools"][0]["feed"], -0.064)  # up-grinding, the default
        info = subprocess.run([BINARY, "info", out, "--no-sample", "--json"], capture_output=True, text=True,
                              timeout=120)
        self.assertEqual(info.returncode, 0, info.stderr)
        self.assertEqual(json.loads(info.stdout)["grains"], 4)

    def test_the_shipped_case_is_what_the_documented_command_writes(self):
        out = self.dir / "wheel-segment.toml"
        r = generate(out, *DOCUMENTED)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(out.read_text(), SHIPPED.read_text())

    def test_the_second_grain_arrives_one_grain_spacing_later(self):
        # At 2.5 um the shipped case's grain 1 (1.9 um deep) misses the lattice's top layer near its
        # tip; grain 2 (4 um, the deepest) starts start_gap + one grain spacing = 22 um before the
        # front face and must first touch the block where the same grain alone in [tool] does, a
        # lattice-dependent distance after its start_gap; grain 3 starts 42 um back.
        settings = ["--quiet", "--no-plot", "--set", 'run.travel="30 um"', "--set", 'output.frame_interval="1 us"',
                    "--set", 'workpiece.spacing="2.5 um"']
        text = SHIPPED.read_text()
        parts = text.split("[[tools]]")
        alone = self.dir / "grain2.toml"
        alone.write_text(parts[0] + "[tool]" + parts[2])
        first = {}
        for name, case, columns in (("segment", SHIPPED, ("grain1_fn_N", "grain2_fn_N", "grain3_fn_N")),
                                    ("alone", alone, ("fn_N",))):
            out = self.dir / name
            r = subprocess.run([BINARY, "run", case, "--out", out, *settings], capture_output=True, text=True,
                               timeout=600, env={**os.environ, "OMP_NUM_THREADS": "1"})
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(out / "forces.csv") as f:
                rows = list(csv.DictReader(f))
            for column in columns:
                touching = [float(row["time_s"]) * 40.0 for row in rows if float(row[column]) > 0]  # travel, m
                first[(name, column)] = touching[0] if touching else None
        segment, single = first[("segment", "grain2_fn_N")], first[("alone", "fn_N")]
        self.assertIsNotNone(segment)
        self.assertEqual(segment, single, first)
        self.assertGreater(segment, 22e-6 - 1e-7)
        self.assertLess(segment, 22e-6 + 2 * 2.5e-6, first)
        self.assertIsNone(first[("segment", "grain3_fn_N")], first)

    def test_bad_input_exits_2_naming_the_key_and_writes_nothing(self):
        straight = self.dir / "straight.toml"
        straight.write_text(BASE.read_text().replace('path = "arc"\n', "").replace('wheel_radius = "50 mm"\n', "")
                            .replace('feed = "-0.064 m/s"\n', ""))
        out = self.dir / "never.toml"
        r = generate(out, base=straight)
        self.assertEqual(r.returncode, 2)
        self.assertIn("tool.path", r.stderr)
        r = generate(out, "--protrusion", "10 um")
        self.assertEqual(r.returncode, 2)
        self.assertIn("--protrusion", r.stderr)
        r = generate(out, "--spacing", "-1 um")
        self.assertEqual(r.returncode, 2)
        self.assertIn("--spacing", r.stderr)
        self.assertFalse(out.exists())


if __name__ == "__main__":
    BINARY = sys.argv.pop(1)
    unittest.main()
