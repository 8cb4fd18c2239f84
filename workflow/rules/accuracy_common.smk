# Case table and inputs of the accuracy rules (accuracy.smk); included after common.smk.


ACCURACY = config["accuracy"]
#: the suites belong to the whole run: a selection of scenes (config ``scenes``) leaves them out
SUITES = ACCURACY["enabled"] and not config["scenes"]


def folder_of_workflow(value):
    """A configured folder: relative to the working directory, else to the workflow (a run in
    another folder finds the repository's own)."""
    folder = Path(value)
    if not folder.is_absolute() and not folder.is_dir():
        folder = Path(workflow.basedir) / folder
    return folder


#: suite scenes (config/suites)
SUITES_DIR = folder_of_workflow(ACCURACY["suites_dir"])


#: the derived runs are short (accuracy t_end): a model restart from the scene's own run (at,
#: say, t = 200 of tern-2-lnb) is not theirs
SHORT_RUN = {"restart_model_at": None}


def _checked_derived_cases(table):
    """Every derived case through the checks its jobs will run (scene, deck, the matched model's
    window), at DAG time: a
    study that could not run stops the workflow before any job, as a bad scene does."""
    from lammps_inputs.layout import check_scene

    for case, facts in table.items():
        if facts.get("suite"):
            continue
        try:
            sc = scenes.load_case(
                facts["file"], facts["name"], facts["variant"], facts["changes"]
            )
            check_scene(sc)
            if facts.get("matched_model"):
                scenes.check_model_run(sc)
        except scenes.SceneError as exc:
            refuse_scene(
                scenes.SceneError(f"config accuracy ({case})", exc.field, exc.reason)
            )
    return table


def _study_seeds(reference_seeds, count):
    """The seeds of a study's variant run: the reference's first ``count`` (more than it has: the
    next integers), so that each side of a change has as many where the reference has them.
    """
    seeds = list(reference_seeds[:count])
    while len(seeds) < count:
        seeds.append(max(seeds) + 1)
    return seeds


def _accuracy_cases():
    """DEM cases of the DEM suite and of the DEM scale study, added to the case table.

    They run through the rules of dem.smk (resolve_scene applies a case's ``changes`` on
    top of its scene at the variant) and are no DEM-vs-model comparisons (``dem`` False).
    """
    table = {}
    if not (ACCURACY["enabled"] and config["dem"]):
        return table
    suite = SUITES_DIR / f"{ACCURACY['dem_suite']}.yaml"
    try:
        for sc in scenes.read_scene_file(suite) if SUITES else []:
            scv = sc.at_variant(VARIANT)
            table[f"{sc.name}.{VARIANT}"] = {
                "file": str(suite),
                "name": sc.name,
                "figure": "stiff-dem",
                "kind": "accuracy",
                "variant": VARIANT,
                "dem": False,
                "seeds": list(scv.dem["seeds"]),
                "restart": None,
                "suite": True,
            }
    except scenes.SceneError as exc:
        raise WorkflowError(f"invalid DEM suite scene: {exc}")
    scale = ACCURACY["dem_scale"]
    # one study per reference scene (those of the run's DEM cases), each its own derived runs
    for scene_case in dict.fromkeys(
        scale["scenes"] if scale["enabled"] and VARIANT == "small" else []
    ):
        reference = f"{scene_case}.{VARIANT}"
        if reference not in DEM_CASES:
            continue
        facts = CASES[reference]
        base = {
            "file": facts["file"],
            "name": facts["name"],
            "figure": "dem-scale",
            "kind": "accuracy",
            "variant": VARIANT,
            "dem": False,
            "restart": None,
            "suite": False,
            "reference": reference,
        }
        seed = int(scale["second_seed"])
        box = [float(x) for x in scale["larger_base"]]
        # a reference that runs this seed itself measures its seed spread directly
        if seed not in facts["seeds"]:
            table[f"{reference}-seed{seed}"] = dict(
                base,
                seeds=[seed],
                label=f"second seed ({seed})",
                changes={
                    "t_end": scale["t_end"],
                    "dem": {"seeds": [seed], **SHORT_RUN},
                },
            )
        # the terms of the verdicts' budget: each run with the model matched to it (the
        # model carries what the change does to the physics; analysis.accuracy.study.small_scale_terms)
        # each variant run with the reference's first seeds (accuracy.dem_scale.seeds; the
        # reference's own seeds are the other side of each change)
        variant_seeds = _study_seeds(facts["seeds"], scale["seeds"])
        matched = dict(base, seeds=variant_seeds, matched_model=True)
        table[f"{reference}-box{box[0]:g}x{box[1]:g}"] = dict(
            matched,
            label=f"larger box ({box[0]:g} x {box[1]:g} d_s)",
            term=("box", "small (reference)"),
            changes={"t_end": scale["t_end"], "dem": {"base": box, **SHORT_RUN}},
        )
        if scale["paper_depth"]:
            depth = scenes.load_scene(facts["file"], case=facts["name"]).depth
            deep = f"paper depth ({depth:g} d_s)"
            table[f"{reference}-depth{depth:g}"] = dict(
                matched,
                label=deep,
                term=("depth", "small (reference)"),
                changes={"t_end": scale["t_end"], "depth": depth, "dem": SHORT_RUN},
            )
            if scale["no_start_shear"]:
                table[f"{reference}-depth{depth:g}-noshear"] = dict(
                    matched,
                    label=f"paper depth ({depth:g} d_s), no start-up shear",
                    term=("start_shear", deep),
                    changes={
                        "t_end": scale["t_end"],
                        "depth": depth,
                        "dem": {"start_shear": 0, **SHORT_RUN},
                    },
                )
    rough = ACCURACY["base_roughness"]
    for scene_case in (
        rough["scenes"] if rough["enabled"] and VARIANT == "small" else []
    ):
        reference = f"{scene_case}.{VARIANT}"
        if reference not in DEM_CASES:
            continue
        facts = CASES[reference]
        sc = scenes.load_scene(facts["file"], case=facts["name"])
        own = sc.at_variant(VARIANT).dem["base_roughness"]
        own = (float(own["d"]), float(own["layers"]))
        kinds = [own] + [
            (scenes.base_diameter(spec["d"], sc.diameters), float(spec["layers"]))
            for spec in rough["bases"]
        ]
        # every base a short run of the study's seeds, the scene's own first: like for like
        for d, layers in dict.fromkeys(kinds):
            table[f"{reference}-base{d:g}x{layers:g}"] = {
                "file": facts["file"],
                "name": facts["name"],
                "figure": "base-roughness",
                "kind": "accuracy",
                "variant": VARIANT,
                "dem": False,
                "restart": None,
                "suite": False,
                "roughness": True,
                "reference": reference,
                "matched_model": True,
                "seeds": _study_seeds(facts["seeds"], rough["seeds"]),
                "label": ("own base" if (d, layers) == own else "base")
                + f" (d = {d:g} d_s, {layers:g} layer(s))",
                "own_base": (d, layers) == own,
                "base": {"d": d, "layers": layers},
                "changes": {
                    "t_end": rough["t_end"],
                    "dem": {"base_roughness": {"d": d, "layers": layers}, **SHORT_RUN},
                },
            }
    return table


ACCURACY_CASES = _checked_derived_cases(_accuracy_cases())
if set(CASES) & set(ACCURACY_CASES):
    raise WorkflowError(
        f"accuracy case names clash with scene cases: {sorted(set(CASES) & set(ACCURACY_CASES))}"
    )
CASES.update(ACCURACY_CASES)
WP_CASES = [c for c in ACCURACY["scenes"] if ACCURACY["enabled"] and c in CHUTE_CASES]
DEM_SUITE_CASES = sorted(c for c, f in ACCURACY_CASES.items() if f["suite"])
DEM_SCALE_CASES = sorted(
    c for c, f in ACCURACY_CASES.items() if not f["suite"] and not f.get("roughness")
)
ROUGHNESS_CASES = sorted(c for c, f in ACCURACY_CASES.items() if f.get("roughness"))
#: the base study's runs in its table's order: per scene case, its own base first
ROUGHNESS_CASES = sorted(
    ROUGHNESS_CASES,
    key=lambda c: (ACCURACY_CASES[c]["reference"], not ACCURACY_CASES[c]["own_base"]),
)
#: the scale study's references (accuracy.dem_scale.scenes of the run's DEM cases): one study each
DEM_SCALE_REFERENCES = sorted({ACCURACY_CASES[c]["reference"] for c in DEM_SCALE_CASES})
DEM_SCALE_TERM_CASES = sorted(
    c for c in DEM_SCALE_CASES if ACCURACY_CASES[c].get("matched_model")
)
#: DEM runs with a model matched to them: the comparisons and the scale study's term runs
MATCHED_CASES = DEM_CASES + sorted(
    c for c, f in ACCURACY_CASES.items() if f.get("matched_model")
)


def accuracy_targets():
    if not ACCURACY["enabled"]:
        return []
    targets = expand(
        "results/accuracy/continuum/{case}/work_precision.png", case=WP_CASES
    )
    targets += ["results/accuracy/continuum/work_precision.csv"] if WP_CASES else []
    targets += (
        [f"results/accuracy/suites/{ACCURACY['model_suite']}.csv"] if SUITES else []
    )
    targets += (
        [f"results/accuracy/suites/{ACCURACY['dem_suite']}.{VARIANT}.csv"]
        if DEM_SUITE_CASES
        else []
    )
    targets += expand(
        "results/accuracy/dem_scale/{reference}/dem_scale.png",
        reference=DEM_SCALE_REFERENCES,
    )
    targets += (
        ["results/accuracy/base_roughness/roughness.png"] if ROUGHNESS_CASES else []
    )
    return targets


def _case_runs(case):
    return [f"results/{case}/dem/seed{s}/complete.json" for s in CASES[case]["seeds"]]


def dem_scale_runs(reference, terms_only=False):
    """The derived runs of one reference's scale study (its term runs only: ``terms_only``)."""
    cases = DEM_SCALE_TERM_CASES if terms_only else DEM_SCALE_CASES
    return [c for c in cases if CASES[c]["reference"] == reference]


def _recorded_scale_studies():
    """The recorded scale studies (verdicts.recorded_scale_studies) of the run's DEM cases
    whose study does not run here, ``{case: table}``, each only where the case's DEM set-up is
    the one it was measured on (analysis.verdicts.recorded); a record of another set-up is named
    and left out, a damaged one stops the workflow before any job."""
    from analysis.verdicts.recorded import recorded_studies

    folder = config["verdicts"]["recorded_scale_studies"]
    if not folder:
        return {}
    root = folder_of_workflow(folder)
    # the digests are not case facts: those are rule params, and a new one would rerun every job
    digests = {
        c: case_scene(c).setup_digest()
        for c in DEM_CASES
        if c not in DEM_SCALE_REFERENCES
    }
    try:
        applies, skipped = recorded_studies(root, digests)
    except scenes.SceneError as exc:
        refuse_scene(exc)
    for reason in skipped.values():
        logger.warning(f"verdicts.recorded_scale_studies: {reason}")
    return applies


#: recorded studies of cases whose study does not run here: their verdicts read the record
RECORDED_SCALE = _recorded_scale_studies()


def dem_scale_measured(case):
    """The scale studies a case's verdicts read, as ``(files, references)`` in the same order:
    its own where it is a reference (its effects are measured on it), else every reference's
    (an effect is carried only where they agree: analysis.verdicts.setup.carry). A reference is
    a study of this run or a record that applies (RECORDED_SCALE)."""
    files = {
        r: f"results/accuracy/dem_scale/{r}/small_scale.csv"
        for r in DEM_SCALE_REFERENCES
    }
    files.update(RECORDED_SCALE)
    references = [case] if case in files else sorted(files)
    return [files[r] for r in references], references
