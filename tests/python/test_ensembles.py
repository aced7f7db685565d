#!/usr/bin/python3
"""Ensembles and trends end to end through the command line (docs/studies.md, "Ensembles", "Trends"):
a study with [ensemble] runs `<variant>_r<k>` folders whose resolved case.toml carries each
realisation's values, realisation k of every variant has the same values (common random numbers),
ensemble.csv holds the means and Student-t intervals of the runs' figures, `--trends` writes the
verdicts, and a rerun runs nothing.

The statistics are checked on a stand-in for `scribesph run` (--runner: a script whose forces are a
formula of the --set values, so the expected means and intervals are computed here by hand); a
second test runs real realisations of a tiny grain case with jitter.

Run by ctest as: /usr/bin/python3 test_ensembles.py <path-to-scribesph>.
"""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

BINARY = None
SCRIPTS = Path(__file__).resolve().parents[2] / "scripts"
# The Student-t 0.975 quantiles in closed form: 1 dof (Cauchy) tan(pi (p - 1/2)), 2 dof (2p - 1)/sqrt(2p(1 - p)).
T975 = {1: math.tan(math.pi * 0.475), 2: 0.95 / math.sqrt(2 * 0.975 * 0.025)}

# Read and checked by the study, never run by the stand-in: fibres and pores for the varied values.
CASE = """[run]
travel = "10 um"
[workpiece]
size = ["40 um", "40 um", "20 um"]
spacing = "2 um"
material = "m"
[workpiece.fibers]
material = "m"
orientation = "transversal"
[workpiece.porosity]
volume_fraction = 0.01
pore_diameter = "6 um"
[materials.m]
model = "elastic"
density = 3000
youngs_modulus = "400 GPa"
poisson_ratio = 0.2
[tool]
preset = "paper_20ms"
speed = "20 m/s"
depth_of_cut = "4 um"
"""

# The stand-in: F_n = v / 20 x (1 + 0.05 noise), the noise a fixed function of the pore seed, so
# realisation k has the same relative noise at every speed and a paired difference has no scatter
# beyond it. It records the arguments of each run.
MOCK = r'''#!/usr/bin/python3
import json, os, sys
args = sys.argv[1:]
out = args[args.index("--out") + 1]
sets = dict(a.split("=", 1) for a in (args[i + 1] for i, x in enumerate(args) if x == "--set"))
speed = float(sets.get("tool.speed", '"20 m/s"').strip('"').split()[0])
seed = int(sets["workpiece.porosity.seed"])
noise = (seed * 2654435761 % 1000) / 1000.0 - 0.5
fn = speed / 20.0 * (1.0 + 0.05 * noise)
os.makedirs(out, exist_ok=True)
with open(os.path.join(out, "summary.json"), "w") as f:
    json.dump({"peak_fn_N": fn, "p95_fn_N": 0.8 * fn, "mean_fn_N": 0.5 * fn, "peak_ft_N": 0.1 * fn,
               "mean_ft_N": 0.05 * fn, "wall_s": 0.01, "particles": 1}, f)
with open(os.path.join(out, "args.json"), "w") as f:
    json.dump(sets, f)
with open(os.environ["MOCK_COUNT"], "a") as f:
    f.write(out + "\n")
'''

# A real tiny case: studies/jitter-base.toml (a sphere sliding through 1 008 particles of the SiC
# matrix), 6 um of travel instead of 10, a few seconds a run.
TINY = Path(__file__).resolve().parents[2] / "studies" / "jitter-base.toml"


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def mean_ci(values):
    n = len(values)
    m = sum(values) / n
    s = math.sqrt(sum((v - m) ** 2 for v in values) / (n - 1))
    return m, T975[n - 1] * s / math.sqrt(n)


class Ensembles(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = Path(self.tmp.name)
        self.env = dict(os.environ, OMP_NUM_THREADS="1", MOCK_COUNT=str(self.dir / "mock_count.txt"))
        (self.dir / "case.toml").write_text(CASE)
        self.mock = self.dir / "mock_run.py"
        self.mock.write_text(MOCK)
        self.mock.chmod(0o755)

    def tearDown(self):
        self.tmp.cleanup()

    def scribesph(self, *args, ok=True):
        r = subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True, env=self.env, cwd=self.dir)
        if ok:
            self.assertEqual(r.returncode, 0, r.stderr + r.stdout)
        return r

    def mock_calls(self):
        path = self.dir / "mock_count.txt"
        return path.read_text().splitlines() if path.exists() else []

    def test_ensemble_table_trends_and_rerun_on_the_stand_in(self):
        (self.dir / "s.toml").write_text(
            '[study]\nname = "ens"\nbase = "case.toml"\noutput = "out"\n'
            '[sweep]\n"tool.speed" = ["20 m/s", "40 m/s"]\n'
            '[ensemble]\nrealisations = 3\nvary = ["fiber_offset", "pore_seed", "jitter"]\nseed = 3\n')
        self.scribesph("study", "s.toml", "--runner", self.mock, "--no-plot")
        out = self.dir / "out"
        names = sorted(p.name for p in out.iterdir() if (p / "summary.json").exists())
        self.assertEqual(names, [f"speed-{v}m_s_r{k}" for v in (20, 40) for k in (1, 2, 3)])
        sets = {n: json.loads((out / n / "args.json").read_text()) for n in names}
        for k in (1, 2, 3):
            a, b = sets[f"speed-20m_s_r{k}"], sets[f"speed-40m_s_r{k}"]
            for key in ("workpiece.fibers.offset", "workpiece.porosity.seed", "workpiece.jitter.seed",
                        "workpiece.jitter.amplitude"):
                self.assertEqual(a[key], b[key], key)  # common random numbers
        self.assertEqual(len({sets[f"speed-20m_s_r{k}"]["workpiece.porosity.seed"] for k in (1, 2, 3)}), 3)
        self.assertEqual(sets["speed-20m_s_r1"]["workpiece.jitter.amplitude"], "0.01")  # the default

        rows = {r["variant"]: r for r in read_csv(out / "ensemble.csv")}
        self.assertEqual(sorted(rows), ["speed-20m_s", "speed-40m_s"])
        for variant in rows:
            peaks = [json.loads((out / f"{variant}_r{k}" / "summary.json").read_text())["peak_fn_N"] for k in (1, 2, 3)]
            m, ci = mean_ci(peaks)
            self.assertEqual(rows[variant]["realisations"], "3")
            self.assertAlmostEqual(float(rows[variant]["peak_fn_mean_N"]), m, delta=1e-12)
            self.assertAlmostEqual(float(rows[variant]["peak_fn_ci95_N"]), ci, delta=1e-9)
            self.assertAlmostEqual(float(rows[variant]["p95_fn_mean_N"]), 0.8 * m, delta=1e-12)
        self.assertIn("## Ensembles", (out / "study.md").read_text())
        study_rows = read_csv(out / "study.csv")
        self.assertEqual([r["realisation"] for r in study_rows], ["1", "1", "2", "2", "3", "3"])
        self.assertEqual(study_rows[5]["ensemble_variant"], "speed-40m_s")

        # The Fig. 5 figure from ensemble.csv: one series per speed panel, the means with their intervals.
        p = subprocess.run(["/usr/bin/python3", SCRIPTS / "plot_study.py", out / "ensemble.csv", "-o", self.dir / "f.png",
                            "--svg"], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(p.stdout.strip(), "series: 2 lines: 0 panels: 2")
        p = subprocess.run(["/usr/bin/python3", SCRIPTS / "plot_study.py", out / "ensemble.csv", "-o", self.dir / "g.png",
                            "--quantity", "p95_fn"], capture_output=True, text=True)
        self.assertEqual((p.returncode, p.stdout.strip()), (0, "series: 2 lines: 0 panels: 2"), p.stderr)
        # The stand-in has no 1 MHz peak: nothing to plot, but no error.
        p = subprocess.run(["/usr/bin/python3", SCRIPTS / "plot_study.py", out / "ensemble.csv", "-o", self.dir / "h.png",
                            "--quantity", "peak_fn_1mhz"], capture_output=True, text=True)
        self.assertEqual((p.returncode, p.stdout.strip()), (0, "series: 0 lines: 0 panels: 1"), p.stderr)

        calls = len(self.mock_calls())
        self.assertEqual(calls, 6)
        r = self.scribesph("study", "s.toml", "--runner", self.mock, "--no-plot")
        self.assertEqual(len(self.mock_calls()), calls, "a rerun of a finished ensemble ran something")
        self.assertEqual(r.stderr.count("finished before, skipped"), 6)

        self.scribesph("study", "s.toml", "--trends")
        self.assertEqual(len(self.mock_calls()), calls, "--trends ran something")
        trends = read_csv(out / "trends.csv")
        peak = [t for t in trends if t["quantity"] == "peak_fn"]
        self.assertEqual(len(peak), 1)
        self.assertEqual((peak[0]["kind"], peak[0]["from"], peak[0]["to"], peak[0]["n"]),
                         ("difference", "20 m/s", "40 m/s", "3"))
        self.assertEqual(peak[0]["verdict"], "holds")
        d = [json.loads((out / f"speed-40m_s_r{k}" / "summary.json").read_text())["peak_fn_N"] -
             json.loads((out / f"speed-20m_s_r{k}" / "summary.json").read_text())["peak_fn_N"] for k in (1, 2, 3)]
        m, ci = mean_ci(d)
        self.assertAlmostEqual(float(peak[0]["estimate"]), m, delta=1e-12)
        self.assertAlmostEqual(float(peak[0]["ci_low"]), m - ci, delta=1e-9)
        self.assertIn("**holds**", (out / "trends.md").read_text())

        # --trends on an unfinished study says which runs are missing.
        (self.dir / "s.toml").write_text((self.dir / "s.toml").read_text().replace("realisations = 3", "realisations = 4"))
        r = self.scribesph("study", "s.toml", "--trends", ok=False)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("2 of 8 runs", r.stderr)
        self.assertIn("speed-20m_s_r4", r.stderr)

    def test_archived_runs_are_not_run_again_wherever_the_study_lies(self):
        study = ('[study]\nname = "arch"\nbase = "case.toml"\noutput = "out"\narchive = "archive"\n'
                 '[sweep]\n"tool.speed" = ["20 m/s", "40 m/s"]\n'
                 '[ensemble]\nrealisations = 2\nvary = ["pore_seed"]\n')
        (self.dir / "s.toml").write_text(study)
        self.scribesph("study", "s.toml", "--runner", self.mock, "--no-plot")
        self.assertEqual(len(self.mock_calls()), 4)
        archive = self.dir / "archive"
        names = sorted(p.name for p in archive.iterdir())
        self.assertEqual(names, [f"speed-{v}m_s_r{k}" for v in (20, 40) for k in (1, 2)])
        record = json.loads((archive / names[0] / "archive.json").read_text())
        self.assertEqual(sorted(record), ["case_hash", "results_version", "variant"])
        self.assertTrue((archive / names[0] / "summary.json").exists())
        table = (self.dir / "out" / "ensemble.csv").read_text()

        # Without the output folder, from the archive alone: nothing runs, the tables are the same.
        subprocess.run(["rm", "-rf", str(self.dir / "out")], check=True)
        dry = self.scribesph("study", "s.toml", "--dry-run").stdout
        self.assertEqual(dry.count("  archived  "), 4, dry)
        r = self.scribesph("study", "s.toml", "--runner", self.mock, "--no-plot")
        self.assertEqual(len(self.mock_calls()), 4, "an archived run ran again")
        self.assertEqual(r.stderr.count("in the archive, skipped"), 4)
        self.assertEqual((self.dir / "out" / "ensemble.csv").read_text(), table)
        subprocess.run(["rm", "-rf", str(self.dir / "out")], check=True)
        self.scribesph("study", "s.toml", "--trends")
        self.assertTrue((self.dir / "out" / "trends.csv").exists())

        # Another clone in another folder: the record names the resolved case, not its path.
        other = self.dir / "elsewhere" / "deeper"
        other.mkdir(parents=True)
        for name in ("s.toml", "case.toml"):
            (other / name).write_text((self.dir / name).read_text())
        subprocess.run(["cp", "-r", str(archive), str(other / "archive")], check=True)
        r = subprocess.run([BINARY, "study", "s.toml", "--runner", str(self.mock), "--no-plot"], capture_output=True,
                           text=True, env=self.env, cwd=other)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(len(self.mock_calls()), 4, "a clone elsewhere ran the archived runs again")

        # A changed case runs again (and is archived in its turn).
        (self.dir / "s.toml").write_text(study.replace('"40 m/s"', '"30 m/s"'))
        r = self.scribesph("study", "s.toml", "--runner", self.mock, "--no-plot")
        self.assertEqual(len(self.mock_calls()), 6)
        self.assertTrue((archive / "speed-30m_s_r2" / "archive.json").exists())

    def test_a_missing_measured_table_is_refused_before_anything_runs(self):
        (self.dir / "s.toml").write_text('[study]\nbase = "case.toml"\nmeasured = "peaks.csv"\n'
                                         '[ensemble]\nrealisations = 2\nvary = ["jitter"]\n')
        r = self.scribesph("study", "s.toml", "--runner", self.mock, ok=False)
        self.assertEqual(r.returncode, 2)
        self.assertIn("s.toml:3: study.measured: the file", r.stderr)
        self.assertEqual(self.mock_calls(), [])

    def test_real_realisations_differ_and_rerun_alone(self):
        (self.dir / "s.toml").write_text(
            f'[study]\nname = "tiny"\nbase = "{TINY}"\noutput = "out"\n[set]\n"run.travel" = "6 um"\n'
            '[ensemble]\nrealisations = 2\nvary = ["jitter"]\nseed = 1\njitter = 0.1\n')
        self.scribesph("study", "s.toml", "--no-plot")
        out = self.dir / "out"
        peaks = []
        for k in (1, 2):
            run = out / f"base_r{k}"
            case = (run / "case.toml").read_text()
            self.assertIn("[workpiece.jitter]", case)
            self.assertIn("amplitude = 0.1", case)
            peaks.append(json.loads((run / "summary.json").read_text())["peak_fn_N"])
        self.assertNotEqual(peaks[0], peaks[1])
        # The same jitter, run alone from a realisation's resolved case, gives the same run.
        self.scribesph("run", out / "base_r1" / "case.toml", "--out", self.dir / "alone", "--threads", "1", "--no-plot",
                       "--quiet")
        alone = json.loads((self.dir / "alone" / "summary.json").read_text())
        self.assertEqual(alone["peak_fn_N"], peaks[0])
        rows = read_csv(out / "ensemble.csv")
        self.assertEqual(len(rows), 1)
        self.assertEqual(rows[0]["realisations"], "2")
        m, ci = mean_ci(peaks)
        self.assertAlmostEqual(float(rows[0]["peak_fn_mean_N"]), m, delta=1e-12 * m)
        self.assertAlmostEqual(float(rows[0]["peak_fn_ci95_N"]), ci, delta=1e-9 * ci)
        r = self.scribesph("study", "s.toml", "--no-plot")
        self.assertEqual(r.stderr.count("finished before, skipped"), 2)


if __name__ == "__main__":
    BINARY = os.path.abspath(sys.argv.pop(1))
    unittest.main()
