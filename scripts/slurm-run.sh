#!/usr/bin/env bash
# A `scribesph study --runner` for Slurm clusters (docs/mpi.md, Studies on a cluster): submits each
# run the study hands it as one batch job that starts `mpirun -np RANKS scribesph run ...`, waits for
# the job to end and exits with the run's exit code, so the study sees the run as if it were local.
#
#   scribesph study STUDY.toml --jobs 8 --threads 4 --runner scripts/slurm-run.sh
#
# Each job gets SCRIBESPH_RANKS MPI ranks (default 16) of --threads cores each. Settings, from the
# environment:
#   SCRIBESPH_BIN        the scribesph binary on the cluster (default: scribesph on PATH, else
#                        build/scribesph next to this script)
#   SCRIBESPH_RANKS      MPI ranks per run (default 16)
#   SCRIBESPH_TIME       the job's time limit, sbatch --time (default 24:00:00)
#   SCRIBESPH_PARTITION  sbatch --partition (default: the cluster's)
#   SCRIBESPH_SBATCH     further sbatch arguments, split on spaces (e.g. "--account=abc --qos=long")
#   SCRIBESPH_MPIRUN     the launcher, split on spaces (default: mpirun)
#
# Five minutes before the time limit Slurm sends SIGUSR1 to the job's shell (--signal=B:USR1@300),
# which hands it to mpirun, which forwards it to every rank: the run writes a checkpoint and exits
# with 4, and running the study again continues it (on any number of ranks). To stop a job early
# with a checkpoint: scancel --signal=USR1 --batch JOBID.
set -euo pipefail
if [ "${1:-}" != "run" ]; then
  echo "slurm-run.sh: expected 'run ...' from scribesph study --runner, got '${1:-}'" >&2
  exit 2
fi
here="$(cd "$(dirname "$0")" && pwd)"
bin="${SCRIBESPH_BIN:-$(command -v scribesph || echo "$here/../build/scribesph")}"
ranks="${SCRIBESPH_RANKS:-16}"
read -ra mpirun <<<"${SCRIBESPH_MPIRUN:-mpirun}"
threads=1
out=run
args=("$@")
for ((k = 0; k < ${#args[@]}; ++k)); do
  case "${args[$k]}" in
    --threads) threads="${args[$((k + 1))]}" ;;
    --out | --restart) out="${args[$((k + 1))]}" ;;
  esac
done
command -v sbatch >/dev/null || { echo "slurm-run.sh: sbatch not found (is this a Slurm cluster?)" >&2; exit 2; }
[ -x "$bin" ] || { echo "slurm-run.sh: SCRIBESPH_BIN: no scribesph binary at '$bin'" >&2; exit 2; }
command -v "${mpirun[0]}" >/dev/null || { echo "slurm-run.sh: SCRIBESPH_MPIRUN: '${mpirun[0]}' not found (load the MPI module, or name the launcher)" >&2; exit 2; }

job="$(mktemp "${TMPDIR:-/tmp}/scribesph-job.XXXXXX")"
trap 'rm -f "$job"' EXIT
{
  echo '#!/usr/bin/env bash'
  echo 'export OMP_NUM_THREADS='"$threads"
  # The shell waits for mpirun; USR1 or TERM to the shell go to mpirun as USR1, which it forwards
  # to the ranks with no kill timer (on TERM it would SIGKILL them a second after passing it on).
  printf 'launch=('
  printf ' %q' "${mpirun[@]}" -np "$ranks" "$bin" "${args[@]}"
  echo ')'
  echo '"${launch[@]}" & pid=$!'
  echo "trap 'kill -USR1 \$pid 2>/dev/null || true' USR1 TERM"
  echo 'code=0'
  echo 'while true; do wait "$pid" && code=0 || code=$?; kill -0 "$pid" 2>/dev/null || break; done'
  echo 'exit "$code"'
} >"$job"

sbatch_args=(--wait --job-name "scribesph-$(basename "$out")" --ntasks "$ranks" --cpus-per-task "$threads"
             --time "${SCRIBESPH_TIME:-24:00:00}" --signal B:USR1@300 --output "$out.slurm.log")
[ -n "${SCRIBESPH_PARTITION:-}" ] && sbatch_args+=(--partition "$SCRIBESPH_PARTITION")
# shellcheck disable=SC2206
[ -n "${SCRIBESPH_SBATCH:-}" ] && sbatch_args+=($SCRIBESPH_SBATCH)
mkdir -p "$(dirname "$out")"
# sbatch --wait exits with the job's exit code: the run's.
code=0
sbatch "${sbatch_args[@]}" "$job" >/dev/null || code=$?
[ -f "$out.slurm.log" ] && cat "$out.slurm.log" >&2
exit "$code"
