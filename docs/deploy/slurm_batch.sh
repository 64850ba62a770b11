#!/usr/bin/env bash
# A Slurm job array that inspects one manifest in N shards, every shard writing into one
# PostgreSQL history database (docs/deploy/README.md).
#   sbatch --array=0-3 docs/deploy/slurm_batch.sh MANIFEST OUT_DIR postgresql://user@host/db
# Task i runs `cadinspect batch MANIFEST --shard i/N` (N = the array's size). OUT_DIR must be
# a folder every node sees (results go to OUT_DIR/<serial>/). CADINSPECT_BIN names the binary
# (default: cadinspect on PATH); CADINSPECT_REPORT the outputs (default pdf,csv,json).
# A task's exit status is 0 when its parts were inspected, whatever their verdicts (they are
# in the database and the task's log); non-zero when a part could not be inspected (2 usage,
# 3 unreadable input, 4 internal), so Slurm marks that task FAILED.
#SBATCH --job-name=cadinspect-batch
#SBATCH --cpus-per-task=2
#SBATCH --output=cadinspect-batch-%A_%a.log
set -uo pipefail
if [[ $# -ne 3 ]]; then
  echo "usage: sbatch --array=0-(N-1) $0 MANIFEST OUT_DIR POSTGRESQL_URL" >&2
  exit 2
fi
: "${SLURM_ARRAY_TASK_ID:?run as a Slurm job array (sbatch --array=...)}"
: "${SLURM_ARRAY_TASK_COUNT:?run as a Slurm job array (sbatch --array=...)}"
"${CADINSPECT_BIN:-cadinspect}" batch "$1" --out "$2" --db "$3" --report "${CADINSPECT_REPORT:-pdf,csv,json}" \
  --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}"
code=$?
case $code in
  0 | 10 | 20 | 30) exit 0 ;;  # verdicts, not failures of the task
  *) exit "$code" ;;
esac
