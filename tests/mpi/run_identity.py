#!/usr/bin/python3
"""The same bits on any number of MPI ranks (docs/mpi.md): the demo-sized case run serially and
with `mpirun -np 1, 2, 3` (oversubscribed) gives byte-identical forces.csv, energy.csv, probes.csv
and frames (every frame, the last included). A second case sets the whole block moving
(no fixed faces), so that the neighbour lists are rebuilt about ten times and particles migrate
between ranks at every rebuild; a third erodes failed particles (they leave the sums and the
halos) on 3 ranks. Then the faults: more ranks than particles is a one-line error, exit 2,
nothing written; a rank that fails on its own ends every rank (MPI_Abort) with its message
instead of leaving the others waiting.

Run by ctest as: /usr/bin/python3 run_identity.py <scribesph> <mpiexec>.
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

BINARY = None
MPIEXEC = None
COMPARED = ["forces.csv", "energy.csv", "probes.csv"]
# The demo with a short travel: about 1700 steps of 3000 particles (a few seconds per run).
SHORT = ["--set", 'run.travel="4 um"']
ERODING = ["--set", 'run.travel="5 um"', "--set", 'solver.failure="erode"']
MOVING = SHORT + ["--set", "workpiece.fixed=[]", "--set", "workpiece.initial_velocity=[-10, 4, 3]"]


def run(out, ranks, extra, env=None, check=True):
    """Runs the demo into `out`, serially (ranks None) or under mpirun with `ranks` processes."""
    command = [BINARY, "run", "--out", str(out), "--quiet", "--no-plot", "--threads", "1"] + extra
    if ranks is not None:
        command = [MPIEXEC, "--oversubscribe", "--allow-run-as-root", "-np", str(ranks)]
        command += ["-x", "SCRIBESPH_FAULT_INJECTION"] if env else []
        command += [BINARY, "run", "--out", str(out), "--quiet", "--no-plot", "--threads", "1"] + extra
    result = subprocess.run(command, capture_output=True, text=True, timeout=300,
                            env=dict(os.environ, **(env or {}), OMP_NUM_THREADS="1"))
    if check and result.returncode != 0:
        raise AssertionError(f"{' '.join(command)} failed ({result.returncode}):\n{result.stderr}")
    return result


class SameBitsOnAnyRankCount(unittest.TestCase):
    def compare(self, serial, other):
        for name in COMPARED + ["frames.pvd"]:
            a, b = (serial / name), (other / name)
            if a.exists() or b.exists():
                self.assertEqual(a.read_bytes(), b.read_bytes(), f"{name}: {serial} vs {other}")
        frames = sorted(p.name for p in (serial / "frames").iterdir())
        self.assertEqual(frames, sorted(p.name for p in (other / "frames").iterdir()))
        self.assertGreaterEqual(len(frames), 2)
        for name in frames:
            self.assertEqual((serial / "frames" / name).read_bytes(), (other / "frames" / name).read_bytes(),
                             f"frames/{name}: {serial} vs {other}")

    def check_case(self, extra, rank_counts):
        """The serial run's forces.csv rows and neighbour-list builds, once the ranks matched it."""
        with tempfile.TemporaryDirectory() as tmp:
            serial = Path(tmp) / "serial"
            run(serial, None, extra)
            for name in COMPARED:
                self.assertTrue((serial / name).exists(), name)
            for ranks in rank_counts:
                out = Path(tmp) / f"np{ranks}"
                run(out, ranks, extra)
                self.compare(serial, out)
            rows = (serial / "forces.csv").read_text().splitlines()[1:]
            return rows, json.loads((serial / "summary.json").read_text())["neighbour_builds"]

    def test_demo_with_the_grain(self):
        rows, _ = self.check_case(SHORT, [1, 2, 3])
        # The grain did cut: a nonzero normal force is part of what is compared.
        self.assertTrue(any(float(r.split(",")[7]) > 0 for r in rows))

    def test_eroding_particles_leave_the_halos(self):
        # failure = "erode": particles ahead of the grain fail and leave the sums mid-run.
        rows, _ = self.check_case(ERODING, [3])
        self.assertTrue(any(float(r.split(",")[7]) > 0 for r in rows))

    def test_moving_block_migrates_particles(self):
        rows, builds = self.check_case(MOVING, [2, 3])
        self.assertGreaterEqual(builds, 5)  # rebuilds, hence migrations, did happen
        self.assertTrue(any(float(r.split(",")[7]) > 0 for r in rows))


class Faults(unittest.TestCase):
    def test_more_ranks_than_particles(self):
        with tempfile.TemporaryDirectory() as tmp:
            out = Path(tmp) / "few"
            tiny = ["--set", 'workpiece.size=["2 um", "2 um", "4 um"]', "--set", 'tool.depth_of_cut="1 um"',
                    "--set", "output.probes=[]"]
            result = run(out, 3, tiny, check=False)
            self.assertEqual(result.returncode, 2, result.stderr)
            ours = [line for line in result.stderr.splitlines() if line.startswith("scribesph:")]
            self.assertEqual(len(ours), 1, result.stderr)
            self.assertIn("workpiece: 2 particles", ours[0])
            self.assertIn("3 MPI ranks", ours[0])
            self.assertFalse(out.exists())

    def test_a_failing_rank_stops_every_rank(self):
        with tempfile.TemporaryDirectory() as tmp:
            result = run(Path(tmp) / "fault", 3, SHORT, env={"SCRIBESPH_FAULT_INJECTION": "1:20"}, check=False)
            self.assertNotEqual(result.returncode, 0)
            self.assertIn("injected fault at step 20 (SCRIBESPH_FAULT_INJECTION) (MPI rank 1 of 3)", result.stderr)


if __name__ == "__main__":
    BINARY = sys.argv.pop(1)
    MPIEXEC = sys.argv.pop(1)
    unittest.main(verbosity=2)
