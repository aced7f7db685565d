#!/usr/bin/python3
"""scripts/slurm-run.sh as `scribesph study --runner` (docs/mpi.md, Studies on a cluster), with a
stand-in `sbatch` that runs the job script at once (as `sbatch --wait` would, its exit code the
job's): a two-variant study runs each variant on 2 MPI ranks through the script, and the results are
byte-identical to serial runs of the same variants. The job script the runner wrote is checked for
the settings a cluster needs (ranks, threads, the USR1 warning before the time limit).

Run by ctest as: /usr/bin/python3 slurm_runner.py <scribesph> <mpiexec> <source dir>.
"""
import json
import os
import stat
import subprocess
import sys
import tempfile
import textwrap
import unittest
from pathlib import Path

BINARY = MPIEXEC = SOURCE = None

# Stands in for sbatch: records its arguments, runs the job script, exits with its code.
FAKE_SBATCH = textwrap.dedent("""\
    #!/usr/bin/env bash
    out=/dev/null
    args=("$@")
    for ((k = 0; k < ${#args[@]}; ++k)); do
      [ "${args[$k]}" = "--output" ] && out="${args[$((k + 1))]}"
    done
    echo "$*" >> "$FAKE_SBATCH_LOG"
    cp "${args[-1]}" "$FAKE_SBATCH_LOG.job"
    bash "${args[-1]}" > "$out" 2>&1
    """)

STUDY = textwrap.dedent("""\
    [study]
    name = "slurm-check"
    base = "{base}"
    jobs = 1
    threads = 1

    [set]
    "run.travel" = "3 um"
    "output.probes" = []

    [sweep]
    "tool.depth_of_cut" = ["1 um", "2 um"]
    """)


class SlurmRunner(unittest.TestCase):
    def test_study_through_slurm_run_matches_serial_runs(self):
        with tempfile.TemporaryDirectory() as tmp:
            tmp = Path(tmp)
            bin_dir = tmp / "bin"
            bin_dir.mkdir()
            sbatch = bin_dir / "sbatch"
            sbatch.write_text(FAKE_SBATCH)
            sbatch.chmod(sbatch.stat().st_mode | stat.S_IXUSR)
            (tmp / "s.toml").write_text(STUDY.format(base=SOURCE / "cases" / "demo.toml"))
            log = tmp / "sbatch.log"
            env = dict(os.environ, PATH=f"{bin_dir}:{os.environ['PATH']}", FAKE_SBATCH_LOG=str(log),
                       SCRIBESPH_BIN=BINARY, SCRIBESPH_RANKS="2", OMP_NUM_THREADS="1",
                       SCRIBESPH_MPIRUN=f"{MPIEXEC} --oversubscribe --allow-run-as-root",
                       OMPI_MCA_mpi_yield_when_idle="1")
            r = subprocess.run([BINARY, "study", str(tmp / "s.toml"), "--out", str(tmp / "study"), "--no-plot",
                                "--quiet", "--runner", str(SOURCE / "scripts" / "slurm-run.sh")],
                               capture_output=True, text=True, env=env, timeout=600)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            submissions = log.read_text().splitlines()
            self.assertEqual(len(submissions), 2)
            for line in submissions:
                for expected in ("--wait", "--ntasks 2", "--cpus-per-task 1", "--signal B:USR1@300"):
                    self.assertIn(expected, line)
            job = Path(str(log) + ".job").read_text()
            self.assertIn("-np 2", job)
            self.assertIn("OMP_NUM_THREADS=1", job)
            self.assertIn("kill -USR1", job)
            variants = sorted(p for p in (tmp / "study").iterdir() if (p / "summary.json").exists())
            self.assertEqual(len(variants), 2)
            for variant in variants:
                summary = json.loads((variant / "summary.json").read_text())
                self.assertEqual(summary["mpi"]["ranks"], 2)
                # The same variant serially: the same bytes.
                serial = tmp / f"serial-{variant.name}"
                subprocess.run([BINARY, "run", str(variant / "case.toml"), "--out", str(serial), "--quiet",
                                "--no-plot", "--threads", "1"], check=True, capture_output=True)
                for name in ("forces.csv", "energy.csv"):
                    self.assertEqual((variant / name).read_bytes(), (serial / name).read_bytes(),
                                     f"{variant.name}/{name}")

    def test_refuses_what_is_not_a_run(self):
        r = subprocess.run(["bash", str(SOURCE / "scripts" / "slurm-run.sh"), "study", "x.toml"],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 2)
        self.assertIn("expected 'run ...'", r.stderr)


if __name__ == "__main__":
    BINARY = sys.argv.pop(1)
    MPIEXEC = sys.argv.pop(1)
    SOURCE = Path(sys.argv.pop(1))
    unittest.main(verbosity=2)
