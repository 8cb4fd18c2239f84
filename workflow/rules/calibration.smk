# Calibration: mu(I), phi(I), a, c (and chi_phi) fitted from this run's own DEM.
#
# The calibration cases (config/calibration/, at the configured variant) run through the DEM
# rules of dem.smk with per-atom stress output. Their steady states are binned here, fitted,
# and written to results/calibration/parameters.yaml, which the DEM comparisons of this run
# use (resolve_scene); model-only cases keep the committed set (scene/parameters/).


rule calibration_bulk:
    """Stress, shear rate, inertial number and phi per bin over the steady window of one case."""
    input:
        runs=dem_seed_runs,
        scene="results/{case}/scene.yaml",
    output:
        bulk="results/{case}/calibration/bulk.json",
        profiles="results/{case}/calibration/profiles.csv",
        vavg="results/{case}/calibration/vavg.csv",
    log:
        "logs/{case}/calibration_bulk.log",
    benchmark:
        "results/benchmarks/{case}/calibration_bulk.tsv"
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=20,
    params:
        settings=config["calibration"],
    script:
        "../scripts/calibrate_bulk.py"


rule calibration_rheology:
    """mu(I), phi(I) and a from the steady monodisperse angles; too few steady angles: no fit."""
    input:
        bulk=expand("results/{case}/calibration/bulk.json", case=CALIBRATION_RHEOLOGY),
        # plane-shear cells fitted with the chutes (shear.smk; empty when switched off)
        shear=shear_bulk_files(),
    output:
        fit="results/calibration/rheology.json",
        mu=report(
            "results/calibration/mu_I.png",
            caption="../report/calibration_mu.rst",
            category="Calibration",
            labels={"figure": "mu(I)"},
        ),
        phi=report(
            "results/calibration/phi_I.png",
            caption="../report/calibration_phi.rst",
            category="Calibration",
            labels={"figure": "phi(I) and P/sigma_yy"},
        ),
    log:
        "logs/calibration/rheology.log",
    benchmark:
        "results/benchmarks/calibration/rheology.tsv"
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        runtime=5,
    params:
        settings=config["calibration"],
        fit=lambda wc, output: read_json(output.fit),
    script:
        "../scripts/calibrate_rheology.py"


rule calibration_drag:
    """c from the binary mixture's y_com(t) (the model with the fitted rheology matched to the
    DEM), chi_phi from its bulk phi; writes the fitted parameter set with its provenance.
    """
    input:
        rheology="results/calibration/rheology.json",
        bulk=expand("results/{case}/calibration/bulk.json", case=CALIBRATION_MIXTURES),
        scenes=expand("results/{case}/scene.yaml", case=CALIBRATION_MIXTURES),
        dem_timeseries=expand(
            "results/{case}/dem/timeseries.csv", case=CALIBRATION_MIXTURES
        ),
        runs=calibration_mixture_runs(),
    output:
        parameters="results/calibration/parameters.yaml",
        drag="results/calibration/drag.json",
        figure=report(
            "results/calibration/binary_fit.png",
            caption="../report/calibration_binary.rst",
            category="Calibration",
            labels={"figure": "binary y_com(t), c and chi_phi"},
        ),
    log:
        "logs/calibration/drag.log",
    benchmark:
        "results/benchmarks/calibration/drag.tsv"
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        runtime=30,
    params:
        settings=config["calibration"],
        cases=CALIBRATION_MIXTURES,
        fit=lambda wc, output: read_json(output.drag),
    script:
        "../scripts/calibrate_drag.py"


rule calibration:
    """Only the calibration: `snakemake calibration`."""
    input:
        calibration_targets(),
        shear_targets(),


rule model_phi_composition:
    """Beyond the paper: the model of a DEM case with the composition-dependent phi_max(f)."""
    input:
        scene=model_scene,
        dem_timeseries="results/{case}/dem/timeseries.csv",
    output:
        timeseries="results/{case}/model_phicomp/timeseries.csv",
        profiles="results/{case}/model_phicomp/profiles.csv",
        run="results/{case}/model_phicomp/run.json",
    log:
        "logs/{case}/continuum_phicomp.log",
    benchmark:
        "results/benchmarks/{case}/continuum_phicomp.tsv"
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=20,
    params:
        model_overrides={"phi_composition": True},
    script:
        "../scripts/run_continuum.py"


rule phi_composition_compare:
    """Does phi_max(f) narrow the model-DEM gap? Both models against the same DEM."""
    input:
        scene=model_scene,
        dem_timeseries="results/{case}/dem/timeseries.csv",
        dem_profiles="results/{case}/dem/profiles.csv",
        model_timeseries="results/{case}/model/timeseries.csv",
        model_profiles="results/{case}/model/profiles.csv",
        comp_timeseries="results/{case}/model_phicomp/timeseries.csv",
        comp_profiles="results/{case}/model_phicomp/profiles.csv",
    output:
        table="results/{case}/compare_phicomp/errors.csv",
        gap="results/{case}/compare_phicomp/gap_change.csv",
        figure=report(
            "results/{case}/compare_phicomp/phi_composition.png",
            caption="../report/phi_composition.rst",
            category="DEM vs model",
            subcategory="{case}",
            labels={"case": "{case}", "figure": "phi_max(f) option"},
        ),
    log:
        "logs/{case}/phi_composition_compare.log",
    benchmark:
        "results/benchmarks/{case}/phi_composition_compare.tsv"
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        runtime=5,
    params:
        table=lambda wc, output: read_csv_records(output.table),
        gap=lambda wc, output: read_csv_records(output.gap),
    script:
        "../scripts/calibrate_phi_composition.py"
