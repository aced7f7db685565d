#!/usr/bin/python3
"""The same bits on any number of MPI ranks (docs/mpi.md): the demo-sized case run serially and
with `mpirun -np 1, 2, 3` (oversubscribed) gives byte-identical forces.csv, energy.csv, probes.csv
and frames (every frame, the last included). A second case sets the whole block moving
(no fixed faces), so that the neighbour lists are rebuilt about ten times and particles migrate
between ranks at every rebuild; a third erodes failed particles (they leave the sums and the
halos) on 3 ranks. Then the faults: more ranks than particles is a one-line error, exit 2,
nothing written; a rank that fails on its own ends every rank (MPI_Abort) with its message
instead of leaving the others waiting. Checkpoints: a run stopped on some rank count
(--stop-after-steps, or SIGUSR1 or SIGTERM to mpirun) continues on another rank count, or
serially, to the serial run's bytes. Re-balancing by measured cost at every migration changes no
output either. With --frame-pieces the frames are .pvtu of one piece per rank, which joined by id
are the serial frames.

Run by ctest as: /usr/bin/python3 run_identity.py <scribesph> <mpiexec>.
"""
import json
import os
import signal
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

BINARY = None
MPIEXEC = None
# Ranks that wait in a collective yield the core instead of spinning: ctest runs other tests beside
# these, and a spinning rank would take their time (and the other ranks').
os.environ["OMPI_MCA_mpi_yield_when_idle"] = "1"
COMPARED = ["forces.csv", "energy.csv", "probes.csv"]
# The demo with a short travel: about 1700 steps of 3000 particles (a few seconds per run).
SHORT = ["--set", 'run.travel="4 um"']
ERODING = ["--set", 'run.travel="5 um"', "--set", 'solver.failure="erode"']
MOVING = SHORT + ["--set", "workpiece.fixed=[]", "--set", "workpiece.initial_velocity=[-10, 4, 3]"]


# A graded block of one material (docs/grading.md): a 24 x 16 x 10 um JH-2 block, 1 um fine in a box
# 1 um deep along the groove and 2 um cubes beyond; a tetra 2 um deep scribing 4 um (about 1 400
# particles, 4 000 steps).
GRADED_CASE = """[run]
travel = "4 um"
[workpiece]
size = ["24 um", "16 um", "10 um"]
spacing = "1 um"
material = "matrix"
[workpiece.grading]
levels = 2
fine_min = ["0 um", "-8 um", "-1 um"]
fine_max = ["24 um", "8 um", "0 um"]
layers = 2
[materials.matrix]
model = "jh2"
preset = "sic_matrix"
[tool]
preset = "paper_20ms"
depth_of_cut = "2 um"
[output]
frame_interval = "0.1 us"
probes = [["12 um", "0 um", "-3 um"]]
"""

# Two spheres side by side ([[tools]], docs/grinding.md "Several grains"), in the block's two halves
# across y, so that on 2 and 3 ranks each grain's contacts lie on other ranks.
TWO_GRAINS_CASE = """[run]
travel = "10 um"
[solver]
viscosity_alpha = 0.5
[workpiece]
size = ["14 um", "20 um", "5 um"]
spacing = "1 um"
material = "ceramic"
fixed = ["bottom"]
[materials.ceramic]
model = "elastic"
density = 3000
youngs_modulus = "300 GPa"
poisson_ratio = 0.2
[[tools]]
shape = "sphere"
radius = "3 um"
start = ["-0.5 um", "-5 um", "-1 um"]
speed = "100 m/s"
friction = 0.2
[[tools]]
shape = "sphere"
radius = "2.5 um"
start = ["-0.5 um", "5 um", "-1.2 um"]
speed = "100 m/s"
friction = 0.3
[output]
force_sample_rate = "1 GHz"
frame_interval = "0.05 us"
probes = [["7 um", "0 um", "-2 um"]]
"""

EXIT_INTERRUPTED = 4


def command_line(out, ranks, extra, env=None, restart=False):
    """The demo into `out` (or continuing the run in `out`), serially (ranks None) or under mpirun."""
    command = [BINARY, "run"] + (["--restart", str(out)] if restart else ["--out", str(out)])
    command += ["--quiet", "--no-plot", "--threads", "1"] + extra
    if ranks is not None:
        launcher = [MPIEXEC, "--oversubscribe", "--allow-run-as-root", "-np", str(ranks)]
        command = launcher + [a for name in (env or {}) for a in ("-x", name)] + command
    return command


def run(out, ranks, extra, env=None, check=True, restart=False, code=0):
    """Runs command_line(...) and expects exit `code` when `check`."""
    command = command_line(out, ranks, extra, env, restart)
    result = subprocess.run(command, capture_output=True, text=True, timeout=300,
                            env=dict(os.environ, **(env or {}), OMP_NUM_THREADS="1"))
    if check and result.returncode != code:
        raise AssertionError(f"{' '.join(command)} failed ({result.returncode}):\n{result.stderr}")
    return result


class SameBitsOnAnyRankCount(unittest.TestCase):
    def compare(self, serial, other):
        for name in COMPARED + ["frames.pvd", "groove.csv"]:
            a, b = (serial / name), (other / name)
            if a.exists() or b.exists():
                self.assertEqual(a.read_bytes(), b.read_bytes(), f"{name}: {serial} vs {other}")
        frames = sorted(p.name for p in (serial / "frames").iterdir())
        self.assertEqual(frames, sorted(p.name for p in (other / "frames").iterdir()))
        self.assertGreaterEqual(len(frames), 2)
        for name in frames:
            self.assertEqual((serial / "frames" / name).read_bytes(), (other / "frames" / name).read_bytes(),
                             f"frames/{name}: {serial} vs {other}")

    def check_case(self, extra, rank_counts, restarts=()):
        """The serial run's forces.csv rows and neighbour-list builds, once the ranks matched it.
        `restarts`: chains of (ranks, stop after steps or None) legs, each continuing the last
        one's checkpoint, which must end with the serial run's bytes."""
        with tempfile.TemporaryDirectory() as tmp:
            serial = Path(tmp) / "serial"
            run(serial, None, extra)
            for name in COMPARED:
                self.assertTrue((serial / name).exists(), name)
            for entry in rank_counts:
                ranks, env = entry if isinstance(entry, tuple) else (entry, None)
                out = Path(tmp) / f"np{ranks}"
                run(out, ranks, extra, env=env)
                self.compare(serial, out)
                if env and "SCRIBESPH_REBALANCE_THRESHOLD" in env:
                    mpi = json.loads((out / "summary.json").read_text())["mpi"]
                    self.assertGreaterEqual(min(mpi["rebalances"]), 5)
                    self.assertEqual(mpi["rebalances"], mpi["migrations"])
            for k, legs in enumerate(restarts):
                out = Path(tmp) / f"restart{k}"
                for leg, (ranks, stop) in enumerate(legs):
                    limit = ["--stop-after-steps", str(stop)] if stop else []
                    run(out, ranks, (extra if leg == 0 else []) + limit, restart=leg > 0,
                        code=EXIT_INTERRUPTED if stop else 0)
                self.compare(serial, out)
            rows = (serial / "forces.csv").read_text().splitlines()[1:]
            return rows, json.loads((serial / "summary.json").read_text())["neighbour_builds"]

    def test_demo_with_the_grain(self):
        # 2 ranks stopped at step 700 go on on 3; a serial run's checkpoint goes on on 2 ranks.
        rows, _ = self.check_case(SHORT, [3], restarts=[[(2, 700), (3, None)], [(None, 500), (2, None)]])
        # The grain did cut: a nonzero normal force is part of what is compared.
        self.assertTrue(any(float(r.split(",")[7]) > 0 for r in rows))

    def test_eroding_particles_leave_the_halos(self):
        # failure = "erode": particles ahead of the grain fail and leave the sums mid-run.
        rows, _ = self.check_case(ERODING, [3])
        self.assertTrue(any(float(r.split(",")[7]) > 0 for r in rows))

    def test_jittered_block(self):
        # [workpiece.jitter] (docs/studies.md, "Ensembles"): the displacements are a hash of the seed
        # and the particle's place, so every rank builds the same jittered block and the runs match.
        jitter = ["--set", "workpiece.jitter.amplitude=0.05", "--set", "workpiece.jitter.seed=3"]
        rows, _ = self.check_case(SHORT + jitter, [3])
        lattice, _ = self.check_case(SHORT, [])
        self.assertNotEqual(rows, lattice)  # the jitter did move the particles

    def test_moving_block_migrates_particles(self):
        # On 3 ranks the cells are cut afresh by measured cost at every migration
        # (SCRIBESPH_REBALANCE_THRESHOLD=0, docs/mpi.md): no output may change. Then restarts
        # between migrations, on other rank counts each time, the last leg serial.
        rows, builds = self.check_case(MOVING, [2, (3, {"SCRIBESPH_REBALANCE_THRESHOLD": "0"})],
                                       restarts=[[(3, 400), (2, 900), (None, None)]])
        self.assertGreaterEqual(builds, 5)  # rebuilds, hence migrations, did happen
        self.assertTrue(any(float(r.split(",")[7]) > 0 for r in rows))


    def test_graded_block(self):
        # A graded block (docs/grading.md): the halos are as deep as the coarsest level's list
        # radius, each list holds the pairs within (R_i + R_j)/2. The grain cuts into the fine box
        # and out of it into the coarse level, and a run stopped on 2 ranks goes on on 3; then the
        # whole block moves, so that particles of both levels migrate.
        with tempfile.TemporaryDirectory() as tmp:
            case = Path(tmp) / "graded.toml"
            case.write_text(GRADED_CASE)
            rows, _ = self.check_case([str(case)], [3], restarts=[[(2, 900), (3, None)]])
            self.assertTrue(any(float(r.split(",")[7]) > 0 for r in rows))
            moving = [str(case), "--set", "workpiece.fixed=[]", "--set", "workpiece.initial_velocity=[-10, 4, 3]"]
            _, builds = self.check_case(moving, [3])
            self.assertGreaterEqual(builds, 3)

    def test_two_grains(self):
        # Each grain gathers its own contacts in id order; a migration moves each grain's
        # per-particle state; a two-grain checkpoint written on 2 ranks goes on on 3.
        with tempfile.TemporaryDirectory() as tmp:
            case = Path(tmp) / "two.toml"
            case.write_text(TWO_GRAINS_CASE)
            rows, _ = self.check_case([str(case)], [2, 3], restarts=[[(2, 600), (3, None)]])
            cells = [r.split(",") for r in rows]
            self.assertEqual(len(cells[0]), 22)  # the totals and five columns per grain
            self.assertTrue(any(float(c[15]) > 0 for c in cells) and any(float(c[20]) > 0 for c in cells))


class FramePieces(unittest.TestCase):
    def test_pvtu_pieces_join_into_the_serial_frames(self):
        # --frame-pieces: each rank writes its owned particles; read back with meshio and joined by
        # id (scripts/vtu_fields.py), every frame has the serial frame's points and fields exactly.
        sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))
        import numpy as np
        import vtu_fields
        with tempfile.TemporaryDirectory() as tmp:
            serial, out = Path(tmp) / "serial", Path(tmp) / "np3"
            run(serial, None, SHORT)
            run(out, 3, SHORT + ["--frame-pieces"])
            for name in COMPARED:
                self.assertEqual((serial / name).read_bytes(), (out / name).read_bytes(), name)
            frames = vtu_fields.pvd_frames(out / "frames.pvd")
            reference = vtu_fields.pvd_frames(serial / "frames.pvd")
            self.assertEqual([t for t, _ in frames], [t for t, _ in reference])
            self.assertGreaterEqual(len(frames), 2)
            for (t, pvtu), (_, vtu) in zip(frames, reference):
                self.assertEqual(pvtu.suffix, ".pvtu")
                self.assertEqual(len(list((out / "frames").glob(pvtu.stem + "_p*.vtu"))), 3)
                joined, expected = vtu_fields.load(pvtu), vtu_fields.load(vtu)
                np.testing.assert_array_equal(joined.point_data["id"].ravel(), np.arange(len(expected.points)))
                np.testing.assert_array_equal(joined.points, expected.points)
                self.assertEqual(set(joined.point_data) - {"id"}, set(expected.point_data))
                for field, values in expected.point_data.items():
                    np.testing.assert_array_equal(joined.point_data[field], values, f"{pvtu.name}: {field}")
                self.assertEqual(vtu_fields.frame_time(joined), vtu_fields.frame_time(expected))


class Stopping(unittest.TestCase):
    def test_signals_to_mpirun_stop_every_rank_with_a_checkpoint(self):
        # OpenMPI's mpirun forwards SIGUSR1 to every rank; on SIGTERM (or SIGINT) it sends the ranks
        # SIGTERM and SIGKILL a second later, time enough for this checkpoint. Both runs continue
        # serially to the bytes of an uninterrupted run.
        extra = ["--set", 'run.travel="8 um"']
        with tempfile.TemporaryDirectory() as tmp:
            serial = Path(tmp) / "serial"
            run(serial, None, extra)
            for sig, said, code in [(signal.SIGUSR1, "stop requested (SIGUSR1)", EXIT_INTERRUPTED),
                                    (signal.SIGTERM, "terminated (SIGTERM)", None)]:
                out = Path(tmp) / sig.name
                command = [a for a in command_line(out, 2, extra) if a != "--quiet"]
                process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                           env=dict(os.environ, OMP_NUM_THREADS="1"))
                # Signalled at rank 0's first progress line (10 % of the travel): well before the end.
                before = []
                for line in process.stderr:
                    before.append(line)
                    if line.startswith("step"):
                        break
                process.send_signal(sig)
                _, rest = process.communicate(timeout=120)
                stderr = "".join(before) + rest
                if code is not None:
                    self.assertEqual(process.returncode, code, stderr)  # mpirun says 1 after a SIGTERM
                ours = [line for line in stderr.splitlines() if line.startswith("scribesph:")]
                self.assertEqual(len(ours), 1, stderr)
                self.assertIn(said, ours[0])
                self.assertTrue((out / "checkpoint.bin").exists(), sig.name)
                run(out, None, [], restart=True)
                for name in COMPARED:
                    self.assertEqual((serial / name).read_bytes(), (out / name).read_bytes(), f"{sig.name}: {name}")


class Faults(unittest.TestCase):
    def test_more_ranks_than_particles(self):
        with tempfile.TemporaryDirectory() as tmp:
            out = Path(tmp) / "few"
            # No supports: the demo's grain would otherwise reach the fixed faces of so small a block,
            # which the set-up refuses first (docs/running.md).
            tiny = ["--set", 'workpiece.size=["2 um", "2 um", "4 um"]', "--set", 'tool.depth_of_cut="1 um"',
                    "--set", "output.probes=[]", "--set", "workpiece.fixed=[]"]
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
