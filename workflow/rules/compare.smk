# DEM against the model: errors per case, paper-style figures, the summary table over cases.


rule compare:
    input:
        unpack(compare_inputs),
    output:
        errors="results/{case}/compare/errors.json",
        summary="results/{case}/compare/summary.csv",
        facts="results/{case}/compare/facts.json",
        # the model at the DEM's times and bins (analysis.compare.model_at_dem; the verdicts read it)
        model_at_dem_timeseries="results/{case}/compare/model_at_dem_timeseries.csv",
        model_at_dem_profiles="results/{case}/compare/model_at_dem_profiles.csv",
        ycom=report(
            "results/{case}/compare/ycom.png",
            caption="../report/compare_ycom.rst",
            category="DEM vs model",
            subcategory="{case}",
            labels={"case": "{case}", "figure": "y_com(t)"},
        ),
        profiles=report(
            "results/{case}/compare/profiles.png",
            caption="../report/compare_profiles.rst",
            category="DEM vs model",
            subcategory="{case}",
            labels={"case": "{case}", "figure": "profiles"},
        ),
        vavg=report(
            "results/{case}/compare/vavg.png",
            caption="../report/compare_vavg.rst",
            category="DEM vs model",
            subcategory="{case}",
            labels={"case": "{case}", "figure": "v_avg(t)"},
        ),
        phi=report(
            "results/{case}/compare/phi_profiles.png",
            caption="../report/compare_phi.rst",
            category="DEM vs model",
            subcategory="{case}",
            labels={"case": "{case}", "figure": "phi(y)"},
        ),
        snapshots=report(
            "results/{case}/compare/snapshots_side.png",
            caption="../report/snapshots.rst",
            category="DEM vs model",
            subcategory="{case}",
            labels={"case": "{case}", "figure": "snapshots"},
        ),
    log:
        "logs/{case}/compare.log",
    benchmark:
        "results/benchmarks/{case}/compare.tsv"
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    params:
        facts=lambda wc, output: read_json(output.facts),
    script:
        "../scripts/compare_case.py"


rule summary:
    input:
        expand("results/{case}/compare/summary.csv", case=VERDICT_CASES),
    output:
        table=report(
            "results/summary.csv",
            caption="../report/summary.rst",
            category="DEM vs model",
        ),
        markdown="results/summary.md",
    log:
        "logs/summary.log",
    benchmark:
        "results/benchmarks/summary.tsv"
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        runtime=2,
    script:
        "../scripts/summary.py"


rule one_seed:
    """Target: the comparison figures of the DEM cases with one seed at this variant. They are
    not in the default run: one seed has no DEM uncertainty, so they get no verdict row.
    """
    input:
        one_seed_targets(),
