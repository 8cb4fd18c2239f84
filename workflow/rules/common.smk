# Config validation, the case table and the functions rules use to find their inputs.
#
# A *case* is one resolved scene the workflow runs, and one folder under results/:
# - ``results/<name>/``: the model at the paper's size (every chute scene case);
# - ``results/<name>.<variant>/``: a DEM case at the configured variant (DEM scenes only), with
#   its DEM runs, the model matched to them, and their comparison.

import functools
import json
import re
import sys
from pathlib import Path

from snakemake.exceptions import WorkflowError
from snakemake.logging import logger
from snakemake.utils import validate

import scene as scenes

CONFIG_SCHEMA = Path(
    workflow.current_basedir.join("../schemas/config.schema.yaml").get_path_or_uri(
        secret_free=False
    )
).resolve()


def _resolved_schema(node, base):
    """``node`` of a JSON schema read from the file ``base``, its ``$ref`` (to another
    file's ``$defs``) merged in; returns (node, the file its references are relative to).
    """
    ref = node.get("$ref")
    if not ref:
        return node, base
    file, _, pointer = ref.partition("#")
    target_file = (base.parent / file).resolve() if file else base
    target = scenes.read_yaml(target_file)
    for part in filter(None, pointer.split("/")):
        target = target[part]
    target, target_file = _resolved_schema(target, target_file)
    merged = {**target, **{k: v for k, v in node.items() if k != "$ref"}}
    merged["properties"] = {
        **target.get("properties", {}),
        **node.get("properties", {}),
    }
    return merged, target_file


def _schema_types(node):
    """The JSON types a schema node accepts (its ``type``, its alternatives', its constants')."""
    kinds = node.get("type", [])
    kinds = {kinds} if isinstance(kinds, str) else set(kinds)
    for alternative in node.get("oneOf", []) + node.get("anyOf", []):
        kinds |= _schema_types(alternative)
    constants = list(node.get("enum", [])) + (
        [node["const"]] if "const" in node else []
    )
    for value in constants:
        kinds.add("string" if isinstance(value, str) else "other")
    return kinds


def typed_config(value, node, base=CONFIG_SCHEMA):
    """``value`` with the strings Snakemake hands over for ``--config`` read as the types the
    schema asks for: ``--config 'calibration={enabled: false}'`` arrives as
    ``{'enabled': 'false'}`` (Snakemake reads nested values as YAML strings). A string where
    the schema takes no string is read as YAML (``false``, ``3``, ``[1, 2]``, ``null``); the
    schema then validates the result as if the user had written it in the config file.
    """
    node, base = _resolved_schema(node, base)
    if isinstance(value, str):
        kinds = _schema_types(node)
        if kinds and "string" not in kinds:
            try:
                value = scenes.parse_yaml(value)
            except scenes.YamlError:
                return value  # left a string: the schema names the key and its type
        else:
            return value
    if isinstance(value, dict):
        properties = node.get("properties", {})
        others = node.get("additionalProperties")
        others = others if isinstance(others, dict) else None
        return {
            k: (
                typed_config(v, properties.get(k, others), base)
                if k in properties or others
                else v
            )
            for k, v in value.items()
        }
    if isinstance(value, list) and isinstance(node.get("items"), dict):
        return [typed_config(v, node["items"], base) for v in value]
    return value


def _refuse_duplicate_keys():
    """A key given twice in a config file is refused (YAML keeps the last without a word)."""
    for path in workflow.configfiles:
        try:
            scenes.read_yaml(path)
        except scenes.YamlError as exc:
            refuse_scene(
                scenes.SceneError(
                    str(path), getattr(exc, "field", "<file>"), exc.reason
                )
            )


def refuse_scene(exc):
    """A bad scene stops the workflow before any job as the command lines do: one line
    ``file: field: reason`` (the same message) and exit code 2."""
    print(f"error: {exc}", file=sys.stderr)
    sys.exit(2)


_refuse_duplicate_keys()
config.update(typed_config(dict(config), scenes.read_yaml(CONFIG_SCHEMA)))
validate(config, schema="../schemas/config.schema.yaml")

VARIANT = config["variant"]


def _scene_files():
    folder = Path(config["scenes_dir"])
    if not folder.is_dir():
        what = "is a file, not a folder" if folder.exists() else "does not exist"
        refuse_scene(scenes.SceneError("config", "scenes_dir", f"'{folder}' {what}"))
    files = sorted(folder.glob("*.yaml"))
    if not files:
        refuse_scene(
            scenes.SceneError(
                "config",
                "scenes_dir",
                f"'{folder}' holds no scene file (*.yaml)",
            )
        )
    if config["scenes"]:
        wanted = set(config["scenes"])
        unknown = wanted - {f.stem for f in files}
        if unknown:
            refuse_scene(
                scenes.SceneError(
                    "config",
                    "scenes",
                    f"no scene file for {sorted(unknown)} in {folder}",
                )
            )
        files = [f for f in files if f.stem in wanted]
    return files


def checked_scene_file(path):
    """The cases of a scene file, each through the validation every command line runs: the
    scene and the file's own fields (scene.read_scene_document: overlays, comparisons), the
    model's steady-flow window (scene.check_model_run) and, for a DEM case at the configured
    variant, the deck's checks (lammps_inputs check_scene).
    Returns the scene.SceneFile and [(scene, scene at the variant or None)]."""
    from lammps_inputs.layout import check_scene

    checked = []
    try:
        document = scenes.read_scene_document(path)
        for sc in document.scenes:
            if sc.kind == "chute":
                scenes.check_model_run(sc)
            scv = None
            if (
                sc.has_dem
                and config["dem"]
                and not (VARIANT == "small" and sc.dem["small"]["skip"])
            ):
                scv = sc.at_variant(VARIANT)
                check_scene(scv)
            checked.append((sc, scv))
    except scenes.SceneError as exc:
        refuse_scene(exc)
    return document, checked


def _case_table():
    """case id -> facts, and scene file stem -> its overlays (scene.Overlay, as the file
    declares them); every scene is validated here, before any job runs."""
    table, overlays = {}, {}
    for path in _scene_files():
        document, checked = checked_scene_file(path)
        overlays[path.stem] = document.overlays
        for sc, scv in checked:
            base = {
                "file": str(path),
                "name": sc.name,
                "figure": sc.data["figure"] or path.stem,
                "kind": sc.kind,
            }
            if sc.name in table:
                raise WorkflowError(f"{path}: case name {sc.name} is used twice")
            table[sc.name] = dict(base, variant=None, dem=False)
            if scv is not None and (
                not config["dem_cases"] or sc.name in config["dem_cases"]
            ):
                restart = scv.dem["restart_model_at"]
                seeds = list(scv.dem["seeds"])
                facts = {}
                count = _seed_count_of(sc.name)
                if count:
                    # config dem_seeds: the power rule's count at another size
                    # (config/verify-paper.yaml), or a one-seed scene's for its verdicts
                    # (config/verify.yaml: tern-3-lnb)
                    seeds = list(range(1, count + 1))
                    facts["changes"] = {"dem": {"seeds": seeds}}
                table[f"{sc.name}.{VARIANT}"] = dict(
                    base,
                    variant=VARIANT,
                    dem=True,
                    seeds=seeds,
                    restart=restart,
                    phi_composition=document.compare["phi_composition"],
                    **facts,
                )
    _refuse_unknown("dem_cases", config["dem_cases"], set(table), "case")
    named = config["dem_seeds"] if isinstance(config["dem_seeds"], dict) else {}
    dem_names = {f["name"] for f in table.values() if f["dem"]}
    _refuse_unknown("dem_seeds", named, dem_names, "DEM case")
    return table, overlays


def _refuse_unknown(key, names, known, what):
    """Refuse a config key that names scenes the selected files do not have."""
    unknown = sorted(set(names) - set(known))
    if unknown:
        refuse_scene(
            scenes.SceneError(
                "config", key, f"no {what} {unknown} in the selected scene files"
            )
        )


def _seed_count_of(name):
    """config dem_seeds for the case ``name``: one count for every case, or a count per scene
    name; None keeps the scene's own seeds."""
    count = config["dem_seeds"]
    return count.get(name) if isinstance(count, dict) else count


def _calibration_table():
    """Calibration cases (config/calibration): DEM runs with per-atom stress, at the variant."""
    table = {}
    # the refit serves only the DEM comparisons: none selected, no calibration
    if not (
        config["dem"]
        and config["calibration"]["enabled"]
        and any(f["dem"] for f in CASES.values())
    ):
        return table
    from lammps_inputs.layout import check_scene

    folder = Path(config["calibration"]["scenes_dir"])
    if not folder.is_dir() or not any(folder.glob("*.yaml")):
        what = "holds no scene file (*.yaml)" if folder.is_dir() else "does not exist"
        refuse_scene(
            scenes.SceneError(
                "config",
                "calibration.scenes_dir",
                f"'{folder}' {what} (calibration.enabled: false runs without)",
            )
        )
    for path in sorted(folder.glob("*.yaml")):
        try:
            cases = scenes.read_scene_file(path)
            for sc in cases:
                scv = sc.at_variant(VARIANT)
                check_scene(scv)
                if not scv.dem["sampling"]["stress"]:
                    raise scenes.SceneError(
                        str(path),
                        "dem.sampling.stress",
                        "a calibration scene needs the stress output",
                    )
                table[f"{sc.name}.{VARIANT}"] = {
                    "file": str(path),
                    "name": sc.name,
                    "figure": "calibration",
                    "kind": "calibration",
                    "variant": VARIANT,
                    "dem": False,
                    "calibration": True,
                    "seeds": list(scv.dem["seeds"]),
                    "restart": None,
                    "mixture": len(sc.species) > 1,
                }
        except scenes.SceneError as exc:
            refuse_scene(exc)
    return _chutes_beside_cells(table)


def _chutes_beside_cells(table):
    """With the shear cells on, only the monodisperse chutes of calibration.shear.chutes run
    (the cells carry mu(I) and phi(I)); the mixtures always do. An unknown name is refused.
    """
    shear = config["calibration"]["shear"]
    if not (table and shear["enabled"]) or shear["chutes"] is None:
        return table
    mono = {f["name"] for f in table.values() if not f["mixture"]}
    unknown = sorted(set(shear["chutes"]) - mono)
    if unknown:
        refuse_scene(
            scenes.SceneError(
                "config",
                "calibration.shear.chutes",
                f"no monodisperse calibration chute named {unknown} in "
                f"{config['calibration']['scenes_dir']} (there: {sorted(mono)})",
            )
        )
    return {
        case: f
        for case, f in table.items()
        if f["mixture"] or f["name"] in shear["chutes"]
    }


CASES, FILE_OVERLAYS = _case_table()
CALIBRATION_CASES = _calibration_table()
if set(CASES) & set(CALIBRATION_CASES):
    raise WorkflowError(
        f"calibration case names clash with scene cases: {sorted(set(CASES) & set(CALIBRATION_CASES))}"
    )
CASES.update(CALIBRATION_CASES)


def _shared_beds():
    """bed name -> its calibration cases: the cases of one calibration scene file that settle
    into the same bed (equal settle_key at every seed: same atoms, contact law and settling;
    they differ only in angle and duration) share one settle job per seed."""
    from lammps_inputs.deck import plan_deck, settle_key

    groups = {}
    for case, facts in CALIBRATION_CASES.items():
        groups.setdefault(facts["file"], []).append(case)
    beds = {}
    for path, cases in groups.items():
        if len(cases) < 2:
            continue
        keys = set()
        for case in cases:
            sc = scenes.load_scene(
                path, case=CALIBRATION_CASES[case]["name"]
            ).at_variant(VARIANT)
            keys.add(
                tuple(
                    settle_key(plan_deck(sc, s))
                    for s in CALIBRATION_CASES[case]["seeds"]
                )
            )
        if len(keys) == 1:
            beds[f"{Path(path).stem}.{VARIANT}"] = sorted(cases)
    return beds


SHARED_BEDS = _shared_beds()
BED_OF_CASE = {c: bed for bed, cases in SHARED_BEDS.items() for c in cases}
CALIBRATION_RHEOLOGY = sorted(
    c for c, f in CALIBRATION_CASES.items() if not f["mixture"]
)
CALIBRATION_MIXTURES = sorted(c for c, f in CALIBRATION_CASES.items() if f["mixture"])
#: the parameter set the DEM comparisons use: refitted from this run's DEM, or the committed one
REFIT = "results/calibration/parameters.yaml" if CALIBRATION_CASES else None
CHUTE_CASES = sorted(
    c for c, f in CASES.items() if f["kind"] == "chute" and not f["dem"]
)
MAP_CASES = sorted(c for c, f in CASES.items() if f["kind"] == "alpha_map")
DEM_CASES = sorted(c for c, f in CASES.items() if f["dem"])
#: the DEM cases of the default run: those with a seed spread, so that each gets a verdict (a
#: single seed has no DEM uncertainty: its comparison is a figure without a verdict row)
VERDICT_CASES = [c for c in DEM_CASES if len(CASES[c]["seeds"]) >= 2]
#: DEM cases with one seed at this variant: left to the one_seed target (figures only)
ONE_SEED_CASES = [c for c in DEM_CASES if len(CASES[c]["seeds"]) < 2]
RESTART_CASES = sorted(c for c in DEM_CASES if CASES[c]["restart"] is not None)


def case_pattern(cases):
    """A wildcard constraint matching exactly these case names (never matches when empty)."""
    return "|".join(re.escape(c) for c in cases) or "(?!)"


def case_pattern_except(cases):
    """A wildcard constraint matching any case name but these (a path component, so '/' follows)."""
    return f"(?!(?:{case_pattern(cases)})/)[^/]+" if cases else "[^/]+"


wildcard_constraints:
    case="[^/]+",
    seed="[0-9]+",


def case_scene_file(wildcards):
    return CASES[wildcards.case]["file"]


@functools.cache
def case_scene(case):
    """A case's scene as resolve_scene makes it (a derived case's changes, box, depth, t_end,
    included), loaded once per case for the DAG-time asks (a run's cost, a record's set-up digest).
    """
    facts = CASES[case]
    return scenes.load_case(
        facts["file"], facts["name"], facts["variant"], facts.get("changes")
    )


def model_scene(wildcards):
    """The scene the model of a case runs with: for a DEM comparison of the default run the
    scene with the set refitted from this run's own DEM (results/<case>/model/scene.yaml);
    otherwise the resolved scene with the committed set. The DEM itself (deck, runs, binning)
    always uses results/<case>/scene.yaml, so it never waits for the calibration."""
    if has_matched_model(wildcards.case) and REFIT:
        return f"results/{wildcards.case}/model/scene.yaml"
    return f"results/{wildcards.case}/scene.yaml"


def case_facts(wildcards):
    return CASES[wildcards.case]


def case_bed(wildcards):
    """The shared settled bed's directory of a DEM case's seed, or None (the run settles itself)."""
    bed = BED_OF_CASE.get(wildcards.case)
    return f"results/beds/{bed}/seed{wildcards.seed}" if bed else None


def bed_inputs(wildcards):
    """The settled bed a DEM run starts from (nothing when it settles itself)."""
    bed = case_bed(wildcards)
    return {"bed": f"{bed}/settled.json"} if bed else {}


def bed_scene(wildcards):
    """The resolved scene of the first case of a shared bed (they all settle alike)."""
    return f"results/{SHARED_BEDS[wildcards.bed][0]}/scene.yaml"


def dem_seed_runs(wildcards):
    return expand(
        "results/{case}/dem/seed{seed}/complete.json",
        case=wildcards.case,
        seed=CASES[wildcards.case]["seeds"],
    )


def model_scene_files():
    """Scene file stem -> its model-only cases (one job runs them all: Python start-up, not
    the solve, dominates a single case) and the overlays the file declares (``overlays`` of
    the scene file: name, the two cases, their legend labels)."""
    files = {}
    for case in CHUTE_CASES:
        stem = Path(CASES[case]["file"]).stem
        entry = files.setdefault(
            stem, {"file": CASES[case]["file"], "cases": [], "overlays": []}
        )
        entry["cases"].append(case)
    for stem, entry in files.items():
        entry["overlays"] = [
            {"name": o.name, "cases": list(o.cases), "legend": list(o.legend)}
            for o in FILE_OVERLAYS[stem]
        ]
    return files


def model_file_outputs(stem):
    """Where a scene file's model-only cases and figures go (results/figures/<stem>/)."""
    entry = MODEL_FILES[stem]
    figures = {
        kind: f"results/figures/{stem}/{kind}.png"
        for kind in ("ycom", "profiles", "vavg")
    }
    if entry["overlays"]:
        figures["overlays"] = f"results/figures/{stem}/overlays.png"
    return figures


MODEL_FILES = model_scene_files()


def model_file_priority(stem):
    """Scheduling priority of a scene file's model job: 0.01 per case (its cost is about one
    solve and three panels per case), below the DEM runs of the default set (:func:`dem_priority`: 0.3 and up).
    """
    return round(0.01 * len(MODEL_FILES[stem]["cases"]), 2)


def read_json(path, default=None):
    """Facts for report captions; the file may not exist yet when the DAG is built."""
    try:
        return json.loads(Path(path).read_text())
    except (OSError, ValueError):
        return default if default is not None else {}


def has_matched_model(case):
    """A DEM comparison, or a run of the DEM scale study (accuracy_common.smk), whose model
    holds as much material as its DEM layer."""
    return bool(CASES[case]["dem"] or CASES[case].get("matched_model"))


def model_inputs(wildcards):
    inputs = {"scene": model_scene(wildcards)}
    if has_matched_model(wildcards.case):
        # the model holds as much material as the DEM layer (docs/model.md, layer dilation)
        inputs["dem_timeseries"] = f"results/{wildcards.case}/dem/timeseries.csv"
    return inputs


def dem_ranks(wildcards):
    from lammps_inputs.layout import planned_ranks

    facts = CASES[wildcards.case]
    return planned_ranks(
        scenes.load_scene(facts["file"], case=facts["name"]).at_variant(
            facts["variant"]
        )
    )


def compare_inputs(wildcards):
    case = wildcards.case
    inputs = {
        "scene": model_scene(wildcards),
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
        raise WorkflowError(
            f"no scene '{wildcards.figure}'; scenes are {sorted({f['figure'] for f in CASES.values()})}"
        )
    targets = []
    for case in members:
        facts = CASES[case]
        if facts["kind"] == "alpha_map":
            targets.append(f"results/{case}/figures/alpha_map.png")
        elif facts["dem"]:
            targets.append(f"results/{case}/compare/ycom.png")
            if case in PHI_COMPOSITION_CASES and CALIBRATION_CASES:
                targets.append(f"results/{case}/compare_phicomp/phi_composition.png")
        elif case in CHUTE_CASES:
            targets += list(model_file_outputs(Path(facts["file"]).stem).values())
    return sorted(set(targets))


def continuum_targets():
    return [
        path
        for stem in sorted(MODEL_FILES)
        for path in model_file_outputs(stem).values()
    ] + expand("results/{case}/figures/alpha_map.png", case=MAP_CASES)


def dem_targets():
    return expand("results/{case}/compare/ycom.png", case=VERDICT_CASES) + (
        ["results/summary.csv", "results/verdicts.csv"] if VERDICT_CASES else []
    )


#: the cases whose segregation is also judged on the DEM's flow: every case with a verdict
KINEMATIC_CASES = VERDICT_CASES if config["verdicts"]["kinematic"] else []
#: the cases whose model restarted from the DEM's state is judged too (dem.restart_model_at)
RESTART_VERDICT_CASES = [c for c in VERDICT_CASES if c in RESTART_CASES]


def _model_tables(case, folder, prefix):
    """A judged model's tables (solution, calibration band, numerical error) under ``folder``."""
    files = {
        "timeseries": "timeseries.csv",
        "profiles": "profiles.csv",
        "band": "band.csv",
        "band_profiles": "band_profiles.csv",
        "band_facts": "band.json",
        "numerical": "numerical.csv",
        "numerical_profiles": "numerical_profiles.csv",
    }
    return {f"{prefix}_{k}": f"results/{case}/{folder}/{v}" for k, v in files.items()}


def judged_model_inputs(wildcards):
    """The other models a case's verdicts judge beside the coupled one: the transport given the
    DEM's flow (kinematic.smk) and the model restarted from the DEM's state, where they run.
    """
    case, inputs = wildcards.case, {}
    if case in KINEMATIC_CASES:
        inputs.update(_model_tables(case, "kinematic", "kinematic"))
    if case in RESTART_VERDICT_CASES:
        inputs.update(_model_tables(case, "model_restart", "restart"))
    return inputs


def one_seed_targets():
    """The comparison figures of the one-seed DEM cases (no verdict: target one_seed)."""
    return expand("results/{case}/compare/ycom.png", case=ONE_SEED_CASES) + [
        f"results/{case}/compare_phicomp/phi_composition.png"
        for case in ONE_SEED_CASES
        if case in PHI_COMPOSITION_CASES and CALIBRATION_CASES
    ]


def calibration_mixture_runs():
    return [
        f"results/{c}/dem/seed{s}/complete.json"
        for c in CALIBRATION_MIXTURES
        for s in CASES[c]["seeds"]
    ]


def read_csv_records(path):
    """Rows of a small CSV for report captions ([] while it does not exist)."""
    import csv

    try:
        with open(path) as fh:
            return list(csv.DictReader(fh))
    except OSError:
        return []


#: DEM cases whose scene file asks for the composition-dependent model too (compare.phi_composition)
PHI_COMPOSITION_CASES = sorted(c for c in DEM_CASES if CASES[c]["phi_composition"])


def calibration_targets():
    if not CALIBRATION_CASES:
        return []
    return ["results/calibration/parameters.yaml", "results/calibration/mu_I.png"]


def phi_composition_targets():
    """Beyond the paper: both models against the DEM of these cases (needs the calibration's chi_phi)."""
    if not CALIBRATION_CASES:
        return []
    return expand(
        "results/{case}/compare_phicomp/phi_composition.png",
        case=[c for c in PHI_COMPOSITION_CASES if c in VERDICT_CASES],
    )


def all_targets(wildcards=None):
    return (
        continuum_targets()
        + calibration_targets()
        + shear_targets()  # shear.smk
        + dem_targets()
        + phi_composition_targets()
        + accuracy_targets()
    )  # accuracy.smk


def parameter_set_of_model(wildcards):
    """The parameter-set file whose fit block (sd, correlations) the model's band is drawn from:
    the refit of this run where the model uses it, else the file of the scene's own set.
    """
    facts = CASES[wildcards.case]
    sc = scenes.load_scene(facts["file"], case=facts["name"])
    if REFIT and sc.model["parameter_set"] == scenes.default_parameter_set():
        return REFIT
    return str(
        scenes.parameter_set_file(sc.model["parameter_set"], Path(facts["file"]).parent)
    )


def systematic_inputs(wildcards):
    """The measured systematic terms of a case's budget: the DEM scale study's small-scale
    terms, when it ran and covers this case (config verdicts): the case's own study where it is
    a reference, else every reference's (dem_scale_measured, accuracy_common.smk). The base is
    judged by each case's own slip (verdicts.slip_limit), the base study compares bases
    (accuracy.base_roughness).
    """
    inputs = {}
    covers = config["verdicts"]["small_scale_covers"]
    studies = dem_scale_measured(wildcards.case)[0]
    if studies and (not covers or CASES[wildcards.case]["figure"] in covers):
        inputs["scale"] = studies
    return inputs
