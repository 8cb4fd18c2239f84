#!/usr/bin/env bash
# Stops the daemons that scripts/slurm_start.sh started (listed in $STATE/started, by pid), and
# nothing else: a SLURM or MUNGE that was running before is left running. Idempotent.
set -euo pipefail

STATE=${SEGBENCH_SLURM_STATE:-/var/lib/segbench-slurm}
LIST="$STATE/started"
[ -f "$LIST" ] || exit 0

# the reverse order of starting: slurmd, slurmctld, then munged (they authenticate through it)
tac "$LIST" | while read -r name pid; do
  [ -n "$pid" ] || continue
  # only the process this script started: same pid and the same program name
  if [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = "$name" ]; then
    kill -TERM "$pid"
    for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    # a daemon that waits for a hung job step does not end on SIGTERM
    if kill -0 "$pid" 2>/dev/null; then kill -KILL "$pid"; echo "killed $name ($pid)"; else echo "stopped $name ($pid)"; fi
  fi
done
rm -f "$LIST"
