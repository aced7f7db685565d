#!/usr/bin/env bash
# Strong scaling of a distributed run (docs/mpi.md, Measured): the demo at a finer spacing for a
# short travel, serially and on 1..R ranks x 1..T threads; prints particle-steps/s of the time loop
# and, per configuration, the share of the loop the busiest rank spent in halo updates, migrations
# and the grain's gather (summary.json's "mpi" block).
#
#   bench/mpi_scaling.sh [BINARY] [--ranks "1 2"] [--threads "1 2"] [--spacing "0.7 um"] [--travel "0.25 um"]
set -euo pipefail
binary=build/scribesph
ranks="1 2"
threads="1 2"
spacing="0.7 um"
travel="0.25 um"
while [ $# -gt 0 ]; do
  case "$1" in
    --ranks) ranks="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --spacing) spacing="$2"; shift 2 ;;
    --travel) travel="$2"; shift 2 ;;
    *) binary="$1"; shift ;;
  esac
done
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
case_args=(--set "workpiece.spacing=\"$spacing\"" --set "run.travel=\"$travel\"" --set "output.frame_interval=\"1 s\""
           --quiet --no-plot)
printf '%-22s %12s %14s %10s %10s %10s\n' "ranks x threads" "wall s" "particle-steps/s" "halo %" "migrate %" "gather %"
for r in $ranks; do
  for t in $threads; do
    dir="$out/np${r}t${t}"
    if [ "$r" = 1 ]; then
      OMP_NUM_THREADS=$t "$binary" run --out "$dir" --threads "$t" "${case_args[@]}" >/dev/null
    else
      OMP_NUM_THREADS=$t mpirun --oversubscribe --allow-run-as-root -np "$r" -x OMP_NUM_THREADS \
        "$binary" run --out "$dir" --threads "$t" "${case_args[@]}" >/dev/null
    fi
    /usr/bin/python3 - "$dir/summary.json" "$r x $t" <<'EOF'
import json, sys
j = json.load(open(sys.argv[1]))
rate = j["particles"] * j["steps"] / j["wall_s"]
m = j.get("mpi")
share = lambda key: 100 * max(a / b for a, b in zip(m[key], m["loop_s"])) if m else 0.0
print(f"{sys.argv[2]:<22} {j['wall_s']:12.2f} {rate:14.3g} {share('halo_s'):10.1f} {share('migration_s'):10.1f} "
      f"{share('grain_gather_s'):10.1f}   ({j['particles']} particles, {j['steps']} steps)")
EOF
  done
done
