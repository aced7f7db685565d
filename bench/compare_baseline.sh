#!/usr/bin/env bash
# Side-by-side speed of this tree against a baseline commit (issue 11: today's main was ab53752),
# end to end through `scribesph run`: builds both, then runs them alternately on the same case so
# that both see the same machine, and prints particle-steps per second, the ratio, whether the two
# runs' forces.csv and energy.csv are the same bytes, and what the rate means for a paper case in
# simulated nanoseconds per wall-clock hour.
#
#   bench/compare_baseline.sh [--baseline COMMIT] [--threads N] [--repeat R] [--case CASE.toml]
#                             [--paper CASE.toml]
#
# Defaults: --baseline ab53752 --threads 2 --repeat 3 --case bench/cases/impact_block_46.toml
# --paper cases/paper/transversal_20ms_10um.toml. Builds into build-baseline/ (the baseline, from a
# `git archive` of the commit) and build-compare/ (this tree), Release, the scribesph target only
# (build/ is left alone). Run it on a quiet machine: every other process shares the cores and the
# caches.
set -euo pipefail
cd "$(dirname "$0")/.."

baseline=ab53752 threads=2 repeat=3 case=bench/cases/impact_block_46.toml
paper=cases/paper/transversal_20ms_10um.toml
while [ $# -gt 0 ]; do
  case "$1" in
    --baseline) baseline=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --repeat) repeat=$2; shift 2 ;;
    --case) case=$2; shift 2 ;;
    --paper) paper=$2; shift 2 ;;
    *) echo "compare_baseline.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
python=/usr/bin/python3
jobs=$(nproc 2>/dev/null || echo 2)

build_tree() {  # $1: source dir, $2: build dir
  cmake -S "$1" -B "$2" -DCMAKE_BUILD_TYPE=Release -DSCRIBESPH_BUILD_TESTS=OFF -DSCRIBESPH_BUILD_BENCH=OFF >/dev/null
  cmake --build "$2" -j "$jobs" --target scribesph >/dev/null
}

base_src=build-baseline/src
base_rev=$(git rev-parse --verify "$baseline^{commit}")
if [ ! -f build-baseline/REVISION ] || [ "$(cat build-baseline/REVISION)" != "$base_rev" ]; then
  rm -rf build-baseline
  mkdir -p "$base_src"
  git archive "$base_rev" | tar -x -C "$base_src"
fi
echo "building the baseline ${baseline} (${base_rev:0:12}) and this tree ($(git describe --always --dirty))" >&2
build_tree "$base_src" build-baseline/build
echo "$base_rev" > build-baseline/REVISION
build_tree . build-compare

out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
rate() {  # $1: binary, $2: output folder -> particle-steps per second of the run
  "$1" run "$case" --out "$2" --force --quiet --no-plot --threads "$threads" >/dev/null
  "$python" -c 'import json,sys; print(json.load(open(sys.argv[1]))["particle_steps_per_s"])' "$2/summary.json"
}
base_rates=() new_rates=()
for r in $(seq 1 "$repeat"); do
  base_rates+=("$(rate build-baseline/build/scribesph "$out/base")")
  new_rates+=("$(rate build-compare/scribesph "$out/new")")
  echo "round $r: baseline ${base_rates[-1]}, this tree ${new_rates[-1]} particle-steps/s" >&2
done

# Whether the two codes computed the same run: their tables byte for byte (a change meant to keep
# the results, such as a uniform block through a graded-capable solver, must give "identical").
for table in forces.csv energy.csv; do
  if [ -f "$out/base/$table" ]; then
    if cmp -s "$out/base/$table" "$out/new/$table"; then echo "$table: identical" >&2; else echo "$table: DIFFERS" >&2; fi
  fi
done

# A paper case's size and first time step as each code computes it from the case file of this tree,
# for the simulated time per wall hour at each rate: its uniform block (the paper cases are graded
# since 2026-12-21; the [workpiece.grading] table is left out, which a baseline before grading needs).
awk '/^\[/ { skip = ($0 ~ /^\[workpiece\.grading\]/) } !skip' "$paper" > "$out/paper_uniform.toml"
build-baseline/build/scribesph info "$out/paper_uniform.toml" --json --no-sample > "$out/paper_base.json"
build-compare/scribesph info "$out/paper_uniform.toml" --json --no-sample > "$out/paper.json"
"$python" - "$out/paper_base.json" "$out/paper.json" "$case" "$threads" "$(nproc)" "${base_rates[*]}" "${new_rates[*]}" "$baseline" <<'EOF'
import json, statistics, sys
paper_base, paper = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
case, threads, cores = sys.argv[3], sys.argv[4], sys.argv[5]
base = [float(x) for x in sys.argv[6].split()]
new = [float(x) for x in sys.argv[7].split()]
b, n = statistics.median(base), statistics.median(new)
per_hour = lambda rate, p: rate / p["particles"] * p["dt_s"] * 3600 * 1e9
print(f"case {case}, {threads} threads on {cores} cores, median of {len(base)} alternating runs")
print(f"| code | particle-steps/s | runs | {paper['case']}: simulated ns per wall hour |")
print("|---|---|---|---|")
print(f"| baseline {sys.argv[8]} | {b:.3g} | {', '.join(f'{x:.3g}' for x in base)} | {per_hour(b, paper_base):.3g} |")
print(f"| this tree | {n:.3g} | {', '.join(f'{x:.3g}' for x in new)} | {per_hour(n, paper):.3g} |")
print(f"speed-up {n / b:.2f}x in particle-steps/s, {per_hour(n, paper) / per_hour(b, paper_base):.2f}x in "
      f"simulated time per wall hour (the paper case: {paper['particles']} particles, first dt "
      f"{paper_base['dt_s']:.3g} s against {paper['dt_s']:.3g} s from the same case file; the rate "
      f"measured on the benchmark case stands in for the paper case's)")
EOF
