"""Config validation, the case table and the functions rules use to find their inputs.

A *case* is one resolved scene the workflow runs, and one folder under results/:
- ``results/<name>/``: the model at the paper's size (every chute scene case);
- ``results/<name>.<variant>/``: a DEM case at the configured variant (DEM scenes only), with
  its DEM runs, the model matched to them, and their comparison.
"""

import json
from pathlib import Path

from snakemake.exceptions import WorkflowError
from snakemake.utils import validate

import scene as scenes

validate(config, schema="../schemas/config.schema.yaml")

VARIANT = config["variant"]


def _scene_files():
    folder = Path(config["scenes_dir"])
    files = sorted(folder.glob("*.yaml"))
    if config["scenes"]:
        wanted = set(config["scenes"])
        unknown = wanted - {f.stem for f in files}
        if unknown:
            raise WorkflowError(f"config scenes: no scene file for {sorted(unknown)} in {folder}")
        files = [f for f in files if f.stem in wanted]
    return files


def _case_table():
    """case id -> facts; every scene is validated here, before any job runs."""
    table = {}
    for path in _scene_files():
        try:
            cases = scenes.read_scene_file(path)
        except scenes.SceneError as exc:
            raise WorkflowError(f"invalid scene: {exc}")
        for sc in cases:
            base = {"file": str(path), "name": sc.name, "figure": sc.data["figure"] or path.stem, "kind": sc.kind}
            if sc.name in table:
                raise WorkflowError(f"{path}: case name {sc.name} is used twice")
            table[sc.name] = dict(base, variant=None, dem=False)
            if sc.has_dem and config["dem"]:
                try:
                    scv = sc.at_variant(VARIANT)
                except scenes.SceneError as exc:
                    raise WorkflowError(f"invalid scene: {exc}")
                restart = scv.dem["restart_model_at"]
                table[f"{sc.name}.{VARIANT}"] = dict(base, variant=VARIANT, dem=True, seeds=list(scv.dem["seeds"]),
                                                     restart=restart)
    return table


def _calibration_table():
    """Calibration cases (config/calibration): DEM runs with per-atom stress, at the variant."""
    table = {}
    if not (config["dem"] and config["calibration"]["enabled"]):
        return table
    for path in sorted(Path(config["calibration"]["scenes_dir"]).glob("*.yaml")):
        try:
            cases = scenes.read_scene_file(path)
            for sc in cases:
                scv = sc.at_variant(VARIANT)
                if not scv.dem["sampling"]["stress"]:
                    raise scenes.SceneError(str(path), "dem.sampling.stress", "a calibration scene needs the stress output")
                table[f"{sc.name}.{VARIANT}"] = {
                    "file": str(path), "name": sc.name, "figure": "calibration", "kind": "calibration",
                    "variant": VARIANT, "dem": False, "calibration": True, "seeds": list(scv.dem["seeds"]),
                    "restart": None, "mixture": len(sc.species) > 1}
        except scenes.SceneError as exc:
            raise WorkflowError(f"invalid calibration scene: {exc}")
    return table


CASES = _case_table()
CALIBRATION_CASES = _calibration_table()
if set(CASES) & set(CALIBRATION_CASES):
    raise WorkflowError(f"calibration case names clash with scene cases: {sorted(set(CASES) & set(CALIBRATION_CASES))}")
CASES.update(CALIBRATION_CASES)
CALIBRATION_RHEOLOGY = sorted(c for c, f in CALIBRATION_CASES.items() if not f["mixture"])
CALIBRATION_MIXTURES = sorted(c for c, f in CALIBRATION_CASES.items() if f["mixture"])
#: the parameter set the DEM comparisons use: refitted from this run's DEM, or the committed one
REFIT = "results/calibration/parameters.yaml" if CALIBRATION_CASES else None
CHUTE_CASES = sorted(c for c, f in CASES.items() if f["kind"] == "chute" and not f["dem"])
MAP_CASES = sorted(c for c, f in CASES.items() if f["kind"] == "alpha_map")
DEM_CASES = sorted(c for c, f in CASES.items() if f["dem"])
RESTART_CASES = sorted(c for c in DEM_CASES if CASES[c]["restart"] is not None)


wildcard_constraints:
    case="[^/]+",
    seed="[0-9]+",


def case_scene_file(wildcards):
    return CASES[wildcards.case]["file"]


def resolve_inputs(wildcards):
    """The scene file; for a DEM comparison also the refitted parameter set (default run).

    Model-only cases (the quick ``continuum`` target) and the calibration runs themselves use
    the committed set (scene/parameters/, model.parameter_set).
    """
    inputs = {"scene": CASES[wildcards.case]["file"]}
    if CASES[wildcards.case]["dem"] and REFIT:
        inputs["parameters"] = REFIT
    return inputs


def case_facts(wildcards):
    return CASES[wildcards.case]


def dem_seed_runs(wildcards):
    return expand("results/{case}/dem/seed{seed}/complete.json", case=wildcards.case,
                  seed=CASES[wildcards.case]["seeds"])


def overlay_groups():
    """Model-only cases of the overlay figures paired by the name before their last '-' token."""
    groups = {}
    for case in CHUTE_CASES:
        facts = CASES[case]
        if facts["figure"] in config["overlay_figures"]:
            stem, _, _ = case.rpartition("-")
            groups.setdefault(stem, []).append(case)
    return {stem: sorted(members) for stem, members in groups.items() if len(members) == 2}


OVERLAYS = overlay_groups()


def read_json(path, default=None):
    """Facts for report captions; the file may not exist yet when the DAG is built."""
    try:
        return json.loads(Path(path).read_text())
    except (OSError, ValueError):
        return default if default is not None else {}


def model_inputs(wildcards):
    inputs = {"scene": f"results/{wildcards.case}/scene.yaml"}
    if CASES[wildcards.case]["dem"]:
        # the model holds as much material as the DEM layer (MODEL.md, layer dilation)
        inputs["dem_timeseries"] = f"results/{wildcards.case}/dem/timeseries.csv"
    return inputs


def dem_ranks(wildcards):
    from lammps_inputs.layout import planned_ranks

    facts = CASES[wildcards.case]
    return planned_ranks(scenes.load_scene(facts["file"], case=facts["name"]).at_variant(facts["variant"]))


def compare_inputs(wildcards):
    case = wildcards.case
    inputs = {
        "scene": f"results/{case}/scene.yaml",
        "model_timeseries": f"results/{case}/model/timeseries.csv",
        "model_profiles": f"results/{case}/model/profiles.csv",
        "model_run": f"results/{case}/model/run.json",
        "dem_timeseries": f"results/{case}/dem/timeseries.csv",
        "dem_profiles": f"results/{case}/dem/profiles.csv",
        "dem_runs": dem_seed_runs(wildcards),
    }
    if CASES[case]["restart"] is not None:
        inputs["restart_timeseries"] = f"results/{case}/model_restart/timeseries.csv"
    return inputs


def scene_targets(wildcards):
    members = [c for c, f in CASES.items() if f["figure"] == wildcards.figure]
    if not members:
        raise WorkflowError(f"no scene '{wildcards.figure}'; scenes are {sorted({f['figure'] for f in CASES.values()})}")
    targets = []
    for case in members:
        facts = CASES[case]
        if facts["kind"] == "alpha_map":
            targets.append(f"results/{case}/figures/alpha_map.png")
        elif facts["dem"]:
            targets.append(f"results/{case}/compare/ycom.png")
        else:
            targets.append(f"results/{case}/figures/ycom.png")
    targets += [f"results/overlays/{stem}.png" for stem, cases in OVERLAYS.items() if cases[0] in members]
    return targets


def continuum_targets():
    return (
        expand("results/{case}/figures/ycom.png", case=CHUTE_CASES)
        + expand("results/{case}/figures/alpha_map.png", case=MAP_CASES)
        + expand("results/overlays/{stem}.png", stem=sorted(OVERLAYS))
    )


def dem_targets():
    return (
        expand("results/{case}/compare/ycom.png", case=DEM_CASES)
        + (["results/summary.csv"] if DEM_CASES else [])
    )


def calibration_mixture_runs():
    return [f"results/{c}/dem/seed{s}/complete.json" for c in CALIBRATION_MIXTURES for s in CASES[c]["seeds"]]


def calibration_targets():
    if not CALIBRATION_CASES:
        return []
    return ["results/calibration/parameters.yaml", "results/calibration/mu_I.png"]


def all_targets(wildcards=None):
    return continuum_targets() + calibration_targets() + dem_targets()
