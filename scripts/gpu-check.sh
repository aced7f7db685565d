#!/usr/bin/env bash
# The GPU checks of issue 16 in one short run, for a machine with an NVIDIA GPU and nvcc (about
# 10 minutes on an H100 with 16 cores: most of it the build). Writes everything into OUT_DIR (default
# $OUT, else results/gpu-check), at most 8 files (what a device call brings back):
#   nvidia-smi.txt   the GPU, driver and CUDA versions
#   build.log        the CUDA build (build-cuda/, Release, CMAKE_CUDA_ARCHITECTURES native; not with --prebuilt)
#   gtest.txt        the backend's tests on this build
#   agreement.txt    tests/gpu_agreement.py (ctest gpu.agreement): GPU vs CPU (elastic forces to 1e-9,
#                    the demo's F_n to 0.5 %), two GPU runs alike
#   bench.txt        bench_gpu: particle-steps/s of the JH-2 impact block at 60^3 and 100^3 particles
#   runs.txt         the demo and 200 steps of a paper case on the GPU: their last lines and summary.json
#   steps.txt        what ran, in order
#   figures.md       the measured figures, one table, with the GPU named
# About 10 minutes on an H100 machine with 16 cores, most of it the build (seconds with --prebuilt).
#   scripts/gpu-check.sh [OUT_DIR] [--jobs N] [--prebuilt]
# --prebuilt: no build; the binaries and libraries of .gpu-pack/ (scripts/gpu-pack.sh, made on a
# machine with the project's libraries and nvcc, carried to the GPU machine, which lacks the
# libraries) are used instead of build-cuda/'s. Without it, the build needs those libraries.
set -uo pipefail
out=${OUT:-results/gpu-check}
jobs=$(nproc)
prebuilt=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --jobs) jobs=$2; shift 2 ;;
    --prebuilt) prebuilt=1; shift ;;
    *) out=$1; shift ;;
  esac
done
root=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$out"
out=$(realpath "$out")
cd "$root"
export PATH=/usr/local/cuda/bin:$PATH
nvidia-smi > "$out/nvidia-smi.txt" 2>&1 || echo "nvidia-smi failed" >> "$out/nvidia-smi.txt"

step() { echo "== $*" | tee -a "$out/steps.txt"; }

if [[ $prebuilt == 1 ]]; then
  step "prebuilt binaries of .gpu-pack ($(cat .gpu-pack/commit 2>/dev/null))"
  export LD_LIBRARY_PATH=$root/.gpu-pack/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
  bin=$root/.gpu-pack/bin/scribesph
  tests=$root/.gpu-pack/bin/scribesph_tests
  bench=$root/.gpu-pack/bin/bench_gpu
else
  step "build (build-cuda)"
  if ! { cmake -S . -B build-cuda -G Ninja -DCMAKE_BUILD_TYPE=Release -DSCRIBESPH_CUDA=ON \
           -DCMAKE_CUDA_ARCHITECTURES=native &&
         cmake --build build-cuda -j "$jobs" --target scribesph scribesph_tests bench_gpu; } > "$out/build.log" 2>&1; then
    echo "build failed: see build.log (a bare GPU machine lacks the project's libraries: use scripts/gpu-pack.sh and --prebuilt)" |
      tee -a "$out/steps.txt"
    tail -30 "$out/build.log"
    exit 1
  fi
  bin=$root/build-cuda/scribesph
  tests=$root/build-cuda/tests/scribesph_tests
  bench=$root/build-cuda/bench/bench_gpu
fi

step "gtests of the backend"
# (DeviceCli runs the scribesph binary at the path it was built at: only without --prebuilt.)
filter='GpuBackendOnHost*:Shared*:HostExecutor*:*PairSums*'
[[ $prebuilt == 0 ]] && filter="$filter:DeviceCli*"
"$tests" --gtest_filter="$filter" > "$out/gtest.txt" 2>&1
tail -3 "$out/gtest.txt" | tee -a "$out/steps.txt"

step "gpu.agreement"
/usr/bin/python3 tests/gpu_agreement.py "$bin" "$root" /tmp/gpu-agreement > "$out/agreement.txt" 2>&1
echo "exit $?" >> "$out/agreement.txt"
grep -E "elastic case|demo |FAIL|skipped|exit" "$out/agreement.txt" | tee -a "$out/steps.txt"

step "bench_gpu"
: > "$out/bench.txt"
for edge in 60 100; do
  echo "-- ${edge}^3" >> "$out/bench.txt"
  timeout 300 "$bench" --particles-per-edge $edge --steps 200 >> "$out/bench.txt" 2>&1
done
grep -E "^--|device|rate|simulated|memory|healthy" "$out/bench.txt" | tee -a "$out/steps.txt"

step "demo and a paper case on the GPU"
runs=/tmp/gpu-check-runs
rm -rf "$runs"
mkdir -p "$runs"
: > "$out/runs.txt"
timeout 300 "$bin" run --device gpu --out "$runs/demo-gpu" --quiet --no-plot --force > "$runs/demo.log" 2>&1
timeout 300 "$bin" run cases/paper/transversal_20ms_10um.toml --device gpu --out "$runs/paper-gpu" --quiet --no-plot \
  --force --stop-after-steps 200 > "$runs/paper.log" 2>&1
for run in demo paper; do
  { echo "-- $run"; tail -3 "$runs/$run.log"; cat "$runs/$run-gpu/summary.json" 2>/dev/null; } >> "$out/runs.txt"
done
tail -8 "$out/runs.txt" | tee -a "$out/steps.txt"

{
  echo "# GPU figures ($(date -u +%Y-%m-%dT%H:%MZ), $(git rev-parse --short HEAD))"
  echo
  echo "GPU: $(nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader 2>/dev/null)"
  echo
  echo "| what | figure |"
  echo "|---|---|"
  for edge in 60 100; do
    block=$(sed -n "/^-- ${edge}^3/,/^-- /p" "$out/bench.txt")
    echo "| bench_gpu ${edge}^3 | $(echo "$block" | grep -E '^rate' | sed 's/rate *//'), $(echo "$block" | grep -E '^simulated' | sed 's/simulated *//') |"
  done
  for run in demo paper; do
    if [[ -f "$runs/$run-gpu/summary.json" ]]; then
      echo "| $run on the GPU | $(/usr/bin/python3 -c "import json,sys; s=json.load(open(sys.argv[1])); print(f\"{s['particles']} particles, {s['steps']} steps, {s['particle_steps_per_s']:.4g} particle-steps/s, peak F_n {s.get('peak_fn_N')}\")" "$runs/$run-gpu/summary.json") |"
    fi
  done
  echo "| gpu.agreement | $(grep -E '^exit' "$out/agreement.txt") (0: pass); $(grep -E 'elastic case|demo peak|demo mean' "$out/agreement.txt" | tr '\n' ';') |"
} > "$out/figures.md"
cat "$out/figures.md"
