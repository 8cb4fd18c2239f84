"""The calibration settings: how calibration runs are judged and averaged (the workflow
config's ``calibration`` section), their defaults and meanings owned by ``calibration.schema.yaml``."""

from __future__ import annotations

import dataclasses
import functools
from pathlib import Path
from typing import Mapping

from scene import read_yaml


#: The calibration settings' schema: the owner of their defaults and meanings (user settings,
#: ``calibration.*`` in ``config/config.yaml``, whose schema takes them from here by ``$ref``).
SETTINGS_SCHEMA = Path(__file__).with_name("calibration.schema.yaml")


@functools.lru_cache(maxsize=None)
def calibration_default(key: str):
    """Default of the calibration setting ``key`` (e.g. ``v_arrest`` -> 0.05), from :data:`SETTINGS_SCHEMA`."""
    return read_yaml(SETTINGS_SCHEMA)["$defs"]["settings"]["properties"][key]["default"]


def _config_default(key: str):
    return dataclasses.field(default_factory=lambda: calibration_default(key))


@dataclasses.dataclass(frozen=True)
class Settings:
    """How calibration runs are judged and averaged: the workflow config's ``calibration``
    section (defaults from its schema, :func:`calibration_default`).

    ``steady_fraction``: the last fraction of each run (steady test and averages);
    ``tolerance``: largest relative change of v_avg between the halves of that window;
    ``v_arrest``: below this v_avg (sqrt(g d_s)) a run has stopped; ``bin_width``: stress
    bins (d_s); ``min_steady_angles``: fewer steady angles give no parameter set;
    ``blocks_per_seed``: time blocks of each seed's window behind a case point's standard
    errors (:func:`analysis.calibration.bulk.case_point`).
    """

    steady_fraction: float = _config_default("steady_fraction")
    tolerance: float = _config_default("steady_tolerance")
    v_arrest: float = _config_default("v_arrest")
    bin_width: float = _config_default("bin_width")
    min_steady_angles: int = _config_default("min_steady_angles")
    blocks_per_seed: int = _config_default("blocks_per_seed")

    @classmethod
    def from_config(cls, calibration: Mapping) -> "Settings":
        """From the config's ``calibration`` mapping (keys as there: ``steady_tolerance`` ...)."""
        names = {"steady_fraction": "steady_fraction", "steady_tolerance": "tolerance", "v_arrest": "v_arrest",
                 "bin_width": "bin_width", "min_steady_angles": "min_steady_angles",
                 "blocks_per_seed": "blocks_per_seed"}
        return cls(**{field: calibration[key] for key, field in names.items() if key in calibration})
