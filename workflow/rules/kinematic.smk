# The segregation judged on the DEM's own flow (analysis.verdicts.kinematic): the matched model's
# species transport driven by the DEM seed mean's measured v(y, t), phi(y, t) and h(t)
# (results/<case>/dem/flow.csv, model.velocity: given) instead of its momentum balance, with its
# calibration band and numerical error as the coupled model's (the same rules, other paths). Its
# y_com and f_i verdicts stand beside the coupled model's (rule verdicts_case); config
# verdicts.kinematic: false leaves it out (KINEMATIC_CASES and judged_model_inputs: common.smk).


rule kinematic_scene:
    """The matched model's scene with its transport driven by the DEM's own flow."""
    input:
        scene=model_scene,
        flow="results/{case}/dem/flow.csv",
    output:
        scene="results/{case}/kinematic/scene.yaml",
    log:
        "logs/{case}/kinematic_scene.log",
    benchmark:
        "results/benchmarks/{case}/kinematic_scene.tsv"
    wildcard_constraints:
        case=case_pattern(KINEMATIC_CASES),
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        runtime=2,
    script:
        "../scripts/kinematic_scene.py"


use rule model_matched as model_kinematic with:
    input:
        scene="results/{case}/kinematic/scene.yaml",
        dem_timeseries="results/{case}/dem/timeseries.csv",
    output:
        timeseries="results/{case}/kinematic/timeseries.csv",
        profiles="results/{case}/kinematic/profiles.csv",
        run="results/{case}/kinematic/run.json",
    log:
        "logs/{case}/kinematic.log",
    benchmark:
        "results/benchmarks/{case}/kinematic.tsv"
    wildcard_constraints:
        case=case_pattern(KINEMATIC_CASES),


use rule model_band as kinematic_band with:
    input:
        scene="results/{case}/kinematic/scene.yaml",
        dem_timeseries="results/{case}/dem/timeseries.csv",
        parameter_set=parameter_set_of_model,
        dem_profiles="results/{case}/dem/profiles.csv",
    output:
        band="results/{case}/kinematic/band.csv",
        profiles="results/{case}/kinematic/band_profiles.csv",
        facts="results/{case}/kinematic/band.json",
    log:
        "logs/{case}/kinematic_band.log",
    benchmark:
        "results/benchmarks/{case}/kinematic_band.tsv"
    wildcard_constraints:
        case=case_pattern(KINEMATIC_CASES),


use rule model_numerical_error as kinematic_numerical_error with:
    input:
        scene="results/{case}/kinematic/scene.yaml",
        dem_timeseries="results/{case}/dem/timeseries.csv",
        dem_profiles="results/{case}/dem/profiles.csv",
    output:
        series="results/{case}/kinematic/numerical.csv",
        profiles="results/{case}/kinematic/numerical_profiles.csv",
        facts="results/{case}/kinematic/numerical.json",
    log:
        "logs/{case}/kinematic_numerical_error.log",
    benchmark:
        "results/benchmarks/{case}/kinematic_numerical_error.tsv"
    wildcard_constraints:
        case=case_pattern(KINEMATIC_CASES),
