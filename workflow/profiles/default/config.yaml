# Local runs (used by `snakemake` when no other profile is given: SNAKEMAKE_PROFILE or
# --workflow-profile). Small DEM boxes run one MPI rank each, several at once.
cores: all
printshellcmds: false
rerun-incomplete: true
keep-going: false
