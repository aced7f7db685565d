#!/usr/bin/python3
"""The short random-case soak (scripts/soak.sh, docs/robustness.md): 40 generated cases, every one
finished, refused naming its key, or stopped as the docs say; none a defect. Also the soak's own
contract: the same seed draws the same cases, and a defect (here a binary whose runs crash) is
classified as one, saved so that it reruns alone, and fails the soak.

Release builds only: under the sanitizers the 40 runs would take most of an hour.

Run by ctest as: /usr/bin/python3 test_soak.py <path-to-scribesph>.
"""
import csv
import importlib.util
import os
import re
import stat
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

SOURCE = Path(__file__).resolve().parents[2]
SOAK = SOURCE / "scripts" / "soak.py"
BINARY = None


def soak_module():
    spec = importlib.util.spec_from_file_location("soak", SOAK)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def is_release(binary):
    r = subprocess.run([binary, "--version"], capture_output=True, text=True)
    return "(Release" in r.stdout


def run_soak(binary, out, *args):
    r = subprocess.run(["/usr/bin/python3", SOAK, "--binary", binary, "--out", out, *args], capture_output=True,
                       text=True, env=dict(os.environ, OMP_NUM_THREADS="1"))
    rows = []
    for table in Path(out).glob("results-seed*.csv"):
        with open(table, newline="") as f:
            rows += list(csv.DictReader(f))
    return r, rows


class SoakGenerator(unittest.TestCase):
    def test_same_seed_same_cases(self):
        soak = soak_module()
        a = [soak.case_toml(soak.draw_case(7, i)) for i in range(20)]
        b = [soak.case_toml(soak.draw_case(7, i)) for i in range(20)]
        self.assertEqual(a, b)
        self.assertNotEqual(a, [soak.case_toml(soak.draw_case(8, i)) for i in range(20)])
        self.assertEqual(len(set(a)), 20)


class ShortSoak(unittest.TestCase):
    def test_forty_cases_without_a_defect(self):
        if not is_release(BINARY):
            self.skipTest("Release builds only")
        with tempfile.TemporaryDirectory() as tmp:
            r, rows = run_soak(BINARY, tmp, "--cases", "40", "--seed", "1", "--jobs", "2", "--particle-steps", "1e6")
            print(r.stdout, file=sys.stderr)
            self.assertEqual(len(rows), 40, r.stdout + r.stderr)
            defects = [f"{x['seed']}-{x['index']}: {x['why']}" for x in rows if x["class"] == "defect"]
            self.assertEqual(defects, [], r.stdout)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            self.assertGreaterEqual(sum(1 for x in rows if x["class"] == "finished"), 15, r.stdout)

    def test_the_saved_defects_are_fixed(self):
        # Every defect the soak found at scale is kept in docs/robustness/soak-*.toml
        # (docs/robustness.md): each reruns alone as finished or as a documented stop.
        if not is_release(BINARY):
            self.skipTest("Release builds only")
        saved = sorted((SOURCE / "docs" / "robustness").glob("soak-*.toml"))
        self.assertGreaterEqual(len(saved), 5)
        outcome = {}
        with tempfile.TemporaryDirectory() as tmp:
            for case in saved:
                folder = Path(tmp) / case.stem
                folder.mkdir()
                # A mesh grain's file is relative to the case's folder: made absolute for the copy.
                text = re.sub(r'^file = "([^"/][^"]*)"', lambda m: f'file = "{(case.parent / m.group(1)).resolve()}"',
                              case.read_text(), flags=re.M)
                (folder / "case.toml").write_text(text)
                r = subprocess.run(["/usr/bin/python3", SOAK, "--binary", BINARY, "--out", Path(tmp) / "out",
                                    "--rerun", folder], capture_output=True, text=True,
                                   env=dict(os.environ, OMP_NUM_THREADS="1"))
                outcome[case.stem] = r.stdout.strip()
                self.assertEqual(r.returncode, 0, f"{case.name}: {r.stdout}{r.stderr}")
        print(outcome, file=sys.stderr)
        # The elastic deep ploughs stop when their stress leaves the elastic model's range, before
        # the contact ahead of the grain snaps (docs/robustness.md); the frictional energy case closes.
        for stem in ("soak-3-401", "soak-11-163"):
            self.assertTrue(outcome[stem].startswith("stopped: "), outcome[stem])
            self.assertIn("beyond the material's range", outcome[stem])
        self.assertTrue(outcome["soak-10-96"].startswith("finished"), outcome["soak-10-96"])

    def test_a_crash_is_a_defect_kept_to_rerun(self):
        with tempfile.TemporaryDirectory() as tmp:
            fake = Path(tmp) / "crashing-scribesph"
            # `info` is the real one; every `run` dies of a signal, as a crash would.
            fake.write_text(f'#!/bin/sh\nif [ "$1" = run ]; then kill -SEGV $$; fi\nexec "{BINARY}" "$@"\n')
            fake.chmod(fake.stat().st_mode | stat.S_IEXEC)
            r, rows = run_soak(str(fake), Path(tmp) / "out", "--cases", "3", "--seed", "1")
            self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
            crashed = [x for x in rows if x["class"] == "defect"]
            self.assertTrue(crashed, r.stdout)
            for x in crashed:
                self.assertIn("exit -11", x["why"])
                saved = Path(tmp) / "out" / "failing" / f"{x['seed']}-{int(x['index']):05d}"
                self.assertTrue((saved / "case.toml").exists())
                self.assertIn("defect", (saved / "why.txt").read_text())
            self.assertIn("defect", r.stdout)


if __name__ == "__main__":
    BINARY = str(Path(sys.argv[1]).resolve()) if len(sys.argv) > 1 else str(SOURCE / "build" / "scribesph")
    unittest.main(argv=sys.argv[:1] + sys.argv[2:], verbosity=2)
