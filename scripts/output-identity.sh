#!/usr/bin/env bash
# Writes a fixed set of outputs with one scribesph binary, so that two builds (before and after a
# refactoring, or two backends) can be compared byte for byte:
#
#   scripts/output-identity.sh BINARY DIR [--quick]
#   diff -r DIR_BEFORE DIR_AFTER && echo identical      # or: cmp each file
#
# What it writes into DIR (files that record run time or the build, summary.json and checkpoint.bin,
# are left out; the figures too, which depend on matplotlib only):
#   demo/        the built-in demo, whole (forces, energy, probes, frames, case.toml, JH-2 table)
#   restart/     the demo stopped after 4000 steps and continued from its checkpoint: the same
#                tables and frames as demo/ (checked here too)
#   paper/       cases/paper/transversal_20ms_10um.toml, its first 200 steps (2 threads)
#   cases/NAME/  every shipped case, resolved (case.toml, after 0 steps) and described
#                (info --no-sample --json, its available_bytes masked); the paper cases on a 70 x 30 x 24 um block (their probes inside) so that
#                they build in a second
#   SHA256SUMS   the checksums of all of the above
# --quick leaves out paper/ (the 200 steps of 970 000 particles take about 4 CPU-minutes).
set -euo pipefail
if [[ $# -lt 2 ]]; then
  echo "usage: $0 BINARY DIR [--quick]" >&2
  exit 2
fi
bin=$(realpath "$1")
out=$2
quick=${3:-}
root=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$out"
out=$(realpath "$out")
cd "$out"  # relative output folders: the resolved cases record them, and must not differ by DIR
export OMP_NUM_THREADS=1

keep_outputs() {  # drop what depends on wall time, the build or matplotlib
  rm -f "$1"/summary.json "$1"/checkpoint.bin "$1"/*.png "$1"/*.svg
}

"$bin" run --out "demo" --force --quiet --no-plot --threads 2
keep_outputs "demo"

"$bin" run --out "restart" --force --quiet --no-plot --threads 2 --stop-after-steps 4000 \
  2>/dev/null || true
"$bin" run --restart "restart" --quiet --no-plot --threads 2
keep_outputs "restart"
for f in forces.csv energy.csv probes.csv frames.pvd; do
  cmp "demo/$f" "restart/$f"
done

if [[ "$quick" != "--quick" ]]; then
  "$bin" run "$root/cases/paper/transversal_20ms_10um.toml" --out "paper" --force --quiet --no-plot \
    --threads 2 --stop-after-steps 200 2>/dev/null || true
  keep_outputs "paper"
fi

for case in "$root"/cases/*.toml "$root"/cases/*/*.toml; do
  name=$(echo "${case#"$root"/cases/}" | tr '/' '_')
  name=${name%.toml}
  set_args=()
  if [[ "$case" == "$root"/cases/paper/* ]]; then
    set_args=(--set 'workpiece.size=["70 um", "30 um", "24 um"]')
  fi
  "$bin" run "$case" "${set_args[@]}" --out "cases/$name" --force --quiet --no-plot \
    --stop-after-steps 0 2>/dev/null || true
  keep_outputs "cases/$name"
  mkdir -p "cases/$name"
  # The machine's free memory is no output of the build: masked, so that two builds compare.
  "$bin" info "$case" "${set_args[@]}" --no-sample --json |
    sed -E 's/("available_bytes": )[0-9.e+]+/\1"(masked)"/' > "cases/$name/info.json"
done

find . -type f ! -name SHA256SUMS | sort | xargs sha256sum > SHA256SUMS
echo "$(wc -l < SHA256SUMS) files in $out (SHA256SUMS)"
