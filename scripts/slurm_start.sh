#!/usr/bin/env bash
# A one-node SLURM cluster on localhost with this machine's cores, for the tests of the cluster
# path (tests/test_slurm.py) and for trying the SLURM profile on a workstation.
#
# Installs Debian's SLURM and MUNGE if missing, writes a minimal slurm.conf (no accounting
# database: Snakemake's SLURM executor then queries job states with `squeue`, which needs
# MinJobAge long enough to still list finished jobs), and starts munged, slurmctld and slurmd,
# each only if it is not running. What it started is recorded in $STATE/started, and
# scripts/slurm_stop.sh stops exactly that. Idempotent: a second call starts nothing.
# `--record FILE` also lists in FILE what this call started, for `slurm_stop.sh FILE` (test.sh).
# Runs as root (as in CI's container): cgroup plugins are off (proctrack/linuxproc, task/none).
#
# Environment: SEGBENCH_SLURM_STATE (default /var/lib/segbench-slurm): state, logs, spool;
# SEGBENCH_SLURM_CONF (default /etc/slurm/slurm.conf).
# An existing /etc/slurm/slurm.conf not written by this script is left alone and used as it is.
set -euo pipefail

# STATE, CONF, MARKER: shared with slurm_stop.sh
. "$(dirname "$0")/slurm_paths.sh"
PARTITION=segbench
RECORD=""
if [ "${1:-}" = --record ]; then RECORD=$2; fi

if [ "$(id -u)" != 0 ]; then
  echo "slurm_start.sh: must run as root (it starts munged, slurmctld and slurmd)" >&2
  exit 2
fi

need_apt=()
command -v slurmctld >/dev/null 2>&1 || need_apt+=(slurm-wlm)
command -v munged >/dev/null 2>&1 || need_apt+=(munge)
# srun --mpi=pmix starts Open MPI programs; SLURM's pmix plugin loads the unversioned libpmix.so
[ -e /usr/lib/x86_64-linux-gnu/pmix2/lib/libpmix.so ] || need_apt+=(libpmix-dev)
if [ ${#need_apt[@]} -gt 0 ]; then
  apt-get update -q
  # the packages' init scripts cannot start daemons in a container; this script starts them
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${need_apt[@]}"
fi

mkdir -p "$STATE"/{ctld,spool,log}
touch "$STATE/started"

started() {
  grep -qx "$1 $2" "$STATE/started" 2>/dev/null || echo "$1 $2" >>"$STATE/started"
  if [ -n "$RECORD" ]; then echo "$1 $2" >>"$RECORD"; fi
}
alive() { [ -n "${1:-}" ] && kill -0 "$1" 2>/dev/null; }
pid_of() { [ -f "$1" ] && cat "$1" || true; }
# a daemon writes its pid file just after it forks into the background
wait_pid() { for _ in $(seq 100); do [ -s "$1" ] && break; sleep 0.1; done; pid_of "$1"; }

# --- MUNGE (credentials between the SLURM daemons and commands) ---
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  [ -s /etc/munge/munge.key ] || { mungekey --create --keyfile=/etc/munge/munge.key; chown munge:munge /etc/munge/munge.key; }
  install -d -o munge -g munge -m 0755 /run/munge
  install -d -o munge -g munge -m 0700 /var/lib/munge /var/log/munge
  runuser -u munge -- munged
  for _ in $(seq 50); do munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break; sleep 0.1; done
  started munged "$(wait_pid /run/munge/munged.pid)"
fi

# --- slurm.conf: this node, its real CPUs and memory, one partition ---
if [ ! -f "$CONF" ] || head -1 "$CONF" | grep -qxF "$MARKER"; then
  host=$(hostname -s)
  # `slurmd -C` prints this node as slurmd sees it (CPUs, sockets, cores, memory)
  node=$(slurmd -C | head -1 | sed "s/^NodeName=[^ ]*/NodeName=$host NodeAddr=127.0.0.1/")
  cat >"$CONF.tmp" <<EOF
$MARKER
ClusterName=segbench
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$STATE/ctld
SlurmdSpoolDir=$STATE/spool
SlurmctldPidFile=$STATE/slurmctld.pid
SlurmdPidFile=$STATE/slurmd.pid
SlurmctldLogFile=$STATE/log/slurmctld.log
SlurmdLogFile=$STATE/log/slurmd.log
# a container: no cgroups
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SwitchType=switch/none
# srun starts Open MPI programs through PMIx (Debian's Open MPI has no PMI-2)
MpiDefault=pmix
# no accounting database (no slurmdbd): job states come from slurmctld (squeue)
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
# finished jobs stay visible to squeue (the executor's status command) and scontrol for 30 min
MinJobAge=1800
# a client waits about MessageTimeout - 1 s for a daemon that is not running; the SLURM
# executor plugin runs 'scontrol show config' as it is imported, at every snakemake start,
# so with the default 10 s each local run paid 9 s once these daemons were stopped (2 s now)
MessageTimeout=3
# a job at its time limit gets SIGTERM, SIGKILL 10 s later; no grace beyond the limit
KillWait=10
OverTimeLimit=0
InactiveLimit=0
ReturnToService=2
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
$node State=UNKNOWN
PartitionName=$PARTITION Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
  if cmp -s "$CONF.tmp" "$CONF"; then rm "$CONF.tmp"; else mv "$CONF.tmp" "$CONF"; conf_changed=1; fi
fi

if ! alive "$(pid_of "$STATE/slurmctld.pid")" && ! scontrol ping 2>/dev/null | grep -q "is UP"; then
  slurmctld
  for _ in $(seq 100); do scontrol ping 2>/dev/null | grep -q "is UP" && break; sleep 0.2; done
  started slurmctld "$(wait_pid "$STATE/slurmctld.pid")"
fi

if ! alive "$(pid_of "$STATE/slurmd.pid")" && ! pgrep -x slurmd >/dev/null; then
  slurmd
  started slurmd "$(wait_pid "$STATE/slurmd.pid")"
fi

# running daemons read a changed slurm.conf
if [ "${conf_changed:-0}" = 1 ]; then scontrol reconfigure 2>/dev/null || true; fi

# ready when the node takes jobs
for _ in $(seq 150); do
  if sinfo -h -N -o '%T' 2>/dev/null | grep -qE '^(idle|mixed|allocated)'; then
    sinfo -N -o '%N %P %T %c %m'
    exit 0
  fi
  sleep 0.2
done
echo "slurm_start.sh: the node did not come up; see $STATE/log/" >&2
sinfo -N -l >&2 || true
exit 1
