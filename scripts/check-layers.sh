#!/usr/bin/env bash
# The layers of src/ include one way: a file includes headers of its own folder, of the folders on
# its floor and of the floors below, never of a floor above (docs/architecture.md, Layers). This script
# reads every #include "..." under src/ and prints each one that runs back up; it is the ctest test
# `layers`. Standard library only, no build needed.
set -euo pipefail

# The floors, ground floor (1) first, one a line; folders on one floor are separated by spaces. The
# one place the order is written down by the code; docs/architecture.md draws and explains it.
FLOORS=(
  "core"
  "material geometry analysis"
  "sph"
  "contact parallel"
  "setup gpu"
  "io verify"
  "driver"
  "study"
  "app"
)

usage() {
  local order="" n
  for ((n = ${#FLOORS[@]}; n >= 1; n--)); do order+="$(printf '  floor %d  %s' "$n" "${FLOORS[n - 1]// /, }")"$'\n'; done
  cat <<EOF
Usage: scripts/check-layers.sh [--root DIR] [--help]

Checks that the folders of src/ include one way, up from the ground floor (floor 1):

${order}
(docs/architecture.md, Layers). A file may include headers of its own folder, of folders on its own
floor and of folders on lower floors, never of a higher floor. Every #include "..." of the files
under src/ (.hpp .cpp .inl .cu .cuh .hpp.in) is read; an include without a folder is a header of the
includer's folder or one generated from a src/FOLDER/NAME.in (build_info.hpp: core).

Prints one line per include that runs back up,
  src/FILE:LINE: FOLDER includes HIGHER_FOLDER/HEADER (floor N > M)
and one per include of, or file in, a folder that is on no floor (a new folder must be placed in
this script's FLOORS and in docs/architecture.md), then exits 1. Exits 0 with
  layers: N includes, none runs back up
when there is none, 2 for a bad command line.

  --root DIR  the source tree to check (default: the one this script is in)
  --help      this text
EOF
}

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
while (($#)); do
  case "$1" in
    -h | --help) usage; exit 0 ;;
    --root)
      [[ $# -ge 2 ]] || { echo "check-layers.sh: --root needs a folder" >&2; exit 2; }
      root="$2"; shift 2 ;;
    *) echo "check-layers.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ -d "$root/src" ]] || { echo "check-layers.sh: no src/ under $root" >&2; exit 2; }

exec /usr/bin/python3 - "$root" "$(IFS="|"; echo "${FLOORS[*]}")" <<'PYTHON'
import os
import re
import sys

root, floors_text = sys.argv[1], sys.argv[2]
floor_of = {}
for n, floor in enumerate(floors_text.split("|"), 1):
    for folder in floor.split():
        floor_of[folder] = n

src = os.path.join(root, "src")
suffixes = (".hpp", ".cpp", ".inl", ".cu", ".cuh", ".hpp.in")
include = re.compile(r'^\s*#\s*include\s*"([^"]+)"')

# Headers generated from a template: src/FOLDER/NAME.in gives NAME, included without a folder.
generated = {}
files = []
for folder, _, names in os.walk(src):
    for name in names:
        path = os.path.join(folder, name)
        if name.endswith(".in"):
            generated[name[: -len(".in")]] = os.path.relpath(folder, src).split(os.sep)[0]
        if name.endswith(suffixes):
            files.append(os.path.relpath(path, src))
files.sort()

def unplaced(folder):
    return (f"{folder} is on no floor: place it in FLOORS in scripts/check-layers.sh"
            " and in docs/architecture.md")

problems = []
checked = 0
for rel in files:
    parts = rel.split(os.sep)
    own = parts[0] if len(parts) > 1 else "src"
    with open(os.path.join(src, rel), encoding="utf-8", errors="replace") as f:
        lines = f.readlines()
    if own not in floor_of:
        problems.append(f"src/{rel}:1: {unplaced(own)}")
        continue
    for number, line in enumerate(lines, 1):
        m = include.match(line)
        if not m:
            continue
        header = m.group(1)
        checked += 1
        if "/" in header:
            target = header.split("/")[0]
        elif os.path.exists(os.path.join(src, own, header)):
            target = own
        elif header in generated:
            target = generated[header]
        else:
            problems.append(f"src/{rel}:{number}: {own} includes {header}, a header of no folder"
                            " of src/")
            continue
        if target not in floor_of:
            problems.append(f"src/{rel}:{number}: {own} includes {header}: {unplaced(target)}")
        elif floor_of[target] > floor_of[own]:
            problems.append(f"src/{rel}:{number}: {own} includes {header} "
                            f"(floor {floor_of[target]} > {floor_of[own]})")

for p in problems:
    print(p)
if problems:
    print(f"layers: {len(problems)} problems in {checked} includes (docs/architecture.md, Layers)",
          file=sys.stderr)
    sys.exit(1)
print(f"layers: {checked} includes, none runs back up")
PYTHON
