#!/usr/bin/env bash
# Builds scribesph and runs the whole test suite (the README's test command; CI runs it too).
#   scripts/test.sh              Release build in build/, all tests
#   scripts/test.sh --sanitize   Debug build with AddressSanitizer + UBSan in build-sanitize/
set -euo pipefail
cd "$(dirname "$0")/.."
"./scripts/install-deps.sh"

build_dir=build
cmake_args=(-DCMAKE_BUILD_TYPE=Release)
if [ "${1:-}" = "--sanitize" ]; then
  build_dir=build-sanitize
  cmake_args=(-DCMAKE_BUILD_TYPE=Debug -DSCRIBESPH_SANITIZE=ON -DSCRIBESPH_BUILD_BENCH=OFF)
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
fi
# Without a GPU the CUDA backend (built when nvcc is found, docs/gpu.md) is only compiled: one
# architecture (H100's) is check enough and halves nvcc's share of the build.
if ! command -v nvidia-smi >/dev/null 2>&1 || ! nvidia-smi -L >/dev/null 2>&1; then
  cmake_args+=(-DCMAKE_CUDA_ARCHITECTURES=90)
fi
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B "$build_dir" "${cmake_args[@]}" >/dev/null
cmake --build "$build_dir" -j "$jobs"
ctest --test-dir "$build_dir" --output-on-failure -j "$jobs"
