# Verdicts: every DEM-vs-model comparison as a validation comparison (ASME V&V 20) that can
# fail, with its power (analysis.verdicts.rules; the rule in docs/verdicts.md).
#
# Per DEM case: the model's one-sigma calibration band (linear sensitivities to the fitted
# parameters, continuum.uncertainty; one extra solve per parameter) and its numerical error at
# its grid (one solve at twice the cells), then the verdict per observable from each DEM seed's
# summary against the model, the set-up effects the DEM scale study measured and the case's own
# base slip against the slip limit as rows of their own; the mutation table reruns the matched model with injected
# errors (analysis.verdicts.mutations: model solves only, seconds). Over all cases:
# results/verdicts.csv, results/mutations.csv and their page in the report (category
# "1. Verdicts", first). `snakemake mutations` builds the mutation table alone.

#: the cases the mutation table reruns: those with a verdict (a seed spread)
MUTATION_CASES = VERDICT_CASES
VERDICT_PARAMS = {
    "significance": config["verdicts"]["significance"],
    "power": config["verdicts"]["power"],
    "slip_limit": config["verdicts"]["slip_limit"],
    # the cases the scale studies a case reads were measured on, in the order of its scale
    # inputs: itself where it is a reference (the effects apply there), else every reference
    # (carried where a second scene agrees)
    "scale_case": lambda wc: dem_scale_measured(wc.case)[1],
}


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


rule model_numerical_error:
    """The matched model's numerical error at its grid: the verdicts' u_num."""
    input:
        unpack(model_inputs),
        dem_profiles="results/{case}/dem/profiles.csv",
    output:
        series="results/{case}/model/numerical.csv",
        profiles="results/{case}/model/numerical_profiles.csv",
        facts="results/{case}/model/numerical.json",
    log:
        "logs/{case}/model_numerical_error.log",
    benchmark:
        "results/benchmarks/{case}/model_numerical_error.tsv"
    wildcard_constraints:
        case=case_pattern(DEM_CASES),
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=30,
    script:
        "../scripts/verdicts_numerical.py"


rule verdicts_case:
    input:
        unpack(systematic_inputs),
        # the transport driven by the DEM's own flow, the model restarted from the DEM's state
        unpack(judged_model_inputs),
        scene=model_scene,
        model_timeseries="results/{case}/model/timeseries.csv",
        model_at_dem_timeseries="results/{case}/compare/model_at_dem_timeseries.csv",
        model_at_dem_profiles="results/{case}/compare/model_at_dem_profiles.csv",
        band="results/{case}/model/band.csv",
        band_profiles="results/{case}/model/band_profiles.csv",
        band_facts="results/{case}/model/band.json",
        numerical="results/{case}/model/numerical.csv",
        numerical_profiles="results/{case}/model/numerical_profiles.csv",
        # the seed means; each seed's tables beside them (dem/seeds/<seed>/, dem_bin writes both)
        dem_timeseries="results/{case}/dem/timeseries.csv",
        dem_profiles="results/{case}/dem/profiles.csv",
    output:
        table="results/{case}/compare/verdicts.csv",
        slip="results/{case}/compare/base_slip.csv",
        figure="results/{case}/compare/verdict_bands.png",
        models_figure=report(
            "results/{case}/compare/kinematic_ycom.png",
            caption="../report/kinematic_ycom.rst",
            category="1. Verdicts",
            subcategory="{case}",
            labels={
                "case": "{case}",
                "figure": "y_com: coupled and given the DEM flow",
            },
        ),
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
        **VERDICT_PARAMS,
    script:
        "../scripts/verdicts_case.py"


rule verdicts_mutations:
    """The matched model of one case rerun with injected errors, judged against the same DEM."""
    input:
        unpack(systematic_inputs),
        scene=model_scene,
        parameter_set=parameter_set_of_model,
        band="results/{case}/model/band.csv",
        band_profiles="results/{case}/model/band_profiles.csv",
        numerical="results/{case}/model/numerical.csv",
        numerical_profiles="results/{case}/model/numerical_profiles.csv",
        dem_timeseries="results/{case}/dem/timeseries.csv",
        dem_profiles="results/{case}/dem/profiles.csv",
    output:
        table="results/{case}/compare/mutations.csv",
    log:
        "logs/{case}/mutations.log",
    benchmark:
        "results/benchmarks/{case}/mutations.tsv"
    wildcard_constraints:
        case=case_pattern(DEM_CASES),
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=30,
    params:
        **VERDICT_PARAMS,
        judged="coupled",
    script:
        "../scripts/verdicts_mutations.py"


use rule verdicts_mutations as restart_mutations with:
    input:
        unpack(systematic_inputs),
        scene="results/{case}/model_restart/scene.yaml",
        parameter_set=parameter_set_of_model,
        band="results/{case}/model_restart/band.csv",
        band_profiles="results/{case}/model_restart/band_profiles.csv",
        numerical="results/{case}/model_restart/numerical.csv",
        numerical_profiles="results/{case}/model_restart/numerical_profiles.csv",
        dem_timeseries="results/{case}/dem/timeseries.csv",
        dem_profiles="results/{case}/dem/profiles.csv",
    output:
        table="results/{case}/compare/mutations_restart.csv",
    log:
        "logs/{case}/mutations_restart.log",
    benchmark:
        "results/benchmarks/{case}/mutations_restart.tsv"
    wildcard_constraints:
        case=case_pattern(RESTART_CASES),
    params:
        **VERDICT_PARAMS,
        judged="restart",


rule mutation_table:
    input:
        expand("results/{case}/compare/mutations.csv", case=MUTATION_CASES),
        # the restarted model's reruns: its verdicts can fail too
        expand(
            "results/{case}/compare/mutations_restart.csv",
            case=[c for c in MUTATION_CASES if c in RESTART_CASES],
        ),
    output:
        report(
            "results/mutations.csv",
            caption="../report/verdicts_mutations.rst",
            category="1. Verdicts",
        ),
    log:
        "logs/mutation_table.log",
    benchmark:
        "results/benchmarks/mutation_table.tsv"
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        runtime=2,
    script:
        "../scripts/verdicts_mutation_table.py"


rule mutations:
    """Target: the mutation table alone (it is also part of the verdicts' page)."""
    input:
        "results/mutations.csv",


rule verdicts:
    input:
        tables=expand("results/{case}/compare/verdicts.csv", case=VERDICT_CASES),
        figures=expand("results/{case}/compare/verdict_bands.png", case=VERDICT_CASES),
        kinematic_figures=expand(
            "results/{case}/compare/kinematic_ycom.png", case=VERDICT_CASES
        ),
        mutations="results/mutations.csv",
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
        cases=VERDICT_CASES,
        significance=config["verdicts"]["significance"],
        power=config["verdicts"]["power"],
    script:
        "../scripts/verdicts.py"


use rule model_band as restart_band with:
    input:
        scene="results/{case}/model_restart/scene.yaml",
        dem_timeseries="results/{case}/dem/timeseries.csv",
        parameter_set=parameter_set_of_model,
        dem_profiles="results/{case}/dem/profiles.csv",
    output:
        band="results/{case}/model_restart/band.csv",
        profiles="results/{case}/model_restart/band_profiles.csv",
        facts="results/{case}/model_restart/band.json",
    log:
        "logs/{case}/restart_band.log",
    benchmark:
        "results/benchmarks/{case}/restart_band.tsv"
    wildcard_constraints:
        case=case_pattern(RESTART_VERDICT_CASES),


use rule model_numerical_error as restart_numerical_error with:
    input:
        scene="results/{case}/model_restart/scene.yaml",
        dem_timeseries="results/{case}/dem/timeseries.csv",
        dem_profiles="results/{case}/dem/profiles.csv",
    output:
        series="results/{case}/model_restart/numerical.csv",
        profiles="results/{case}/model_restart/numerical_profiles.csv",
        facts="results/{case}/model_restart/numerical.json",
    log:
        "logs/{case}/restart_numerical_error.log",
    benchmark:
        "results/benchmarks/{case}/restart_numerical_error.tsv"
    wildcard_constraints:
        case=case_pattern(RESTART_VERDICT_CASES),
