#!/bin/bash
# The README's Slurm array job, run for real: a one-node Slurm cluster on this machine (munged,
# slurmctld and slurmd from Debian's packages, a minimal configuration written here, as root),
# tools/cluster/slurm_bench.sh on scenarios/ci.yaml with 4 shards, and the merged database
# compared episode for episode with a single-process run of the same suite. The daemons are
# stopped at the end, also on failure.
#
#   test_slurm.sh VIGO SOURCE_DIR WORK_DIR
set -euo pipefail
vigo=$1 source=$2 work=$3
script=$source/tools/cluster/slurm_bench.sh

fail() { echo "FAIL: $*" >&2; exit 1; }

# One source: the README's cluster section holds the script verbatim.
/usr/bin/python3 - "$source/README.md" "$script" <<'PY' || fail "README.md's cluster section differs from tools/cluster/slurm_bench.sh"
import sys
readme, script = (open(p).read() for p in sys.argv[1:3])
sys.exit(0 if "```sh\n" + script + "```\n" in readme else 1)
PY

[ "$(id -u)" -eq 0 ] || fail "needs root (it starts munged, slurmctld and slurmd)"
for b in munged mungekey slurmctld slurmd sbatch sinfo scancel sqlite3; do
  command -v "$b" >/dev/null || fail "$b is missing (tools/bootstrap.sh installs it)"
done

rm -rf "$work" && mkdir -p "$work"
daemons=$(mktemp -d /tmp/vigo-slurm.XXXXXX)  # short paths: unix sockets allow ~100 chars
conf=$daemons/slurm.conf
export SLURM_CONF=$conf

cleanup() {
  set +e
  scancel --quiet --full -u root 2>/dev/null
  for p in slurmd slurmctld munged; do
    [ -f "$daemons/$p.pid" ] && kill "$(cat "$daemons/$p.pid")" 2>/dev/null
  done
  for _ in $(seq 50); do
    alive=0
    for p in slurmd slurmctld munged; do
      [ -f "$daemons/$p.pid" ] && kill -0 "$(cat "$daemons/$p.pid")" 2>/dev/null && alive=1
    done
    [ $alive -eq 0 ] && break
    sleep 0.2
  done
  for p in slurmd slurmctld munged; do
    [ -f "$daemons/$p.pid" ] && kill -9 "$(cat "$daemons/$p.pid")" 2>/dev/null
  done
  cp "$daemons"/*.log "$work"/ 2>/dev/null
  rm -rf "$daemons"
}
trap cleanup EXIT

mungekey --create --keyfile="$daemons/munge.key" --force
munged --force --socket="$daemons/munge.sock" --key-file="$daemons/munge.key" \
  --pid-file="$daemons/munged.pid" --log-file="$daemons/munged.log" \
  --seed-file="$daemons/munged.seed" || fail "munged did not start ($(cat "$daemons/munged.log"))"

host=$(hostname -s)
cpus=$(nproc)
mkdir -p "$daemons/state" "$daemons/spool"
cat > "$conf" <<CONF
ClusterName=vigotest
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$daemons/munge.sock
SlurmctldPort=16917
SlurmdPort=16918
StateSaveLocation=$daemons/state
SlurmdSpoolDir=$daemons/spool
SlurmctldPidFile=$daemons/slurmctld.pid
SlurmdPidFile=$daemons/slurmd.pid
SlurmctldLogFile=$daemons/slurmctld.log
SlurmdLogFile=$daemons/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF

slurmctld -f "$conf" || fail "slurmctld did not start"
slurmd -f "$conf" || fail "slurmd did not start"
for i in $(seq 120); do
  state=$(sinfo -h -n "$host" -o %t 2>/dev/null || true)
  [ "$state" = idle ] && break
  [ "$i" -eq 120 ] && fail "the node never became idle (state '$state'; logs in $work)"
  sleep 0.5
done
echo "slurm: node $host idle with $cpus CPUs"

start=$(date +%s)
(cd "$source" && VIGO=$vigo SHARD_DIR=$work/shards \
  "$script" "$source/scenarios/ci.yaml" 4 "$work/merged.sqlite") ||
  fail "the array job or the merge failed (shard logs in $work/shards)"
echo "slurm: 4 shards and the merge in $(( $(date +%s) - start )) s"

"$vigo" bench "$source/scenarios/ci.yaml" --jobs 1 -q --db "$work/single.sqlite" >/dev/null

q="SELECT m.name, e.env, e.run, e.goal, e.seed, e.outcome, e.reason, e.flight_time_s,
   e.path_length_m, e.min_clearance_static_m, e.min_clearance_dynamic_m, e.replans,
   e.planner_failures, e.digest, e.end_event, e.contact_mover, e.hold_start_s, e.hold_mover,
   e.hold_mover_clearance_m FROM episodes e JOIN methods m ON m.id = e.method_id
   ORDER BY 1, 2, 3, 4"
sqlite3 "$work/merged.sqlite" "$q" > "$work/merged.txt"
sqlite3 "$work/single.sqlite" "$q" > "$work/single.txt"
n=$(wc -l < "$work/single.txt")
[ "$n" -gt 0 ] || fail "the single-process run holds no episodes"
diff -q "$work/merged.txt" "$work/single.txt" >/dev/null ||
  fail "the merged database differs from the single-process run: diff $work/merged.txt $work/single.txt"
echo "ok: the merged database equals the single-process run, $n episodes"
