#!/usr/bin/env bash
# The paper suite sharded on a real Slurm cluster (ctest Lab.SlurmEndToEnd): starts munged,
# slurmctld and slurmd for this host from a generated slurm.conf in a temporary folder (one node
# with this machine's CPUs, proctrack/linuxproc and task/none: no cgroups, no systemd), submits a
# reduced paper suite as 4 shards and the merge job through scripts/slurm/submit.sh, waits for the
# merge with a bound, and compares the merged report with a local unsharded run: byte for byte, but
# for the line that states the wall time (report.md) and the keys that state the run's layout
# (results.json: threads, wall_seconds, shards). Stops the daemons it started by their PIDs.
#   tests/lab/slurm_e2e.sh BUILD/bin/set-inspector SOURCE_ROOT OUT_DIR
# Fails (never skips) when a daemon cannot start, printing its log: scripts/test.sh installs munge,
# slurmctld, slurmd and slurm-client. Leaves OUT_DIR/local, OUT_DIR/merged(.parts) and the logs.
set -uo pipefail
umask 022  # munged refuses group- or world-writable folders

BIN="${1:?usage: slurm_e2e.sh SET_INSPECTOR SOURCE_ROOT OUT_DIR}"
ROOT="${2:?usage: slurm_e2e.sh SET_INSPECTOR SOURCE_ROOT OUT_DIR}"
OUT="${3:?usage: slurm_e2e.sh SET_INSPECTOR SOURCE_ROOT OUT_DIR}"
TRIALS="${SET_SLURM_TRIALS:-1}"
CLUSTER=""

fail() {
  echo "slurm_e2e: FAIL: $*" >&2
  if [ -n "$CLUSTER" ]; then
    for log in "$CLUSTER"/log/*.log; do
      [ -f "$log" ] && { echo "--- $log (last 30 lines)" >&2; tail -n 30 "$log" >&2; }
    done
  fi
  for log in "$OUT"/merged.parts/slurm-*.log; do
    [ -f "$log" ] && { echo "--- $log" >&2; tail -n 20 "$log" >&2; }
  done
  exit 1
}

stop_daemons() {
  [ -n "$CLUSTER" ] || return 0
  scancel --user="$(id -un)" 2>/dev/null  # nothing outlives the test, not even a job still running
  local pids=()
  for name in slurmd slurmctld munged; do
    local file="$CLUSTER/run/$name.pid"
    [ -f "$file" ] || continue
    local pid
    pid="$(cat "$file")"
    kill "$pid" 2>/dev/null && pids+=("$pid")
  done
  # They are not this shell's children: wait (bounded) until each is gone.
  for pid in "${pids[@]}"; do timeout 20 tail --pid="$pid" -f /dev/null; done
  rm -rf "$CLUSTER"
}
trap stop_daemons EXIT

for tool in munged munge slurmctld slurmd sbatch scontrol; do
  command -v "$tool" >/dev/null 2>&1 || PATH="$PATH:/usr/sbin" command -v "$tool" >/dev/null 2>&1 ||
    fail "$tool not found: install munge, slurmctld, slurmd and slurm-client (scripts/test.sh does)"
done
export PATH="$PATH:/usr/sbin"
[ -x "$BIN" ] || fail "no set-inspector binary at $BIN"
rm -rf "$OUT" && mkdir -p "$OUT" || fail "cannot create $OUT"
OUT="$(cd "$OUT" && pwd)"

# A short folder for the daemons (a Unix socket path must stay under 108 bytes). munged wants its
# key private and its socket's folder open to all.
CLUSTER="$(mktemp -d /tmp/set-slurm.XXXXXX)" || fail "mktemp failed"
chmod 755 "$CLUSTER"
mkdir -p "$CLUSTER/key" "$CLUSTER/run" "$CLUSTER/log" "$CLUSTER/state" "$CLUSTER/spool" || fail "mkdir failed"
chmod 700 "$CLUSTER/key" && chmod 755 "$CLUSTER/run"
head -c 1024 /dev/urandom >"$CLUSTER/key/munge.key" && chmod 400 "$CLUSTER/key/munge.key" || fail "no munge key"
SOCKET="$CLUSTER/run/munge.socket"
munged --socket="$SOCKET" --key-file="$CLUSTER/key/munge.key" --log-file="$CLUSTER/log/munged.log" \
  --pid-file="$CLUSTER/run/munged.pid" --seed-file="$CLUSTER/key/munged.seed" || fail "munged did not start"
echo probe | munge -S "$SOCKET" | unmunge -S "$SOCKET" >/dev/null || fail "munge cannot encode and decode"

# Two free loopback ports for slurmctld and slurmd.
read -r CTLD_PORT SLURMD_PORT < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])') || fail "no free ports"
HOST="$(hostname -s 2>/dev/null || uname -n)"
HOST="${HOST%%.*}"
[ -n "$HOST" ] || fail "this machine has no host name (hostname -s and uname -n are empty)"
USER_NAME="$(id -un)"
export SLURM_CONF="$CLUSTER/slurm.conf"
cat >"$SLURM_CONF" <<CONF
ClusterName=set-e2e
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=$USER_NAME
SlurmdUser=$USER_NAME
AuthType=auth/munge
AuthInfo=socket=$SOCKET
CredType=cred/munge
StateSaveLocation=$CLUSTER/state
SlurmdSpoolDir=$CLUSTER/spool
SlurmctldPidFile=$CLUSTER/run/slurmctld.pid
SlurmdPidFile=$CLUSTER/run/slurmd.pid
SlurmctldLogFile=$CLUSTER/log/slurmctld.log
SlurmdLogFile=$CLUSTER/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
ReturnToService=2
MinJobAge=3600
NodeName=setnode NodeAddr=127.0.0.1 CPUs=$(nproc)
PartitionName=e2e Nodes=setnode Default=YES MaxTime=60 State=UP
CONF
slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start"
slurmd -f "$SLURM_CONF" -N setnode || fail "slurmd did not start"
# Ready when the controller answers (a bounded wait on the daemon's own answer).
timeout 60 bash -c 'until scontrol ping 2>/dev/null | grep -q "is UP"; do sleep 0.2; done' ||
  fail "slurmctld did not answer within 60 s"
echo "slurm_e2e: munged, slurmctld and slurmd up (ports $CTLD_PORT, $SLURMD_PORT): $(sinfo -h -o '%P %D %c %T')"

# The same reduced suite, first in one go here, then as 4 shards on the cluster.
"$BIN" eval --suite paper --trials "$TRIALS" --threads 2 --out "$OUT/local" --quiet || fail "the local run failed"
SUBMIT_LOG="$OUT/submit.log"
timeout 600 bash "$ROOT/scripts/slurm/submit.sh" --shards 4 --cpus-per-task 1 --time 30 --partition e2e \
  --binary "$BIN" --out "$OUT/merged" --wait -- eval --suite paper --trials "$TRIALS" >"$SUBMIT_LOG" 2>&1
STATUS=$?
cat "$SUBMIT_LOG"
[ "$STATUS" -eq 0 ] || fail "submit.sh --wait exited $STATUS"
ARRAY="$(sed -n 's/^submitted job array \([0-9]*\):.*/\1/p' "$SUBMIT_LOG")"
MERGE="$(sed -n 's/^submitted merge job \([0-9]*\) .*/\1/p' "$SUBMIT_LOG")"
[ -n "$ARRAY" ] && [ -n "$MERGE" ] || fail "submit.sh did not say what it submitted"
for i in 0 1 2 3; do
  state="$(scontrol show job "${ARRAY}_$i" -o 2>/dev/null | grep -o 'JobState=[A-Z]*')"
  echo "slurm_e2e: job ${ARRAY}_$i $state"
  [ "$state" = "JobState=COMPLETED" ] || fail "shard job ${ARRAY}_$i: $state"
done
state="$(scontrol show job "$MERGE" -o 2>/dev/null | grep -o 'JobState=[A-Z]*')"
echo "slurm_e2e: merge job $MERGE $state"
[ "$state" = "JobState=COMPLETED" ] || fail "merge job $MERGE: $state"
cat "$OUT"/merged.parts/slurm-merge-*.log

# The merged report is the local one.
L="$OUT/local" M="$OUT/merged"
diff <(grep -v '^Wall time: ' "$L/report.md") <(grep -v '^Wall time: ' "$M/report.md") ||
  fail "report.md differs (beyond its wall-time line)"
grep -q '^Wall time: 4 shards merged' "$M/report.md" || fail "the merged report does not say it was merged"
python3 - "$L/results.json" "$M/results.json" <<'PY' || fail "results.json differs (beyond threads, wall_seconds, shards)"
import json, sys
local, merged = (json.load(open(f)) for f in sys.argv[1:])
assert len(merged["shards"]) == 4, merged["shards"]
for j in (local, merged):
    for key in ("threads", "wall_seconds", "shards"):
        j.pop(key, None)
sys.exit(0 if local == merged else 1)
PY
count=0
for f in "$L"/*; do
  name="$(basename "$f")"
  case "$name" in report.md|results.json) continue ;; esac
  cmp "$f" "$M/$name" || fail "$name differs"
  count=$((count + 1))
done
[ "$count" -ge 10 ] || fail "only $count files to compare (trials.jsonl, traces, figures expected)"
[ "$(ls "$L" | wc -l)" -eq "$(ls "$M" | wc -l)" ] || fail "the merged folder has other files than the local one"
echo "slurm_e2e: PASS: the 4 shards merged by Slurm's merge job equal the local run ($count files byte for byte," \
  "report.md and results.json but for the wall time and layout)"
