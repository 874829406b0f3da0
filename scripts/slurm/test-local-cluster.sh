#!/usr/bin/env bash
# A real Slurm on this machine: stands up a one-node cluster (munged,
# slurmctld, slurmd, all as root, state and logs in a temp folder), submits
# a sharded `gundamq compare` of a small suite as a job array plus the merge
# job with an afterok dependency, waits, and compares the merged files byte
# for byte with a local unsharded run. Every daemon it started is stopped by
# its pid (never by name), also on failure.
#
# Usage: scripts/slurm/test-local-cluster.sh [GUNDAMQ_BINARY]
# Needs root and Debian's slurm-wlm (apt-get install -y slurm-wlm, which
# brings munge). Exits 0 when the merged run equals the local one.
set -euo pipefail
cd "$(dirname "$0")/../.."
bin="$(realpath "${1:-${CARGO_TARGET_DIR:-target}/release/gundamq}")"
[ -x "$bin" ] || { echo "no gundamq binary at $bin: cargo build --release first" >&2; exit 1; }
for tool in munged slurmctld slurmd sbatch mungekey; do
    command -v "$tool" >/dev/null || { echo "$tool not found: apt-get install -y slurm-wlm" >&2; exit 1; }
done
[ "$(id -u)" = 0 ] || { echo "the one-node cluster runs its daemons as root" >&2; exit 1; }

work="$(mktemp -d /tmp/gundamq-slurm.XXXXXX)"
pids=()
stop() {
    for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
    for pid in "${pids[@]}"; do
        for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
        kill -9 "$pid" 2>/dev/null || true
    done
}
trap stop EXIT
mkdir -p "$work"/{state,spool,log,munge,run}

# munge: its own socket and pid file; the key apt made (or a new one).
key=/etc/munge/munge.key
[ -f "$key" ] || mungekey --create --keyfile="$key"
chown munge:munge "$key" 2>/dev/null || true
munged --force --socket="$work/munge/munge.socket" --pid-file="$work/munge/munged.pid" \
    --log-file="$work/log/munged.log" --seed-file="$work/munge/seed" --key-file="$key"
for _ in $(seq 50); do [ -s "$work/munge/munged.pid" ] && break; sleep 0.1; done
pids+=("$(cat "$work/munge/munged.pid")")

cpus="$(nproc)"
mem=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 / 2 ))
cat > "$work/slurm.conf" <<CONF
ClusterName=gundamq-test
SlurmctldHost=localhost
AuthType=auth/munge
AuthInfo=socket=$work/munge/munge.socket
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SlurmUser=root
SlurmdUser=root
ReturnToService=2
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/run/slurmctld.pid
SlurmdPidFile=$work/run/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
SlurmctldPort=16817
SlurmdPort=16818
NodeName=localhost CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$work/slurm.conf"
slurmctld -f "$SLURM_CONF"
for _ in $(seq 100); do [ -s "$work/run/slurmctld.pid" ] && break; sleep 0.1; done
pids+=("$(cat "$work/run/slurmctld.pid")")
slurmd -f "$SLURM_CONF"
for _ in $(seq 100); do [ -s "$work/run/slurmd.pid" ] && break; sleep 0.1; done
pids+=("$(cat "$work/run/slurmd.pid")")
for _ in $(seq 100); do sinfo -h -o %T 2>/dev/null | grep -qE '^idle' && break; sleep 0.2; done
sinfo

# The run: a small suite in four shards, then the merge after them.
suite=(simple dynamic:0.15 --algos astar,dstar-lite,rrt,gundamq --seeds 2)
"$bin" compare "${suite[@]}" --out "$work/local" >/dev/null
cd "$work"
export GUNDAMQ="$bin"
here="$OLDPWD/scripts/slurm"
array=$(sbatch --parsable --cpus-per-task=1 --array=0-3 "$here/compare.sbatch" "$work/cluster" "${suite[@]}")
merge=$(sbatch --parsable --cpus-per-task=1 --dependency="afterok:${array%%;*}" --wait "$here/merge.sbatch" "$work/cluster")
echo "array job $array and merge job $merge done"
status=0
for f in results.csv results.json summary.md simple.svg dynamic-15_.svg; do
    if cmp -s "local/$f" "cluster/merged/$f"; then
        echo "identical: $f"
    else
        echo "DIFFERS: $f" >&2
        status=1
    fi
done
[ "$status" = 0 ] || { tail -n 20 slurm-*.out "$work"/log/*.log >&2 || true; }
cd /
stop
trap - EXIT
rm -rf "$work"
exit "$status"
