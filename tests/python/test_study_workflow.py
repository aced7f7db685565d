#!/usr/bin/python3
"""The study workflow end to end through the command line: `scribesph study` (expansion, the tables,
resume after an interruption), `scribesph experiment` (the synthetic dynamometer signal: planted
peaks and slope recovered), `scribesph calibrate` (a known answer recovered, and a rerun replayed),
and the plots (valid PNG and SVG with the expected number of series).

The calibration and regression checks here use a stand-in for `scribesph run` (--runner, a small
script that writes summary.json from a formula of the --set values), so their answers are exact and
they take seconds; tests/python/test_calibration_recovery.py calibrates real runs of a tiny grain case.

Run by ctest as: /usr/bin/python3 test_study_workflow.py <path-to-scribesph>.
"""
import csv
import json
import os
import re
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

SOURCE = Path(__file__).resolve().parents[2]
PYTHON = "/usr/bin/python3"
SCRIPTS = SOURCE / "scripts"
BINARY = None
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"

# A tiny elastic block without a grain: 6 x 4 x 4 particles, 20 ns. Each run takes well under a second.
BLOCK = """[run]
end_time = "20 ns"
[workpiece]
size = ["6 um", "4 um", "4 um"]
spacing = "1 um"
material = "m"
fixed = ["bottom"]
[[workpiece.velocity_region]]
min = [0, "-2 um", "-4 um"]
max = ["2 um", "2 um", 0]
velocity = [1, 0, 0]
[materials.m]
model = "elastic"
density = 3000
youngs_modulus = "400 GPa"
poisson_ratio = 0.2
[output]
frame_interval = "10 ns"
"""

# A case with a grain, for the runs of the stand-in runner (it is read and checked, never run).
GRAIN_CASE = """[run]
travel = "10 um"
[workpiece]
size = ["40 um", "60 um", "30 um"]
spacing = "2 um"
material = "m"
[workpiece.fibers]
material = "m"
orientation = "transversal"
[materials.m]
model = "elastic"
density = 3000
youngs_modulus = "400 GPa"
poisson_ratio = 0.2
[tool]
preset = "paper_20ms"
speed = "20 m/s"
depth_of_cut = "10 um"
friction = 0.35
"""

# The stand-in for `scribesph run`: peak F_n = (a * d_c[um] + b) * speed factor, with a from the
# friction and b from the Young's modulus, so a calibration of both has one exact answer.
MOCK = r'''#!/usr/bin/python3
import json, os, re, sys
args = sys.argv[1:]
assert args[0] == "run", args
out = args[args.index("--out") + 1]
sets = dict(a.split("=", 1) for a in (args[i + 1] for i, x in enumerate(args) if x == "--set"))
def quantity(text, default):
    if text is None:
        return default
    text = text.strip().strip('"')
    number, *unit = text.split()
    scale = {"um": 1e-6, "GPa": 1e9, "m/s": 1.0}.get(unit[0], 1.0) if unit else 1.0
    return float(number) * scale
d = quantity(sets.get("tool.depth_of_cut"), 10e-6) * 1e6
mu = quantity(sets.get("tool.friction"), 0.35)
E = quantity(sets.get("materials.m.youngs_modulus"), 400e9) / 1e9
v = quantity(sets.get("tool.speed"), 20.0)
fn = ((0.5 + mu) * 0.1 * d + E / 1000.0) * (1.0 + 0.01 * (v - 20.0))
os.makedirs(out, exist_ok=True)
with open(os.path.join(out, "summary.json"), "w") as f:
    json.dump({"peak_fn_N": fn, "mean_fn_N": 0.5 * fn, "peak_ft_N": 0.1 * fn, "mean_ft_N": 0.05 * fn,
               "wall_s": 0.01, "particles": 123}, f)
with open(os.environ["MOCK_COUNT"], "a") as f:
    f.write(out + "\n")
'''


def mock_fn(d_um, mu, E_GPa, v=20.0):
    return ((0.5 + mu) * 0.1 * d_um + E_GPa / 1000.0) * (1.0 + 0.01 * (v - 20.0))


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def svg_ids(path, prefix):
    return re.findall(r'id="(%s[^"]*)"' % prefix, Path(path).read_text())


class Workflow(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = Path(self.tmp.name)
        self.env = dict(os.environ, OMP_NUM_THREADS="1", MOCK_COUNT=str(self.dir / "mock_count.txt"))
        (self.dir / "block.toml").write_text(BLOCK)
        (self.dir / "grain.toml").write_text(GRAIN_CASE)
        mock = self.dir / "mock_run.py"
        mock.write_text(MOCK)
        mock.chmod(0o755)
        self.mock = mock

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

    # ---- study ----------------------------------------------------------------------------------

    def test_study_runs_every_variant_and_resumes_only_the_missing_ones(self):
        (self.dir / "s.toml").write_text(
            '[study]\nname = "blocks"\nbase = "block.toml"\noutput = "out"\njobs = 2\n'
            '[sweep]\n"materials.m.youngs_modulus" = ["200 GPa", "400 GPa"]\n'
            '"workpiece.initial_velocity" = [[0, 0, 0], [0, 0, 1]]\n')
        dry = self.scribesph("study", "s.toml", "--dry-run")
        self.assertEqual(dry.stdout.count("to run"), 4, dry.stdout)
        r = self.scribesph("study", "s.toml", "--no-plot")
        self.assertIn("4 variants (0 failed)", r.stderr)
        rows = read_csv(self.dir / "out" / "study.csv")
        self.assertEqual([row["status"] for row in rows], ["done"] * 4)
        self.assertEqual(rows[1]["variant"], "youngs_modulus-200GPa_initial_velocity-_0_0_1_")
        self.assertEqual(rows[1]["workpiece.initial_velocity"], "[ 0; 0; 1 ]")
        for row in rows:
            summary = json.loads((self.dir / "out" / row["variant"] / "summary.json").read_text())
            self.assertEqual(float(row["particles"]), summary["particles"])
            self.assertEqual(row["peak_fn_N"], "")  # no grain, no force
        self.assertIn("| youngs_modulus-400GPa_initial_velocity-_0_0_0_ | 400 GPa |",
                      (self.dir / "out" / "study.md").read_text())

        # Interrupt: one variant never finished (its folder has a run's files but no record), one was
        # never started. A rerun runs those two only and leaves the others' files untouched.
        names = [row["variant"] for row in rows]
        (self.dir / "out" / names[0] / "study-variant.json").unlink()
        subprocess.run(["rm", "-r", str(self.dir / "out" / names[3])], check=True)
        kept = {n: (self.dir / "out" / n / "summary.json").stat().st_mtime_ns for n in names[1:3]}
        dry = self.scribesph("study", "s.toml", "--dry-run")
        self.assertEqual(dry.stdout.count("to run"), 2, dry.stdout)
        r = self.scribesph("study", "s.toml", "--no-plot")
        self.assertEqual(r.stderr.count("finished before, skipped"), 2, r.stderr)
        self.assertEqual(r.stderr.count(": started"), 2, r.stderr)
        for n, mtime in kept.items():
            self.assertEqual((self.dir / "out" / n / "summary.json").stat().st_mtime_ns, mtime)
        self.assertEqual([row["status"] for row in read_csv(self.dir / "out" / "study.csv")],
                         ["done", "skipped", "skipped", "done"])
        # A changed study (another value for the same variant name) is not mistaken for a finished one.
        r = self.scribesph("study", "s.toml", "--no-plot", "--set", "run.end_time=\"10 ns\"")
        self.assertEqual(r.stderr.count(": started"), 4, r.stderr)

        # The frames are real solver output: the Fig. 6 script draws them.
        out = self.dir / "strain.png"
        p = subprocess.run([PYTHON, SCRIPTS / "plot_strain.py", self.dir / "out" / names[0] / "frames.pvd",
                            "-o", out, "--svg"], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("panels: 2", p.stdout)
        self.assertEqual(out.read_bytes()[:8], PNG_MAGIC)
        self.assertEqual(sorted(svg_ids(out.with_suffix(".svg"), "series-")), ["series-section", "series-top"])

    def test_a_run_cut_off_with_a_checkpoint_resumes_and_ends_as_an_uninterrupted_one(self):
        (self.dir / "s.toml").write_text('[study]\nbase = "block.toml"\noutput = "out"\n'
                                         '[sweep]\n"materials.m.youngs_modulus" = ["400 GPa"]\n')
        # A wrapper that runs the real program but stops it after 40 steps with a checkpoint, as a
        # batch system's time limit or SIGTERM would.
        wrapper = self.dir / "stop_early.sh"
        wrapper.write_text('#!/bin/sh\nexec "%s" "$@" --stop-after-steps 40\n' % BINARY)
        wrapper.chmod(0o755)
        r = self.scribesph("study", "s.toml", "--no-plot", "--runner", wrapper, ok=False)
        self.assertEqual(r.returncode, 3, r.stderr)
        variant = self.dir / "out" / "youngs_modulus-400GPa"
        self.assertTrue((variant / "checkpoint.bin").exists())
        self.assertFalse((variant / "summary.json").exists())
        self.assertIn("to resume", self.scribesph("study", "s.toml", "--dry-run").stdout)
        # Another case (here another time step) never continues that checkpoint.
        self.assertIn("to run", self.scribesph("study", "s.toml", "--dry-run", "--set", "solver.cfl=0.3").stdout)

        r = self.scribesph("study", "s.toml", "--no-plot")
        self.assertIn("youngs_modulus-400GPa: resumed from its checkpoint", r.stderr)
        self.assertEqual([row["status"] for row in read_csv(self.dir / "out" / "study.csv")], ["done"])
        log = (self.dir / "out" / "logs" / "youngs_modulus-400GPa.log").read_text()
        self.assertIn("at step 40", log)  # the first part's log is kept, the second appended

        # The same study run without interruption writes the same tables, byte for byte.
        self.scribesph("study", "s.toml", "--no-plot", "--out", "straight")
        straight = self.dir / "straight" / "youngs_modulus-400GPa"
        self.assertEqual((variant / "energy.csv").read_bytes(), (straight / "energy.csv").read_bytes())
        self.assertEqual(json.loads((variant / "summary.json").read_text())["steps"],
                         json.loads((straight / "summary.json").read_text())["steps"])

    def test_failed_variant_is_reported_and_retried(self):
        (self.dir / "s.toml").write_text('[study]\nbase = "block.toml"\noutput = "out"\n'
                                         '[sweep]\n"solver.max_speed_factor" = [1.0, 1e-9]\n')
        r = self.scribesph("study", "s.toml", "--no-plot", ok=False)
        self.assertEqual(r.returncode, 3, r.stderr)
        self.assertIn("1 of 2 variants failed", r.stderr)
        rows = read_csv(self.dir / "out" / "study.csv")
        self.assertEqual([row["status"] for row in rows], ["done", "failed"])
        self.assertTrue((self.dir / "out" / "logs" / (rows[1]["variant"] + ".log")).stat().st_size > 0)

    def test_bad_study_exits_2_before_running(self):
        (self.dir / "s.toml").write_text('[study]\nbase = "block.toml"\noutput = "out"\n'
                                         '[sweep]\n"workpiece.spacing" = ["1 um", "1 GPa"]\n')
        r = self.scribesph("study", "s.toml", ok=False)
        self.assertEqual(r.returncode, 2)
        self.assertIn("variant 'spacing-1GPa'", r.stderr)
        self.assertFalse((self.dir / "out").exists())

    def test_regression_table_and_fig5_plot(self):
        measured = self.dir / "measured.csv"
        measured.write_text("speed_m_per_s,orientation,depth_of_cut_um,fn_N,fn_scatter_N\n"
                            "20,transversal,10,1.0,0.1\n20,transversal,15,1.4,0.1\n40,normal,10,2.0,\n40,normal,15,2.9,\n")
        (self.dir / "s.toml").write_text(
            '[study]\nbase = "grain.toml"\noutput = "out"\n'
            '[[linked]]\nname = "v"\n"tool.speed" = ["20 m/s", "40 m/s"]\n"tool.preset" = ["paper_20ms", "paper_40ms"]\n'
            '[sweep]\n"workpiece.fibers.orientation" = ["transversal", "normal"]\n'
            '"tool.depth_of_cut" = ["5 um", "10 um", "15 um"]\n')
        r = self.scribesph("study", "s.toml", "--runner", self.mock, "--jobs", "3")
        self.assertEqual(len(self.mock_calls()), 12)
        rows = read_csv(self.dir / "out" / "study.csv")
        self.assertAlmostEqual(float(rows[0]["peak_fn_N"]), mock_fn(5, 0.35, 400), places=12)
        fits = read_csv(self.dir / "out" / "regression.csv")
        self.assertEqual(len(fits), 4)
        # The stand-in is linear in d_c: slope (0.5 + 0.35) * 0.1 N/um * speed factor, exactly.
        for fit in fits:
            factor = 1.0 + 0.01 * (float(fit["speed_m_per_s"]) - 20.0)
            self.assertAlmostEqual(float(fit["slope_N_per_m"]), 0.085e6 * factor, delta=1e-6)
            self.assertAlmostEqual(float(fit["intercept_N"]), 0.4 * factor, places=9)
            self.assertAlmostEqual(float(fit["r_squared"]), 1.0, places=12)
        # The command drew the figure: 4 simulated series with 4 lines, two panels.
        self.assertEqual((self.dir / "out" / "study.png").read_bytes()[:8], PNG_MAGIC)
        self.assertEqual(len(svg_ids(self.dir / "out" / "study.svg", "series-sim")), 4)
        self.assertEqual(len(svg_ids(self.dir / "out" / "study.svg", "fit-sim")), 4)
        self.assertEqual((self.dir / "out" / "forces.png").exists(), False)  # the stand-in writes no forces
        # With the measurements: 2 more series (open markers) and 2 more lines.
        fig = self.dir / "fig5.png"
        p = subprocess.run([PYTHON, SCRIPTS / "plot_study.py", self.dir / "out" / "study.csv", "--measured", measured,
                            "-o", fig, "--svg"], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("series: 6 lines: 6 panels: 2", p.stdout)
        self.assertEqual(len(svg_ids(fig.with_suffix(".svg"), "series-meas")), 2)
        self.assertIn(b"<svg", fig.with_suffix(".svg").read_bytes()[:500])

    # ---- calibration ------------------------------------------------------------------------------

    def test_calibration_recovers_the_known_parameters_and_a_rerun_replays(self):
        true_mu, true_E = 0.42, 310.0
        with open(self.dir / "measured.csv", "w") as f:
            f.write("speed_m_per_s,orientation,depth_of_cut_um,fn_N\n")
            for d in (5, 10, 15):
                f.write(f"20,transversal,{d},{mock_fn(d, true_mu, true_E)!r}\n")
            f.write("40,transversal,10,9.99\n")  # a row no case matches: ignored
        (self.dir / "c.toml").write_text(
            '[study]\nname = "cal"\nbase = "grain.toml"\noutput = "cal"\n'
            '[sweep]\n"tool.depth_of_cut" = ["5 um", "10 um", "15 um"]\n'
            '[calibration]\nmeasured = "measured.csv"\nobjective = "rms"\nalgorithm = "bobyqa"\n'
            'max_evaluations = 40\nx_tolerance = 1e-4\n'
            '[[parameter]]\nkey = "tool.friction"\nmin = 0.1\nmax = 0.8\nstart = 0.3\n'
            '[[parameter]]\nkey = "materials.m.youngs_modulus"\nunit = "GPa"\nmin = 200\nmax = 500\n')
        r = self.scribesph("calibrate", "c.toml", "--runner", self.mock)
        best = json.loads((self.dir / "cal" / "calibration.json").read_text())
        # Two unknowns, three exact measurements: the optimum is the planted point, with zero error.
        self.assertAlmostEqual(best["parameters"]["tool.friction"], true_mu, delta=1e-3)
        self.assertAlmostEqual(best["parameters"]["materials.m.youngs_modulus"], true_E, delta=1.0)
        self.assertLess(best["objective"], 1e-4)
        rows = read_csv(self.dir / "cal" / "calibration.csv")
        self.assertEqual(len(rows), best["evaluations"])
        self.assertEqual(len(self.mock_calls()), 3 * len(rows))
        self.assertIn("| `tool.friction` |", (self.dir / "cal" / "result.md").read_text())
        conv = self.dir / "cal" / "convergence.svg"
        self.assertEqual((self.dir / "cal" / "convergence.png").read_bytes()[:8], PNG_MAGIC)
        self.assertEqual(len(svg_ids(conv, "series-parameter")), 2)

        # The same command again: every evaluation is replayed from calibration.csv, nothing runs.
        calls = len(self.mock_calls())
        r = self.scribesph("calibrate", "c.toml", "--runner", self.mock, "--no-plot")
        self.assertEqual(len(self.mock_calls()), calls)
        self.assertEqual(r.stderr.count("replayed"), len(rows))
        self.assertEqual(json.loads((self.dir / "cal" / "calibration.json").read_text()), best)

        # Interrupted after 5 evaluations: the rerun replays 5 and runs the rest, to the same answer.
        lines = (self.dir / "cal" / "calibration.csv").read_text().splitlines(keepends=True)
        (self.dir / "cal" / "calibration.csv").write_text("".join(lines[:3 + 5]))
        subprocess.run(["rm", "-r", str(self.dir / "cal" / "evaluations")], check=True)
        r = self.scribesph("calibrate", "c.toml", "--runner", self.mock, "--no-plot")
        self.assertEqual(r.stderr.count("replayed"), 5)
        self.assertEqual(len(self.mock_calls()), calls + 3 * (len(rows) - 5))
        self.assertEqual(json.loads((self.dir / "cal" / "calibration.json").read_text()), best)

    def test_calibration_refuses_a_case_without_measurement(self):
        (self.dir / "measured.csv").write_text("speed_m_per_s,depth_of_cut_um,fn_N\n20,10,1.0\n")
        (self.dir / "c.toml").write_text(
            '[study]\nbase = "grain.toml"\n[sweep]\n"tool.depth_of_cut" = ["10 um", "12 um"]\n'
            '[calibration]\nmeasured = "measured.csv"\n[[parameter]]\nkey = "tool.friction"\nmin = 0.1\nmax = 0.8\n')
        r = self.scribesph("calibrate", "c.toml", "--runner", self.mock, ok=False)
        self.assertEqual(r.returncode, 2)
        self.assertIn("variant 'depth_of_cut-12um' (speed 20 m/s, depth of cut 12 um", r.stderr)
        self.assertEqual(self.mock_calls(), [])

    # ---- experiment -------------------------------------------------------------------------------

    def test_experiment_recovers_the_planted_peaks_and_slope(self):
        signal, planted = self.dir / "signal.csv", self.dir / "planted.csv"
        g = subprocess.run([PYTHON, SCRIPTS / "make_synthetic_signal.py", "-o", signal, "--planted", planted,
                            "--slope", "0.06", "--intercept", "0.15", "--noise", "0.005", "--seed", "7"],
                           capture_output=True, text=True)
        self.assertEqual(g.returncode, 0, g.stderr)
        self.assertIn("SYNTHETIC", signal.read_text()[:200])
        r = self.scribesph("experiment", "--signal", signal, "--out", "exp", "--grooves", "12",
                           "--groove-spacing", "0.5 mm", "--inclination", "0.26 deg", "--length", "5.5 mm",
                           "--speed", "20 m/s", "--orientation", "normal", "--smooth", "5")
        truth = read_csv(planted)
        peaks = read_csv(self.dir / "exp" / "peaks.csv")
        self.assertEqual(len(peaks), 12)
        for t, p in zip(truth, peaks):
            self.assertAlmostEqual(float(p["depth_of_cut_um"]), float(t["depth_of_cut_um"]), places=6)
            self.assertAlmostEqual(float(p["fn_N"]), float(t["fn_N"]), delta=0.01)  # noise 0.005 N, smoothed over 5 samples
            self.assertAlmostEqual(float(p["ft_N"]), 0.1 * float(t["fn_N"]), delta=0.01)
            self.assertEqual(p["orientation"], "normal")
        events = read_csv(self.dir / "exp" / "events.csv")
        for t, e in zip(truth, events):
            self.assertAlmostEqual(float(e["time_peak_s"]), float(t["time_start_s"]) + 75e-6, delta=15e-6)
        fit = read_csv(self.dir / "exp" / "fit.csv")[0]
        self.assertAlmostEqual(float(fit["slope_N_per_m"]) * 1e-6, 0.06, delta=0.0006)  # 1 %
        self.assertAlmostEqual(float(fit["intercept_N"]), 0.15, delta=0.006)
        self.assertRegex(r.stdout, r"F_n = 0\.0599\d* N/um")
        self.assertEqual(len(svg_ids(self.dir / "exp" / "experiment.svg", "series-")), 3)  # signal, events, peaks
        self.assertEqual(len(svg_ids(self.dir / "exp" / "experiment.svg", "fit-")), 1)

        # The peaks table feeds the table mode, which fits the same line.
        self.scribesph("experiment", "--table", self.dir / "exp" / "peaks.csv", "--out", "exp2", "--no-plot")
        self.assertAlmostEqual(float(read_csv(self.dir / "exp2" / "fit.csv")[0]["slope_N_per_m"]),
                               float(fit["slope_N_per_m"]), delta=1e-9 * float(fit["slope_N_per_m"]))

        # A wrong groove count is refused with the count it found.
        r = self.scribesph("experiment", "--signal", signal, "--out", "exp3", "--grooves", "11",
                           "--groove-spacing", "0.5 mm", "--inclination", "0.26 deg", "--length", "5.5 mm",
                           "--speed", "20 m/s", ok=False)
        self.assertEqual(r.returncode, 2)
        self.assertIn("found 12 scribe events", r.stderr)

    def test_the_shipped_synthetic_example_is_analysed(self):
        example = SOURCE / "examples" / "experiment" / "synthetic_signal.csv"
        r = self.scribesph("experiment", "--signal", example, "--out", "ex", "--grooves", "12",
                           "--groove-spacing", "0.5 mm", "--inclination", "0.26 deg", "--length", "5.5 mm",
                           "--speed", "20 m/s", "--smooth", "5", "--no-plot")
        fit = read_csv(self.dir / "ex" / "fit.csv")[0]
        self.assertAlmostEqual(float(fit["slope_N_per_m"]) * 1e-6, 0.06, delta=0.0006)

    def test_table_errors_name_file_line_and_column(self):
        bad = self.dir / "bad.csv"
        bad.write_text("speed_m_per_s,orientation,depth_of_cut_um,fn_N\n20,normal,10,1.0\n20,normal,ten,1.2\n")
        r = self.scribesph("experiment", "--table", bad, "--out", "e", ok=False)
        self.assertEqual(r.returncode, 2)
        self.assertIn("bad.csv:3: depth_of_cut_um: 'ten' is not a finite number", r.stderr)


if __name__ == "__main__":
    BINARY = str(Path(sys.argv[1]).resolve()) if len(sys.argv) > 1 else str(SOURCE / "build" / "scribesph")
    unittest.main(argv=sys.argv[:1] + sys.argv[2:], verbosity=2)
