#!/usr/bin/env bash
# Builds scribesph and runs the whole test suite (the README's test command; CI runs it too).
#   scripts/test.sh              Release build in build/, all tests
#   scripts/test.sh --sanitize   Debug build with AddressSanitizer + UBSan in build-sanitize/
set -euo pipefail
cd "$(dirname "$0")/.."
"./scripts/install-deps.sh"

sanitize=()
if [ "${1:-}" = "--sanitize" ]; then
  sanitize=(--sanitize)
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
fi
# The demo's build folder and flags (scripts/configure.sh): after scripts/demo.sh only the tests
# are left to build.
build_dir=$(./scripts/configure.sh "${sanitize[@]}")
jobs=$(nproc 2>/dev/null || echo 2)
cmake --build "$build_dir" -j "$jobs"
ctest --test-dir "$build_dir" --output-on-failure -j "$jobs"
