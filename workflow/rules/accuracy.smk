# Accuracy and robustness: how accurate each number is and what it cost.
#
# - Continuum work-precision (``config accuracy.scenes``, model cases at paper size): grids
#   x tolerances against a 4x finer reference, error of y_com(t) and of the f_i profiles
#   against wall time, observed orders, the default settings marked
#   (results/accuracy/continuum/).
# - DEM scale (``accuracy.dem_scale``, small variant only): the small run of each reference scene
#   (``accuracy.dem_scale.scenes``) against the same scene in a larger box, at the paper's depth
#   (with and without start-up shear) and with a second seed, to a short t_end, with their DEM
#   cost; from the runs with a matched model the verdicts' small-scale terms of that scene
#   (results/accuracy/dem_scale/<reference>/small_scale.csv).
# - Stiff/extreme suites (config/suites/): the model cases (also asserted by
#   tests/test_continuum_stiff.py) and the DEM cases, one table row per case
#   (results/accuracy/suites/).
#
# ``accuracy.enabled: false`` leaves all of it out of the default run.


rule accuracy_work_precision:
    """Grids x tolerances of one model case against a 4x finer reference (continuum.studies)."""
    input:
        scene="results/{case}/scene.yaml",
    output:
        table="results/accuracy/continuum/{case}/work_precision.csv",
        facts="results/accuracy/continuum/{case}/work_precision.json",
        figure=report(
            "results/accuracy/continuum/{case}/work_precision.png",
            caption="../report/accuracy_work_precision.rst",
            category="Accuracy",
            subcategory="Continuum: error against run time",
            labels={"case": "{case}"},
        ),
    log:
        "logs/accuracy/work_precision_{case}.log",
    benchmark:
        "results/benchmarks/accuracy/work_precision_{case}.tsv"
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=30,
    params:
        settings=ACCURACY,
        facts=lambda wc, output: read_json(output.facts),
    script:
        "../scripts/accuracy_work_precision.py"


rule accuracy_work_precision_table:
    input:
        expand("results/accuracy/continuum/{case}/work_precision.csv", case=WP_CASES),
    output:
        report(
            "results/accuracy/continuum/work_precision.csv",
            caption="../report/accuracy_work_precision_table.rst",
            category="Accuracy",
            subcategory="Continuum: error against run time",
            labels={"case": "all", "figure": "table"},
        ),
    log:
        "logs/accuracy/work_precision_table.log",
    benchmark:
        "results/benchmarks/accuracy/work_precision_table.tsv"
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        runtime=2,
    params:
        facts=lambda wc, input: [read_json(p.replace(".csv", ".json")) for p in input],
    script:
        "../scripts/accuracy_table.py"


rule accuracy_model_suite:
    """Every stiff/extreme model case at its own grid and t_end: outcome, steps, cost, conservation, bounds."""
    input:
        suite=f"{SUITES_DIR}/{{suite}}.yaml",
    output:
        table=report(
            "results/accuracy/suites/{suite}.csv",
            caption="../report/accuracy_model_suite.rst",
            category="Accuracy",
            subcategory="Stiff and extreme cases",
            labels={"suite": "{suite}"},
        ),
        facts="results/accuracy/suites/{suite}.json",
    log:
        "logs/accuracy/{suite}.log",
    benchmark:
        "results/benchmarks/accuracy/{suite}.tsv"
    wildcard_constraints:
        suite="[^./]+",
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        runtime=20,
    params:
        facts=lambda wc, output: read_json(output.facts, default=[]),
    script:
        "../scripts/accuracy_model_suite.py"


rule accuracy_dem_suite:
    """The DEM suite's runs (dem.smk rules) in one table: outcome, dt, steps, wall time, spheres kept, f bounds."""
    input:
        runs=[r for c in DEM_SUITE_CASES for r in _case_runs(c)],
        tables=expand("results/{case}/dem/timeseries.csv", case=DEM_SUITE_CASES),
        scenes=expand("results/{case}/scene.yaml", case=DEM_SUITE_CASES),
    output:
        table=report(
            f"results/accuracy/suites/{ACCURACY['dem_suite']}.{VARIANT}.csv",
            caption="../report/accuracy_dem_suite.rst",
            category="Accuracy",
            subcategory="Stiff and extreme cases",
            labels={"suite": ACCURACY["dem_suite"]},
        ),
        facts=f"results/accuracy/suites/{ACCURACY['dem_suite']}.{VARIANT}.json",
    log:
        f"logs/accuracy/{ACCURACY['dem_suite']}.{VARIANT}.log",
    benchmark:
        f"results/benchmarks/accuracy/{ACCURACY['dem_suite']}.{VARIANT}.tsv"
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        runtime=5,
    params:
        cases=DEM_SUITE_CASES,
        lmp=config["lmp"],
        facts=lambda wc, output: read_json(output.facts, default=[]),
    script:
        "../scripts/accuracy_dem_suite.py"


rule accuracy_dem_scale:
    """The small DEM run of one reference scene against a larger box, the paper's depth (with and
    without start-up shear) and a second seed (analysis.accuracy.dem_scale)."""
    input:
        scene="results/{reference}/scene.yaml",
        ref_timeseries="results/{reference}/dem/timeseries.csv",
        ref_runs=lambda wc: _case_runs(wc.reference),
        timeseries=lambda wc: expand(
            "results/{case}/dem/timeseries.csv", case=dem_scale_runs(wc.reference)
        ),
        runs=lambda wc: [_case_runs(c)[0] for c in dem_scale_runs(wc.reference)],
        # the matched models of the reference and of every term run (small_scale_terms)
        ref_model="results/{reference}/model/timeseries.csv",
        models=lambda wc: expand(
            "results/{case}/model/timeseries.csv",
            case=dem_scale_runs(wc.reference, terms_only=True),
        ),
    output:
        figure=report(
            "results/accuracy/dem_scale/{reference}/dem_scale.png",
            caption="../report/accuracy_dem_scale.rst",
            category="Accuracy",
            subcategory="DEM: small scale against larger box and second seed",
            labels={"reference": "{reference}", "figure": "DEM against DEM"},
        ),
        table="results/accuracy/dem_scale/{reference}/dem_scale.csv",
        facts="results/accuracy/dem_scale/{reference}/dem_scale.json",
        terms="results/accuracy/dem_scale/{reference}/small_scale.csv",
        terms_figure=report(
            "results/accuracy/dem_scale/{reference}/small_scale.png",
            caption="../report/accuracy_small_scale.rst",
            category="Accuracy",
            subcategory="DEM: small scale against larger box and second seed",
            labels={"reference": "{reference}", "figure": "set-up effects"},
        ),
    log:
        "logs/accuracy/dem_scale/{reference}.log",
    benchmark:
        "results/benchmarks/accuracy/dem_scale/{reference}.tsv"
    wildcard_constraints:
        reference=case_pattern(DEM_SCALE_REFERENCES),
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        runtime=5,
    params:
        labels=lambda wc: [CASES[c]["label"] for c in dem_scale_runs(wc.reference)],
        terms=lambda wc: [
            (CASES[c]["term"][0], CASES[c]["label"], CASES[c]["term"][1])
            for c in dem_scale_runs(wc.reference, terms_only=True)
        ],
        term_labels=lambda wc: [
            CASES[c]["label"] for c in dem_scale_runs(wc.reference, terms_only=True)
        ],
        t_min=ACCURACY["dem_scale"]["t_min"],
        reference=lambda wc: wc.reference,
        facts=lambda wc, output: read_json(output.facts),
        term_rows=lambda wc, output: read_csv_records(output.terms),
    script:
        "../scripts/accuracy_dem_scale.py"


rule accuracy_base_roughness:
    """The base study: each core scene on its own base and on the study's other bases, short runs
    each with its matched model: the slip at the base, the DEM's flow speed, the comparison and the cost.
    """
    input:
        scenes=expand("results/{case}/scene.yaml", case=ROUGHNESS_CASES),
        dem=expand("results/{case}/dem/timeseries.csv", case=ROUGHNESS_CASES),
        models=expand("results/{case}/model/timeseries.csv", case=ROUGHNESS_CASES),
    output:
        table="results/accuracy/base_roughness/roughness.csv",
        figure=report(
            "results/accuracy/base_roughness/roughness.png",
            caption="../report/accuracy_base_roughness.rst",
            category="Accuracy",
            subcategory="DEM: slip at the base",
        ),
    log:
        "logs/accuracy/base_roughness.log",
    benchmark:
        "results/benchmarks/accuracy/base_roughness.tsv"
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        runtime=5,
    params:
        # per run (its own base first per scene): its scene case and label
        references=[CASES[c]["reference"] for c in ROUGHNESS_CASES],
        labels=[CASES[c]["label"] for c in ROUGHNESS_CASES],
        slip_limit=config["verdicts"]["slip_limit"],
        rows=lambda wc, output: read_csv_records(output.table),
    script:
        "../scripts/accuracy_base_roughness.py"


rule accuracy:
    """The accuracy study and the stiff suites alone."""
    input:
        accuracy_targets(),
