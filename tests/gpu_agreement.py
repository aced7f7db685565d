#!/usr/bin/env python3
"""ctest gpu.agreement: the CUDA backend against the CPU solver (docs/gpu.md).

  tests/gpu_agreement.py SCRIBESPH_BINARY SOURCE_DIR [WORK_DIR]

1. tests/gpu/elastic_scribe.toml (an elastic block scribed with friction, about 1000 steps) with
   --device gpu and --device cpu: forces.csv's forces agree to 1e-9 relative (of the largest |F| of
   the run) at every sample, the times to 1e-9 relative;
2. the built-in demo on both: summary.json's peak_fn_N and mean_fn_N agree to 0.5 %;
3. the GPU twice: forces.csv the same bytes (determinism).
Exits 77 (ctest's skip code, SKIP_RETURN_CODE) saying "skipped: no GPU" when the binary has no CUDA
backend or finds no device; 1 on a disagreement; 0 otherwise.
GPU_AGREEMENT_DEVICE=gpu-on-host runs the same comparisons with the backend on the host executor (a
check of this script on a machine without a GPU: there every difference is 0).
"""
import os
import csv
import json
import pathlib
import shutil
import subprocess
import sys
import tempfile

SKIP = 77


def run(binary, args, out):
    cmd = [binary, "run", *args, "--out", str(out), "--quiet", "--no-plot", "--force"]
    return subprocess.run(cmd, capture_output=True, text=True)


def forces(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return [(float(r["time_s"]), float(r["fx_N"]), float(r["fy_N"]), float(r["fz_N"])) for r in rows]


def main():
    binary, source = sys.argv[1], pathlib.Path(sys.argv[2])
    work = pathlib.Path(sys.argv[3]) if len(sys.argv) > 3 else pathlib.Path(tempfile.mkdtemp())
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    case = str(source / "tests" / "gpu" / "elastic_scribe.toml")

    device = os.environ.get("GPU_AGREEMENT_DEVICE", "gpu")
    gpu = run(binary, [case, "--device", device], work / "elastic-gpu")
    if gpu.returncode == 2 and "--device gpu:" in gpu.stderr:
        print("skipped: no GPU (" + gpu.stderr.strip().splitlines()[-1] + ")")
        return SKIP
    if gpu.returncode != 0:
        print("GPU run failed:", gpu.stderr)
        return 1
    cpu = run(binary, [case, "--device", "cpu"], work / "elastic-cpu")
    if cpu.returncode != 0:
        print("CPU run failed:", cpu.stderr)
        return 1
    again = run(binary, [case, "--device", device], work / "elastic-gpu-again")
    failures = []
    a, b = forces(work / "elastic-gpu" / "forces.csv"), forces(work / "elastic-cpu" / "forces.csv")
    if len(a) != len(b):
        failures.append(f"forces.csv: {len(a)} GPU rows, {len(b)} CPU rows")
    scale = max(max(abs(x) for r in b for x in r[1:]), 1e-300)
    worst = 0.0
    for ra, rb in zip(a, b):
        if abs(ra[0] - rb[0]) > 1e-9 * abs(rb[0]):
            failures.append(f"time {ra[0]} against {rb[0]}")
            break
        worst = max(worst, max(abs(x - y) for x, y in zip(ra[1:], rb[1:])) / scale)
    print(f"elastic case: {len(b)} samples, largest force difference {worst:.3e} of max |F| = {scale:.4g} N")
    if worst > 1e-9:
        failures.append(f"forces differ by {worst:.3e} relative (tolerance 1e-9)")
    if again.returncode != 0 or (work / "elastic-gpu" / "forces.csv").read_bytes() != (
            work / "elastic-gpu-again" / "forces.csv").read_bytes():
        failures.append("two GPU runs gave different forces.csv")

    for name, d in (("gpu", device), ("cpu", "cpu")):
        r = run(binary, ["--device", d], work / f"demo-{name}")
        if r.returncode != 0:
            failures.append(f"demo on {d} failed: {r.stderr}")
    if not failures:
        sg = json.loads((work / "demo-gpu" / "summary.json").read_text())
        sc = json.loads((work / "demo-cpu" / "summary.json").read_text())
        for key in ("peak_fn_N", "mean_fn_N"):
            rel = abs(sg[key] - sc[key]) / abs(sc[key])
            print(f"demo {key}: GPU {sg[key]:.6g} N, CPU {sc[key]:.6g} N, difference {100 * rel:.3f} %")
            if rel > 0.005:
                failures.append(f"demo {key} differs by {100 * rel:.3f} % (tolerance 0.5 %)")
        print(f"demo rate: GPU {sg.get('particle_steps_per_s', 0):.4g}, CPU {sc.get('particle_steps_per_s', 0):.4g} particle-steps/s")
    for f in failures:
        print("FAIL:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
