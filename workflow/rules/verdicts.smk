# Verdicts: every DEM-vs-model comparison read against its error budget (analysis.verdicts.rules).
#
# Per DEM case: the model's one-sigma calibration band (linear sensitivities to the fitted
# parameters, continuum.uncertainty; one extra solve per parameter), then the verdict per
# observable against the DEM seed standard error, that band and the small-scale systematic
# measured by the DEM scale study. Over all cases: results/verdicts.csv and its page in the
# report (category "1. Verdicts", first).


rule model_band:
    """One-sigma calibration band of the model matched to a DEM case."""
    input:
        unpack(model_inputs),
        parameter_set=parameter_set_of_model,
        dem_profiles="results/{case}/dem/profiles.csv",
    output:
        band="results/{case}/model/band.csv",
        profiles="results/{case}/model/band_profiles.csv",
        facts="results/{case}/model/band.json",
    log:
        "logs/{case}/model_band.log",
    benchmark:
        "results/benchmarks/{case}/model_band.tsv"
    wildcard_constraints:
        case=case_pattern(DEM_CASES),
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=30,
    script:
        "../scripts/model_band.py"


rule verdicts_case:
    input:
        unpack(systematic_inputs),
        scene=model_scene,
        model_timeseries="results/{case}/model/timeseries.csv",
        model_at_dem_timeseries="results/{case}/compare/model_at_dem_timeseries.csv",
        model_at_dem_profiles="results/{case}/compare/model_at_dem_profiles.csv",
        band="results/{case}/model/band.csv",
        band_profiles="results/{case}/model/band_profiles.csv",
        band_facts="results/{case}/model/band.json",
        dem_timeseries="results/{case}/dem/timeseries.csv",
        dem_profiles="results/{case}/dem/profiles.csv",
    output:
        table="results/{case}/compare/verdicts.csv",
        slip="results/{case}/compare/base_slip.csv",
        figure="results/{case}/compare/verdict_bands.png",
    log:
        "logs/{case}/verdicts.log",
    benchmark:
        "results/benchmarks/{case}/verdicts.tsv"
    wildcard_constraints:
        case=case_pattern(DEM_CASES),
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        runtime=5,
    params:
        threshold=config["verdicts"]["z_threshold"],
        slip_threshold=config["verdicts"]["base_slip_threshold"],
    script:
        "../scripts/verdicts_case.py"


rule verdicts:
    input:
        tables=expand("results/{case}/compare/verdicts.csv", case=DEM_CASES),
        figures=expand("results/{case}/compare/verdict_bands.png", case=DEM_CASES),
    output:
        table=report(
            "results/verdicts.csv",
            caption="../report/verdicts_table.rst",
            category="1. Verdicts",
        ),
        page=report(
            "results/verdicts.html",
            caption="../report/verdicts.rst",
            category="1. Verdicts",
        ),
    log:
        "logs/verdicts.log",
    benchmark:
        "results/benchmarks/verdicts.tsv"
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        runtime=5,
    params:
        cases=DEM_CASES,
        threshold=config["verdicts"]["z_threshold"],
    script:
        "../scripts/verdicts.py"
