"""Continuum model runs: every chute case at paper size, and the model matched to each DEM case."""


rule resolve_scene:
    """The resolved scene of a DEM, calibration, accuracy or map case (rule model writes
    that of a model-only case itself)."""
    wildcard_constraints:
        case=case_pattern_except(CHUTE_CASES),
    input:
        scene=case_scene_file,
    output:
        "results/{case}/scene.yaml",
    params:
        facts=case_facts,
    log:
        "logs/{case}/resolve_scene.log",
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        runtime=2,
    script:
        "../scripts/resolve_scene.py"


rule refit_scene:
    """A DEM case's scene with the parameter set refitted from this run's DEM (the model and
    the comparison use it; a scene naming another set, and a scene's own values, still win)."""
    input:
        scene="results/{case}/scene.yaml",
        parameters="results/calibration/parameters.yaml",
    output:
        "results/{case}/model/scene.yaml",
    params:
        facts=case_facts,
    log:
        "logs/{case}/refit_scene.log",
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        runtime=2,
    script:
        "../scripts/resolve_scene.py"


rule model:
    """A model-only case at the paper's size: its resolved scene, the run and its paper-style
    figures in one job (Python start-up, not the solve, dominates such a small job)."""
    wildcard_constraints:
        case=case_pattern(CHUTE_CASES),
    input:
        scene_file=case_scene_file,
    output:
        scene="results/{case}/scene.yaml",
        timeseries="results/{case}/model/timeseries.csv",
        profiles="results/{case}/model/profiles.csv",
        run="results/{case}/model/run.json",
        ycom=report("results/{case}/figures/ycom.png", caption="../report/model_ycom.rst",
                    category="Model (paper size)", subcategory="{case}", labels={"case": "{case}", "figure": "y_com(t)"}),
        profiles_figure=report("results/{case}/figures/profiles.png", caption="../report/model_profiles.rst",
                               category="Model (paper size)", subcategory="{case}",
                               labels={"case": "{case}", "figure": "profiles"}),
        vavg=report("results/{case}/figures/vavg.png", caption="../report/model_vavg.rst",
                    category="Model (paper size)", subcategory="{case}", labels={"case": "{case}", "figure": "v_avg(t)"}),
    params:
        case=case_facts,
        facts=lambda wc, output: read_json(output.run),
    log:
        "logs/{case}/continuum.log",
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=20,
    script:
        "../scripts/run_continuum.py"


rule model_matched:
    """The model of a DEM case, holding as much material as the DEM layer (compared, no figures of its own)."""
    wildcard_constraints:
        case=case_pattern(DEM_CASES),
    input:
        unpack(model_inputs),
    output:
        timeseries="results/{case}/model/timeseries.csv",
        profiles="results/{case}/model/profiles.csv",
        run="results/{case}/model/run.json",
    log:
        "logs/{case}/continuum.log",
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=20,
    script:
        "../scripts/run_continuum.py"


rule model_restart:
    input:
        scene=model_scene,
        dem_timeseries="results/{case}/dem/timeseries.csv",
        dem_profiles="results/{case}/dem/profiles.csv",
    output:
        timeseries="results/{case}/model_restart/timeseries.csv",
        profiles="results/{case}/model_restart/profiles.csv",
        run="results/{case}/model_restart/run.json",
        init="results/{case}/model_restart/initial_state.csv",
    params:
        restart_time=lambda wc: CASES[wc.case]["restart"],
    log:
        "logs/{case}/continuum_restart.log",
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=20,
    script:
        "../scripts/run_continuum.py"


rule alpha_map:
    input:
        scene="results/{case}/scene.yaml",
    output:
        report("results/{case}/figures/alpha_map.png", caption="../report/alpha_map.rst",
               category="Model (paper size)", subcategory="{case}", labels={"case": "{case}", "figure": "alpha map"}),
    log:
        "logs/{case}/alpha_map.log",
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        runtime=5,
    script:
        "../scripts/alpha_map.py"


rule overlay:
    input:
        lambda wc: expand("results/{case}/model/timeseries.csv", case=OVERLAYS[wc.stem]),
        scenes=lambda wc: expand("results/{case}/scene.yaml", case=OVERLAYS[wc.stem]),
    output:
        figure=report("results/overlays/{stem}.png", caption="../report/overlay.rst",
                      category="Model consistency checks", labels={"pair": "{stem}"}),
        table="results/overlays/{stem}.csv",
    params:
        cases=lambda wc: OVERLAYS[wc.stem],
    log:
        "logs/overlays/{stem}.log",
    conda:
        "../envs/segbench.yaml"
    threads: 1
    resources:
        runtime=5,
    script:
        "../scripts/overlay.py"


rule continuum:
    """Quick check: every model scene at paper size, figures included; no DEM, no LAMMPS."""
    input:
        continuum_targets(),
