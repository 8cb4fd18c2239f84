# Resources of the DEM runs: how long a LAMMPS job asks for (rule dem_run in dem.smk) and the
# scheduling priorities of the DEM chain (scene, bed, deck, run).
import functools

#: wall time per atom and step of these decks on one idle core (docs/dem.md: 56-62 ns)
DEM_NS_PER_ATOM_STEP = 62.0
#: parallel efficiency assumed when sizing a job (docs/dem.md, 2 ranks: 0.9 at 5000-11000
#: atoms, 0.6 at 1250; more ranks of a fixed box lose more)
DEM_PARALLEL_EFFICIENCY = 0.5
#: a DEM attempt asks for this many times its estimated cost, within these bounds (minutes);
#: a run killed at the limit resumes from its newest restart when retried
DEM_RUNTIME_MARGIN = 2.0
DEM_RUNTIME_BOUNDS = (15, 24 * 60)


def dem_cost_seconds(wildcards):
    """Estimated wall time (s) of one whole DEM run (settling and the tilted run; flowing
    spheres only) on one idle core."""
    return _dem_cost_of_case(wildcards.case)


@functools.cache
def _dem_cost_of_case(case):
    """:func:`dem_cost_seconds` of a case, once per case (every seed's runtime and priority ask)."""
    from lammps_inputs import contact
    from lammps_inputs.layout import flowing_counts

    # the case as resolve_scene makes it: a derived case's changes (box, depth, t_end) count
    sc = case_scene(case)
    dem = sc.dem
    pairs = contact.pair_table(
        sc.diameters, float(dem["base_roughness"]["d"]), dem["contact"]
    )
    dt = contact.time_step(pairs, dem["contact"]["collision_steps"])
    # the base settles for up to 20 time units (lammps_inputs.deck), the layer up to settle.max_time
    steps = (sc.t_end + dem["settle"]["max_time"] + 20.0) / dt
    return steps * sum(flowing_counts(sc)) * DEM_NS_PER_ATOM_STEP * 1e-9


def dem_runtime(wildcards, threads):
    """Minutes one DEM attempt asks for: the estimated cost on ``threads`` ranks times the margin."""
    import math

    seconds = dem_cost_seconds(wildcards) / (threads * DEM_PARALLEL_EFFICIENCY)
    low, high = DEM_RUNTIME_BOUNDS
    return int(min(high, max(low, math.ceil(DEM_RUNTIME_MARGIN * seconds / 60.0))))


def dem_priority(wildcards):
    """Scheduling priority of a DEM run: its estimated core-minutes, so that the longest runs
    start first and the last minutes of a run are not one long job on one busy core."""
    return _priority_of_case(wildcards.case)


def bed_priority(wildcards):
    """A shared bed's settle job goes with its longest tilted run (:func:`dem_priority`)."""
    return max(_priority_of_case(case) for case in SHARED_BEDS[wildcards.bed])


def scene_priority(wildcards):
    """A case's resolve_scene goes with its DEM runs (:func:`dem_priority`; scene, calibration
    and accuracy cases alike); 0 for a case without DEM runs. At priority 0 the 0.3-s job
    waited behind every higher-priority cell and chute, and held the second-longest run of
    the default set (tern-3-lnb, 13 min) back to the end.
    """
    return (
        _priority_of_case(wildcards.case) if CASES[wildcards.case].get("seeds") else 0
    )


def _priority_of_case(case):
    return round(_dem_cost_of_case(case) / 60.0, 1)
