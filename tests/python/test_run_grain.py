#!/usr/bin/python3
"""`scribesph run` and `scribesph info` on cases with a grain, end to end through the binary:
forces.csv sampling and columns, the grain's motion, summary.json figures recomputed here from
forces.csv, the force plot, the energy table's contact work, and `info` on a full paper case checked
against numbers worked out from the case (particle count, CFL time step, steps).

Run by ctest as: /usr/bin/python3 test_run_grain.py <path-to-scribesph>.
"""
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

import numpy as np

BINARY = None
SOURCE = Path(__file__).resolve().parents[2]
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"

# A sphere of radius 6 um pressed 2 um deep into a small block of the paper's SiC matrix (JH-2),
# sliding along x at 50 m/s. 2 um start gap; the run ends after 10 um of travel, inside the 14 um
# block. The block is 12 um wide so that the sphere (4.5 um half-width at the surface) passes along
# the fixed sides without touching them (the set-up refuses a grain touching a fixed particle). A
# material that yields: an elastic block ploughed 2 spacings deep cannot relieve the stress, which
# leaves the elastic model's range at 0.12 us and stops the run (docs/robustness.md, "The elastic deep
# plough"); the matrix holds the grain's particles 0.12 spacings deep.
CASE = """
[run]
travel = "10 um"

[workpiece]
size = ["14 um", "12 um", "6 um"]
spacing = "1 um"
material = "ceramic"

[materials.ceramic]
model = "jh2"
preset = "sic_matrix"

[tool]
shape = "sphere"
radius = "6 um"
depth_of_cut = "2 um"
start_gap = "2 um"
speed = "50 m/s"
friction = 0.3

[output]
force_sample_rate = "200 MHz"
frame_interval = "0.1 us"
"""


# A shallow cut with a free back face, run.travel far past the 12 um block: the grain leaves it
# through the back face. (With the back face fixed, the default, a grain leaving through it crushes
# the last particles against the supports and the run blows up first: docs/running.md.)
LEAVING_CASE = """
[run]
travel = "1e30 um"
[workpiece]
size = ["12 um", "12 um", "8 um"]
spacing = "1 um"
material = "m"
fixed = ["bottom"]
[materials.m]
model = "elastic"
density = 3000
youngs_modulus = "200 GPa"
poisson_ratio = 0.25
[tool]
shape = "sphere"
radius = "3 um"
depth_of_cut = "1 um"
speed = "100 m/s"
friction = 0.2
[output]
frame_interval = "1 s"
"""


def read_csv(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return header, {name: data[:, i] for i, name in enumerate(header)}


class RunWithGrain(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.dir = Path(cls.tmp.name)
        (cls.dir / "case.toml").write_text(CASE)
        cls.out = cls.dir / "out"
        env = dict(os.environ, OMP_NUM_THREADS="1")
        cls.result = subprocess.run([BINARY, "run", cls.dir / "case.toml", "--out", cls.out], capture_output=True,
                                    text=True, env=env)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_run_succeeds_and_reports_forces(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        self.assertIn("peak F_n", self.result.stderr)
        self.assertNotIn("has left the workpiece", self.result.stderr)
        self.assertFalse(json.loads((self.out / "summary.json").read_text())["grain_left_workpiece"])
        # Not a terminal: the progress goes one line per 10 %, each with the grain and F_n.
        progress = [l for l in self.result.stderr.splitlines() if l.startswith("step")]
        self.assertGreaterEqual(len(progress), 5)
        self.assertLessEqual(len(progress), 12)
        self.assertTrue(all("grain x =" in l and "F_n =" in l for l in progress))

    def test_forces_csv_columns_sampling_and_motion(self):
        header, f = read_csv(self.out / "forces.csv")
        self.assertEqual(header, ["time_s", "tool_x_m", "tool_y_m", "tool_z_m", "fx_N", "fy_N", "fz_N", "fn_N", "ft_N",
                                  "penetration_m", "fn_path_N", "ft_path_N"])
        # A horizontal path along +x: the path's normal is +z and its tangent +x, the penetration the
        # depth of the reference point.
        np.testing.assert_array_equal(f["fn_path_N"], f["fn_N"])
        np.testing.assert_array_equal(f["ft_path_N"], f["ft_N"])
        np.testing.assert_array_equal(f["penetration_m"], -f["tool_z_m"])
        t = f["time_s"]
        # 10 um at 50 m/s = 0.2 us; a row at 0 and every 5 ns: 41 rows (the last may land on the end).
        end = 10e-6 / 50.0
        self.assertIn(len(t), (40, 41, 42))
        self.assertEqual(t[0], 0.0)
        # Each row is the first step at or after its sample time, within one step (~0.1 ns here).
        k = np.arange(len(t))
        self.assertTrue(np.all(t >= k * 5e-9 - 1e-21))
        self.assertTrue(np.all(t - k * 5e-9 < 0.5e-9))
        self.assertLessEqual(t[-1], end + 0.5e-9)
        # The grain moves at 50 m/s along x from x = -(2 um + sqrt(2 R d - d^2)), lowest point at z = -2 um.
        x0 = -(2e-6 + math.sqrt(2 * 6e-6 * 2e-6 - 4e-12))
        np.testing.assert_allclose(f["tool_x_m"], x0 + 50.0 * t, rtol=0, atol=1e-12)
        np.testing.assert_allclose(f["tool_z_m"], -2e-6, rtol=0, atol=1e-15)
        np.testing.assert_array_equal(f["fn_N"], f["fz_N"])
        np.testing.assert_array_equal(f["ft_N"], -f["fx_N"])
        # No force before first contact (2 um of travel = 40 ns), a pushing force after.
        self.assertTrue(np.all(f["fn_N"][t < 35e-9] == 0.0))
        self.assertGreater(f["fn_N"][-1], 0.0)
        # Sliding with friction 0.3: the tangential force resists the motion.
        self.assertGreater(f["ft_N"][-1], 0.0)

    def test_summary_figures_are_those_of_forces_csv(self):
        s = json.loads((self.out / "summary.json").read_text())
        _, f = read_csv(self.out / "forces.csv")
        self.assertEqual(s["peak_fn_N"], f["fn_N"].max())
        self.assertEqual(s["peak_ft_N"], f["ft_N"].max())
        # Window: second half of the travel from first contact (2 um) to the end (10 um): [6, 10] um.
        lo, hi = s["mean_window_travel_m"]
        self.assertAlmostEqual(hi, 10e-6, delta=0.05e-6)  # the end is the first step past 10 um
        self.assertAlmostEqual(hi, s["travel_m"], delta=1e-18)
        self.assertAlmostEqual(lo, 0.5 * (2e-6 + hi), delta=1e-18)
        travel = 50.0 * f["time_s"]
        inside = (travel >= lo) & (travel <= hi)
        self.assertGreater(inside.sum(), 15)
        self.assertAlmostEqual(s["mean_fn_N"], f["fn_N"][inside].mean(), delta=1e-12 * abs(s["mean_fn_N"]))
        self.assertAlmostEqual(s["mean_ft_N"], f["ft_N"][inside].mean(), delta=1e-12 * abs(s["mean_ft_N"]))
        self.assertAlmostEqual(s["p95_fn_N"], np.percentile(f["fn_N"][inside], 95), delta=1e-12 * abs(s["p95_fn_N"]))
        # The run lasts 0.2 us, less than the dynamometer's 1 us: every centred window holds the whole
        # history, whose mean is then the peak at 1 MHz.
        self.assertLess(f["time_s"][-1], 0.5e-6)
        self.assertAlmostEqual(s["peak_fn_1mhz_N"], f["fn_N"].mean(), delta=1e-12 * abs(s["peak_fn_1mhz_N"]))
        for key in ("particles", "steps", "wall_s", "particle_steps_per_s", "version"):
            self.assertIn(key, s)
        self.assertEqual(s["particles"], 14 * 12 * 6)

    def test_the_groove_left_behind(self):
        # groove.csv and summary.json's groove (docs/outputs.md): the sphere (radius 6 um) 2 um deep
        # leaves a groove as wide as its chord there, 2 sqrt(6^2 - 4^2) = 8.94 um, within a spacing.
        g = json.loads((self.out / "summary.json").read_text())["groove"]
        self.assertLess(abs(g["width_m"] - 2 * math.sqrt(36 - 16) * 1e-6), 1.01e-6, g)
        self.assertGreater(g["depth_m"], 1e-6)
        self.assertLess(g["depth_m"], 4e-6)
        self.assertGreater(g["area_m2"], 0.0)
        self.assertGreaterEqual(g["damaged_depth_m"], 0.0)
        rows = np.genfromtxt(self.out / "groove.csv", delimiter=",", names=True)  # empty cells: NaN
        self.assertEqual(list(rows.dtype.names), ["station", "x_m", "y_m", "across_m", "surface_depth_m",
                                                  "damaged_depth_m"])
        self.assertEqual(sorted(set(rows["station"])), [1.0, 2.0, 3.0])
        # Away from the groove the surface is the original one (the block's edge bins, |y| = 6 um).
        edge = np.abs(rows["across_m"]) > 5.9e-6
        np.testing.assert_allclose(rows["surface_depth_m"][edge], 0.0, atol=1e-12)
        # The cross-section figure: a surface per station.
        png = self.out / "groove.png"
        p = subprocess.run(["/usr/bin/python3", SOURCE / "scripts" / "plot_groove.py", self.out / "groove.csv", "-o", png],
                           capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertTrue(p.stdout.startswith("series: 3 lines: "), p.stdout)
        self.assertEqual(png.read_bytes()[:8], PNG_MAGIC)

    def test_plot_and_energy(self):
        self.assertEqual((self.out / "forces.png").read_bytes()[:8], PNG_MAGIC)
        header, e = read_csv(self.out / "energy.csv")
        self.assertIn("contact_work_J", header)
        # The grain does work on the block once in contact; the balance column is
        # K + I + spring + friction heat + eroded - W (docs/outputs.md), and it stays at its initial
        # value up to the time integration's error: within 1 % of the work done.
        for column in ("contact_spring_J", "friction_heat_J", "eroded_kinetic_J", "eroded_internal_J"):
            self.assertIn(column, header)
        work = e["contact_work_J"][-1]
        self.assertGreater(work, 0.0)
        self.assertGreater(e["contact_spring_J"][-1], 0.0)
        self.assertGreater(e["friction_heat_J"][-1], 0.0)
        np.testing.assert_allclose(e["total_J"],
                                   e["kinetic_J"] + e["internal_J"] + e["contact_spring_J"] + e["friction_heat_J"]
                                   + e["eroded_kinetic_J"] + e["eroded_internal_J"] - e["contact_work_J"],
                                   rtol=1e-12, atol=1e-30)
        drift = np.abs(e["total_J"] - e["total_J"][0]).max() / work
        print(f"energy balance: max |total - total(0)| / work = {drift:.4f}", file=sys.stderr)
        self.assertLess(drift, 0.01)


class GrainLeavesTheBlock(unittest.TestCase):
    """A run whose run.travel goes far past the block ends once the grain can meet no particle again
    (its bounding box beyond the particles by a spacing and moving away), with a message; `info`
    warns of it beforehand and gives the travel where that happens for the block at rest."""

    def test_run_stops_after_the_cut_and_info_warns(self):
        with tempfile.TemporaryDirectory() as tmp:
            d = Path(tmp)
            (d / "case.toml").write_text(LEAVING_CASE)
            env = dict(os.environ, OMP_NUM_THREADS="1")
            info = subprocess.run([BINARY, "info", d / "case.toml", "--json", "--no-sample"], capture_output=True,
                                  text=True, env=env)
            self.assertEqual(info.returncode, 0, info.stderr)
            info = json.loads(info.stdout)
            self.assertEqual(len(info["warnings"]), 1, info["warnings"])
            self.assertIn("leaves the block after", info["warnings"][0])
            leave = info["tool"]["travel_to_leave_m"]
            # The sphere (r = 3 um, its reference point its lowest point) has left when its back,
            # 3 um behind that point, is one spacing (1 um) past the last particles (x = 11.5 um).
            start_x = info["tool"]["start_m"][0]
            self.assertAlmostEqual(leave, (11.5e-6 + 1e-6 + 3e-6) - start_x, delta=1e-9)
            r = subprocess.run([BINARY, "run", d / "case.toml", "--out", d / "out", "--no-plot"], capture_output=True,
                               text=True, env=env)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("the grain has left the workpiece after", r.stderr)
            summary = json.loads((d / "out" / "summary.json").read_text())
            self.assertTrue(summary["grain_left_workpiece"])
            # Checked every 64 steps (about 0.4 um of travel here); particles pushed ahead delay it a little.
            self.assertGreaterEqual(summary["travel_m"], leave - 1e-9)
            self.assertLess(summary["travel_m"], leave + 3e-6)
            self.assertIn("peak_fn_N", summary)
            # Within the block nothing changes: the 10 um run ends at its travel, with no warning.
            (d / "short.toml").write_text(CASE)
            info = json.loads(subprocess.run([BINARY, "info", d / "short.toml", "--json", "--no-sample"],
                                             capture_output=True, text=True, env=env).stdout)
            self.assertEqual(info["warnings"], [])


class InfoOnAPaperCase(unittest.TestCase):
    def test_full_size_case_without_sample(self):
        # The uniform block (the shipped case is graded: docs/grading.md, GradedInfo in test_big_cases).
        case = SOURCE / "cases" / "paper" / "transversal_20ms_10um.toml"
        r = subprocess.run([BINARY, "info", case, "--json", "--no-sample", "--set", "workpiece.grading.levels=1"],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        info = json.loads(r.stdout)
        self.assertEqual(info["particles"], 119 * 120 * 68)
        self.assertAlmostEqual(info["fiber_ratio"], 0.611, delta=0.005)
        # CFL step with the fastest material at rest: the matrix, c = sqrt((K1 + 4G/3)/rho0).
        c = math.sqrt((220e9 + 4.0 / 3.0 * 170e9) / 3163.0)
        dt = 0.55 * 1.3e-6 / c  # the paper cases' cfl (docs/stability.md)
        self.assertAlmostEqual(info["dt_s"], dt, delta=1e-9 * dt)
        self.assertEqual(info["end_time_s"], 60e-6 / 20.0)
        self.assertEqual(info["steps"], math.ceil(3e-6 / info["dt_s"]))
        self.assertAlmostEqual(info["tool"]["velocity_m_s"][0], 20.0)
        self.assertAlmostEqual(info["tool"]["start_m"][2], -10e-6, delta=1e-15)
        self.assertAlmostEqual(info["tool"]["travel_to_block_m"], 2e-6, delta=1e-12)

    def test_demo_with_a_timed_sample(self):
        r = subprocess.run([BINARY, "info", "--sample-steps", "3", "--threads", "1"], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("estimate", r.stdout)
        self.assertIn("fibre ratio", r.stdout)


if __name__ == "__main__":
    BINARY = sys.argv.pop(1)
    unittest.main()
