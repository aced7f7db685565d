#!/usr/bin/env bash
# Installs every build, test and plotting dependency of scribesph from Debian packages.
# Safe to run again: it installs only what is missing. Needs root (or sudo) and apt-get.
# Why each package: docs/dependencies.md.
set -euo pipefail

packages=(
  g++ cmake make pkg-config git
  libtomlplusplus-dev   # case files (TOML)
  libcli11-dev          # command line
  libfmt-dev            # formatting (g++ 12 has no <format>)
  nlohmann-json3-dev    # summary.json, study tables
  libgtest-dev          # tests
  libbenchmark-dev      # benchmarks
  libnlopt-dev          # derivative-free optimisers for calibration
  libopenmpi-dev openmpi-bin  # optional: distributed runs (mpirun -np N scribesph run, docs/mpi.md)
  python3 python3-numpy python3-matplotlib python3-meshio  # plots; independent VTU reader in tests
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "scribesph: installing missing Debian packages: ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update
"${sudo_cmd[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
