#!/usr/bin/env bash
# What each job of scripts/slurm/submit.sh runs on its node:
#   job.sh shard N PARTS PART_FLAG PART_SUFFIX BINARY COMMAND...   (one task of the job array)
#   job.sh merge OUT BINARY PART...                                (the merge job)
set -euo pipefail
case "$1" in
  shard)
    N="$2" PARTS="$3" PART_FLAG="$4" PART_SUFFIX="$5" BINARY="$6"
    shift 6
    I="${SLURM_ARRAY_TASK_ID:?not inside a Slurm job array}"
    echo "shard $I/$N on $(hostname) with ${SLURM_CPUS_PER_TASK:-1} CPUs: set-inspector $*"
    # The progress bar writes a line per tenth into the job's log.
    exec "$BINARY" "$@" --shard "$I/$N" --threads "${SLURM_CPUS_PER_TASK:-1}" "$PART_FLAG" "$PARTS/part-$I$PART_SUFFIX"
    ;;
  merge)
    OUT="$2" BINARY="$3"
    shift 3
    echo "merge on $(hostname): $# parts into $OUT"
    exec "$BINARY" merge --out "$OUT" "$@"
    ;;
  *)
    echo "job.sh: shard or merge, not '$1'" >&2
    exit 2
    ;;
esac
