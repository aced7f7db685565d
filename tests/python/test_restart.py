#!/usr/bin/python3
"""Checkpoints and restarts through the real `scribesph run`: a run of N steps, and the same run
stopped part way (after a step count, by SIGINT, by SIGKILL after a periodic checkpoint, by a full
disk) and continued with --restart, give byte-identical forces.csv, energy.csv, probes.csv, frames and
frames.pvd, with no row repeated or missing; a blow-up keeps the last good checkpoint, from which the
same blow-up recurs; a corrupt checkpoint is refused (exit 2, folder untouched); a restart whose case
differs is refused.

Run by ctest as: /usr/bin/python3 test_restart.py <path-to-scribesph>
"""
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
import unittest
from pathlib import Path

BINARY = None

# A sphere sliding into a small elastic block with friction and a probe: a few hundred steps, a few
# seconds on one thread. Frames every 0.02 us, checkpoints every 0.01 us of simulated time.
CASE = """
[run]
end_time = "0.06 us"
[workpiece]
size = ["8 um", "6 um", "5 um"]
spacing = "1 um"
material = "ceramic"
[materials.ceramic]
model = "elastic"
density = 3000
youngs_modulus = "300 GPa"
poisson_ratio = 0.2
[tool]
shape = "sphere"
radius = "3 um"
depth_of_cut = "1 um"
start_gap = "0.2 um"
speed = "100 m/s"
friction = 0.3
[output]
force_sample_rate = "500 MHz"
frame_interval = "0.02 us"
probes = [["1 um", "0 um", "-1 um"], ["4 um", "1 um", "-2 um"]]
"""
COMPARED = ["forces.csv", "energy.csv", "probes.csv", "frames.pvd"]


def env():
    return {**os.environ, "OMP_NUM_THREADS": "1"}


class Restart(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.dir = Path(cls.tmp.name)
        cls.case = cls.dir / "case.toml"
        cls.case.write_text(CASE)
        r = cls.run_cli([cls.case, "--out", cls.dir / "whole"])
        assert r.returncode == 0, r.stderr
        cls.whole = cls.dir / "whole"
        cls.steps = json.loads((cls.whole / "summary.json").read_text())["steps"]

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    @staticmethod
    def run_cli(args, **kw):
        return subprocess.run([BINARY, "run", *map(str, args), "--quiet", "--no-plot"], capture_output=True,
                              text=True, env=env(), timeout=300, **kw)

    def assert_same_results(self, out):
        for name in COMPARED:
            self.assertEqual((out / name).read_bytes(), (self.whole / name).read_bytes(), name)
        frames = sorted(p.name for p in (self.whole / "frames").glob("*.vtu"))
        self.assertGreaterEqual(len(frames), 3)
        self.assertEqual(sorted(p.name for p in (out / "frames").glob("*.vtu")), frames)
        for f in frames:
            self.assertEqual((out / "frames" / f).read_bytes(), (self.whole / "frames" / f).read_bytes(), f)
        # Rows: times strictly increasing (nothing repeated), as many as the whole run's.
        times = [float(line.split(",")[0]) for line in (out / "forces.csv").read_text().splitlines()[1:]]
        self.assertTrue(all(a < b for a, b in zip(times, times[1:])))
        a = json.loads((out / "summary.json").read_text())
        b = json.loads((self.whole / "summary.json").read_text())
        for key in ["peak_fn_N", "mean_fn_N", "peak_ft_N", "mean_ft_N", "steps", "simulated_time_s", "frames",
                    "contact_work_J", "case_hash", "particles"]:
            self.assertEqual(a[key], b[key], key)
        self.assertTrue(a["restarted"])
        self.assertFalse(b["restarted"])

    def test_whole_run_is_a_real_test(self):
        self.assertGreater(self.steps, 50)
        fn = [float(line.split(",")[7]) for line in (self.whole / "forces.csv").read_text().splitlines()[1:]]
        self.assertGreater(max(fn), 0.0)  # the grain is in contact
        self.assertTrue(json.loads((self.whole / "summary.json").read_text())["case_hash"].startswith("fnv1a64:"))

    def test_stop_after_steps_then_restart_is_bit_for_bit(self):
        out = self.dir / "stopped"
        r = self.run_cli([self.case, "--out", out, "--stop-after-steps", self.steps // 2])
        self.assertEqual(r.returncode, 4, r.stderr)
        self.assertIn(f"--restart {out}", r.stderr)
        self.assertTrue((out / "checkpoint.bin").is_file())
        # Rows and a torn line written after the checkpoint (as by a crash) are cut off on restart.
        with open(out / "forces.csv", "a") as f:
            f.write("1,2,3,4,5,6,7,8,9\n1,2,3")
        r = self.run_cli(["--restart", out])
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assert_same_results(out)

    def test_restart_from_the_checkpoint_file_with_the_case_and_twice(self):
        out = self.dir / "twice"
        r = self.run_cli([self.case, "--out", out, "--stop-after-steps", self.steps // 3])
        self.assertEqual(r.returncode, 4, r.stderr)
        r = self.run_cli([self.case, "--restart", out / "checkpoint.bin", "--stop-after-steps", 2 * self.steps // 3])
        self.assertEqual(r.returncode, 4, r.stderr)
        r = self.run_cli(["--restart", out])
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assert_same_results(out)

    def test_sigint_then_restart(self):
        out = self.dir / "sigint"
        p = subprocess.Popen([BINARY, "run", str(self.case), "--out", str(out), "--no-plot"], stderr=subprocess.PIPE,
                             text=True, env=env())
        # Wait until the run is under way (its first frame is written), then interrupt it.
        deadline = time.time() + 60
        while not (out / "frames" / "frame_000001.vtu").exists() and time.time() < deadline and p.poll() is None:
            time.sleep(0.01)
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=120)
        if p.returncode == 0:
            self.skipTest("the run finished before the signal arrived")
        self.assertEqual(p.returncode, 4, err)
        self.assertIn("interrupted (SIGINT)", err)
        self.assertIn(f"scribesph run --restart {out}", err)
        r = self.run_cli(["--restart", out])
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assert_same_results(out)

    def test_killed_run_continues_from_its_last_periodic_checkpoint(self):
        out = self.dir / "killed"
        p = subprocess.Popen([BINARY, "run", str(self.case), "--out", str(out), "--quiet", "--no-plot",
                              "--set", 'output.checkpoint_interval="0.01 us"'], env=env(),
                             stderr=subprocess.DEVNULL)
        deadline = time.time() + 60
        while not (out / "frames" / "frame_000002.vtu").exists() and time.time() < deadline and p.poll() is None:
            time.sleep(0.01)
        p.kill()  # SIGKILL: no checkpoint on the way out, rows after the last one are in the tables
        p.wait()
        if p.returncode == 0:
            self.skipTest("the run finished before the kill")
        self.assertTrue((out / "checkpoint.bin").is_file())
        r = self.run_cli(["--restart", out])
        self.assertEqual(r.returncode, 0, r.stderr)
        # The periodic checkpoints are part of the case here; compare with a whole run that had them.
        whole = self.dir / "whole_with_checkpoints"
        if not whole.exists():
            r = self.run_cli([self.case, "--out", whole, "--set", 'output.checkpoint_interval="0.01 us"'])
            self.assertEqual(r.returncode, 0, r.stderr)
        for name in COMPARED:
            self.assertEqual((out / name).read_bytes(), (whole / name).read_bytes(), name)
        # Checkpoints do not change the results: the same bytes as the run without them.
        for name in COMPARED:
            self.assertEqual((whole / name).read_bytes(), (self.whole / name).read_bytes(), name)

    def test_full_disk_stops_with_the_checkpoint_intact(self):
        out = self.dir / "full"
        (out / "frames").mkdir(parents=True)
        # The second frame's temporary file is /dev/full: writing it fails with ENOSPC, as on a full disk.
        os.symlink("/dev/full", out / "frames" / "frame_000001.vtu.tmp")
        r = self.run_cli([self.case, "--out", out, "--force", "--set", 'output.checkpoint_interval="0.01 us"'])
        self.assertEqual(r.returncode, 3, r.stderr)
        message = r.stderr.strip().splitlines()[-1]
        if os.environ.get("SCRIBESPH_SHOW_MESSAGES"):
            print(message)
        self.assertIn("No space left on device", message)
        self.assertIn("frame_000001.vtu", message)
        self.assertIn("the last checkpoint", message)
        self.assertIn(f"--restart {out}", message)
        # Space again: the run continues from its checkpoint to the same results as the run that had
        # the same periodic checkpoints.
        (out / "frames" / "frame_000001.vtu.tmp").unlink(missing_ok=True)  # the failed write removed it
        r = self.run_cli(["--restart", out])
        self.assertEqual(r.returncode, 0, r.stderr)
        for name in COMPARED:
            self.assertEqual((out / name).read_bytes(), (self.whole / name).read_bytes(), name)

    def test_blow_up_keeps_the_last_good_checkpoint(self):
        # A speed limit of 0.002 sound speeds (about 21 m/s) is passed soon after the grain (100 m/s)
        # touches the block, after some periodic checkpoints.
        out = self.dir / "blowup"
        settings = ["--set", "solver.max_speed_factor=0.002", "--set", 'output.checkpoint_interval="0.001 us"']
        r = self.run_cli([self.case, "--out", out, *settings])
        self.assertEqual(r.returncode, 3, r.stderr)
        message = r.stderr.strip().splitlines()[-1]
        self.assertIn("above the limit", message)
        self.assertIn("the last good frame is", message)
        self.assertIn(f"the last checkpoint, {out / 'checkpoint.bin'}", message)
        # The checkpoint is usable, and the run from it meets the same blow-up at the same step.
        r = self.run_cli(["--restart", out])
        self.assertEqual(r.returncode, 3, r.stderr)
        again = r.stderr.strip().splitlines()[-1]
        self.assertEqual(again.split("; the last good frame")[0], message.split("; the last good frame")[0])

    def test_corrupt_or_missing_checkpoint_is_refused_and_nothing_changes(self):
        out = self.dir / "corrupt"
        r = self.run_cli([self.case, "--out", out, "--stop-after-steps", 10])
        self.assertEqual(r.returncode, 4, r.stderr)
        data = bytearray((out / "checkpoint.bin").read_bytes())
        data[len(data) // 2] ^= 0x40
        (out / "checkpoint.bin").write_bytes(bytes(data))
        before = {p: p.read_bytes() for p in sorted(out.rglob("*")) if p.is_file()}
        r = self.run_cli(["--restart", out])
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
        self.assertIn(str(out / "checkpoint.bin"), r.stderr)
        self.assertIn("checksum", r.stderr)
        self.assertEqual(before, {p: p.read_bytes() for p in sorted(out.rglob("*")) if p.is_file()})
        r = self.run_cli(["--restart", self.dir / "nowhere"])
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("no checkpoint", r.stderr)

    def test_restart_with_another_case_or_setting_is_refused(self):
        out = self.dir / "other"
        r = self.run_cli([self.case, "--out", out, "--stop-after-steps", 10])
        self.assertEqual(r.returncode, 4, r.stderr)
        other = self.dir / "other.toml"
        other.write_text(CASE.replace('friction = 0.3', 'friction = 0.4'))
        r = self.run_cli([other, "--restart", out])
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("not the one the checkpoint was written for", r.stderr)
        r = self.run_cli(["--restart", out, "--set", "tool.friction=0.4"])
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("only run.end_time and run.travel", r.stderr)
        # A longer run is allowed.
        r = self.run_cli(["--restart", out, "--set", 'run.end_time="0.065 us"'])  # 0.07 us reaches the fixed back face
        self.assertEqual(r.returncode, 0, r.stderr)


if __name__ == "__main__":
    BINARY = os.path.abspath(sys.argv.pop(1) if len(sys.argv) > 1 else "build/scribesph")
    unittest.main()
