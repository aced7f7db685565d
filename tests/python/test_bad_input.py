#!/usr/bin/python3
"""Bad input, end to end: a table of malformed case files and command lines, each run through the
real `scribesph run`. Every one must give exit code 2, a one-line message on stderr naming the file,
the key (with the line where the TOML parser gives one) and the reason, and write nothing: the run
folder (--out), the working folder and a pre-existing output folder are byte for byte as before.
A valid case run the same way must succeed, so the table cannot pass by everything failing.

Run by ctest as: /usr/bin/python3 test_bad_input.py <path-to-scribesph>
"""
import os
import struct
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

BINARY = None  # set from argv

# The smallest valid case; line numbers below refer to it (appended text starts at line 12).
MINIMAL = """[run]
end_time = "0.002 us"
[workpiece]
size = ["3 um", "3 um", "3 um"]
spacing = "1 um"
material = "m"
[materials.m]
model = "elastic"
density = 3000
youngs_modulus = "200 GPa"
poisson_ratio = 0.25
"""
APPENDED = 12
GRAIN = '[tool]\npreset = "paper_20ms"\ndepth_of_cut = "1 um"\n'  # lines 12-14
STL_GRAIN = '[tool]\nshape = "stl"\nfile = "grain.stl"\nscale = 1e-6\ndepth_of_cut = "1 um"\n'


def variant(old="", new="", extra=""):
    text = MINIMAL
    if old:
        assert old in text, old
        text = text.replace(old, new, 1)
    return text + extra


def binary_stl(triangles, announced=None):
    """Binary STL: 80-byte header, count, 50 bytes per triangle."""
    data = b"\0" * 80 + struct.pack("<I", len(triangles) if announced is None else announced)
    for tri in triangles:
        data += struct.pack("<3f", 0, 0, 0)
        for v in tri:
            data += struct.pack("<3f", *v)
        data += b"\0\0"
    return data


TETRA = [((0, 0, 0), (0, 1, 0), (1, 0, 0)), ((0, 0, 0), (1, 0, 0), (0, 0, 1)),
         ((0, 0, 0), (0, 0, 1), (0, 1, 0)), ((1, 0, 0), (0, 1, 0), (0, 0, 1))]

# Each case: name, case text (None: no case file written), extra command-line arguments, the
# fragments the message must contain (in addition to the file name when there is a case file), and
# files to create beside the case ({name: bytes}). "{case}" in args and fragments is the case path.
# `grain` marks cases whose error is found when the grain is set up: they are checked once the
# binary has grain contact (until then it refuses every [tool] case, for another reason).
CASES = [
    # Syntax errors: the TOML parser's line.
    dict(name="unclosed table header", text=variant(extra="[tool\n"),
         fragments=[f"case.toml:{APPENDED}:", "TOML syntax error"]),
    dict(name="key defined twice", text=variant('spacing = "1 um"', 'spacing = "1 um"\nspacing = 2'),
         fragments=["case.toml:6:", "TOML syntax error"]),
    dict(name="unterminated string", text=variant('material = "m"', 'material = "m'),
         fragments=["case.toml:6:", "TOML syntax error"]),
    dict(name="unit without quotes", text=variant('end_time = "0.002 us"', "end_time = 0.002 us"),
         fragments=["case.toml:2:", "TOML syntax error"]),
    dict(name="not text at all", text="\x00\x01\x02\xff\xfe garbage\n",
         fragments=["case.toml:1:", "TOML syntax error"]),
    # Unknown keys and sections.
    dict(name="unknown section", text=variant(extra="[solverr]\ncfl = 0.3\n"),
         fragments=[f"case.toml:{APPENDED}:", "solverr", "did you mean 'solver'"]),
    dict(name="misspelt key", text=variant("spacing =", "spacng ="),
         fragments=["case.toml:5:", "workpiece.spacng", "did you mean 'spacing'"]),
    dict(name="key in the wrong section", text=variant('material = "m"', 'material = "m"\ncfl = 0.3'),
         fragments=["case.toml:7:", "workpiece.cfl", "is a key of [solver]"]),
    dict(name="unknown material parameter", text=variant(extra="youngs_modulos = 1\n"),
         fragments=[f"case.toml:{APPENDED}:", "materials.m.youngs_modulos", "did you mean 'youngs_modulus'"]),
    # Wrong types.
    dict(name="boolean for a length", text=variant('spacing = "1 um"', "spacing = true"),
         fragments=["case.toml:5:", "workpiece.spacing", "expected a length"]),
    dict(name="array for a time", text=variant('end_time = "0.002 us"', "end_time = [1, 2]"),
         fragments=["case.toml:2:", "run.end_time"]),
    dict(name="string for a list of faces", text=variant('material = "m"', 'material = "m"\nfixed = "bottom"'),
         fragments=["case.toml:7:", "workpiece.fixed", "expected an array of face names"]),
    dict(name="two-component vector", text=variant('material = "m"', 'material = "m"\ninitial_velocity = [1, 0]'),
         fragments=["case.toml:7:", "workpiece.initial_velocity", "expected 3 values"]),
    # Wrong units.
    dict(name="length for a time", text=variant('end_time = "0.002 us"', 'end_time = "2 um"'),
         fragments=["case.toml:2:", "run.end_time", "is a length"]),
    dict(name="pressure for a speed", text=variant(extra=GRAIN + 'speed = "20 GPa"\n'),
         fragments=["case.toml:15:", "tool.speed", "is a pressure, but a speed is expected"]),
    dict(name="unknown unit", text=variant('"1 um"', '"1 parsec"'),
         fragments=["case.toml:5:", "workpiece.spacing", "unknown unit"]),
    dict(name="number that is not one", text=variant('"1 um"', '"one um"'),
         fragments=["case.toml:5:", "workpiece.spacing", "not a number"]),
    # Negative or zero sizes.
    dict(name="negative block size", text=variant('["3 um", "3 um"', '["-3 um", "3 um"'),
         fragments=["case.toml:4:", "workpiece.size[0]", "greater than zero"]),
    dict(name="zero spacing", text=variant('spacing = "1 um"', "spacing = 0"),
         fragments=["case.toml:5:", "workpiece.spacing", "greater than zero"]),
    dict(name="spacing larger than the block", text=variant('spacing = "1 um"', 'spacing = "4 um"'),
         fragments=["case.toml:5:", "workpiece.spacing", "larger than the block"]),
    dict(name="negative end time", text=variant('"0.002 us"', '"-1 us"'),
         fragments=["case.toml:2:", "run.end_time", "greater than zero"]),
    dict(name="zero frame interval", text=variant(extra="[output]\nframe_interval = 0\n"),
         fragments=[f"case.toml:{APPENDED + 1}:", "output.frame_interval", "greater than zero"]),
    dict(name="zero sphere radius", text=variant(extra='[tool]\nshape = "sphere"\nradius = 0\n'),
         fragments=["case.toml:14:", "tool.radius", "greater than zero"]),
    # The grain's paths (issue 14).
    dict(name="zero direction", text=variant(extra=GRAIN + "direction = [0, 0, 0]\n"),
         fragments=[f"case.toml:{APPENDED + 3}:", "tool.direction", "zero"]),
    dict(name="hold without indentation", text=variant(extra=GRAIN + 'hold = "1 ns"\n'),
         fragments=[f"case.toml:{APPENDED + 3}:", "tool.hold", "only to an indentation"]),
    dict(name="unload without indentation", text=variant(extra=GRAIN + "unload = true\n"),
         fragments=[f"case.toml:{APPENDED + 3}:", "tool.unload", "only to an indentation"]),
    dict(name="arc lowest point on the surface",
         text=variant(extra='[tool]\npreset = "paper_20ms"\npath = "arc"\nwheel_radius = "1 m"\ndepth_of_cut = 0\n'),
         fragments=["tool.depth_of_cut", "lowest point"]),
    dict(name="wheel radius below the depth of cut",
         text=variant(extra=GRAIN + 'path = "arc"\nwheel_radius = "0.5 um"\n'),
         fragments=[f"case.toml:{APPENDED + 4}:", "tool.wheel_radius", "below the depth of cut"]),
    # Out-of-range parameters.
    dict(name="cfl above one", text=variant(extra="[solver]\ncfl = 2\n"),
         fragments=[f"case.toml:{APPENDED + 1}:", "solver.cfl", "must be in (0, 1]"]),
    dict(name="smoothing factor below one", text=variant(extra="[solver]\nsmoothing_factor = 0.5\n"),
         fragments=[f"case.toml:{APPENDED + 1}:", "solver.smoothing_factor", "must be in [1, 3]"]),
    dict(name="porosity above one", text=variant(extra="[workpiece.porosity]\nvolume_fraction = 5\n"),
         fragments=[f"case.toml:{APPENDED + 1}:", "workpiece.porosity.volume_fraction", "must be in [0, 1)"]),
    dict(name="Poisson ratio above 0.5", text=variant("poisson_ratio = 0.25", "poisson_ratio = 0.6"),
         fragments=["case.toml:11:", "materials.m.poisson_ratio", "(-1, 0.5)"]),
    dict(name="negative friction", text=variant(extra=GRAIN + "friction = -0.1\n"),
         fragments=["case.toml:15:", "tool.friction", "must not be negative"]),
    dict(name="probe outside the block", text=variant(extra='[output]\nprobes = [["50 um", 0, "-1 um"]]\n'),
         fragments=[f"case.toml:{APPENDED + 1}:", "output.probes[0]", "outside the block"]),
    dict(name="grain deeper than the block", text=variant(extra='[tool]\npreset = "paper_20ms"\ndepth_of_cut = "5 um"\n'),
         fragments=["case.toml:14:", "tool.depth_of_cut", "through the whole block"]),
    # Inconsistent material parameters.
    dict(name="both elastic pairs", text=variant(extra='bulk_modulus = "100 GPa"\n'),
         fragments=[f"case.toml:{APPENDED}:", "materials.m.bulk_modulus", "not both"]),
    dict(name="Young's modulus without Poisson's ratio", text=variant("poisson_ratio = 0.25\n", ""),
         fragments=["case.toml:7: materials.m: poisson_ratio", "go together"]),
    dict(name="JH-2 with P_HEL above HEL",
         text=variant('model = "elastic"\ndensity = 3000\nyoungs_modulus = "200 GPa"\npoisson_ratio = 0.25\n',
                      'model = "jh2"\npreset = "sic_matrix"\nPHEL = "20 GPa"\n'),
         fragments=["case.toml:10:", "materials.m.PHEL", "must be < HEL"]),
    dict(name="undefined material", text=variant('material = "m"', 'material = "mm"'),
         fragments=["case.toml:6:", "workpiece.material", "not defined under [materials]"]),
    # Conflicting or incomplete keys.
    dict(name="travel without a grain", text=variant('end_time = "0.002 us"', 'travel = "5 um"'),
         fragments=["case.toml:2:", "run.travel", "no [tool]"]),
    dict(name="no end of the run", text=variant('end_time = "0.002 us"\n', ""),
         fragments=["run.end_time", "the run has no end"]),
    # Found by the random-case soak (docs/robustness.md): a grain driven against fixed side particles
    # blew up (now refused before the run), and pores with no room named neither file nor key.
    dict(name="grain touching a fixed face", text=variant('end_time = "0.002 us"', 'travel = "5 um"', GRAIN),
         fragments=["case.toml: workpiece.fixed: the grain ", "fixed", " face (its particle at"]),
    dict(name="pores with no room between the fibres",
         text=variant('material = "m"\n', 'material = "m"\n[workpiece.fibers]\nmaterial = "m"\ndiameter = "1 um"\n'
                      'pitch = "1.1 um"\n[workpiece.porosity]\nvolume_fraction = 0.01\npore_diameter = "1.5 um"\n'
                      'location = "matrix"\n'),
         fragments=["case.toml: workpiece.porosity.volume_fraction:", "could not reach"]),
    dict(name="sphere key on a tetra", text=variant(extra=GRAIN + 'radius = "5 um"\n'),
         fragments=["case.toml:15:", "tool.radius", 'applies only to shape = "sphere"']),
    dict(name="empty case file", text="", fragments=["workpiece"]),
    # Missing and unreadable files.
    dict(name="case file missing", text=None, args=["{dir}/no_such_case.toml"],
         fragments=["no_such_case.toml"]),
    dict(name="case file is a folder", text=None, args=["{dir}"], fragments=["{dir}"]),
    dict(name="STL file missing", text=variant(extra=STL_GRAIN),
         fragments=["case.toml:14:", "tool.file", "cannot find the STL file"]),
    dict(name="STL that is text", text=variant(extra=STL_GRAIN), files={"grain.stl": b"hello, not a mesh\n"},
         fragments=["grain.stl"], grain=True),
    dict(name="STL empty", text=variant(extra=STL_GRAIN), files={"grain.stl": b""},
         fragments=["grain.stl"], grain=True),
    dict(name="STL binary truncated", text=variant(extra=STL_GRAIN),
         files={"grain.stl": binary_stl(TETRA, announced=9)[:-30]}, fragments=["grain.stl"], grain=True),
    dict(name="STL open mesh", text=variant(extra=STL_GRAIN), files={"grain.stl": binary_stl(TETRA[:3])},
         fragments=["grain.stl"], grain=True),
    dict(name="STL with NaN", text=variant(extra=STL_GRAIN),
         files={"grain.stl": binary_stl([((float("nan"), 0, 0), (0, 1, 0), (1, 0, 0))] + TETRA[1:])},
         fragments=["grain.stl"], grain=True),
    # Command lines.
    dict(name="zero threads", text=MINIMAL, args=["--threads", "0"], fragments=["--threads"], named=False),
    dict(name="threads not a number", text=MINIMAL, args=["--threads", "many"], fragments=["--threads"],
         named=False),
    dict(name="unknown option", text=MINIMAL, args=["--frobnicate"], fragments=["--frobnicate"], named=False),
    dict(name="two case files", text=MINIMAL, args=["{case}"], fragments=["case.toml"]),
    dict(name="--set without a value", text=MINIMAL, args=["--set", "solver.cfl"],
         fragments=["--set solver.cfl", "key=value"]),
    dict(name="--set unknown key", text=MINIMAL, args=["--set", "solver.cfll=0.2"],
         fragments=["--set solver.cfll=0.2", "solver.cfll", "did you mean 'cfl'"]),
    dict(name="--set wrong unit", text=MINIMAL, args=["--set", "run.end_time=5 GPa"],
         fragments=["--set run.end_time=5 GPa", "run.end_time", "is a pressure"]),
    dict(name="--set out of range", text=MINIMAL, args=["--set", "solver.cfl=-1"],
         fragments=["--set solver.cfl=-1", "solver.cfl", "must be in (0, 1]"]),
    dict(name="--checkpoint-every negative", text=MINIMAL, args=["--checkpoint-every", "-1"],
         fragments=["--checkpoint-every"], named=False),
    # A graded block (docs/grading.md): without a grain its fine box must be given.
    dict(name="graded block without a fine box", text=MINIMAL, args=["--set", "workpiece.grading.levels=2"],
         fragments=["workpiece.grading.fine_min", "missing", "a case without [tool]"]),
    dict(name="grading levels too many", text=variant(extra="[workpiece.grading]\nlevels = 3\n"),
         fragments=[f"case.toml:{APPENDED + 1}: workpiece.grading.levels", "thinnest side"]),
    # Restarts.
    dict(name="--restart without a checkpoint", text=None, args=["--restart", "{dir}"],
         fragments=["--restart", "no checkpoint", "checkpoint.bin"]),
    dict(name="--restart of a file that is not a checkpoint", text=MINIMAL, args=["--restart", "{case}"],
         fragments=["not a scribesph checkpoint"]),
    # Output folders.
    dict(name="output folder holds a result", text=MINIMAL, out="existing",
         fragments=["--out", "already holds files", "--force"]),
    dict(name="output path is a file", text=MINIMAL, out="file", fragments=["--out", "not a folder"]),
]


class BadInput(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = Path(self.tmp.name)

    def tearDown(self):
        self.tmp.cleanup()

    def snapshot(self):
        return {str(p.relative_to(self.dir)): (p.read_bytes() if p.is_file() else None)
                for p in sorted(self.dir.rglob("*"))}

    def run_cli(self, args, cwd):
        return subprocess.run([BINARY, "run", *args], capture_output=True, text=True, cwd=cwd,
                              env={**os.environ, "OMP_NUM_THREADS": "1"}, timeout=120)

    def has_grain_contact(self):
        case = self.dir / "sphere.toml"
        case.write_text(variant(extra='[tool]\nshape = "sphere"\nradius = "1 um"\ndepth_of_cut = "0.5 um"\n'))
        r = self.run_cli([str(case), "--out", str(self.dir / "probe_out"), "--quiet"], self.dir)
        for p in sorted((self.dir / "probe_out").rglob("*"), reverse=True):
            p.rmdir() if p.is_dir() else p.unlink()
        if (self.dir / "probe_out").exists():
            (self.dir / "probe_out").rmdir()
        case.unlink()
        return "grain contact is not available" not in r.stderr

    def test_valid_case_runs(self):
        case = self.dir / "case.toml"
        case.write_text(MINIMAL)
        r = self.run_cli([str(case), "--out", str(self.dir / "out"), "--quiet"], self.dir)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue((self.dir / "out" / "summary.json").is_file())

    def test_table_has_enough_cases(self):
        self.assertGreaterEqual(len(CASES), 30)

    def test_every_bad_input_is_refused_cleanly(self):
        grain = self.has_grain_contact()
        for c in CASES:
            with self.subTest(c["name"]):
                self.check(c, grain)

    def check(self, c, grain):
        work = self.dir / c["name"].replace(" ", "_").replace("'", "").replace("/", "_")
        work.mkdir()
        if c.get("grain") and not grain:
            return  # checked once the binary has grain contact
        case = work / "case.toml"
        if c["text"] is not None:
            case.write_bytes(c["text"].encode("utf-8", "surrogateescape"))
        for name, data in c.get("files", {}).items():
            (work / name).write_bytes(data)
        out = work / "out"
        if c.get("out") == "existing":
            out.mkdir()
            (out / "forces.csv").write_text("time_s\n1\n")
        elif c.get("out") == "file":
            out.write_text("not a folder\n")

        def fill(s):
            return s.replace("{case}", str(case)).replace("{dir}", str(work))

        args = ([str(case)] if c["text"] is not None else []) + [fill(a) for a in c.get("args", [])]
        args += ["--out", str(out)]
        before = self.snapshot()
        r = self.run_cli(args, work)
        after = self.snapshot()

        self.assertEqual(r.returncode, 2, f"stdout: {r.stdout}\nstderr: {r.stderr}")
        lines = r.stderr.strip("\n").split("\n")
        self.assertEqual(len(lines), 1, f"one line expected:\n{r.stderr}")
        message = lines[0]
        if os.environ.get("SCRIBESPH_SHOW_MESSAGES"):
            print(f"{c['name']:40s} {message}")
        self.assertTrue(message.startswith("scribesph: error: "), message)
        if c["text"] is not None and c.get("named", True):
            self.assertIn(str(case), message)
        for fragment in c["fragments"]:
            self.assertIn(fill(fragment), message)
        self.assertEqual(before, after, "something was written")
        self.assertEqual(r.stdout, "")


if __name__ == "__main__":
    BINARY = os.path.abspath(sys.argv.pop(1) if len(sys.argv) > 1 else "build/scribesph")
    unittest.main()
