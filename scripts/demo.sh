#!/usr/bin/env bash
# Installs the dependencies, builds scribesph and runs the built-in demo case (the README's first
# quick-start command). Results go to results/demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
"./scripts/install-deps.sh"
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$jobs" --target scribesph
./build/scribesph demo --out results/demo "$@"
