#!/usr/bin/python3
"""Look inside scribesph field frames without ParaView.

    vtu_fields.py FRAME.vtu [more.vtu ...]       point count, fields, their types and ranges
    vtu_fields.py RUN/frames.pvd                  the frames of a collection, then the last frame
    vtu_fields.py --check FRAME.vtu --points N --fields a,b [--pattern] [--time T]
                                                  exit 0 if the frame has N points and these fields

The frame is read with meshio (Debian's python3-meshio), a reader independent of the writer in
src/io/vtu_writer.cpp, which is why the tests use this script to verify what the writer wrote.

--pattern checks the values of a test frame bit for bit: the frame must have an Int32 field "id"
(the index of the point in the writer's arrays, so a subset can be checked as well), and component
c of a field with n components at point id must be (id*n + c) * 0.5 for Float64 fields, id*n + c for
Int32 fields and (id*n + c) mod 256 for UInt8 fields; the position is the Float64 pattern with n = 3.

As a library: load(path) -> meshio.Mesh, describe(mesh) -> list of dicts, pattern_errors(mesh).
"""
import argparse
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

try:
    import meshio
except ImportError:  # pragma: no cover - depends on the machine
    sys.exit("vtu_fields.py needs meshio: apt-get install python3-meshio")


def load(path):
    """The frame at `path` as a meshio.Mesh. A .pvtu (a distributed run's frame as one piece per
    rank, `scribesph run --frame-pieces`) is read piece by piece and joined in the order of the
    pieces' "id" field, which makes it the frame a serial run writes, with "id" added."""
    path = Path(path)
    if path.suffix == ".pvtu":
        return load_pieces(path)
    return meshio.read(str(path), file_format="vtu")


def load_pieces(path):
    root = ET.parse(str(path)).getroot()
    pieces = [meshio.read(str(path.parent / p.get("Source")), file_format="vtu") for p in root.iter("Piece")]
    if not pieces:
        raise ValueError(f"{path}: no pieces")
    ids = np.concatenate([m.point_data["id"] for m in pieces]).ravel()
    order = np.argsort(ids, kind="stable")
    points = np.concatenate([m.points for m in pieces])[order]
    data = {name: np.concatenate([m.point_data[name] for m in pieces])[order] for name in pieces[0].point_data}
    cells = [("vertex", np.arange(len(points)).reshape(-1, 1))]
    mesh = meshio.Mesh(points, cells, point_data=data)
    mesh.field_data = dict(pieces[0].field_data)
    return mesh


def pvd_frames(path):
    """[(time, frame path)] of a .pvd collection, in file order."""
    root = ET.parse(str(path)).getroot()
    folder = Path(path).parent
    return [(float(d.get("timestep")), folder / d.get("file")) for d in root.iter("DataSet")]


def components(array):
    return 1 if array.ndim == 1 else int(np.prod(array.shape[1:]))


def describe(mesh):
    """One dict per point field: name, dtype, components, min, max (over all components)."""
    rows = []
    for name, array in mesh.point_data.items():
        finite = array[np.isfinite(array)] if array.dtype.kind == "f" else array
        rows.append({
            "name": name,
            "dtype": str(array.dtype),
            "components": components(array),
            "min": finite.min() if finite.size else float("nan"),
            "max": finite.max() if finite.size else float("nan"),
        })
    return rows


def frame_time(mesh):
    value = mesh.field_data.get("TimeValue")
    return None if value is None else float(np.asarray(value).ravel()[0])


def pattern_value(ids, n, dtype):
    """Expected values for points `ids` of a field with n components, shape (len(ids), n)."""
    base = ids.astype(np.int64)[:, None] * n + np.arange(n, dtype=np.int64)[None, :]
    if dtype.kind == "f":
        return base.astype(np.float64) * 0.5
    if dtype == np.uint8:
        return (base % 256).astype(np.uint8)
    return base.astype(dtype)


def pattern_errors(mesh):
    """What differs from the --pattern test frame; empty if all matches bit for bit."""
    errors = []
    ids = mesh.point_data.get("id")
    if ids is None or ids.dtype != np.int32:
        return ["no Int32 field 'id'"]
    ids = ids.ravel()
    expected = pattern_value(ids, 3, np.dtype(np.float64))
    if mesh.points.dtype != np.float64 or not np.array_equal(mesh.points, expected):
        errors.append("positions differ from the pattern")
    for name, array in mesh.point_data.items():
        n = components(array)
        want = pattern_value(ids, n, array.dtype).reshape(array.shape)
        if not np.array_equal(array, want):
            bad = np.argwhere(array.reshape(len(ids), n) != want.reshape(len(ids), n))[0]
            errors.append(f"field '{name}' differs at point {bad[0]} component {bad[1]}")
    return errors


def check(args):
    path = Path(args.check)
    if path.with_name(path.name + ".tmp").exists():
        print(f"{path}: a temporary file was left next to the frame", file=sys.stderr)
        return 1
    mesh = load(path)
    errors = []
    if args.points is not None and len(mesh.points) != args.points:
        errors.append(f"{len(mesh.points)} points, expected {args.points}")
    if args.fields is not None:
        want = [f for f in args.fields.split(",") if f]
        if sorted(mesh.point_data) != sorted(want):
            errors.append(f"fields {sorted(mesh.point_data)}, expected {sorted(want)}")
    cell_types = [block.type for block in mesh.cells]
    if cell_types != ["vertex"] or len(mesh.cells[0].data) != len(mesh.points):
        errors.append(f"cells {cell_types}, expected one vertex cell per point")
    if args.time is not None and frame_time(mesh) != args.time:
        errors.append(f"time {frame_time(mesh)}, expected {args.time}")
    if args.pattern:
        errors += pattern_errors(mesh)
    for e in errors:
        print(f"{path}: {e}", file=sys.stderr)
    if not errors:
        print(f"{path}: ok ({len(mesh.points)} points, {len(mesh.point_data)} fields)")
    return 1 if errors else 0


def show(path):
    path = Path(path)
    if path.suffix == ".pvd":
        frames = pvd_frames(path)
        print(f"{path}: {len(frames)} frames")
        for time, frame in frames:
            print(f"  t = {time:.6g} s  {frame}")
        if not frames:
            return
        path = frames[-1][1]
    mesh = load(path)
    time = frame_time(mesh)
    print(f"{path}: {len(mesh.points)} points" + ("" if time is None else f", t = {time:.6g} s"))
    if len(mesh.points):
        lo, hi = mesh.points.min(axis=0), mesh.points.max(axis=0)
        print(f"  bounds  x [{lo[0]:.6g}, {hi[0]:.6g}]  y [{lo[1]:.6g}, {hi[1]:.6g}]  "
              f"z [{lo[2]:.6g}, {hi[2]:.6g}] m")
    for row in describe(mesh):
        print(f"  {row['name']:<24} {row['dtype']:<8} x{row['components']}  "
              f"min {row['min']:.6g}  max {row['max']:.6g}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("files", nargs="*", help=".vtu frames or a .pvd collection")
    parser.add_argument("--check", metavar="FRAME", help="verify FRAME; exit status 0 if it passes")
    parser.add_argument("--points", type=int, help="with --check: expected point count")
    parser.add_argument("--fields", help="with --check: expected point fields, comma-separated")
    parser.add_argument("--time", type=float, help="with --check: expected TimeValue")
    parser.add_argument("--pattern", action="store_true", help="with --check: test-pattern values")
    args = parser.parse_args(argv)
    if args.check:
        return check(args)
    if not args.files:
        parser.error("give a frame, a .pvd, or --check FRAME")
    for f in args.files:
        show(f)
    return 0


if __name__ == "__main__":
    sys.exit(main())
