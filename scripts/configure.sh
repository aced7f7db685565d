#!/usr/bin/env bash
# Configures the build folder that both quick-start commands use (scripts/demo.sh, scripts/test.sh),
# with the same flags, so that the test command builds only what the demo did not (the tests):
#   scripts/configure.sh              Release build in build/
#   scripts/configure.sh --sanitize   Debug build with AddressSanitizer + UBSan in build-sanitize/
# Prints the build folder. Without a GPU the CUDA backend (built when nvcc is found, docs/gpu.md) is
# only compiled: one architecture (H100's) is check enough and halves nvcc's share of the build.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=build
cmake_args=(-DCMAKE_BUILD_TYPE=Release)
if [ "${1:-}" = "--sanitize" ]; then
  build_dir=build-sanitize
  cmake_args=(-DCMAKE_BUILD_TYPE=Debug -DSCRIBESPH_SANITIZE=ON -DSCRIBESPH_BUILD_BENCH=OFF)
fi
if ! command -v nvidia-smi >/dev/null 2>&1 || ! nvidia-smi -L >/dev/null 2>&1; then
  cmake_args+=(-DCMAKE_CUDA_ARCHITECTURES=90)
fi
cmake -S . -B "$build_dir" "${cmake_args[@]}" >/dev/null
echo "$build_dir"
