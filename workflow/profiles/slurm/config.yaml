# Paper-size scenes on a SLURM cluster (snakemake-executor-plugin-slurm):
#   export SEGBENCH_SLURM_ACCOUNT=myproject SEGBENCH_SLURM_PARTITION=compute
#   snakemake all one_seed --workflow-profile workflow/profiles/slurm --config variant=paper
# (README, "The cluster path"). Each rule states its own runtime (minutes) and memory; a DEM run asks
# for twice its cost estimated from the scene's size and ranks (rule dem_run), at most a day.
# To change it: --set-resources dem_run:runtime=MINUTES "dem_run:mpi='srun' if threads > 1 else ''"
# (the command line replaces this file's whole set-resources list, so repeat the mpi entry).
executor: slurm
jobs: 100
latency-wait: 60
rerun-incomplete: true
# a DEM job killed at its wall-time limit resumes from its newest restart when retried
retries: 2
default-resources:
  # from the environment, so that nobody edits this file (Snakemake expands $VARS here)
  slurm_account: "$SEGBENCH_SLURM_ACCOUNT"
  slurm_partition: "$SEGBENCH_SLURM_PARTITION"
  runtime: 60
  mem_mb_per_cpu: 2000
set-resources:
  dem_run:
    # LAMMPS's ranks are the job's tasks, started by srun inside the allocation (one rank:
    # lmp alone; the executor refuses an MPI job of one task). A cluster whose srun does not
    # default to PMIx for Open MPI: "'srun --mpi=pmix' if threads > 1 else ''"
    mpi: "'srun' if threads > 1 else ''"
    mem_mb_per_cpu: 2000
