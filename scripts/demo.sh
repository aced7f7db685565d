#!/usr/bin/env bash
# The README's first quick-start command: installs the dependencies, builds scribesph and runs the
# main demo into results/demo/:
#   1. the JH-2 response of the SiC matrix along a uniaxial-strain path (CSV + plot), the single
#      material-point test of explicit codes;
#   2. the SPH solver on a SiC block hit by an impacting slab (energy, probes, ParaView frames).
# (The scribing demo with the diamond grain, `scribesph run` with no case, arrives with the contact
# integration; see the README's status section.)
set -euo pipefail
cd "$(dirname "$0")/.."
"./scripts/install-deps.sh"
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$jobs" --target scribesph
mkdir -p results/demo
./build/scribesph material --model jh2 --preset sic_matrix --path uniaxial_strain \
  --strain -0.08 --rate 1 --steps 800 \
  --out results/demo/jh2_uniaxial_strain.csv --plot results/demo/jh2_uniaxial_strain.png
./build/scribesph run cases/verification/impact_block.toml --out results/demo/impact_block --force "$@"
echo
echo "scribesph demo: results in results/demo/"
echo "  jh2_uniaxial_strain.csv / .png   JH-2 material point (SiC matrix) in uniaxial strain"
echo "  impact_block/                    energy.csv, probes.csv, summary.json, frames.pvd (ParaView)"
