#!/usr/bin/python3
"""A pass continued on the end state of another run (`output.final_state`, `run --continue-from`,
docs/grinding.md), through the real `scribesph run`:

- with no grain, a block ringing from an initial velocity region, run for n1 steps with
  final_state = true and continued for n2 more, ends with the particle arrays, byte for byte, of one
  run stopped after n1 + n2 steps (the continued pass carries dt and the neighbour lists over);
- a second grain pass on the groove of the first: the first pass's eroded particles stay eroded,
  its damage stays, the second pass's energy account starts from the inherited state
  (summary.json's drift as small as a fresh run's), summary.json names the run it continued;
- a case that differs outside [tool], [run], [output] and [continue] is refused, naming the key and
  both values, as is a folder without final_state.bin; nothing is written;
- [continue]: groove_offset moves the second pass across the groove by a fraction of the first
  groove's measured width (or of groove_width), written into the resolved case; drop_debris stops the
  first pass's eroded particles and records them; relax_time damps the inherited ringing before the
  pass's clock starts; a fresh run with [continue] is refused;
- a study's `[[variant]] continue_from`: the source runs first with final_state forced on, the
  continued variant starts from its folder, a second `scribesph study` runs nothing again; a
  continue_from naming no earlier variant, or a continued case on another workpiece, is refused
  before anything runs.

Run by ctest as: /usr/bin/python3 test_continue.py <path-to-scribesph>
"""
import json
import os
import struct
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

BINARY = None

# An elastic block, one end moving: waves that reflect and ring; no grain. About 100 steps per 0.01 us.
RINGING = """
[run]
end_time = "{end}"
[workpiece]
size = ["8 um", "6 um", "5 um"]
spacing = "1 um"
material = "ceramic"
fixed = ["bottom"]
[[workpiece.velocity_region]]
min = ["0 um", "-3 um", "-5 um"]
max = ["2 um", "3 um", "0 um"]
velocity = [40, 5, -10]
[materials.ceramic]
model = "elastic"
density = 3000
youngs_modulus = "300 GPa"
poisson_ratio = 0.2
[output]
frame_interval = "1 us"
final_state = true
"""

# A JH-2 block scribed by a sphere that erodes what it breaks, then a second pass along the same line.
SCRIBED = """
[run]
travel = "8 um"
[solver]
failure = "erode"
[workpiece]
size = ["12 um", "10 um", "6 um"]
spacing = "1 um"
material = "matrix"
[materials.matrix]
model = "jh2"
preset = "sic_matrix"
[tool]
shape = "sphere"
radius = "3 um"
depth_of_cut = "{depth}"
start_gap = "0.5 um"
speed = "100 m/s"
friction = 0.2
[output]
frame_interval = "1 us"
final_state = true
"""


def run(args, **kw):
    return subprocess.run([BINARY, "run", *map(str, args), "--quiet", "--no-plot"], capture_output=True, text=True,
                          env={**os.environ, "OMP_NUM_THREADS": "1"}, timeout=600, **kw)


def blocks(path):
    """The payload blocks of a checkpoint file (io/checkpoint.hpp): tag -> bytes."""
    data = Path(path).read_bytes()
    assert data[:8] == b"SCRSPHCK", path
    version_length = struct.unpack_from("<I", data, 24)[0]
    at, end = 32 + version_length, len(data) - 24
    out = {}
    while at < end:
        tag = data[at:at + 4].decode()
        length = struct.unpack_from("<Q", data, at + 4)[0]
        out[tag] = data[at + 12:at + 12 + length]
        at += 12 + length
    return out


class ContinuedPass(unittest.TestCase):
    def test_no_contact_continues_the_bits_of_one_run(self):
        with tempfile.TemporaryDirectory() as tmp:
            d = Path(tmp)
            (d / "first.toml").write_text(RINGING.format(end="0.01 us"))
            (d / "second.toml").write_text(RINGING.format(end="0.015 us"))
            r = run([d / "first.toml", "--out", d / "first"])
            self.assertEqual(r.returncode, 0, r.stderr)
            r = run([d / "second.toml", "--out", d / "second", "--continue-from", d / "first"])
            self.assertEqual(r.returncode, 0, r.stderr)
            n1 = json.loads((d / "first" / "summary.json").read_text())["steps"]
            second = json.loads((d / "second" / "summary.json").read_text())
            n2 = second["steps"]
            self.assertGreater(n1, 50)
            self.assertGreater(n2, 50)
            self.assertEqual(Path(second["continued_from"]), d / "first")
            (d / "whole.toml").write_text(RINGING.format(end="1 us"))
            r = run([d / "whole.toml", "--out", d / "whole", "--stop-after-steps", n1 + n2])
            self.assertEqual(r.returncode, 4, r.stderr)  # interrupted, with its checkpoint
            continued = blocks(d / "second" / "final_state.bin")
            whole = blocks(d / "whole" / "checkpoint.bin")
            self.assertEqual(continued["PART"], whole["PART"])
            # The clock is the pass's own: t, steps differ; the particles do not.
            self.assertNotEqual(continued["SOLV"], whole["SOLV"])

    def test_a_second_pass_cuts_the_damaged_workpiece(self):
        with tempfile.TemporaryDirectory() as tmp:
            d = Path(tmp)
            (d / "first.toml").write_text(SCRIBED.format(depth="1.5 um"))
            (d / "second.toml").write_text(SCRIBED.format(depth="2 um"))
            self.assertEqual(run([d / "first.toml", "--out", d / "first"]).returncode, 0)
            r = run([d / "second.toml", "--out", d / "second", "--continue-from", d / "first"])
            self.assertEqual(r.returncode, 0, r.stderr)
            first = json.loads((d / "first" / "summary.json").read_text())
            second = json.loads((d / "second" / "summary.json").read_text())
            self.assertIsNone(first["continued_from"])
            self.assertEqual(Path(second["continued_from"]), d / "first")
            self.assertGreater(second["peak_fn_N"], 0.0)
            # The energy account of the second pass closes as the first's does.
            self.assertLess(second["energy_balance"]["max_relative_drift"],
                            max(2.0 * first["energy_balance"]["max_relative_drift"], 0.02))
            # What the first pass broke is still broken when the second starts (its first frame).
            sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))
            import vtu_fields
            end_of_first = vtu_fields.load(vtu_fields.pvd_frames(d / "first" / "frames.pvd")[-1][1]).point_data
            start_of_second = vtu_fields.load(vtu_fields.pvd_frames(d / "second" / "frames.pvd")[0][1]).point_data
            self.assertGreater(end_of_first["failed"].sum(), 0, "the first pass broke nothing: cut deeper")
            self.assertEqual(end_of_first["failed"].tolist(), start_of_second["failed"].tolist())
            self.assertEqual(end_of_first["damage"].tolist(), start_of_second["damage"].tolist())

    def test_another_workpiece_or_no_final_state_is_refused(self):
        with tempfile.TemporaryDirectory() as tmp:
            d = Path(tmp)
            (d / "first.toml").write_text(RINGING.format(end="0.002 us"))
            self.assertEqual(run([d / "first.toml", "--out", d / "first"]).returncode, 0)
            (d / "finer.toml").write_text(RINGING.format(end="0.002 us").replace('spacing = "1 um"',
                                                                                   'spacing = "0.5 um"'))
            r = run([d / "finer.toml", "--out", d / "finer", "--continue-from", d / "first"])
            self.assertEqual(r.returncode, 2)
            self.assertIn("workpiece.spacing", r.stderr)
            self.assertIn("changes only [tool], [run], [output] and [continue]", r.stderr)
            self.assertFalse((d / "finer").exists())
            (d / "first" / "final_state.bin").unlink()
            r = run([d / "first.toml", "--out", d / "again", "--continue-from", d / "first"])
            self.assertEqual(r.returncode, 2)
            self.assertIn("no final_state.bin", r.stderr)
            self.assertFalse((d / "again").exists())


def forces(path):
    """forces.csv as a dict of column -> list of floats."""
    lines = Path(path).read_text().splitlines()
    names = lines[0].split(",")
    rows = [[float(v) for v in line.split(",")] for line in lines[1:]]
    return {n: [r[k] for r in rows] for k, n in enumerate(names)}


def study(args, cwd):
    """`scribesph study` in `cwd` (a study's output folder is relative to the current folder)."""
    return subprocess.run([BINARY, "study", *map(str, args)], capture_output=True, text=True, cwd=cwd,
                          env={**os.environ, "OMP_NUM_THREADS": "1"}, timeout=600)


class BetweenThePasses(unittest.TestCase):
    """[continue]: where the second pass cuts, and what happens to the first pass's debris."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.d = Path(cls.tmp.name)
        (cls.d / "first.toml").write_text(SCRIBED.format(depth="1.5 um"))
        r = run([cls.d / "first.toml", "--out", cls.d / "first"])
        assert r.returncode == 0, r.stderr
        cls.first = json.loads((cls.d / "first" / "summary.json").read_text())

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def second(self, name, continue_table):
        (self.d / f"{name}.toml").write_text(SCRIBED.format(depth="1.5 um") + continue_table)
        r = run([self.d / f"{name}.toml", "--out", self.d / name, "--continue-from", self.d / "first"])
        self.assertEqual(r.returncode, 0, r.stderr)
        return json.loads((self.d / name / "summary.json").read_text())

    def test_groove_offset_counts_in_the_measured_width(self):
        width = self.first["groove"]["width_m"]
        self.assertGreater(width, 2e-6)
        s = self.second("beside", "[continue]\ngroove_offset = 0.5\n")
        self.assertAlmostEqual(s["continuation"]["lateral_shift_m"], 0.5 * width, delta=1e-15)
        y_first = forces(self.d / "first" / "forces.csv")["tool_y_m"][0]
        y_second = forces(self.d / "beside" / "forces.csv")["tool_y_m"][0]
        self.assertAlmostEqual(y_second - y_first, 0.5 * width, delta=1e-12)
        # The resolved case keeps the width, so that the pass placed again (a restart) cuts alike.
        self.assertIn("groove_width", (self.d / "beside" / "case.toml").read_text())
        self.assertEqual(s["continuation"]["first_case_hash"], self.first["case_hash"])
        self.assertIsNone(s["continuation"]["debris"])

    def test_groove_offset_in_a_given_width(self):
        s = self.second("given", "[continue]\ngroove_offset = 1\ngroove_width = \"2 um\"\n")
        self.assertAlmostEqual(s["continuation"]["lateral_shift_m"], 2e-6, delta=1e-15)
        self.assertAlmostEqual(forces(self.d / "given" / "forces.csv")["tool_y_m"][0], 2e-6, delta=1e-12)

    def test_drop_debris_stops_the_eroded_particles(self):
        sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))
        import vtu_fields
        s = self.second("dropped", "[continue]\ndrop_debris = true\n")
        end_of_first = vtu_fields.load(vtu_fields.pvd_frames(self.d / "first" / "frames.pvd")[-1][1]).point_data
        start = vtu_fields.load(vtu_fields.pvd_frames(self.d / "dropped" / "frames.pvd")[0][1]).point_data
        eroded = end_of_first["failed"].ravel() > 0
        self.assertGreater(eroded.sum(), 0)
        debris = s["continuation"]["debris"]
        self.assertEqual(debris["count"], int(eroded.sum()))
        self.assertGreater(debris["mass_kg"], 0.0)
        self.assertGreater(debris["kinetic_energy_J"], 0.0)
        speed = (start["velocity"].reshape(-1, 3) ** 2).sum(axis=1) ** 0.5
        self.assertEqual(float(speed[eroded].max()), 0.0)

    def test_relax_time_damps_the_inherited_ringing(self):
        # Velocity damping with time constant tau = relax_time / 5 takes a ringing elastic field's
        # mechanical energy down as exp(-t / tau) on average over its cycles (the block's lowest modes,
        # near 2e9 rad/s here, are underdamped at 1 / tau = 2.5e8 /s): exp(-5) = 0.7 % after relax_time;
        # the kinetic part is bounded by it. The bound below leaves a factor of 7 for the residual field
        # and the damage the first pass left.
        s = self.second("relaxed", "[continue]\nrelax_time = \"0.02 us\"\n")
        relax = s["continuation"]["relaxation"]
        self.assertAlmostEqual(relax["time_s"], 2e-8, delta=1e-20)
        self.assertAlmostEqual(relax["damping_time_s"], 4e-9, delta=1e-20)
        self.assertGreater(relax["steps"], 10)
        self.assertGreater(relax["kinetic_energy_before_J"], 0.0)
        self.assertLess(relax["kinetic_energy_after_J"], 0.05 * relax["kinetic_energy_before_J"])
        # The pass starts from the relaxed block: its clock at 0, its kinetic energy the relaxed one.
        energy = forces(self.d / "relaxed" / "energy.csv")
        self.assertEqual(energy["time_s"][0], 0.0)
        self.assertAlmostEqual(energy["kinetic_J"][0], relax["kinetic_energy_after_J"],
                               delta=1e-9 * relax["kinetic_energy_before_J"])
        self.assertLess(s["energy_balance"]["max_relative_drift"],
                        max(2.0 * self.first["energy_balance"]["max_relative_drift"], 0.02))

    def test_continue_without_continue_from_is_refused(self):
        (self.d / "alone.toml").write_text(SCRIBED.format(depth="1.5 um") + "[continue]\ngroove_offset = 0.5\n")
        r = run([self.d / "alone.toml", "--out", self.d / "alone"])
        self.assertEqual(r.returncode, 2)
        self.assertIn("continue.groove_offset", r.stderr)
        self.assertIn("--continue-from", r.stderr)
        self.assertFalse((self.d / "alone").exists())


class StudyPasses(unittest.TestCase):
    """[[variant]] continue_from: a double pass as a study."""

    def test_a_study_runs_the_second_pass_on_the_first(self):
        with tempfile.TemporaryDirectory() as tmp:
            d = Path(tmp)
            (d / "base.toml").write_text(SCRIBED.format(depth="1.5 um").replace("final_state = true\n", ""))
            (d / "passes.toml").write_text(
                '[study]\nname = "passes"\noutput = "out"\nbase = "base.toml"\n'
                '[[variant]]\nname = "first"\n'
                '[[variant]]\nname = "beside"\ncontinue_from = "first"\n'
                'set = { "continue.groove_offset" = 0.5 }\n')
            r = study([d / "passes.toml", "--quiet"], d)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            first = json.loads((d / "out" / "first" / "summary.json").read_text())
            beside = json.loads((d / "out" / "beside" / "summary.json").read_text())
            self.assertTrue((d / "out" / "first" / "final_state.bin").is_file())
            self.assertEqual((d / beside["continued_from"]).resolve(), (d / "out" / "first").resolve())
            self.assertAlmostEqual(beside["continuation"]["lateral_shift_m"], 0.5 * first["groove"]["width_m"],
                                   delta=1e-15)
            r = study([d / "passes.toml"], d)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertEqual(r.stderr.count("finished before, skipped"), 2, r.stderr)

    def test_bad_continue_from_is_refused_before_anything_runs(self):
        with tempfile.TemporaryDirectory() as tmp:
            d = Path(tmp)
            (d / "base.toml").write_text(SCRIBED.format(depth="1.5 um"))
            head = '[study]\nname = "passes"\noutput = "out"\nbase = "base.toml"\n'
            (d / "later.toml").write_text(head + '[[variant]]\nname = "beside"\ncontinue_from = "first"\n'
                                          '[[variant]]\nname = "first"\n')
            r = study([d / "later.toml"], d)
            self.assertEqual(r.returncode, 2)
            self.assertIn("variant[0].continue_from", r.stderr)
            self.assertIn("not defined before", r.stderr)
            (d / "finer.toml").write_text(head + '[[variant]]\nname = "first"\n'
                                          '[[variant]]\nname = "finer"\ncontinue_from = "first"\n'
                                          'set = { "workpiece.spacing" = "0.5 um" }\n')
            r = study([d / "finer.toml"], d)
            self.assertEqual(r.returncode, 2)
            self.assertIn("workpiece.spacing", r.stderr)
            self.assertIn("variant 'finer'", r.stderr)
            self.assertFalse((d / "out" / "first").exists())


if __name__ == "__main__":
    BINARY = str(Path(sys.argv.pop(1)).resolve()) if len(sys.argv) > 1 else "build/scribesph"
    unittest.main(verbosity=2)
