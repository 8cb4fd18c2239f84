# Plane shear at imposed pressure for the rheology calibration (kind: shear scenes of
# config/calibration/shear/, lammps_inputs.shear_deck, analysis.calibration.shear).
#
# Each case runs in results/shear/<case>/seed<k>/ (deck, LAMMPS, wall record, dumps) and is
# binned like a calibration chute into results/shear/<case>/calibration/. The monodisperse
# cases join the chutes in the fit of mu(I) and phi(I) (rule calibration_rheology); the
# mixtures are compared with that fit, I built on the local volume-weighted mean diameter.


rule shear_scene:
    """The resolved shear scene (every default, the derived velocity and duration)."""
    input:
        scene=lambda wc: SHEAR_CASES[wc.shear_case]["file"],
    output:
        scene="results/shear/{shear_case}/scene.yaml",
    log:
        "logs/shear/{shear_case}/scene.log",
    benchmark:
        "results/benchmarks/shear/{shear_case}/scene.tsv"
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        runtime=5,
    params:
        facts=lambda wc: SHEAR_CASES[wc.shear_case],
    script:
        "../scripts/shear_scene.py"


rule shear_run:
    """Deck and LAMMPS run of one seed of a shear case (short: run from the start, no restarts)."""
    input:
        scene="results/shear/{shear_case}/scene.yaml",
    output:
        complete="results/shear/{shear_case}/seed{seed}/complete.json",
    log:
        "logs/shear/{shear_case}/run_seed{seed}.log",
    benchmark:
        "results/benchmarks/shear/{shear_case}/run_seed{seed}.tsv"
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        tasks=1,
        cpus_per_task=1,
        mem_mb_per_cpu=1000,
        runtime=shear_runtime,
    params:
        lmp=config.get("lmp", "lmp"),
    script:
        "../scripts/shear_run.py"


rule shear_bulk:
    """Stress, shear rate, I and phi per bin over the steady window; the wall's record."""
    input:
        runs=lambda wc: expand(
            "results/shear/{case}/seed{seed}/complete.json",
            case=wc.shear_case,
            seed=SHEAR_CASES[wc.shear_case]["seeds"],
        ),
        scene="results/shear/{shear_case}/scene.yaml",
    output:
        bulk="results/shear/{shear_case}/calibration/bulk.json",
        profiles="results/shear/{shear_case}/calibration/profiles.csv",
        vavg="results/shear/{shear_case}/calibration/vavg.csv",
    log:
        "logs/shear/{shear_case}/bulk.log",
    benchmark:
        "results/benchmarks/shear/{shear_case}/bulk.tsv"
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=20,
    params:
        settings=config["calibration"],
    script:
        "../scripts/shear_bulk.py"


rule shear_rheology_figure:
    """mu(I) and phi(I) over chute and shear points with the joint fit and its residuals."""
    input:
        fit="results/calibration/rheology.json",
        mixtures=shear_bulk_files(SHEAR_MIXTURES),
    output:
        figure=report(
            "results/calibration/rheology_joint.png",
            caption="../report/calibration_joint.rst",
            category="Calibration",
            labels={"figure": "mu(I), phi(I): chutes and plane shear"},
        ),
        points="results/calibration/rheology_points.csv",
    log:
        "logs/calibration/rheology_joint.log",
    benchmark:
        "results/benchmarks/calibration/rheology_joint.tsv"
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        runtime=5,
    params:
        fit=lambda wc, input: read_json(input.fit),
    script:
        "../scripts/shear_rheology_figure.py"


rule shear_mixtures:
    """Mixtures in the shear cell against the monodisperse mu(I) and phi(I), I on the local
    volume-weighted mean diameter (and on other means, to see which collapses them best).
    """
    input:
        fit="results/calibration/rheology.json",
        mixtures=shear_bulk_files(SHEAR_MIXTURES),
    output:
        table="results/calibration/shear_mixtures.csv",
        summary="results/calibration/shear_mixtures.json",
        figure=report(
            "results/calibration/shear_mixtures.png",
            caption="../report/calibration_mixtures.rst",
            category="Calibration",
            labels={"figure": "mixtures vs monodisperse mu(I), phi(I)"},
        ),
    log:
        "logs/calibration/shear_mixtures.log",
    benchmark:
        "results/benchmarks/calibration/shear_mixtures.tsv"
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        runtime=5,
    params:
        table=lambda wc, output: read_csv_records(output.table),
    script:
        "../scripts/shear_mixtures.py"
