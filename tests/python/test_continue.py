#!/usr/bin/python3
"""A pass continued on the end state of another run (`output.final_state`, `run --continue-from`,
docs/grinding.md), through the real `scribesph run`:

- with no grain, a block ringing from an initial velocity region, run for n1 steps with
  final_state = true and continued for n2 more, ends with the particle arrays, byte for byte, of one
  run stopped after n1 + n2 steps (the continued pass carries dt and the neighbour lists over);
- a second grain pass on the groove of the first: the first pass's eroded particles stay eroded,
  its damage stays, the second pass's energy account starts from the inherited state
  (summary.json's drift as small as a fresh run's), summary.json names the run it continued;
- a case that differs outside [tool], [run] and [output] is refused, naming the key and both values,
  as is a folder without final_state.bin; nothing is written.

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
            self.assertIn("changes only [tool], [run] and [output]", r.stderr)
            self.assertFalse((d / "finer").exists())
            (d / "first" / "final_state.bin").unlink()
            r = run([d / "first.toml", "--out", d / "again", "--continue-from", d / "first"])
            self.assertEqual(r.returncode, 2)
            self.assertIn("no final_state.bin", r.stderr)
            self.assertFalse((d / "again").exists())


if __name__ == "__main__":
    BINARY = str(Path(sys.argv.pop(1)).resolve()) if len(sys.argv) > 1 else "build/scribesph"
    unittest.main(verbosity=2)
