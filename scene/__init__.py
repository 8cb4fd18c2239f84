"""Scenes: the one place where a case of the workbench is defined and validated.

Every other package (``continuum``, ``lammps_inputs``, ``analysis``, the workflow) reads
scenes through this package and nothing else; it imports none of them.
"""

from .case import LARGEST, VARIANTS, Scene, Species, base_diameter, resolve_mapping, setup_digest_of
from .checks import WELL_MIXED, check_dem_run
from .errors import SceneError
from .files import (
    Overlay,
    SceneFile,
    check_overrides_applied,
    overrides_named,
    deep_merge,
    load_case,
    load_scene,
    parse_overrides,
    read_scene_document,
    read_scene_file,
    write_scene,
)
from .observables import BAND_DIAMETERS, bulk_band
from .parameter_sets import (
    ALL_PARAMETERS,
    OPTIONAL_PARAMETERS,
    PARAMETER_NAMES,
    ParameterSet,
    load_parameter_set,
    parameter_set_file,
)
from .schema import FILE_FIELDS, default_parameter_set
from .flow import check_model_run, flow_window_refusal, steady_flow_window, stress_ratio
from .given_flow import GivenFlowTable, read_given_flow
from .init_table import InitTable, read_init_table
from .outputs import (COMMAND_LINE, MANIFEST, OUTPUT_KINDS, atomic_output_dir, atomic_output_file, check_output_dir,
                      output_kind, read_manifest, write_manifest)
from .yamlio import YamlError, parse_yaml, read_yaml

__all__ = [
    "ALL_PARAMETERS", "BAND_DIAMETERS", "FILE_FIELDS", "OPTIONAL_PARAMETERS", "PARAMETER_NAMES", "bulk_band", "check_dem_run", "setup_digest_of", "VARIANTS", "ParameterSet", "Scene", "SceneError", "Species",
    "check_overrides_applied", "overrides_named", "deep_merge", "default_parameter_set", "load_case", "load_parameter_set", "parameter_set_file", "load_scene", "parse_overrides", "read_scene_file",
    "Overlay", "SceneFile", "read_scene_document",
    "LARGEST", "WELL_MIXED", "base_diameter", "resolve_mapping", "write_scene",
    "check_model_run", "flow_window_refusal", "steady_flow_window", "stress_ratio",
    "GivenFlowTable", "read_given_flow", "InitTable", "read_init_table", "atomic_output_dir", "atomic_output_file", "check_output_dir",
    "COMMAND_LINE", "MANIFEST", "OUTPUT_KINDS", "output_kind", "read_manifest", "write_manifest",
    "YamlError", "parse_yaml", "read_yaml",
]
