#!/usr/bin/env bash
# The README's first quick-start command: installs the dependencies, builds scribesph and runs the
# built-in scribing demo (`scribesph run` with no case: cases/demo.toml, a reduced paper case) into
# results/demo/ — forces.csv, forces.png, summary.json, frames — then the JH-2 material-point
# response of the SiC matrix in uniaxial strain next to it. Extra arguments go to `scribesph run`
# (e.g. --threads 2).
set -euo pipefail
cd "$(dirname "$0")/.."
"./scripts/install-deps.sh"
jobs=$(nproc 2>/dev/null || echo 2)
build_dir=$(./scripts/configure.sh)  # the test command's build folder and flags too
cmake --build "$build_dir" -j "$jobs" --target scribesph
./build/scribesph run --out results/demo --force "$@"
./build/scribesph material --model jh2 --preset sic_matrix --path uniaxial_strain \
  --strain -0.08 --rate 1 --steps 800 \
  --out results/demo/jh2_uniaxial_strain.csv --plot results/demo/jh2_uniaxial_strain.png
echo
echo "scribesph demo: results in results/demo/"
echo "  forces.csv, forces.png     force on the grain over its travel (F_n, F_t)"
echo "  summary.json               peak and mean forces, size and speed of the run"
echo "  frames.pvd, frames/*.vtu   fields for ParaView (or scripts/vtu_fields.py)"
echo "  jh2_uniaxial_strain.*      JH-2 material point (SiC matrix) in uniaxial strain"
