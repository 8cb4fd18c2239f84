# Sourced by slurm_start.sh and slurm_stop.sh: where the test cluster keeps its state and
# configuration, and the first line that marks a slurm.conf as written by slurm_start.sh.
STATE=${SEGBENCH_SLURM_STATE:-/var/lib/segbench-slurm}
CONF=${SEGBENCH_SLURM_CONF:-/etc/slurm/slurm.conf}
MARKER="# written by segbench scripts/slurm_start.sh"
