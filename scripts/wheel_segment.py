#!/usr/bin/python3
"""A wheel segment: several grains on the wheel's arc, one after another, at seeded random
protrusion heights (issue 29, docs/grinding.md "A wheel segment").

Reads a base case whose [tool] is a grain on the arc path (tool.path = "arc", wheel_radius,
depth_of_cut, speed, start_gap, feed) and writes a case with that grain repeated as [[tools]]:

- grain k (from 1) trails grain 1 by (k - 1) * spacing along the wheel's circumference: its
  start_gap is the base start_gap + (k - 1) * spacing, so it reaches the block (k - 1) * spacing /
  speed later on the same circle (near the block the arc of a wheel of radius R >> spacing runs
  along x: the x gap equals the arc length to (spacing / R)^2 / 8 relative, 2e-8 for 40 um on 50 mm);
- its protrusion: a height h_k drawn uniformly from [0, protrusion] (Python's random.Random(seed)),
  the most protruding grain cutting the base depth of cut: depth_k = depth - (max h - h_k), on a
  circle of radius R - (max h - h_k) about the same wheel centre;
- the feed's sign sets the kind of pass: down-grinding (the table moves with the grain at the bottom
  of the wheel, feed > 0) or up-grinding (against it, feed < 0), with the base feed's magnitude;
- run.travel grows by (n - 1) * spacing, so that the last grain makes the first one's pass. Each
  grain's lowest point is under the middle of the block (the arc path's placement); the table's
  motion between two grains' passes, feed * spacing / speed (1.6 nm for the paper's wheel and 40 um),
  is left out.

    /usr/bin/python3 scripts/wheel_segment.py BASE.toml OUT.toml --grains 3 --spacing "20 um" \\
        --protrusion "1.5 um" --seed 1 --mode up

Exit 2 with a message naming the option or the base key for bad input; nothing is written then.
"""
import argparse
import random
import re
import sys
import tomllib
from pathlib import Path

UNITS = {"m": 1.0, "mm": 1e-3, "um": 1e-6, "nm": 1e-9, "m/s": 1.0, "mm/s": 1e-3}


def fail(message):
    print(f"wheel_segment: {message}", file=sys.stderr)
    sys.exit(2)


def quantity(value, name):
    """A TOML value of the case file in SI: a number, or a string "<number> <unit>"."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return float(value)
    if isinstance(value, str):
        m = re.fullmatch(r"\s*([-+0-9.eE]+)\s*([a-z/]+)\s*", value)
        if m and m.group(2) in UNITS:
            try:
                return float(m.group(1)) * UNITS[m.group(2)]
            except ValueError:
                pass
    fail(f"{name}: cannot read {value!r} as a length or speed (a number in SI or e.g. \"10 um\")")


def without_tool_table(text):
    """The case text with its [tool] table (header to the next header) left out."""
    out, inside = [], False
    for line in text.splitlines(keepends=True):
        header = re.match(r"\s*\[\[?([^\]]+)\]\]?", line)
        if header:
            inside = header.group(1).strip() == "tool"
        if not inside:
            out.append(line)
    return "".join(out)


def toml_value(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, list):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    fail(f"cannot write {value!r}")


def segment(base, grains, spacing, protrusion, seed, mode):
    """The [[tools]] tables (dicts) and the run's travel for the segment."""
    tool = base.get("tool")
    if not isinstance(tool, dict):
        fail("the base case has no [tool] table")
    if tool.get("path") != "arc":
        fail("tool.path: the base grain must be on the wheel's arc (path = \"arc\")")
    if grains < 1:
        fail(f"--grains: at least 1, got {grains}")
    if spacing <= 0:
        fail(f"--spacing: must be positive, got {spacing}")
    if protrusion < 0:
        fail(f"--protrusion: must be zero or positive, got {protrusion}")
    radius = quantity(tool.get("wheel_radius"), "tool.wheel_radius")
    depth = quantity(tool.get("depth_of_cut", "10 um"), "tool.depth_of_cut")
    gap = quantity(tool.get("start_gap", "2 um"), "tool.start_gap")
    feed = abs(quantity(tool.get("feed", 0.0), "tool.feed"))
    rng = random.Random(seed)
    heights = [rng.uniform(0.0, protrusion) for _ in range(grains)]
    top = max(heights)
    tables = []
    for k, h in enumerate(heights):
        below = top - h  # how far grain k sits below the most protruding one
        if not depth - below > 0:
            fail(f"--protrusion: grain {k + 1} sits {below * 1e6:.4g} um below the highest, deeper than the depth "
                 f"of cut {depth * 1e6:.4g} um: it would not touch the block; give a smaller protrusion")
        t = dict(tool)
        t["depth_of_cut"] = depth - below
        t["wheel_radius"] = radius - below
        t["start_gap"] = gap + k * spacing
        t["feed"] = feed if mode == "down" else -feed
        tables.append(t)
    run = base.get("run", {})
    travel = quantity(run["travel"], "run.travel") + (grains - 1) * spacing if "travel" in run else None
    return tables, travel, heights


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("base", type=Path)
    p.add_argument("out", type=Path)
    p.add_argument("--grains", type=int, default=3)
    p.add_argument("--spacing", default="20 um", help="along the wheel's circumference between grains")
    p.add_argument("--protrusion", default="1 um", help="the range of the grains' random heights")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--mode", choices=["up", "down"], default="up")
    a = p.parse_args()
    try:
        text = a.base.read_text()
        base = tomllib.loads(text)
    except (OSError, tomllib.TOMLDecodeError) as e:
        fail(f"{a.base}: {e}")
    tables, travel, heights = segment(base, a.grains, quantity(a.spacing, "--spacing"),
                                      quantity(a.protrusion, "--protrusion"), a.seed, a.mode)
    out = without_tool_table(text)
    if travel is not None:
        out = re.sub(r"(?m)^(\s*travel\s*=\s*).*$", lambda m: m.group(1) + repr(travel), out, count=1)
    lines = [f"\n# A wheel segment: scripts/wheel_segment.py {a.base.name} --grains {a.grains} --spacing "
             f"\"{a.spacing}\" --protrusion \"{a.protrusion}\" --seed {a.seed} --mode {a.mode}",
             "# heights (um): " + ", ".join(f"{h * 1e6:.4f}" for h in heights)]
    for t in tables:
        lines.append("[[tools]]")
        lines += [f"{key} = {toml_value(value)}" for key, value in t.items()]
        lines.append("")
    a.out.parent.mkdir(parents=True, exist_ok=True)
    a.out.write_text(out.rstrip("\n") + "\n" + "\n".join(lines))
    print(f"wheel_segment: {len(tables)} grains into {a.out}")


if __name__ == "__main__":
    main()
