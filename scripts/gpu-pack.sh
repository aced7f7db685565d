#!/usr/bin/env bash
# Prepares, on a development machine with nvcc (no GPU needed), what scripts/gpu-check.sh --prebuilt
# needs on a bare GPU machine that has CUDA, CMake and ninja but not the project's libraries (fmt,
# toml++, NLopt, GoogleTest, Google Benchmark): the CUDA build's binaries for sm_90 (H100/H200) and
# sm_80, and the shared libraries they load that such a machine may lack, in .gpu-pack/ (ignored
# by .gitignore; name it in the device call's `carry`, about 25 MB).
#   scripts/gpu-pack.sh [--jobs N]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
jobs=2
[[ "${1:-}" == "--jobs" ]] && jobs=${2:-2}
export PATH=/usr/local/cuda/bin:$PATH
cmake -S . -B build-cuda -G Ninja -DCMAKE_BUILD_TYPE=Release -DSCRIBESPH_CUDA=ON -DSCRIBESPH_BUILD_TESTS=ON \
  -DSCRIBESPH_BUILD_BENCH=ON "-DCMAKE_CUDA_ARCHITECTURES=80;90" > /dev/null
cmake --build build-cuda -j "$jobs" --target scribesph scribesph_tests bench_gpu
rm -rf .gpu-pack
mkdir -p .gpu-pack/bin .gpu-pack/lib
cp build-cuda/scribesph build-cuda/tests/scribesph_tests build-cuda/bench/bench_gpu .gpu-pack/bin/
# The libraries beyond the C and C++ runtimes (those the GPU image has, newer).
for b in .gpu-pack/bin/*; do
  ldd "$b" | awk '$3 ~ /^\// {print $3}'
done | sort -u | grep -vE '/(libc|libm|libgcc_s|libstdc\+\+|ld-linux[^/]*|libpthread|libdl|librt)\.so' |
  while read -r lib; do cp -L "$lib" .gpu-pack/lib/; done
git rev-parse HEAD > .gpu-pack/commit
du -sh .gpu-pack
ls .gpu-pack/lib
