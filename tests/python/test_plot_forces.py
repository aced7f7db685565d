#!/usr/bin/python3
"""scripts/plot_forces.py: the running mean drawn over the sampled force, and the plot itself.

Run by ctest as: /usr/bin/python3 test_plot_forces.py <path-to-scribesph> (the binary is not used).
"""
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

import numpy as np

SCRIPTS = Path(__file__).resolve().parents[2] / "scripts"
sys.path.insert(0, str(SCRIPTS))
import plot_forces  # noqa: E402

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


class RunningMean(unittest.TestCase):
    # Samples every 0.2 um of travel, as the demo's 100 MHz at 20 m/s.
    travel = np.arange(0.0, 30.0 + 1e-9, 0.2)

    def test_constant_signal_is_unchanged(self):
        mean = plot_forces.running_mean(self.travel, np.full_like(self.travel, 0.7), 5.0)
        np.testing.assert_allclose(mean, 0.7, rtol=1e-14)

    def test_linear_ramp_is_unchanged_away_from_the_ends(self):
        # The centred mean of a linear function is its value at the centre; near the ends the window
        # is cut by the record and the mean moves inwards.
        ramp = 0.1 * self.travel + 0.2
        mean = plot_forces.running_mean(self.travel, ramp, 5.0)
        inside = (self.travel >= 2.5) & (self.travel <= 27.5)
        np.testing.assert_allclose(mean[inside], ramp[inside], rtol=1e-12)
        self.assertGreater(mean[0], ramp[0])
        self.assertLess(mean[-1], ramp[-1])

    def test_window_counts_the_samples_within_half_a_window(self):
        # A unit step at 10 um. At 11 um the window [8.5, 13.5] holds the samples 8.6 ... 13.4: 25,
        # of which 10.0 ... 13.4 (18) are one.
        step = (self.travel >= 10.0 - 1e-9).astype(float)
        mean = plot_forces.running_mean(self.travel, step, 5.0)
        self.assertAlmostEqual(mean[int(round(11.0 / 0.2))], 18.0 / 25.0, places=12)
        self.assertEqual(mean[int(round(5.0 / 0.2))], 0.0)

    def test_zero_window_means_no_mean(self):
        self.assertIsNone(plot_forces.running_mean(self.travel, self.travel, 0.0))


class Plot(unittest.TestCase):
    def test_writes_a_png_with_and_without_the_mean(self):
        with tempfile.TemporaryDirectory() as d:
            csv = Path(d) / "forces.csv"
            t = np.arange(0, 151) * 1e-8
            x = -2e-6 + 20.0 * t
            rows = [f"{ti:.9g},{xi:.9g},0,-6e-6,{-np.sin(ti * 1e7) ** 2:.6g},0,{np.sin(ti * 1e7) ** 2:.6g},"
                    f"{np.sin(ti * 1e7) ** 2:.6g},{np.sin(ti * 1e7) ** 2:.6g}" for ti, xi in zip(t, x)]
            csv.write_text("time_s,tool_x_m,tool_y_m,tool_z_m,fx_N,fy_N,fz_N,fn_N,ft_N\n" + "\n".join(rows) + "\n")
            for window in ("5", "0"):
                png = Path(d) / f"f{window}.png"
                r = subprocess.run([sys.executable, SCRIPTS / "plot_forces.py", csv, "-o", png, "--mean-window", window],
                                   capture_output=True, text=True)
                self.assertEqual(r.returncode, 0, r.stderr)
                self.assertEqual(png.read_bytes()[:8], PNG_MAGIC)
            r = subprocess.run([sys.executable, SCRIPTS / "plot_forces.py", csv, "-o", Path(d) / "x.png",
                                "--mean-window", "-1"], capture_output=True, text=True)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("--mean-window", r.stderr)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
