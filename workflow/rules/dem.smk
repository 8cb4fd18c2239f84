# DEM: LAMMPS decks for each seed of a DEM case, their runs (resumable), and binning.


rule dem_bed:
    """Settles one bed shared by the DEM cases of one composition and seed (the calibration
    chutes at several angles); each tilted run starts from it instead of settling itself.
    """
    input:
        scene=bed_scene,
    output:
        settled="results/beds/{bed}/seed{seed}/settled.json",
    log:
        "logs/beds/{bed}/dem_bed_seed{seed}.log",
    benchmark:
        "results/benchmarks/beds/{bed}/dem_bed_seed{seed}.tsv"
    priority: bed_priority
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        runtime=60,
    params:
        lmp=config.get("lmp", "lmp"),
    script:
        "../scripts/dem_bed.py"


rule dem_deck:
    input:
        scene="results/{case}/scene.yaml",
    output:
        deck="results/{case}/dem/seed{seed}/in.chute",
    log:
        "logs/{case}/dem_deck_seed{seed}.log",
    benchmark:
        "results/benchmarks/{case}/dem_deck_seed{seed}.tsv"
    # as its run: a cheap deck job waiting behind the shear cells held a long chute back
    priority: dem_priority
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        runtime=5,
    params:
        bed=case_bed,
    script:
        "../scripts/dem_deck.py"


rule dem_run:
    """Runs LAMMPS; a killed run resumes from its newest restart when the rule runs again."""
    input:
        unpack(bed_inputs),
        deck="results/{case}/dem/seed{seed}/in.chute",
    output:
        # written only when LAMMPS finished cleanly: nothing looks complete after a failure
        complete="results/{case}/dem/seed{seed}/complete.json",
    log:
        "logs/{case}/dem_run_seed{seed}.log",
    benchmark:
        "results/benchmarks/{case}/dem_run_seed{seed}.tsv"
    priority: dem_priority
    conda:
        "../envs/segbench.yaml"
    threads: dem_ranks
    resources:
        tasks=dem_ranks,
        # one CPU per MPI rank: the SLURM executor asks for tasks x cpus_per_task CPUs
        cpus_per_task=1,
        # how LAMMPS's ranks are started (lammps_inputs.run.mpi_launch_prefix): mpirun here,
        # srun in the SLURM profile; one rank runs lmp alone (and the SLURM executor refuses
        # an MPI job of one task)
        mpi=lambda wildcards, threads: "mpirun" if threads > 1 else "",
        mem_mb_per_cpu=1000,
        runtime=dem_runtime,
    params:
        lmp=config["lmp"],
    script:
        "../scripts/dem_run.py"


rule dem_bin:
    input:
        runs=dem_seed_runs,
        scene="results/{case}/scene.yaml",
    output:
        timeseries="results/{case}/dem/timeseries.csv",
        profiles="results/{case}/dem/profiles.csv",
        # every frame's seed-mean phi, v and h: the flow the kinematic model is driven by
        flow="results/{case}/dem/flow.csv",
    log:
        "logs/{case}/dem_bin.log",
    benchmark:
        "results/benchmarks/{case}/dem_bin.tsv"
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        mem_mb=4000,
        runtime=60,
    script:
        "../scripts/dem_bin.py"
