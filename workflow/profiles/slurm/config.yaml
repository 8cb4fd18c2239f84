# Paper-size scenes on a SLURM cluster (snakemake-executor-plugin-slurm):
#   snakemake --workflow-profile workflow/profiles/slurm --config variant=paper
# The LAMMPS rule declares its MPI tasks (resources.tasks, from dem.mpi_ranks of the scene);
# the plugin submits it with that many tasks. Set your account and partition below.
executor: slurm
jobs: 100
latency-wait: 60
rerun-incomplete: true
retries: 1   # a DEM job killed at the wall-time limit resumes from its newest restart
default-resources:
  slurm_account: "CHANGE_ME"
  slurm_partition: "CHANGE_ME"
  runtime: 60
  mem_mb_per_cpu: 2000
set-resources:
  dem_run:
    runtime: 2880
    mem_mb_per_cpu: 2000
