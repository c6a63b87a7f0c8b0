#!/usr/bin/env bash
# Submits a set-inspector run to Slurm as a job array of N shards and a merge job that starts once
# every shard has succeeded (--dependency=afterok). The merged output is what the unsharded command
# writes (docs/cluster.md). The build, the weights and the output folder must be on a file system
# every node sees.
#
#   scripts/slurm/submit.sh --shards 64 --out report [--partition P] [--cpus-per-task 1] \
#       [--time 02:00:00] [--binary build/bin/set-inspector] [--plan] [--wait] \
#       -- eval --suite paper --trials 2048
#
# Before submitting, the command's own --check refuses bad flags, configs, weights or outputs;
# --plan prints what each shard costs instead (it times one trial of each run here). --wait returns
# when the merge job ends, with its exit status.
#
# The command after -- is eval --suite paper, eval --scenario or collect, without --shard, --out,
# --json or --threads: this script gives each shard its own part and as many threads as CPUs.
set -euo pipefail

HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
usage() {
  sed -n '2,16p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2
  exit 2
}
fail() {
  echo "submit.sh: $*" >&2
  exit 2
}

SHARDS="" OUT="" PARTITION="" CPUS=1 TIME="01:00:00" BINARY="$ROOT/build/bin/set-inspector" WAIT="" CHECK="--check"
value() { [ $# -ge 2 ] && [ -n "$2" ] || fail "$1 needs a value (see --help)"; }
while [ $# -gt 0 ]; do
  case "$1" in
    --shards) value "$@"; SHARDS="$2"; shift 2 ;;
    --out) value "$@"; OUT="$2"; shift 2 ;;
    --partition) value "$@"; PARTITION="$2"; shift 2 ;;
    --cpus-per-task) value "$@"; CPUS="$2"; shift 2 ;;
    --time) value "$@"; TIME="$2"; shift 2 ;;
    --binary) value "$@"; BINARY="$2"; shift 2 ;;
    --wait) WAIT="--wait"; shift ;;
    --plan) CHECK="--plan"; shift ;;
    -h|--help) usage ;;
    --) shift; break ;;
    *) fail "unknown flag '$1' (see --help)" ;;
  esac
done
[ $# -gt 0 ] || fail "give the command after --, e.g. -- eval --suite paper --trials 2048"
# Slurm's default MaxArraySize is 1001; one shard is the command itself, run without this script.
[[ "$SHARDS" =~ ^[1-9][0-9]*$ ]] && [ "$SHARDS" -ge 2 ] && [ "$SHARDS" -le 1000 ] ||
  fail "--shards N: a count in 2..1000 (more than Slurm's default array size needs MaxArraySize raised)"
[[ "$CPUS" =~ ^[1-9][0-9]*$ ]] && [ "$CPUS" -le 64 ] || fail "--cpus-per-task C: a count in 1..64"
[ -n "$OUT" ] || fail "--out PATH: where the merged output goes"
[ -x "$BINARY" ] || fail "$BINARY: no set-inspector binary there (build it, or give --binary)"
command -v sbatch >/dev/null || fail "sbatch not found: run this on a Slurm submit host"

# Which flag names a shard's part: --json PART.json for eval --scenario, --out PARTDIR otherwise.
PART_FLAG="--out" PART_SUFFIX=""
for arg in "$@"; do
  case "$arg" in
    --shard|--shard=*|--out|--out=*|--json|--json=*|--threads|--threads=*|--plan|--check)
      fail "leave ${arg%%=*} out of the command: each shard gets its own" ;;
    --scenario|--scenario=*) PART_FLAG="--json" PART_SUFFIX=".json" ;;
  esac
done
case "$1" in
  eval) ;;
  collect) [ "$CHECK" = "--check" ] || fail "--plan is for eval (collect has no --plan)" ;;
  *) fail "'$1' cannot be sharded (eval --suite paper, eval --scenario or collect)" ;;
esac

# The output and the parts' folder are checked now, not after the array has run.
OUT="$(realpath -m "$OUT")"
case "$OUT" in *%*) fail "--out: no % in the path (Slurm expands it in log names)" ;; esac
PARTS="$OUT.parts"
[ -d "$(dirname "$OUT")" ] || fail "--out: $(dirname "$OUT") does not exist"
[ ! -e "$OUT" ] || fail "--out: $OUT exists already"
[ ! -e "$PARTS" ] || fail "$PARTS exists already (the parts of an earlier submission?)"
# The command checks itself with shard 0's arguments (or times its trials: --plan), running nothing.
mkdir "$PARTS"
# Until the array is in, a failure takes the parts' folder with it, so the same command can be rerun.
trap 'rmdir "$PARTS" 2>/dev/null' EXIT
if ! "$BINARY" "$@" --shard "0/$SHARDS" --threads "$CPUS" "$PART_FLAG" "$PARTS/part-0$PART_SUFFIX" "$CHECK"; then
  rmdir "$PARTS"
  fail "the command was refused (above); nothing submitted"
fi

SBATCH=(sbatch --parsable --cpus-per-task="$CPUS" --time="$TIME")
[ -z "$PARTITION" ] || SBATCH+=(--partition="$PARTITION")
ARRAY=$("${SBATCH[@]}" --job-name=set-shards --array="0-$((SHARDS - 1))" --output="$PARTS/slurm-%A_%a.log" \
  "$HERE/job.sh" shard "$SHARDS" "$PARTS" "$PART_FLAG" "$PART_SUFFIX" "$BINARY" "$@")
ARRAY="${ARRAY%%;*}"
trap - EXIT
echo "submitted job array $ARRAY: $SHARDS shards of: set-inspector $*"
PART_LIST=()
for ((i = 0; i < SHARDS; i++)); do PART_LIST+=("$PARTS/part-$i$PART_SUFFIX"); done
MERGE=$("${SBATCH[@]}" --job-name=set-merge --dependency="afterok:$ARRAY" --kill-on-invalid-dep=yes \
  --output="$PARTS/slurm-merge-%j.log" $WAIT "$HERE/job.sh" merge "$OUT" "$BINARY" "${PART_LIST[@]}")
MERGE="${MERGE%%;*}"
echo "submitted merge job $MERGE (after job array $ARRAY succeeds) into $OUT"
