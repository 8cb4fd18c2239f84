# Paper-size scenes on a SLURM cluster (snakemake-executor-plugin-slurm):
#   export SEGBENCH_SLURM_ACCOUNT=myproject SEGBENCH_SLURM_PARTITION=compute
#   snakemake --workflow-profile workflow/profiles/slurm --config variant=paper
# (README, "Cluster"). Each rule states its own runtime (minutes) and memory; a DEM run's
# runtime is given per scene size below or on the command line (--set-resources replaces the
# whole set-resources list of this file, so repeat the mpi line there).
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
    # minutes per attempt: 2 days covers a 100 x 100 d_s box on 64 ranks (README, "Cluster")
    runtime: 2880
    mem_mb_per_cpu: 2000
