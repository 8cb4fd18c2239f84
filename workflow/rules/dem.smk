"""DEM: LAMMPS decks for each seed of a DEM case, their runs (resumable), and binning."""


rule dem_deck:
    input:
        scene="results/{case}/scene.yaml",
    output:
        deck="results/{case}/dem/seed{seed}/in.chute",
    log:
        "logs/{case}/dem_deck_seed{seed}.log",
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        runtime=5,
    script:
        "../scripts/dem_deck.py"


rule dem_run:
    """Runs LAMMPS; a killed run resumes from its newest restart when the rule runs again."""
    input:
        deck="results/{case}/dem/seed{seed}/in.chute",
    output:
        # written only when LAMMPS finished cleanly: nothing looks complete after a failure
        complete="results/{case}/dem/seed{seed}/complete.json",
    params:
        lmp=config.get("lmp", "lmp"),
    log:
        "logs/{case}/dem_run_seed{seed}.log",
    conda:
        "../envs/segbench.yaml"
    threads: dem_ranks
    resources:
        tasks=dem_ranks,
        mpi="mpirun",
        mem_mb_per_cpu=1000,
        runtime=24 * 60,
    script:
        "../scripts/dem_run.py"


rule dem_bin:
    input:
        runs=dem_seed_runs,
        scene="results/{case}/scene.yaml",
    output:
        timeseries="results/{case}/dem/timeseries.csv",
        profiles="results/{case}/dem/profiles.csv",
    log:
        "logs/{case}/dem_bin.log",
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        mem_mb=4000,
        runtime=60,
    script:
        "../scripts/dem_bin.py"
