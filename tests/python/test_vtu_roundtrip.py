#!/usr/bin/python3
"""The post-processing scripts: plot_forces.py draws valid PNG/SVG files from forces.csv (also from a
file with only its header, or one with a torn last line), and vtu_fields.py reads and checks frames
and collections. The C++ writer's frames are checked with vtu_fields.py --check by the GoogleTest
IoTest.MeshioReadsBackExactlyWhatWasWritten; here the reader is tested against frames that meshio
itself wrote, so the two checks do not lean on each other.

Run by ctest as: /usr/bin/python3 test_vtu_roundtrip.py <path-to-scribesph> (the binary is unused).
"""
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

import numpy as np
import meshio

SOURCE = Path(__file__).resolve().parents[2]
PYTHON = "/usr/bin/python3"
PLOT = SOURCE / "scripts" / "plot_forces.py"
FIELDS = SOURCE / "scripts" / "vtu_fields.py"
HEADER = "time_s,tool_x_m,tool_y_m,tool_z_m,fx_N,fy_N,fz_N,fn_N,ft_N\n"
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def write_forces(path, samples, speed=20.0, peak=1.5):
    with open(path, "w") as f:
        f.write(HEADER)
        for i in range(samples):
            t = i * 1e-8
            fn = peak * np.sin(np.pi * i / max(samples - 1, 1))
            f.write(f"{t!r},{-2e-6 + speed * t!r},0,-1e-05,{0.1 * fn!r},0,{fn!r},{fn!r},{0.1 * fn!r}\n")


def run(*args):
    return subprocess.run([PYTHON, *map(str, args)], capture_output=True, text=True)


class PlotForces(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = Path(self.tmp.name)

    def tearDown(self):
        self.tmp.cleanup()

    def test_two_series_give_a_png_and_an_svg(self):
        a, b = self.dir / "a.csv", self.dir / "b.csv"
        write_forces(a, 50, speed=20.0)
        write_forces(b, 30, speed=40.0, peak=2.0)
        out = self.dir / "forces.png"
        r = run(PLOT, a, b, "-o", out, "--labels", "20 m/s", "40 m/s", "--svg")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(out.read_bytes()[:8], PNG_MAGIC)
        self.assertGreater(out.stat().st_size, 10000)
        self.assertIn(b"<svg", out.with_suffix(".svg").read_bytes()[:500])

    def test_time_axis(self):
        a = self.dir / "a.csv"
        write_forces(a, 10)
        out = self.dir / "t.png"
        r = run(PLOT, a, "-o", out, "--x", "time")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(out.read_bytes()[:8], PNG_MAGIC)

    def test_header_only_and_torn_files_are_plotted(self):
        empty, torn = self.dir / "empty.csv", self.dir / "torn.csv"
        empty.write_text(HEADER)
        write_forces(torn, 5)
        with open(torn, "a") as f:
            f.write("5e-08,1e-0")
        out = self.dir / "e.png"
        r = run(PLOT, empty, torn, "-o", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(out.read_bytes()[:8], PNG_MAGIC)

    def test_wrong_file_is_refused_with_its_name(self):
        bad = self.dir / "energy.csv"
        bad.write_text("time_s,kinetic_J\n0,1\n")
        r = run(PLOT, bad, "-o", self.dir / "x.png")
        self.assertEqual(r.returncode, 1)
        self.assertIn("energy.csv", r.stderr)
        r = run(PLOT, bad, bad, "-o", self.dir / "x.png", "--labels", "one")
        self.assertEqual(r.returncode, 1)


class VtuFields(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = Path(self.tmp.name)
        n = 12
        ids = np.arange(n, dtype=np.int32)
        base = lambda k: ids.astype(np.int64)[:, None] * k + np.arange(k)[None, :]
        self.mesh = meshio.Mesh(
            points=base(3) * 0.5,
            cells=[("vertex", np.arange(n).reshape(n, 1))],
            point_data={"id": ids, "pressure": ids * 0.5, "velocity": base(3) * 0.5,
                        "material": (ids % 256).astype(np.uint8)},
        )
        self.frame = self.dir / "frame_000000.vtu"
        meshio.write(self.frame, self.mesh, binary=True)

    def tearDown(self):
        self.tmp.cleanup()

    def test_check_passes_on_a_matching_frame(self):
        r = run(FIELDS, "--check", self.frame, "--points", 12, "--fields", "id,pressure,velocity,material",
                "--pattern")
        self.assertEqual(r.returncode, 0, r.stderr)

    def test_check_fails_on_a_mismatch(self):
        self.assertEqual(run(FIELDS, "--check", self.frame, "--points", 11).returncode, 1)
        self.assertEqual(run(FIELDS, "--check", self.frame, "--fields", "id").returncode, 1)
        self.mesh.point_data["pressure"][7] += 1e-12
        meshio.write(self.frame, self.mesh, binary=True)
        r = run(FIELDS, "--check", self.frame, "--pattern")
        self.assertEqual(r.returncode, 1)
        self.assertIn("pressure", r.stderr)

    def test_check_fails_when_a_temporary_was_left(self):
        (self.dir / "frame_000000.vtu.tmp").write_bytes(b"")
        self.assertEqual(run(FIELDS, "--check", self.frame).returncode, 1)

    def test_listing_a_frame_and_a_collection(self):
        r = run(FIELDS, self.frame)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("12 points", r.stdout)
        self.assertIn("velocity", r.stdout)
        pvd = self.dir / "frames.pvd"
        pvd.write_text('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n<Collection>\n'
                       '<DataSet timestep="5e-07" group="" part="0" file="frame_000000.vtu"/>\n'
                       '</Collection>\n</VTKFile>\n')
        r = run(FIELDS, pvd)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("1 frames", r.stdout)
        self.assertIn("12 points", r.stdout)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
