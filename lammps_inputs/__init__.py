"""LAMMPS decks for the paper's DEM chute, built from a scene, and their runs.

``build_deck(scene, seed, workdir)`` validates the scene and writes the deck (``in.chute``
and its includes, ``data.init``, ``dem.json``); ``run_deck(workdir)`` runs it with Debian's
LAMMPS, resuming from the newest restart file when one exists; a layer that did not settle
stops the run before the tilt (``LammpsError``). ``deck.write_bed``/``run.run_bed`` make a settled
bed that decks of other angles start from (``write_deck(plan, dir, bed=...)``). The dumps it writes are
named and read by :mod:`scene.dump`. The contact-law helpers
(``pair_damping``, ``collision_time``) are the formulas the deck uses. Imports only ``scene``.
"""

from .collision import measure_restitution
from .contact import DENSITY, PairCoeff, collision_time, damping_ratio, pair_damping, pair_table, time_step
from .deck import DeckInfo, build_deck, lammps_styles, read_meta
from .layout import check_scene, particle_counts
from .run import LammpsError, Loop, RunResult, restart_files, run_deck

__all__ = [
    "DENSITY", "DeckInfo", "LammpsError", "Loop", "PairCoeff", "RunResult", "build_deck", "check_scene",
    "collision_time", "damping_ratio", "lammps_styles", "measure_restitution", "pair_damping",
    "pair_table", "particle_counts", "read_meta", "restart_files", "run_deck", "time_step",
]
