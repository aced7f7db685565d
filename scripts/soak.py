#!/usr/bin/python3
"""A random-case soak: generate valid cases from the case schema, run each, classify the result.

    scripts/soak.sh [--cases N] [--seed S] [--minutes M] [--jobs J] [--out DIR] [--binary PATH]
    scripts/soak.sh --rerun DIR/failing/CASE_ID            run one saved case again, classify it

Each case is drawn from its own generator, seeded by (seed, index), so the same seed gives the same
cases, case k of a soak is the same whatever N is, and a failing case reruns alone. Every value lies
inside the range the schema documents (`scribesph schema`; the CFL number inside the range
docs/stability.md measured stable). The census (`scribesph info --json --no-sample`) bounds each case
to a few seconds of work: where the particle-steps the case asks for exceed --particle-steps, its
end time is cut to what that budget buys (`run.end_time`), and its wall-clock limit is taken from
that count at a slow rate.

Classes (docs/robustness.md, "The random-case soak"):
  finished  exit 0, every output parses, no NaN or inf in it, the energy account closes where
            summary.json says it is a valid check;
  refused   exit 2 before any work, one line naming the key (`file[:line]: section.key: reason`),
            and nothing written in the output folder;
  stopped   exit 3 with a stop the docs name as the right answer for that input (DOCUMENTED_STOPS);
  defect    anything else: a crash or signal, exit 3 for a blow-up, an internal error, a hang past
            the limit, NaN/inf or an unparsable output, an energy account off, a refusal that names
            no key or leaves files behind.
Each case that is not finished or refused is written to OUT/failing/ID/ (case.toml, the run's
stderr, why.txt) so that it reruns alone. Exit status: 0 when no case is a defect, 1 otherwise.
"""
import argparse
import concurrent.futures
import csv
import json
import math
import os
import random
import re
import shutil
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
UM = 1e-6

# Stops the docs name as the right answer for the input (docs/running.md, "When a run fails").
# Stops during a run that the docs name as the right answer for the input:
DOCUMENTED_STOPS = [
    # an elastic workpiece (which neither yields nor fails) stressed beyond half its Young's modulus
    # (docs/robustness.md, "The elastic deep plough"): a material that cannot yield ploughed deep
    re.compile(r"run failed: von Mises stress [0-9.e+]+ GPa beyond the material.s range "),
]
# A refusal names the case key: "FILE[:LINE]: section.key[.sub]: reason" or a --set override.
REFUSAL = re.compile(r"error: [^\n]*?: (run|solver|workpiece|materials|tool|output)(\.[A-Za-z0-9_]+)+: ")
ENERGY_TOLERANCE = 0.05  # |total_J(t) - total_J(0)| / scale, where the account is a valid check
FACES = ["top", "bottom", "front", "back", "left", "right", "front_lower_half"]
DEFAULT_FIXED = ["bottom", "back", "left", "right", "front_lower_half"]


# ----------------------------------------------------------------------------------------------
# The case generator.


def um(x):
    return f"{x:.4g} um"


def draw_material(rng, role):
    """A material table: elastic or JH-2 (one of its presets), as the schema allows."""
    if rng.random() < 0.3:
        return {
            "model": "elastic",
            "density": round(rng.uniform(2500.0, 3600.0), 1),
            "youngs_modulus": f"{rng.uniform(150.0, 450.0):.4g} GPa",
            "poisson_ratio": round(rng.uniform(0.1, 0.35), 3),
        }
    preset = "sic_fiber" if role == "fiber" and rng.random() < 0.8 else rng.choice(["sic_matrix", "sic_fiber"])
    return {"model": "jh2", "preset": preset}


def draw_block(rng):
    """Block size and a spacing that gives a few hundred to a few thousand particles."""
    while True:
        size = [rng.uniform(12.0, 40.0), rng.uniform(16.0, 40.0), rng.uniform(6.0, 20.0)]
        spacing = rng.choice([1.0, 1.25, 1.5, 2.0, 2.5, 3.0])
        count = math.prod(max(1, round(s / spacing)) for s in size)
        if 150 <= count <= 2500 and spacing <= min(size) / 3.0:
            return size, spacing


def draw_grain(rng, spacing, depth):
    shape = rng.choices(["tetra", "sphere", "berkovich", "vickers", "cone", "stl"], [4, 3, 1, 1, 1, 1])[0]
    tool = {"shape": shape}
    if shape == "tetra":
        tool["preset"] = rng.choice(["paper_20ms", "paper_40ms"])
    elif shape == "sphere":
        tool["radius"] = um(rng.uniform(max(2.0 * spacing, depth), max(2.0 * spacing, depth, 15.0)))
    elif shape == "cone":
        tool["cone_angle"] = f"{rng.uniform(40.0, 80.0):.4g} deg"
    elif shape == "stl":
        tool["file"] = str(ROOT / "fuzz/corpus/stl/tetra_ascii.stl")
        tool["scale"] = um(rng.uniform(10.0, 25.0))
    if shape in ("sphere", "berkovich", "vickers", "cone", "tetra") and rng.random() < 0.25:
        tool["surface"] = "mesh"
    return tool


def draw_case(seed, index):
    """Case `index` of soak `seed`: a dict of TOML tables, every value inside its documented range."""
    rng = random.Random(f"scribesph-soak:{seed}:{index}")
    size, spacing = draw_block(rng)
    lx, ly, lz = size
    materials = {"matrix": draw_material(rng, "matrix")}
    workpiece = {"size": [um(s) for s in size], "spacing": um(spacing), "material": "matrix"}
    r = rng.random()
    if r < 0.3:
        workpiece["fixed"] = DEFAULT_FIXED
    elif r < 0.4:
        workpiece["fixed"] = []
    else:  # mostly the supports a scribe can have; the top and the front (the grain's way in) rarely
        faces = DEFAULT_FIXED if rng.random() < 0.85 else FACES
        workpiece["fixed"] = sorted(rng.sample(faces, rng.randint(1, len(faces) - 1)), key=FACES.index)
    case = {"workpiece": workpiece, "materials": materials}
    if rng.random() < 0.45:
        materials["fiber"] = draw_material(rng, "fiber")
        pitch = rng.uniform(2.0 * spacing, max(2.5 * spacing, min(lx, ly, lz) / 1.5))
        orientation = rng.choice(["transversal", "normal", "longitudinal", "axis"])
        if orientation == "axis":
            orientation = [round(rng.uniform(-1, 1), 3) for _ in range(3)]
            if all(abs(a) < 1e-3 for a in orientation):
                orientation = [1.0, 0.0, 0.0]
        case["workpiece.fibers"] = {
            "material": "fiber",
            "diameter": um(rng.uniform(spacing, pitch)),
            "pitch": um(pitch),
            "orientation": orientation,
            "packing": rng.choice(["square", "hexagonal"]),
        }
    if rng.random() < 0.25:
        locations = ["matrix", "interface", "anywhere"] if "fiber" in materials else ["anywhere"]
        case["workpiece.porosity"] = {
            "volume_fraction": round(rng.uniform(0.0, 0.15), 3),
            "pore_diameter": um(rng.uniform(spacing, 3.0 * spacing)),
            "seed": rng.randint(0, 1000),
            "location": rng.choice(locations),
        }
    case["solver"] = {
        "failure": rng.choice(["erode", "fluid"]),
        "cfl": round(rng.uniform(0.1, 0.65), 3),
        "kernel": rng.choice(["wendland_c2", "cubic_spline"]),
    }
    depth = spacing + (lz / 2.0 - spacing) * rng.random() ** 2  # shallow cuts more often (a grain's width grows with depth)
    tool = draw_grain(rng, spacing, depth)
    speed = math.exp(rng.uniform(math.log(1.0), math.log(100.0)))
    tool.update({
        "depth_of_cut": um(depth),
        "start_gap": um(0.0 if rng.random() < 0.5 else rng.uniform(0.0, 1.0) * spacing),
        "speed": f"{speed:.4g} m/s",
        "friction": 0.0 if rng.random() < 0.2 else round(rng.uniform(0.0, 0.8), 3),
    })
    run = {}
    path = rng.choices(["scribe", "scribe_angle", "scribe_inclined", "indent", "arc"], [5, 2, 1, 2, 2])[0]
    if path.startswith("scribe"):
        direction = [1.0, 0.0, 0.0]
        if path == "scribe_angle":
            # mostly with a +x component (the default placement needs one; tool.start is not drawn)
            a = rng.uniform(-0.45 * math.pi, 0.45 * math.pi) if rng.random() < 0.85 else rng.uniform(-math.pi, math.pi)
            direction = [round(math.cos(a), 4), round(math.sin(a), 4), 0.0]
        tool["direction"] = direction
        if path == "scribe_inclined":
            tool["inclination"] = f"{rng.uniform(-30.0, 30.0):.3g} deg"
        run["travel"] = um((rng.uniform(0.2, 0.8) if rng.random() < 0.7 else rng.uniform(0.8, 1.6)) * lx)
    elif path == "indent":
        tool["direction"] = [0.0, 0.0, -1.0]
        hold = rng.choice([0.0, rng.uniform(0.0, 20.0)])
        if hold > 0.0:
            tool["hold"] = f"{hold:.3g} ns"
        gap = float(tool["start_gap"].split()[0])
        down = (gap + depth) * UM / speed + hold * 1e-9
        if rng.random() < 0.6:
            tool["unload"] = True  # ends when contact is lost; the end time only bounds it
            run["end_time"] = f"{(down + (gap + depth) * UM / speed) * 1.5 * 1e9:.4g} ns"
        else:
            run["end_time"] = f"{down * 1.2 * 1e9:.4g} ns"
    else:
        tool["path"] = "arc"
        tool["wheel_radius"] = um(rng.uniform(1.5 * depth + 5.0, 500.0))
        if rng.random() < 0.5:
            tool["feed"] = f"{rng.uniform(-0.3, 0.3) * speed:.4g} m/s"
        run["travel"] = um(rng.uniform(0.5, 1.5) * lx)
    case["tool"] = tool
    case["run"] = run
    case["output"] = {"force_sample_rate": "200 MHz", "frame_interval": "1 s"}
    return case


def toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    return "[" + ", ".join(toml_value(x) for x in v) + "]"


def case_toml(case, header=""):
    order = ["run", "solver", "workpiece", "workpiece.fibers", "workpiece.porosity"]
    names = [n for n in order if n in case] + sorted(n for n in case if n not in order and n != "materials")
    out = [header] if header else []
    for name in names:
        out.append(f"[{name}]")
        out += [f"{k} = {toml_value(v)}" for k, v in case[name].items()]
        out.append("")
    for name, table in case.get("materials", {}).items():
        out.append(f"[materials.{name}]")
        out += [f"{k} = {toml_value(v)}" for k, v in table.items()]
        out.append("")
    return "\n".join(out)


# ----------------------------------------------------------------------------------------------
# Running and classifying one case.


def finite_csv(path):
    """None when every cell of the table is a finite number and the header has the row's width."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return f"{path.name}: empty"
    width = len(rows[0])
    for n, row in enumerate(rows[1:], start=2):
        if len(row) != width:
            return f"{path.name}:{n}: {len(row)} cells for {width} columns"
        for cell in row:
            try:
                value = float(cell)
            except ValueError:
                continue  # a text column (a material name)
            if not math.isfinite(value):
                return f"{path.name}:{n}: {cell}"
    return None


def energy_drift(path):
    """The account's error, max_t |total(t) - total(0)| or the largest energy the grain's interface
    gave back (-friction_heat_J where negative: a passive interface only dissipates), whichever is
    larger, and the scale max_t |W| + K(0) + I(0) it is measured against."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return 0.0, 0.0
    total0 = float(rows[0]["total_J"])
    scale = float(rows[0]["kinetic_J"]) + float(rows[0]["internal_J"])
    scale += max(abs(float(r["contact_work_J"])) for r in rows)
    drift = max(abs(float(r["total_J"]) - total0) for r in rows)
    gain = max(-float(r["friction_heat_J"]) for r in rows)
    return max(drift, gain), scale


def frame_problem(path):
    """Why the frame does not read back (meshio, a reader independent of ours) or holds a NaN/inf."""
    import meshio
    import numpy as np
    try:
        mesh = meshio.read(str(path), file_format="vtu")
    except Exception as e:  # any failure of the reader is the frame's defect
        return f"{path.name}: {e}"
    arrays = [("points", mesh.points)] + list(mesh.point_data.items())
    for name, values in arrays:
        if values.dtype.kind == "f" and not np.all(np.isfinite(values)):
            return f"{path.name}: {name} holds NaN or inf"
    return None


def reject_constant(name):
    raise ValueError(f"non-finite number {name}")


def check_outputs(out):
    """Why the outputs of a finished run are wrong, or None."""
    try:
        summary = json.loads((out / "summary.json").read_text(), parse_constant=reject_constant)
    except (OSError, ValueError) as e:
        return f"summary.json: {e}", None
    for name in ("forces.csv", "energy.csv", "probes.csv"):
        if (out / name).exists():
            why = finite_csv(out / name)
            if why:
                return why, None
    try:
        ET.parse(out / "frames.pvd")
        frames = sorted((out / "frames").glob("*.vtu"))
        if frames:
            why = frame_problem(frames[-1])
            if why:
                return why, None
    except (OSError, ET.ParseError) as e:
        return f"frames.pvd: {e}", None
    drift, scale = energy_drift(out / "energy.csv")
    relative = drift / scale if scale > 0 else 0.0
    balance = summary.get("energy_balance", {})
    if balance.get("valid", True) and scale > 1e-14 and relative > ENERGY_TOLERANCE:
        return f"energy balance off by {relative:.3g} of {scale:.3g} J", relative
    return None, relative


def run_process(args, timeout):
    start = time.monotonic()
    try:
        p = subprocess.run(args, capture_output=True, text=True, timeout=timeout)
        return p.returncode, p.stdout, p.stderr, time.monotonic() - start
    except subprocess.TimeoutExpired as e:
        err = e.stderr.decode(errors="replace") if isinstance(e.stderr, bytes) else (e.stderr or "")
        return None, "", err, time.monotonic() - start


def census(binary, case_file):
    rc, out, err, _ = run_process([binary, "info", str(case_file), "--json", "--no-sample"], 60)
    if rc == 0:
        return json.loads(out), None
    return None, (rc, err)


def classify_refusal(rc, err, out_dir):
    if rc != 2:
        return "defect", f"exit {rc} before the run: {err.strip()[-400:]}"
    line = err.strip()
    if not REFUSAL.search(line):
        return "defect", f"refused without naming a key: {line[-400:]}"
    if out_dir.exists() and any(out_dir.iterdir()):
        return "defect", f"refused but wrote {sorted(p.name for p in out_dir.iterdir())}"
    return "refused", line.splitlines()[-1][:300]


def run_case(binary, case, work, budget):
    """Run one case in `work`; return a result row."""
    work.mkdir(parents=True, exist_ok=True)
    case_file = work / "case.toml"
    case_file.write_text(case_toml(case))
    row = {"particles": 0, "steps_estimate": 0, "capped": False, "wall_s": 0.0, "energy_relative": "",
           # the workpiece's models, matrix first: "elastic", "jh2/elastic" (matrix/fibre)
           "materials": "/".join(m.get("model", "") for m in case.get("materials", {}).values())}
    info, refusal = census(binary, case_file)
    out_dir = work / "out"
    if info is not None:
        particles = int(info["particles"])
        steps = float(info["steps"])
        dt = float(info["dt_s"])
        row["particles"] = particles
        if particles * steps > budget:
            end_time = budget / particles * dt
            case["run"] = {"end_time": f"{end_time * 1e9:.6g} ns"}
            case_file.write_text(case_toml(case))
            steps = end_time / dt
            row["capped"] = True
        row["steps_estimate"] = int(steps)
    # A slow rate (a loaded core, failure growing the neighbour lists) and the set-up's own time.
    limit = 60.0 + 3.0 * row["particles"] * max(row["steps_estimate"], 1) / 1e5
    row["limit_s"] = round(limit)
    rc, _, err, wall = run_process(
        [binary, "run", str(case_file), "--out", str(out_dir), "--quiet", "--no-plot", "--threads", "1"], limit)
    row["wall_s"] = round(wall, 2)
    row["rc"] = rc
    if rc is None:
        klass, why = "defect", f"hang: still running after {limit:.0f} s"
    elif refusal is not None:
        klass, why = classify_refusal(rc, err, out_dir)
        if klass == "refused" and refusal[0] != 2:
            klass, why = "defect", f"info exit {refusal[0]}, run refused: {why}"
    elif rc == 0:
        why, relative = check_outputs(out_dir)
        try:
            summary = json.loads((out_dir / "summary.json").read_text())
            row["fast_debris"] = summary.get("debris", {}).get("fast_particles", "")
            # How much of the penalty contact's margin the run used (docs/contact.md).
            depth = summary.get("peak_penetration_spacings")
            row["peak_penetration"] = "" if depth is None else f"{depth:.3g}"
        except (OSError, ValueError):
            pass
        row["energy_relative"] = "" if relative is None else f"{relative:.3g}"
        klass = "finished" if why is None else "defect"
    elif rc == 2:
        klass, why = classify_refusal(rc, err, out_dir)
        why = "info accepted it; " + why if klass == "defect" else why
    elif rc == 3 and any(p.search(err) for p in DOCUMENTED_STOPS):
        klass, why = "stopped", err.strip().splitlines()[-1][:300]
    else:
        tail = err.strip().splitlines()[-1] if err.strip() else ""
        klass, why = "defect", f"exit {rc}: {tail[:400]}"
    row["class"], row["why"] = klass, why
    (work / "stderr.txt").write_text(err)
    (work / "why.txt").write_text(f"{klass}: {why}\n")
    return row


def soak_one(binary, seed, index, root, budget):
    case = draw_case(seed, index)
    work = root / "cases" / f"{seed}-{index:05d}"
    shutil.rmtree(work, ignore_errors=True)
    row = run_case(binary, case, work, budget)
    row.update({"seed": seed, "index": index})
    if row["class"] in ("defect", "stopped"):
        keep = root / "failing" / f"{seed}-{index:05d}"
        shutil.rmtree(keep, ignore_errors=True)
        keep.mkdir(parents=True)
        header = f"# soak seed {seed}, case {index}: {row['class']}: {row['why']}\n".replace("\n", " ") + "\n"
        (keep / "case.toml").write_text(case_toml(case, header))
        shutil.copy(work / "stderr.txt", keep / "stderr.txt")
        shutil.copy(work / "why.txt", keep / "why.txt")
    shutil.rmtree(work, ignore_errors=True)
    return row


COLUMNS = ["seed", "index", "class", "rc", "particles", "steps_estimate", "capped", "wall_s", "limit_s",
           "energy_relative", "fast_debris", "peak_penetration", "materials", "why"]


def print_table(rows, stream=sys.stdout):
    classes = ["finished", "refused", "stopped", "defect"]
    counts = {k: sum(1 for r in rows if r["class"] == k) for k in classes}
    print(f"soak: {len(rows)} cases", file=stream)
    for k in classes:
        print(f"  {k:<9} {counts[k]:>6}", file=stream)
    reasons = {}
    for r in rows:
        if r["class"] in ("refused", "stopped", "defect"):
            key = re.sub(r"[-+]?\d[\d.e+-]*", "#", r["why"])[:110]
            reasons.setdefault((r["class"], key), []).append(f"{r['seed']}-{r['index']}")
    for (k, why), ids in sorted(reasons.items(), key=lambda kv: (kv[0][0], -len(kv[1]))):
        print(f"  {k:<9} {len(ids):>5} × {why}   e.g. {ids[0]}", file=stream)
    return counts


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cases", type=int, default=100)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--first", type=int, default=0, help="index of the first case (to continue a soak)")
    ap.add_argument("--minutes", type=float, default=0.0, help="start no case after this many minutes (0: no limit)")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--particle-steps", type=float, default=3e6, help="work per case, particles × steps")
    ap.add_argument("--out", default="results/soak")
    ap.add_argument("--binary", default=str(ROOT / "build/scribesph"))
    ap.add_argument("--rerun", help="a saved case folder (OUT/failing/ID): run it again and classify it")
    a = ap.parse_args()
    binary = str(Path(a.binary).resolve())
    root = Path(a.out).resolve()
    if a.rerun:
        case_dir = Path(a.rerun)
        import tomllib
        case = tomllib.loads((case_dir / "case.toml").read_text())
        flat = {}
        for name, table in case.items():
            if name == "workpiece":
                flat["workpiece"] = {k: v for k, v in table.items() if not isinstance(v, dict)}
                for sub in ("fibers", "porosity"):
                    if sub in table:
                        flat[f"workpiece.{sub}"] = table[sub]
            else:
                flat[name] = table
        shutil.rmtree(root / "rerun", ignore_errors=True)
        row = run_case(binary, flat, root / "rerun", a.particle_steps * 100)
        print(f"{row['class']}: {row['why']}")
        return 0 if row["class"] != "defect" else 1
    root.mkdir(parents=True, exist_ok=True)
    start = time.monotonic()
    rows = []
    results = root / f"results-seed{a.seed}.csv"
    with open(results, "a" if a.first else "w", newline="") as f, concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        writer = csv.DictWriter(f, COLUMNS, extrasaction="ignore")
        if f.tell() == 0:
            writer.writeheader()
        pending = set()
        index = a.first
        while index < a.first + a.cases or pending:
            while (index < a.first + a.cases and len(pending) < a.jobs
                   and not (a.minutes > 0 and time.monotonic() - start > 60.0 * a.minutes)):
                pending.add(pool.submit(soak_one, binary, a.seed, index, root, a.particle_steps))
                index += 1
            if not pending:
                break
            done, pending = concurrent.futures.wait(pending, return_when=concurrent.futures.FIRST_COMPLETED)
            for fut in done:
                row = fut.result()
                rows.append(row)
                writer.writerow(row)
                f.flush()
                if row["class"] == "defect":
                    print(f"soak: defect {row['seed']}-{row['index']}: {row['why']}", file=sys.stderr, flush=True)
    rows.sort(key=lambda r: r["index"])
    counts = print_table(rows)
    print(f"soak: results in {results}; failing cases in {root / 'failing'}")
    return 1 if counts["defect"] else 0


if __name__ == "__main__":
    sys.exit(main())
