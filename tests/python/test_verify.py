#!/usr/bin/python3
"""`scribesph verify` end to end, on its cheapest problems (the whole quick set runs as the ctest
verify.quick): the exit code, the table on stdout, verify.json and verify.md in --out and that they
say the same, --only with names and families, a failing check exits 1 (through the test-only
--scale-tolerance NAME=0, which shrinks one problem's tolerances to nothing), and bad input exits 2
and writes nothing.

Run by ctest as: /usr/bin/python3 test_verify.py <path-to-scribesph>
"""
import json
import re
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

BINARY = None  # set from argv


def verify(*args, cwd=None):
    return subprocess.run([BINARY, "verify", "--threads", "1", *args], capture_output=True, text=True,
                          cwd=cwd, timeout=300)


def markdown_rows(text):
    """The rows of verify.md's table as lists of cells (without the header and the rule)."""
    rows = [line for line in text.splitlines() if line.startswith("| ")]
    cells = lambda row: re.split(r"(?<!\\)\|", row.strip()[1:-1])
    return [[cell.strip().replace("\\|", "|") for cell in cells(row)] for row in rows[1:]]


def table_rows(stdout):
    """The table's rows on stdout: (problem, result) of each line between the header and the summary."""
    lines = stdout.splitlines()
    assert lines[0].split()[:3] == ["problem", "check", "measured"], lines[0]
    assert lines[-1].startswith("verify: "), lines[-1]
    return [(line.split()[0], line.split()[-1]) for line in lines[1:-1]]


class Verify(unittest.TestCase):
    def run_into(self, tmp, *args):
        out = Path(tmp) / "verify"
        r = verify("--out", str(out), *args)
        return r, out

    def check_report(self, r, out, expected_problems, passing):
        report = json.loads((out / "verify.json").read_text())
        md = (out / "verify.md").read_text()
        self.assertEqual([p["name"] for p in report["problems"]], expected_problems)
        self.assertEqual(report["pass"], passing)
        checks = [(p["name"], c) for p in report["problems"] for c in p["checks"]]
        self.assertEqual(report["checks"], len(checks))
        self.assertEqual(report["failed_checks"], sum(not c["pass"] for _, c in checks))
        # verify.md's table and verify.json agree row by row.
        rows = markdown_rows(md)
        self.assertEqual(len(rows), len(checks), md)
        for row, (problem, c) in zip(rows, checks):
            self.assertEqual(row[0], problem)
            self.assertEqual(row[1], c["check"])
            measured = "not measured" if c["measured"] is None else "{:.6g}".format(c["measured"])
            self.assertEqual(row[2], measured)
            self.assertEqual(row[5], c["unit"])
            self.assertEqual(row[6], "pass" if c["pass"] else "FAIL")
        self.assertIn("**pass**" if passing else "**FAIL**", md)
        # So does the table on stdout.
        self.assertEqual(table_rows(r.stdout), [(p, "pass" if c["pass"] else "FAIL") for p, c in checks])
        return report

    def test_passing_problems_exit_0_and_write_both_reports(self):
        with tempfile.TemporaryDirectory() as tmp:
            r, out = self.run_into(tmp, "--only", "patch,jh2_fibre_elastic")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.check_report(r, out, ["jh2_fibre_elastic", "patch"], True)
            self.assertIn("all pass", r.stdout)
            self.assertEqual(sorted(p.name for p in out.iterdir()), ["verify.json", "verify.md"])

    def test_only_selects_a_family_by_prefix(self):
        with tempfile.TemporaryDirectory() as tmp:
            r, out = self.run_into(tmp, "--only", "jh2")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.check_report(r, out, ["jh2_matrix_yield", "jh2_fibre_elastic", "jh2_block"], True)

    def test_a_failing_check_exits_1_with_the_reports_written(self):
        with tempfile.TemporaryDirectory() as tmp:
            r, out = self.run_into(tmp, "--only", "jh2_matrix_yield,patch", "--scale-tolerance",
                                   "jh2_matrix_yield=0")
            self.assertEqual(r.returncode, 1, r.stderr)
            report = self.check_report(r, out, ["jh2_matrix_yield", "patch"], False)
            self.assertFalse(report["problems"][0]["pass"])
            self.assertTrue(report["problems"][1]["pass"])
            self.assertIn("FAILED", r.stdout)
            self.assertIn("checks failed", r.stderr)

    def test_bad_input_exits_2_and_writes_nothing(self):
        for args in (["--only", "hertzz"], ["--threads", "0"], ["--scale-tolerance", "patch"],
                     ["--scale-tolerance", "nothing=0"], ["--no-such-option"]):
            with tempfile.TemporaryDirectory() as tmp:
                r, out = self.run_into(tmp, *args)
                self.assertEqual(r.returncode, 2, (args, r.stderr))
                self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
                self.assertFalse(out.exists(), args)
        r = verify("--only", "hertzz", "--out", "/nonexistent")
        self.assertIn("did you mean 'hertz'", r.stderr)

    def test_help_names_the_exit_codes(self):
        r = subprocess.run([BINARY, "verify", "--help"], capture_output=True, text=True, timeout=60)
        self.assertEqual(r.returncode, 0)
        self.assertIn("1 a check failed", r.stdout)
        self.assertNotIn("scale-tolerance", r.stdout)  # test-only, hidden


if __name__ == "__main__":
    BINARY = sys.argv.pop(1)
    unittest.main()
