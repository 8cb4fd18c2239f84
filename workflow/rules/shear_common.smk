# The plane-shear cases of the calibration and the functions shear.smk and calibration.smk use
# to find them (kind: shear scenes of config calibration.shear.scenes_dir).


def _shear_table():
    """Shear cases (config calibration.shear.scenes_dir), validated at DAG time like every scene."""
    from lammps_inputs.shear_deck import check_shear_scene

    table = {}
    settings = config["calibration"].get("shear", {})
    if not (CALIBRATION_CASES and settings.get("enabled", True)):
        return table
    for path in sorted(
        Path(settings.get("scenes_dir", "config/calibration/shear")).glob("*.yaml")
    ):
        try:
            for sc in scenes.read_scene_file(path):
                check_shear_scene(sc)
                # between walls the cell is binned like a chute (per-atom stress); a
                # Lees-Edwards cell records its global stress instead
                if not (sc.shear.lees_edwards or sc.dem["sampling"]["stress"]):
                    raise scenes.SceneError(
                        str(path),
                        "dem.sampling.stress",
                        "a calibration shear cell between walls needs the stress output",
                    )
                table[sc.name] = {
                    "file": str(path),
                    "name": sc.name,
                    "seeds": list(sc.dem["seeds"]),
                    "mixture": len(sc.species) > 1,
                    "t_end": sc.t_end,
                    "atoms": None,
                }
        except scenes.SceneError as exc:
            refuse_scene(exc)
    return table


SHEAR_CASES = _shear_table()
SHEAR_MONO = sorted(c for c, f in SHEAR_CASES.items() if not f["mixture"])
SHEAR_MIXTURES = sorted(c for c, f in SHEAR_CASES.items() if f["mixture"])


def shear_bulk_files(cases=None):
    return expand(
        "results/shear/{case}/calibration/bulk.json",
        case=SHEAR_MONO if cases is None else cases,
    )


def shear_targets():
    if not SHEAR_CASES:
        return []
    return ["results/calibration/rheology_joint.png"] + (
        ["results/calibration/shear_mixtures.csv"] if SHEAR_MIXTURES else []
    )


def shear_runtime(wildcards):
    """Minutes a run may take: generous (the machine may be shared), from its sheared time."""
    return int(min(24 * 60, 15 + SHEAR_CASES[wildcards.shear_case]["t_end"] / 2))


wildcard_constraints:
    shear_case=case_pattern(SHEAR_CASES),
