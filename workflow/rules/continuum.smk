# Continuum model runs: every chute case at paper size, and the model matched to each DEM case.


rule resolve_scene:
    """The resolved scene of a DEM, calibration, accuracy or map case (rule model writes
    that of a model-only case itself)."""
    input:
        scene=case_scene_file,
    output:
        "results/{case}/scene.yaml",
    log:
        "logs/{case}/resolve_scene.log",
    benchmark:
        "results/benchmarks/{case}/resolve_scene.tsv"
    wildcard_constraints:
        case=case_pattern_except(CHUTE_CASES),
    priority: scene_priority
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        runtime=2,
    params:
        facts=case_facts,
    script:
        "../scripts/resolve_scene.py"


rule refit_scene:
    """A DEM case's scene with the parameter set refitted from this run's DEM (the model and
    the comparison use it; a scene naming another set, and a scene's own values, still win).
    """
    input:
        scene="results/{case}/scene.yaml",
        parameters="results/calibration/parameters.yaml",
    output:
        "results/{case}/model/scene.yaml",
    log:
        "logs/{case}/refit_scene.log",
    benchmark:
        "results/benchmarks/{case}/refit_scene.tsv"
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        runtime=2,
    params:
        facts=case_facts,
    script:
        "../scripts/resolve_scene.py"


# The model-only cases of a scene file at the paper's size: resolved scenes, runs, the
# paper-style figures (one panel per case) and the overlays of paired formulations, in one
# job per file (Python start-up, not the solve, dominates a single case). One rule per file,
# since a file's cases are its outputs.
for _stem, _entry in MODEL_FILES.items():
    _figures = model_file_outputs(_stem)

    rule:
        name:
            f"model_{re.sub(r'[^0-9A-Za-z]', '_', _stem)}"
        input:
            scene_file=_entry["file"],
        output:
            scenes=expand("results/{case}/scene.yaml", case=_entry["cases"]),
            timeseries=expand(
                "results/{case}/model/timeseries.csv", case=_entry["cases"]
            ),
            profiles=expand("results/{case}/model/profiles.csv", case=_entry["cases"]),
            runs=expand("results/{case}/model/run.json", case=_entry["cases"]),
            ycom=report(
                _figures["ycom"],
                caption="../report/model_ycom.rst",
                category="Model (paper size)",
                subcategory=_stem,
                labels={"scene": _stem, "figure": "y_com(t)"},
            ),
            profiles_figure=report(
                _figures["profiles"],
                caption="../report/model_profiles.rst",
                category="Model (paper size)",
                subcategory=_stem,
                labels={"scene": _stem, "figure": "profiles"},
            ),
            vavg=report(
                _figures["vavg"],
                caption="../report/model_vavg.rst",
                category="Model (paper size)",
                subcategory=_stem,
                labels={"scene": _stem, "figure": "v_avg(t)"},
            ),
            overlays=(
                [
                    report(
                        _figures["overlays"],
                        caption="../report/overlay.rst",
                        category="Model consistency checks",
                        labels={"scene": _stem},
                    )
                ]
                if "overlays" in _figures
                else []
            ),
            overlay_table=(
                [f"results/figures/{_stem}/overlays.csv"]
                if "overlays" in _figures
                else []
            ),
        log:
            f"logs/figures/{_stem}/model.log",
        benchmark:
            f"results/benchmarks/figures/{_stem}/model.tsv"
        # the files with most cases first, so that the last seconds of `snakemake continuum`
        # are not one 12-case file on one core; below the default set's DEM runs (0.3 and up)
        priority: model_file_priority(_stem)
        conda:
            "../envs/segbench.yaml"
        threads: 1
        resources:
            mem_mb=1000,
            runtime=30,
        params:
            stem=_stem,
            cases=_entry["cases"],
            overlays=_entry["overlays"],
            facts=lambda wc, output: [read_json(path) for path in output.runs],
            overlay_rows=lambda wc, output: (
                read_csv_records(output.overlay_table[0])
                if output.overlay_table
                else []
            ),
        script:
            "../scripts/model_scene_file.py"


rule model_matched:
    """The model of a DEM case, holding as much material as the DEM layer (compared, no figures of its own)."""
    input:
        unpack(model_inputs),
    output:
        timeseries="results/{case}/model/timeseries.csv",
        profiles="results/{case}/model/profiles.csv",
        run="results/{case}/model/run.json",
    log:
        "logs/{case}/continuum.log",
    benchmark:
        "results/benchmarks/{case}/continuum.tsv"
    wildcard_constraints:
        case=case_pattern(MATCHED_CASES),
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=20,
    script:
        "../scripts/run_continuum.py"


rule restart_scene:
    """The matched model's scene restarted from the DEM's seed-mean state at dem.restart_model_at."""
    input:
        scene=model_scene,
        dem_timeseries="results/{case}/dem/timeseries.csv",
        dem_profiles="results/{case}/dem/profiles.csv",
    output:
        scene="results/{case}/model_restart/scene.yaml",
        init="results/{case}/model_restart/initial_state.csv",
    log:
        "logs/{case}/restart_scene.log",
    benchmark:
        "results/benchmarks/{case}/restart_scene.tsv"
    wildcard_constraints:
        case=case_pattern(RESTART_CASES),
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        runtime=2,
    params:
        restart_time=lambda wc: CASES[wc.case]["restart"],
    script:
        "../scripts/restart_scene.py"


use rule model_matched as model_restart with:
    input:
        scene="results/{case}/model_restart/scene.yaml",
        dem_timeseries="results/{case}/dem/timeseries.csv",
    output:
        timeseries="results/{case}/model_restart/timeseries.csv",
        profiles="results/{case}/model_restart/profiles.csv",
        run="results/{case}/model_restart/run.json",
    log:
        "logs/{case}/continuum_restart.log",
    benchmark:
        "results/benchmarks/{case}/continuum_restart.tsv"
    wildcard_constraints:
        case=case_pattern(RESTART_CASES),


rule alpha_map:
    input:
        scene="results/{case}/scene.yaml",
    output:
        report(
            "results/{case}/figures/alpha_map.png",
            caption="../report/alpha_map.rst",
            category="Model (paper size)",
            subcategory="{case}",
            labels={"case": "{case}", "figure": "alpha map"},
        ),
    log:
        "logs/{case}/alpha_map.log",
    benchmark:
        "results/benchmarks/{case}/alpha_map.tsv"
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        runtime=5,
    script:
        "../scripts/alpha_map.py"


rule continuum:
    """Quick check: every model scene at paper size, figures included; no DEM, no LAMMPS."""
    input:
        continuum_targets(),
