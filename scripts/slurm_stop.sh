#!/usr/bin/env bash
# Stops the daemons that scripts/slurm_start.sh started, by pid, and nothing else: a SLURM or
# MUNGE that was running before is left running. Idempotent. Once no SLURM daemon is left, the
# slurm.conf that slurm_start.sh wrote is put aside ($STATE/slurm.conf.stopped; slurm_start.sh
# writes it again): it only made every SLURM client wait MessageTimeout - 1 s for a controller
# that is gone, among them the Snakemake SLURM plugin's `scontrol show config` at every
# `snakemake` start (2 s each).
#   bash scripts/slurm_stop.sh          # all that slurm_start.sh started ($STATE/started)
#   bash scripts/slurm_stop.sh FILE     # those one call recorded (slurm_start.sh --record FILE)
set -euo pipefail

. "$(dirname "$0")/slurm_paths.sh"
ALL="$STATE/started"
LIST=${1:-$ALL}
if [ -f "$LIST" ]; then
  # the reverse order of starting: slurmd, slurmctld, then munged (they authenticate through it)
  tac "$LIST" | while read -r name pid; do
    [ -n "$pid" ] || continue
    # only the process slurm_start.sh started: the same pid running the same program
    if [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = "$name" ]; then
      kill -TERM "$pid"
      for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      # a daemon that waits for a hung job step does not end on SIGTERM
      if kill -0 "$pid" 2>/dev/null; then kill -KILL "$pid"; echo "killed $name ($pid)"; else echo "stopped $name ($pid)"; fi
    fi
    if [ -f "$ALL" ]; then grep -vx "$name $pid" "$ALL" >"$ALL.tmp" || true; mv "$ALL.tmp" "$ALL"; fi
  done
  [ "$LIST" = "$ALL" ] || rm -f "$LIST"
fi

if ! pgrep -x slurmctld >/dev/null && ! pgrep -x slurmd >/dev/null \
   && [ -f "$CONF" ] && head -1 "$CONF" | grep -qxF "$MARKER"; then
  mkdir -p "$STATE"
  mv "$CONF" "$STATE/slurm.conf.stopped"
fi
