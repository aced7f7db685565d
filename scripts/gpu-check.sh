#!/usr/bin/env bash
# The GPU checks of issue 16 in one short run, for a machine with an NVIDIA GPU and nvcc (about
# 10 minutes on an H100 with 16 cores: most of it the build). Writes everything into OUT_DIR (default
# $OUT, else results/gpu-check):
#   build.log             the CUDA build (build-cuda/, Release, CMAKE_CUDA_ARCHITECTURES native)
#   nvidia-smi.txt        the GPU, driver and CUDA versions
#   gtest.txt             the backend's tests (GpuBackendOnHost*, DeviceCli*, Shared*) on this build
#   agreement.txt         ctest gpu.agreement: GPU vs CPU (elastic forces to 1e-9, demo F_n to 0.5 %)
#   bench_gpu_*.txt       particle-steps/s of the JH-2 impact block (60^3, 100^3 particles)
#   demo-gpu/, paper-gpu/ the demo and 200 steps of a paper case on the GPU (summary.json: rates)
#   figures.md            the measured figures, one table, with the GPU named
#   scripts/gpu-check.sh [OUT_DIR] [--jobs N]
set -uo pipefail
out=${1:-${OUT:-results/gpu-check}}
jobs=$(nproc)
[[ "${2:-}" == "--jobs" ]] && jobs=${3:-$jobs}
root=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$out"
out=$(realpath "$out")
cd "$root"
export PATH=/usr/local/cuda/bin:$PATH
nvidia-smi > "$out/nvidia-smi.txt" 2>&1 || echo "nvidia-smi failed" >> "$out/nvidia-smi.txt"

step() { echo "== $*" | tee -a "$out/steps.txt"; }

step "build (build-cuda)"
if ! { cmake -S . -B build-cuda -G Ninja -DCMAKE_BUILD_TYPE=Release -DSCRIBESPH_CUDA=ON \
         -DCMAKE_CUDA_ARCHITECTURES=native &&
       cmake --build build-cuda -j "$jobs" --target scribesph scribesph_tests bench_gpu; } > "$out/build.log" 2>&1; then
  echo "build failed: see build.log" | tee -a "$out/steps.txt"
  tail -30 "$out/build.log"
  exit 1
fi
bin=build-cuda/scribesph

step "gtests of the backend"
build-cuda/tests/scribesph_tests --gtest_filter='GpuBackendOnHost*:DeviceCli*:Shared*:HostExecutor*:*PairSums*' \
  > "$out/gtest.txt" 2>&1
tail -3 "$out/gtest.txt" | tee -a "$out/steps.txt"

step "gpu.agreement"
(cd build-cuda && ctest -R '^gpu\.agreement$' --output-on-failure) > "$out/agreement.txt" 2>&1
grep -E "elastic case|demo |FAIL|skipped|Passed|Failed" "$out/agreement.txt" | tee -a "$out/steps.txt"

step "bench_gpu"
for edge in 60 100; do
  timeout 300 build-cuda/bench/bench_gpu --particles-per-edge $edge --steps 200 > "$out/bench_gpu_$edge.txt" 2>&1
  grep -E "device|rate|simulated|memory|healthy" "$out/bench_gpu_$edge.txt" | tee -a "$out/steps.txt"
done

step "demo and a paper case on the GPU"
timeout 300 "$bin" run --device gpu --out "$out/demo-gpu" --quiet --no-plot --force > "$out/demo-gpu.log" 2>&1
timeout 300 "$bin" run cases/paper/transversal_20ms_10um.toml --device gpu --out "$out/paper-gpu" --quiet --no-plot \
  --force --stop-after-steps 200 > "$out/paper-gpu.log" 2>&1
tail -2 "$out/demo-gpu.log" "$out/paper-gpu.log" | tee -a "$out/steps.txt"

{
  echo "# GPU figures ($(date -u +%Y-%m-%dT%H:%MZ), $(git rev-parse --short HEAD))"
  echo
  echo "GPU: $(nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader 2>/dev/null)"
  echo
  echo "| what | figure |"
  echo "|---|---|"
  for edge in 60 100; do
    echo "| bench_gpu ${edge}^3 | $(grep -E '^rate' "$out/bench_gpu_$edge.txt" | sed 's/rate *//'), $(grep -E '^simulated' "$out/bench_gpu_$edge.txt" | sed 's/simulated *//') |"
  done
  for run in demo-gpu paper-gpu; do
    if [[ -f "$out/$run/summary.json" ]]; then
      echo "| $run | $(/usr/bin/python3 -c "import json,sys; s=json.load(open(sys.argv[1])); print(f\"{s['particles']} particles, {s['steps']} steps, {s['particle_steps_per_s']:.4g} particle-steps/s, peak F_n {s.get('peak_fn_N')}\")" "$out/$run/summary.json") |"
    fi
  done
  echo "| gpu.agreement | $(grep -cE 'Passed' "$out/agreement.txt") passed; $(grep -E 'elastic case|demo peak|demo mean' "$out/agreement.txt" | tr '\n' ';') |"
} > "$out/figures.md"
cat "$out/figures.md"
