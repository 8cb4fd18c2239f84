"""Bad input at every entry point: refused with exit code 2 and one line ``file: field: reason``
naming the innermost field, before any work, leaving the output folder as it was.

Table-driven over the four entry points: ``python -m continuum``, ``python -m lammps_inputs``,
``python -m analysis`` (in-process through each ``main(argv)``, the same code as the command
line), and ``snakemake -n`` (a few real runs on a config pointing at one bad scene each,
started together). A handful of real subprocesses prove the exit code and the absence of a
traceback. Then the valid extremes (1 and 10 species, 10:1 sizes, fraction 1e-6 written as
``1e-6``, depth 1e4) finish with no NaN and every f inside [0, 1].
"""

from __future__ import annotations

import copy
import json
import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml

from analysis.__main__ import main as analysis_main
from continuum.cli import main as continuum_main
from lammps_inputs.cli import main as lammps_main
from scene import deep_merge, write_manifest

ROOT = Path(__file__).resolve().parents[1]

#: a cheap model-only chute (2:1 binary, half each)
MODEL = {"name": "t", "species": [{"name": "L", "d": 2.0, "fraction": 0.5}, {"name": "S", "d": 1.0, "fraction": 0.5}],
         "theta": 25, "depth": 20, "t_end": 100, "model": {"numerics": {"cells": 16}}}
#: a tiny DEM chute (the dem-stiff reference of config/suites: a deck in well under a second)
DEM = {"name": "d", "species": [{"name": "L", "d": 1.5, "fraction": 0.5}, {"name": "S", "d": 1.0, "fraction": 0.5}],
       "theta": 25, "depth": 6, "t_end": 20, "model": {"numerics": {"cells": 16}},
       "dem": {"base": [8, 8], "small": {"base": [8, 8], "depth": 6, "t_end": 20},
               "sampling": {"dump_interval": 1, "restart_interval": 10, "thermo_interval": 1, "bin_width": 0.5,
                            "average_window": 2},
               "settle": {"max_time": 20}}}

#: a tiny plane-shear cell (kind: shear): 2:1 binary between rough walls under a load
SHEAR = {"name": "s", "kind": "shear",
         "species": [{"name": "L", "d": 2.0, "fraction": 0.5}, {"name": "S", "d": 1.0, "fraction": 0.5}],
         "shear": {"pressure": 10, "gap": 8, "box": [8, 8], "inertial_number": 0.1},
         "dem": {"sampling": {"stress": True, "thermo_interval": 0.1}}}


def table(rows, columns=("y", "f_L", "f_S")):
    """CSV text of an initial table."""
    return ",".join(columns) + "\n" + "".join(",".join(str(x) for x in r) + "\n" for r in rows)


GOOD_ROWS = [(y + 0.5, 0.5, 0.5) for y in range(20)]
#: a table whose L holds 0.6 of the layer, the scene 0.5 (20 % off)
OFF_ROWS = [(y + 0.5, 0.6, 0.4) for y in range(20)]
LAYERED = [(y + 0.5, 1.0 if y >= 10 else 0.0, 0.0 if y >= 10 else 1.0) for y in range(20)]


#: a file of two cases (b solved for S), for the file's own fields
TWO_CASES = {"cases": {"a": {}, "b": {"model": {"evolve": ["S"]}}}}


def init(csv_text, **more):
    return {"init": {"table": "init.csv", **more}, "_table": csv_text}


# (id, base scene, changes (merged; "_text" replaces the file, "_table" writes init.csv), extra
#  arguments, field named, words of the reason)
SCENE_CASES = [
    # -- the angle
    ("theta-string", MODEL, {"theta": "steep"}, [], "theta", "not of type 'number'"),
    ("theta-bool", MODEL, {"theta": True}, [], "theta", "not of type 'number'"),
    ("theta-zero", MODEL, {"theta": 0}, [], "theta", "(0, 90)"),
    ("theta-90", MODEL, {"theta": 90}, [], "theta", "(0, 90)"),
    ("theta-negative", MODEL, {"theta": -5}, [], "theta", "(0, 90)"),
    ("theta-nan", MODEL, {"_drop": "theta", "_text": "theta: .nan"}, [], "theta", "finite"),
    ("theta-inf", MODEL, {"_drop": "theta", "_text": "theta: .inf"}, [], "theta", "finite"),
    ("theta-above-window", MODEL, {"theta": 40}, [], "theta", "above the steady-flow window"),
    ("theta-below-window", MODEL, {"theta": 10}, [], "theta", "below the steady-flow window"),
    ("steady-velocity-accelerating", MODEL, {"theta": 40, "model": {"velocity": "steady", "allow_accelerating": True}},
     [], "model.velocity", "prescribed steady velocity needs a steady state"),
    ("theta-missing", MODEL, {"_drop": "theta"}, [], "theta", "required field is missing"),
    # -- depth and duration
    ("depth-zero", MODEL, {"depth": 0}, [], "depth", "must be positive"),
    ("depth-negative", MODEL, {"depth": -1}, [], "depth", "must be positive"),
    ("depth-0.01", MODEL, {"depth": 0.01}, [], "depth", "thinner than 2 largest diameters"),
    ("depth-under-two-grains", MODEL, {"depth": 3.9}, [], "depth", "thinner than 2 largest diameters"),
    ("depth-string", MODEL, {"depth": "deep"}, [], "depth", "not of type 'number'"),
    ("depth-missing", MODEL, {"_drop": "depth"}, [], "depth", "required field is missing"),
    ("t_end-zero", MODEL, {"t_end": 0}, [], "t_end", "must be positive"),
    ("t_end-negative", MODEL, {"t_end": -10}, [], "t_end", "must be positive"),
    ("t_end-string", MODEL, {"t_end": "long"}, [], "t_end", "not of type 'number'"),
    ("t_end-missing", MODEL, {"_drop": "t_end"}, [], "t_end", "required field is missing"),
    # -- name, kind, unknown fields
    ("name-space", MODEL, {"name": "bad name"}, [], "name", "does not match"),
    ("name-number", MODEL, {"name": 3}, [], "name", "not of type 'string'"),
    ("name-missing", MODEL, {"_drop": "name"}, [], "name", "required field is missing"),
    ("kind-unknown", MODEL, {"kind": "other"}, [], "kind", "is not one of"),
    ("unknown-top-field", MODEL, {"colour": "red"}, [], "colour", "unknown field"),
    ("model-not-mapping", MODEL, {"model": 3}, [], "model", "not of type 'object'"),
    # -- species
    ("species-empty", MODEL, {"species": []}, [], "species", "non-empty"),
    ("species-string", MODEL, {"species": "L"}, [], "species", "not of type 'array'"),
    ("species-missing", MODEL, {"_drop": "species"}, [], "species", "required field is missing"),
    ("species-item-string", MODEL, {"species": ["L", {"name": "S", "d": 1.0, "fraction": 1.0}]}, [], "species[0]",
     "not of type 'object'"),
    ("species-d-missing", MODEL, {"species": [{"name": "L", "fraction": 0.5}, {"name": "S", "d": 1.0, "fraction": 0.5}]},
     [], "species[0].d", "required field is missing"),
    ("species-fraction-missing", MODEL, {"species": [{"name": "L", "d": 2.0}, {"name": "S", "d": 1.0, "fraction": 1.0}]},
     [], "species[0].fraction", "required field is missing"),
    ("species-name-missing", MODEL, {"species": [{"name": "L", "d": 2.0, "fraction": 0.5}, {"d": 1.0, "fraction": 0.5}]},
     [], "species[1].name", "required field is missing"),
    ("species-d-zero", MODEL, {"species": [{"name": "L", "d": 0, "fraction": 0.5}, {"name": "S", "d": 1.0, "fraction": 0.5}]},
     [], "species[0].d", "must be positive"),
    ("species-d-negative", MODEL, {"species": [{"name": "L", "d": -2, "fraction": 0.5}, {"name": "S", "d": 1.0, "fraction": 0.5}]},
     [], "species[0].d", "must be positive"),
    ("species-d-string", MODEL, {"species": [{"name": "L", "d": "big", "fraction": 0.5}, {"name": "S", "d": 1.0, "fraction": 0.5}]},
     [], "species[0].d", "not of type 'number'"),
    ("species-fraction-zero", MODEL, {"species": [{"name": "L", "d": 2.0, "fraction": 0.0}, {"name": "S", "d": 1.0, "fraction": 1.0}]},
     [], "species[0].fraction", "is 0: species 'L' would hold no material"),
    ("species-fraction-negative", MODEL, {"species": [{"name": "L", "d": 2.0, "fraction": -0.1}, {"name": "S", "d": 1.0, "fraction": 1.1}]},
     [], "species[0].fraction", "must lie in [0, 1]"),
    ("species-fraction-above-one", MODEL, {"species": [{"name": "L", "d": 2.0, "fraction": 1.5}, {"name": "S", "d": 1.0, "fraction": -0.5}]},
     [], "species[0].fraction", "must lie in [0, 1]"),
    ("species-fraction-string", MODEL, {"species": [{"name": "L", "d": 2.0, "fraction": "half"}, {"name": "S", "d": 1.0, "fraction": 0.5}]},
     [], "species[0].fraction", "not of type 'number'"),
    ("species-fractions-sum", MODEL, {"species": [{"name": "L", "d": 2.0, "fraction": 0.4}, {"name": "S", "d": 1.0, "fraction": 0.5}]},
     [], "species", "sum to 1"),
    ("species-smallest-not-one", MODEL, {"species": [{"name": "L", "d": 3.0, "fraction": 0.5}, {"name": "S", "d": 2.0, "fraction": 0.5}]},
     [], "species", "smallest must be 1"),
    ("species-names-repeated", MODEL, {"species": [{"name": "S", "d": 2.0, "fraction": 0.5}, {"name": "S", "d": 1.0, "fraction": 0.5}]},
     [], "species", "unique"),
    ("species-name-pattern", MODEL, {"species": [{"name": "1L", "d": 2.0, "fraction": 0.5}, {"name": "S", "d": 1.0, "fraction": 0.5}]},
     [], "species[0].name", "does not match"),
    ("species-unknown-field", MODEL, {"species": [{"name": "L", "d": 2.0, "fraction": 0.5, "colour": "red"},
                                                  {"name": "S", "d": 1.0, "fraction": 0.5}]},
     [], "species[0].colour", "unknown field"),
    # -- model parameters and switches
    ("mu_m-below-mu_s", MODEL, {"model": {"mu_m": 0.3}}, [], "model.mu_m", "must exceed mu_s"),
    ("mu_s-negative", MODEL, {"model": {"mu_s": -0.1}}, [], "model.mu_s", "must be >= 0"),
    ("phi_max-above-one", MODEL, {"model": {"phi_max": 1.2}}, [], "model.phi_max", "must be below 1"),
    ("phi_max-zero", MODEL, {"model": {"phi_max": 0}}, [], "model.phi_max", "must be positive"),
    ("I0-zero", MODEL, {"model": {"I0": 0}}, [], "model.I0", "must be positive"),
    ("c-negative", MODEL, {"model": {"c": -1}}, [], "model.c", "must be positive"),
    ("b-zero", MODEL, {"model": {"b": 0}}, [], "model.b", "must be positive"),
    ("a-too-large", MODEL, {"model": {"a": 3}}, [], "model.a", "1 - a tan(theta) must be positive"),
    ("beta-negative", MODEL, {"model": {"beta": -1}}, [], "model.beta", "must be >= 0"),
    ("mu_s-string", MODEL, {"model": {"mu_s": "low"}}, [], "model.mu_s", "not of type 'number'"),
    ("phi_min-above-phi_max", MODEL, {"model": {"phi_min": 0.7}}, [], "model.phi_min", "must lie in (0, phi_max"),
    ("phi_fixed-above-one", MODEL, {"model": {"phi_fixed": 1.5}}, [], "model.phi_fixed", "must lie in (0, 1)"),
    ("model-unknown-field", MODEL, {"model": {"mu_ss": 0.4}}, [], "model.mu_ss", "unknown field"),
    ("cells-few", MODEL, {"model": {"numerics": {"cells": 3}}}, [], "model.numerics.cells", "at least 8"),
    ("cells-many", MODEL, {"model": {"numerics": {"cells": 1000000}}}, [], "model.numerics.cells", "at most 20000"),
    ("cells-fractional", MODEL, {"model": {"numerics": {"cells": 2.5}}}, [], "model.numerics.cells", "not of type 'integer'"),
    ("surface-refinement-below-one", MODEL, {"model": {"numerics": {"surface_refinement": 0.5}}}, [],
     "model.numerics.surface_refinement", "must be >= 1"),
    ("rtol-zero", MODEL, {"model": {"numerics": {"rtol": 0}}}, [], "model.numerics.rtol", "must lie in (0, 1)"),
    ("rtol-two", MODEL, {"model": {"numerics": {"rtol": 2}}}, [], "model.numerics.rtol", "must lie in (0, 1)"),
    ("atol-zero", MODEL, {"model": {"numerics": {"atol": 0}}}, [], "model.numerics.atol", "must be positive"),
    ("max-step-negative", MODEL, {"model": {"numerics": {"max_step": -1}}}, [], "model.numerics.max_step", "must be >= 0"),
    # scipy's BDF takes its own 4 Newton iterations per step: the option went with continuum/bdf.py
    ("newton-iterations-gone", MODEL, {"model": {"numerics": {"newton_iterations": 8}}}, [],
     "model.numerics.newton_iterations", "unknown field"),
    ("face-order-three", MODEL, {"model": {"numerics": {"face_order": 3}}}, [], "model.numerics.face_order",
     "3 is not one of [2, 4]"),
    ("dilatancy-jacobian-dense", MODEL, {"model": {"numerics": {"dilatancy_jacobian": "dense"}}}, [],
     "model.numerics.dilatancy_jacobian", "'dense' is not one of ['frozen', 'exact']"),
    ("numerics-unknown-field", MODEL, {"model": {"numerics": {"grid": 3}}}, [], "model.numerics.grid", "unknown field"),
    ("velocity-unknown", MODEL, {"model": {"velocity": "fast"}}, [], "model.velocity", "is not one of"),
    ("dilatancy-string", MODEL, {"model": {"dilatancy": "yes"}}, [], "model.dilatancy", "not of type 'boolean'"),
    ("lift-without-values", MODEL, {"model": {"lift": {"enabled": True}}}, [], "model.lift.A", "no value"),
    ("lift-A-string", MODEL, {"model": {"lift": {"A": "x"}}}, [], "model.lift.A", "is not of type"),
    ("evolve-unknown-species", MODEL, {"model": {"evolve": ["X"]}}, [], "model.evolve", "unknown species"),
    ("evolve-all-species", MODEL, {"model": {"evolve": ["L", "S"]}}, [], "model.evolve", "name N-1 = 1 distinct"),
    ("phi-composition-without-dilatancy", MODEL, {"model": {"phi_composition": True, "dilatancy": False}}, [],
     "model.phi_composition", "needs dilatancy: true"),
    ("regularisation-zero", MODEL, {"model": {"shear_rate_regularisation": 0}}, [], "model.shear_rate_regularisation",
     "must be positive"),
    ("parameter-set-unknown", MODEL, {"model": {"parameter_set": "nonesuch"}}, [], "model.parameter_set",
     "no parameter set 'nonesuch'"),
    # -- output rows
    ("timeseries-dt-hang", MODEL, {"output": {"timeseries_dt": 1e-7}}, [], "output.timeseries_dt",
     "more than 200000"),
    ("timeseries-dt-negative", MODEL, {"output": {"timeseries_dt": -1}}, [], "output.timeseries_dt", "must be >= 0"),
    ("profile-times-negative", MODEL, {"output": {"profile_times": [-1, 10]}}, [], "output.profile_times", "must be >= 0"),
    ("profile-times-many", MODEL, {"output": {"profile_times": list(range(2000))}}, [], "output.profile_times",
     "at most 1000"),
    ("profile-times-string", MODEL, {"output": {"profile_times": "often"}}, [], "output.profile_times",
     "not of type 'array'"),
    ("profile-time-string", MODEL, {"output": {"profile_times": [0, "x"]}}, [], "output.profile_times[1]",
     "not of type 'number'"),
    ("output-unknown-field", MODEL, {"output": {"every": 3}}, [], "output.every", "unknown field"),
    ("profile-time-beyond-end", MODEL, {"output": {"profile_times": [0, 50, 150]}}, [], "output.profile_times",
     "times [150] lie beyond t_end = 100"),
    ("timeseries-dt-beyond-end", MODEL, {"output": {"timeseries_dt": 120}}, [], "output.timeseries_dt",
     "120 is longer than the run (t_end = 100)"),
    # -- a key given twice: YAML would keep the last without a word
    ("duplicate-top-key", MODEL, {"_drop": "depth", "_text": "depth: 20\ndepth: 30"}, [], "depth",
     "given twice, at lines 14 and 15"),
    ("duplicate-nested-key", MODEL, {"_drop": "model", "_text": "model:\n  mu_s: 0.3\n  mu_s: 0.4"}, [],
     "model.mu_s", "given twice, at lines 13 and 14"),
    ("duplicate-key-in-list", MODEL, {"_drop": "species", "_text": "species:\n- {name: L, d: 2.0, d: 3.0, fraction: 0.5}\n"
                                      "- {name: S, d: 1.0, fraction: 0.5}"}, [], "species[0].d", "given twice, at lines 9 and 9"),
    ("pset-duplicate-key", MODEL, {"model": {"parameter_set": "pset.yaml"},
                                   "_pset": "name: p\nvalues: {mu_s: 0.3}\nvalues: {mu_s: 0.4}\n"}, [], "values",
     "given twice, at lines 2 and 3"),
    # -- the DEM section (any entry point validates it)
    ("dem-number", MODEL, {"dem": 3}, [], "dem", "none of: null, object"),
    ("dem-base-string", MODEL, {"dem": {"base": "x"}}, [], "dem.base", "not of type 'array'"),
    ("dem-base-one-width", MODEL, {"dem": {"base": [20]}}, [], "dem.base", "is too short"),
    ("dem-base-narrow", MODEL, {"dem": {"base": [5, 20]}}, [], "dem.base", "narrower than 4 largest diameters"),
    ("dem-kn-negative", MODEL, {"dem": {"contact": {"kn": -1}}}, [], "dem.contact.kn", "must be positive"),
    ("dem-kn-string", MODEL, {"dem": {"contact": {"kn": "stiff"}}}, [], "dem.contact.kn", "not of type 'number'"),
    ("dem-restitution", MODEL, {"dem": {"contact": {"restitution": 1.2}}}, [], "dem.contact.restitution",
     "must lie in (0, 1)"),
    ("dem-friction-zero", MODEL, {"dem": {"contact": {"friction": 0}}}, [], "dem.contact.friction", "must be positive"),
    ("dem-kt-zero", MODEL, {"dem": {"contact": {"kt_over_kn": 0}}}, [], "dem.contact.kt_over_kn", "must be positive"),
    ("dem-contact-unknown", MODEL, {"dem": {"contact": {"damping": 0.1}}}, [], "dem.contact.damping", "unknown field"),
    ("dem-seed-zero", MODEL, {"dem": {"seeds": [0]}}, [], "dem.seeds", "positive integers"),
    ("dem-seeds-repeated", MODEL, {"dem": {"seeds": [1, 1]}}, [], "dem.seeds", "must differ"),
    ("dem-seeds-empty", MODEL, {"dem": {"seeds": []}}, [], "dem.seeds", "non-empty"),
    ("dem-seed-fractional", MODEL, {"dem": {"seeds": [1.5]}}, [], "dem.seeds[0]", "not of type 'integer'"),
    ("dem-small-t_end-zero", MODEL, {"dem": {"small": {"t_end": 0}}}, [], "dem.small.t_end", "must be positive"),
    ("dem-small-depth-zero", MODEL, {"dem": {"small": {"depth": 0}}}, [], "dem.small.depth", "must be positive"),
    ("dem-small-depth-thin", MODEL, {"dem": {"small": {"depth": 3}}}, [], "dem.small.depth",
     "less than two largest diameters"),
    ("dem-small-base-narrow", MODEL, {"dem": {"small": {"base": [3, 8]}}}, [], "dem.small.base",
     "narrower than 4 largest diameters"),
    ("dem-small-ranks-zero", MODEL, {"dem": {"small": {"mpi_ranks": 0}}}, [], "dem.small.mpi_ranks", "must be >= 1"),
    ("dem-ranks-negative", MODEL, {"dem": {"mpi_ranks": -1}}, [], "dem.mpi_ranks", "must be >= 0"),
    ("dem-base-sphere-wide", MODEL, {"dem": {"base_roughness": {"d": 7}}}, [], "dem.base_roughness.d",
     "wider than a quarter"),
    ("dem-base-sphere-zero", MODEL, {"dem": {"base_roughness": {"d": 0}}}, [], "dem.base_roughness.d", "must be positive"),
    ("dem-restart-beyond-end", MODEL, {"dem": {"restart_model_at": 1e9}}, [], "dem.restart_model_at",
     "must lie in (0, t_end"),
    ("dem-small-restart-beyond-end", MODEL, {"dem": {"small": {"restart_model_at": 500}}}, [],
     "dem.small.restart_model_at", "must lie in (0, t_end = 400)"),
    ("dem-restart-unknown-keyword", MODEL, {"dem": {"small": {"restart_model_at": "mixed"}}}, [],
     "dem.small.restart_model_at", "well_mixed"),
    ("dem-dump-interval-zero", MODEL, {"dem": {"sampling": {"dump_interval": 0}}}, [], "dem.sampling.dump_interval",
     "must be positive"),
    ("dem-bin-width-wide", MODEL, {"dem": {"sampling": {"bin_width": 100}}}, [], "dem.sampling.bin_width",
     "wider than a quarter"),
    ("dem-window-zero", MODEL, {"dem": {"sampling": {"average_window": 0}}}, [], "dem.sampling.average_window",
     "must be positive"),
    ("dem-settle-zero", MODEL, {"dem": {"settle": {"max_time": 0}}}, [], "dem.settle.max_time", "must be positive"),
    ("dem-start-shear-negative", MODEL, {"dem": {"start_shear": -1}}, [], "dem.start_shear", "less than the minimum"),
    ("dem-steep", MODEL, {"theta": 50, "dem": {}, "model": {"allow_accelerating": True}}, [], "theta",
     "DEM scene needs 0 < theta <= 45"),
    ("alpha-map-with-dem", MODEL, {"kind": "alpha_map", "dem": {}}, [], "dem", "model-only"),
    # -- the file itself
    ("file-malformed", MODEL, {"_text": "name: x\nspecies: [\n", "_replace": True}, [], "<file>", "not valid YAML"),
    ("file-empty", MODEL, {"_text": "", "_replace": True}, [], "<top>", "the file is empty"),
    ("file-list", MODEL, {"_text": "- 1\n- 2\n", "_replace": True}, [], "<top>", "must be a mapping"),
    ("file-scalar", MODEL, {"_text": "3\n", "_replace": True}, [], "<top>", "must be a mapping"),
    ("file-binary", MODEL, {"_bytes": b"\xff\xfe\x00\x01"}, [], "<file>", "cannot read"),
    ("cases-number", MODEL, {"cases": {"a": 3}}, [], "cases.a", "must be a mapping of overrides"),
    ("cases-list", MODEL, {"cases": [1, 2]}, [], "cases", "must map a case key"),
    ("cases-bad-angle", MODEL, {"cases": {"a": {"theta": 99}}}, ["--case", "a"], "cases.a.theta", "(0, 90)"),
    ("cases-name", MODEL, {"cases": {"a": {"name": "x"}}}, [], "cases.a.name", "takes its name"),
    ("cases-second-bad", MODEL, {"cases": {"a": {}, "b": {"depth": 0}}}, ["--case", "a"], "cases.b.depth",
     "must be positive"),
    ("cases-inherit-bad", MODEL, {"depth": 0, "cases": {"a": {"theta": 26}}}, ["--case", "a"], "depth",
     "(in case a)"),
    ("case-unknown", MODEL, {"cases": {"a": {}, "b": {}}}, ["--case", "z"], "cases", "no case 'z'"),
    # -- the file's own fields: overlays (two of its cases drawn together) and extra comparisons
    ("overlay-unknown-case", MODEL, {**TWO_CASES, "overlays": [{"name": "p", "cases": ["a", "z"]}]}, ["--case", "a"],
     "overlays[0].cases[1]", "no case 'z' in this file (its cases: a, b)"),
    ("overlay-one-case", MODEL, {**TWO_CASES, "overlays": [{"name": "p", "cases": ["a"]}]}, ["--case", "a"],
     "overlays[0].cases", "is too short"),
    ("overlay-three-cases", MODEL, {**TWO_CASES, "overlays": [{"name": "p", "cases": ["a", "b", "a"]}]},
     ["--case", "a"], "overlays[0].cases", "is too long"),
    ("overlay-same-case-twice", MODEL, {**TWO_CASES, "overlays": [{"name": "p", "cases": ["a", "a"]}]},
     ["--case", "a"], "overlays[0].cases[1]", "the same case as cases[0]"),
    ("overlay-case-number", MODEL, {**TWO_CASES, "overlays": [{"name": "p", "cases": ["a", 3]}]}, ["--case", "a"],
     "overlays[0].cases[1]", "not of type 'string'"),
    ("overlay-name-missing", MODEL, {**TWO_CASES, "overlays": [{"cases": ["a", "b"]}]}, ["--case", "a"],
     "overlays[0].name", "required field is missing"),
    ("overlay-names-repeated", MODEL, {**TWO_CASES, "overlays": [{"name": "p", "cases": ["a", "b"]},
                                                                 {"name": "p", "cases": ["b", "a"]}]},
     ["--case", "a"], "overlays[1].name", "names another overlay"),
    ("overlay-unknown-field", MODEL, {**TWO_CASES, "overlays": [{"name": "p", "cases": ["a", "b"], "colour": "red"}]},
     ["--case", "a"], "overlays[0].colour", "unknown field"),
    ("overlay-legend-one", MODEL, {**TWO_CASES, "overlays": [{"name": "p", "cases": ["a", "b"], "legend": ["x"]}]},
     ["--case", "a"], "overlays[0].legend", "is too short"),
    ("overlays-mapping", MODEL, {**TWO_CASES, "overlays": {"p": ["a", "b"]}}, ["--case", "a"], "overlays",
     "not of type 'array'"),
    ("overlay-without-cases", MODEL, {"overlays": [{"name": "p", "cases": ["a", "b"]}]}, [], "overlays",
     "a file without cases"),
    ("overlay-alpha-map-case", MODEL, {"cases": {"a": {}, "m": {"kind": "alpha_map"}},
                                       "overlays": [{"name": "p", "cases": ["a", "m"]}]}, ["--case", "a"],
     "overlays[0].cases[1]", "an alpha_map case"),
    ("overlays-in-a-case", MODEL, {"cases": {"a": {"overlays": []}, "b": {}}}, ["--case", "a"], "cases.a.overlays",
     "a field of the scene file"),
    ("compare-model-only", MODEL, {"compare": {"phi_composition": True}}, [], "compare.phi_composition",
     "no DEM case"),
    ("compare-unknown-field", MODEL, {"compare": {"phi_comp": True}}, [], "compare.phi_comp", "unknown field"),
    ("compare-string", MODEL, {"compare": {"phi_composition": "yes"}}, [], "compare.phi_composition",
     "not of type 'boolean'"),
    ("compare-without-dilatancy", MODEL, {"dem": {}, "model": {"dilatancy": False}, "compare": {"phi_composition": True}},
     [], "compare.phi_composition",
     "case t cannot run with model.phi_composition: the composition-dependent phi_max needs dilatancy: true"),
    ("case-not-named", MODEL, {"cases": {"a": {}, "b": {}}}, [], "cases", "several cases"),
    # -- initial tables
    ("init-unknown", MODEL, {"init": "mixd"}, [], "init", "none of: 'mixed', 'snb', 'lnb', object"),
    ("init-number", MODEL, {"init": 3}, [], "init", "none of"),
    ("init-table-missing", MODEL, {"init": {"table": "nowhere.csv"}}, [], "init.table", "does not exist"),
    ("init-table-a-folder", MODEL, {"init": {"table": "."}}, [], "init.table", "is a folder, not a profile table"),
    ("parameter-set-a-folder", MODEL, {"model": {"parameter_set": "."}}, [], "model.parameter_set",
     "is a folder, not a parameter set file"),
    ("init-table-field-misspelt", MODEL, {"init": {"tabel": "x.csv"}}, [], "init.tabel", "unknown field"),
    ("init-time-string", MODEL, {**init(table(GOOD_ROWS), time="late")}, [], "init.time", "not of type 'number'"),
    ("init-inventory-unknown", MODEL, {**init(table(GOOD_ROWS), inventory="fix")}, [], "init.inventory", "is not one of"),
    ("init-header-only", MODEL, {**init("y,f_L,f_S\n")}, [], "init.table", "header only"),
    ("init-empty-file", MODEL, {**init("")}, [], "init.table", "empty file"),
    ("init-f-above-one", MODEL, {**init(table([(y + 0.5, 1.2, -0.2) for y in range(20)]))}, [], "init.table",
     "f_L must lie in [0, 1]"),
    ("init-f-below-zero", MODEL, {**init(table([(y + 0.5, 0.5, -0.3) for y in range(20)]))}, [], "init.table",
     "f_S must lie in [0, 1]"),
    ("init-column-missing", MODEL, {**init(table([(y + 0.5, 0.5) for y in range(20)], ("y", "f_L")))}, [],
     "init.table", "lacks the columns ['f_S']"),
    ("init-no-coordinate", MODEL, {**init(table([(0.5, 0.5)] * 4, ("f_L", "f_S")))}, [], "init.table",
     "needs an 'xi' or a 'y' column"),
    ("init-nan", MODEL, {**init(table([(0.5, "", 0.5)] + GOOD_ROWS[1:]))}, [], "init.table",
     "column f_L holds a missing or non-numeric value"),
    ("init-text", MODEL, {**init(table([(0.5, "lots", 0.5)] + GOOD_ROWS[1:]))}, [], "init.table",
     "non-numeric value ('lots')"),
    ("init-inventory-off", MODEL, {**init(table(OFF_ROWS))}, [], "init.table", "off by 20 %"),
    ("init-time-beyond-end", MODEL, {**init(table(GOOD_ROWS), time=1e9)}, [], "init.time", "must lie in [0, t_end = 100)"),
    ("init-time-at-end", MODEL, {**init(table(GOOD_ROWS), time=100)}, [], "init.time", "must lie in [0, t_end = 100)"),
    ("init-time-negative", MODEL, {**init(table(GOOD_ROWS), time=-1)}, [], "init.time", "must lie in [0, t_end"),
    ("init-time-absent", MODEL, {**init(table([(0, *r) for r in GOOD_ROWS], ("t", "y", "f_L", "f_S")), time=5)}, [],
     "init.time", "holds no state at t = 5 (its times: 0)"),
    ("init-xi-above-one", MODEL, {**init(table([(1.5, 0.5, 0.5), (0.5, 0.5, 0.5)], ("xi", "f_L", "f_S")))}, [],
     "init.table", "xi must lie in [0, 1]"),
    ("init-y-negative", MODEL, {**init(table([(-1, 0.5, 0.5)] + GOOD_ROWS))}, [], "init.table", "y must be >= 0"),
    ("init-species-absent", MODEL, {**init(table([(y + 0.5, 0.0, 1.0) for y in range(20)]))}, [], "init.table",
     "holds none of ['L']"),
    ("init-row-empty", MODEL, {**init(table([(0.5, 0.0, 0.0)] + GOOD_ROWS[1:]))}, [], "init.table",
     "every f vanishes in some row"),
    # -- parameter sets given as files (their own file is named)
    ("pset-malformed", MODEL, {"model": {"parameter_set": "pset.yaml"}, "_pset": "values: [\n"}, [], "<file>",
     "not valid YAML"),
    ("pset-list", MODEL, {"model": {"parameter_set": "pset.yaml"}, "_pset": "- 1\n- 2\n"}, [], "<top>",
     "must be a mapping with 'values'"),
    ("pset-values-list", MODEL, {"model": {"parameter_set": "pset.yaml"}, "_pset": "values: [1, 2]\n"}, [], "values",
     "must map parameter names to numbers"),
    ("pset-lacks", MODEL, {"model": {"parameter_set": "pset.yaml"}, "_pset": "values: {mu_s: 0.3}\n"}, [], "values",
     "parameter set lacks mu_m"),
    ("pset-value-string", MODEL, {"model": {"parameter_set": "pset.yaml"}, "_pset_values": {"mu_s": "abc"}}, [],
     "values.mu_s", "must be a finite number, got 'abc'"),
    ("pset-value-nan", MODEL, {"model": {"parameter_set": "pset.yaml"}, "_pset_values": {"mu_s": float("nan")}}, [],
     "values.mu_s", "must be a finite number"),
    ("pset-unknown-parameter", MODEL, {"model": {"parameter_set": "pset.yaml"}, "_pset_values": {"zeta": 1.0}}, [],
     "values.zeta", "unknown parameter"),
    ("pset-bad-value", MODEL, {"model": {"parameter_set": "pset.yaml"}, "_pset_values": {"I0": 0.0}}, [],
     "model.parameter_set[I0]", "must be positive"),
]

#: refusals of the continuum command line's own arguments
CONTINUUM_ARGS = [
    ("set-malformed-yaml", ["--set", "theta=[1"], "<command line>", "--set theta", "not valid YAML"),
    ("set-no-equals", ["--set", "theta"], "<command line>", "--set theta", "KEY=VALUE"),
    ("set-empty-key", ["--set", "=3"], "<command line>", "--set =3", "dotted field name"),
    ("set-conflict", ["--set", "model=1", "--set", "model.mu_s=0.3"], "<command line>", "--set model.mu_s",
     "set to a value by another"),
    ("set-theta-string", ["--set", "theta=abc"], "<command line>", "--set theta", "not of type 'number'"),
    ("set-timeseries-hang", ["--set", "output.timeseries_dt=1e-7"], "<command line>", "--set output.timeseries_dt", "rows"),
    ("set-unknown-field", ["--set", "model.mu_ss=0.3"], "<command line>", "--set model.mu_ss", "unknown field"),
    ("set-file-field", ["--set", "compare.phi_composition=true"], "SCENE", "compare", "a field of the scene file"),
    ("set-fraction-zero", ["--set", "species=[{name: L, d: 2, fraction: 0}, {name: S, d: 1, fraction: 1}]"],
     "<command line>", "--set species[0].fraction", "is 0"),
    ("variant-model-only", ["--variant", "small"], "SCENE", "dem", "model-only scene has no DEM variant"),
    ("variant-unknown", ["--variant", "huge"], "<command line>", "--variant", "invalid choice"),
    ("h-min-negative", ["--h-min", "-1"], "<command line>", "--h-min", "positive finite number"),
    ("h-min-string", ["--h-min", "deep"], "<command line>", "--h-min", "must be a number"),
    ("h-min-thin", ["--h-min", "0.5"], "<command line>", "--h-min", "thinner than 2 largest diameters"),
    ("unknown-option", ["--colour", "red"], "<command line>", "python -m continuum", "unrecognized arguments"),
    # -- a --set that would do nothing is refused
    ("set-small-without-variant", ["--set", "dem.small.t_end=8"], "<command line>", "--set dem.small.t_end",
     "this run is at no DEM variant"),
    ("set-model-parameter-twice", ["--set", "model={mu_s: 0.3, mu_s: 0.4}"], "<command line>", "--set model",
     "given twice, at lines 1 and 1: keep one (mu_s)"),
]


def write_scene_file(folder: Path, base: dict, changes: dict) -> Path:
    """The scene file of a case (and its init table or parameter set) in ``folder``."""
    changes = dict(changes)
    path = folder / "scene.yaml"
    if "_bytes" in changes:
        path.write_bytes(changes["_bytes"])
        return path
    if "_table" in changes:
        (folder / "init.csv").write_text(changes.pop("_table"))
    if "_pset" in changes:
        (folder / "pset.yaml").write_text(changes.pop("_pset"))
    if "_pset_values" in changes:
        values = dict(yaml.safe_load((ROOT / "scene/parameters/default.yaml").read_text())["values"])
        values.update(changes.pop("_pset_values"))
        (folder / "pset.yaml").write_text(yaml.safe_dump({"name": "p", "values": values}))
    text = changes.pop("_text", None)
    replace = changes.pop("_replace", False)
    data = copy.deepcopy(base)
    if "_drop" in changes:
        data.pop(changes.pop("_drop"))
    data = deep_merge(data, changes)
    if "init" in changes and isinstance(changes["init"], dict) and "table" in changes["init"]:
        data["init"] = changes["init"]           # not merged into a string default
    if text is not None and replace:
        path.write_text(text)
    else:
        path.write_text(yaml.safe_dump(data, sort_keys=False) + ("" if text is None else text + "\n"))
    return path


def sentinel_output(folder: Path, kind: str = "model", name: str = "out") -> Path:
    """An existing output folder holding a previous result of ``kind`` (its manifest says so:
    the command may replace it), to prove a refusal leaves it alone."""
    out = folder / name
    out.mkdir()
    (out / "previous.txt").write_text("previous result")
    write_manifest(out, kind)
    return out


def assert_untouched(out: Path):
    assert sorted(p.name for p in out.iterdir()) == ["manifest.json", "previous.txt"]
    assert (out / "previous.txt").read_text() == "previous result"
    # no temporary sibling left behind
    assert [p.name for p in out.parent.iterdir() if p.name.startswith(f".{out.name}.")] == []


def assert_refused(rc, capsys, origin, field, words):
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert rc == 2, err
    assert len(lines) == 1, err
    assert f"{origin}: {field}: " in lines[0], lines[0]
    assert words in lines[0].split(f"{field}: ", 1)[1], lines[0]
    assert "Traceback" not in err


def scene_case_id(case):
    return case[0]


@pytest.mark.parametrize("case", SCENE_CASES, ids=scene_case_id)
def test_continuum_refuses_a_bad_scene(tmp_path, capsys, case):
    _, base, changes, extra, field, words = case
    path = write_scene_file(tmp_path, base, changes)
    # a parameter set's own mistakes name its file; a value the scene cannot use names the scene
    names_pset = ("_pset" in changes or "_pset_values" in changes) and not field.startswith("model.")
    origin = str(tmp_path / "pset.yaml") if names_pset else str(path)
    out = sentinel_output(tmp_path)
    rc = continuum_main([str(path), "-o", str(out), *extra])
    assert_refused(rc, capsys, origin, field, words)
    assert_untouched(out)


@pytest.mark.parametrize("case", CONTINUUM_ARGS, ids=scene_case_id)
def test_continuum_refuses_bad_arguments(tmp_path, capsys, case):
    _, extra, origin, field, words = case
    path = write_scene_file(tmp_path, MODEL, {})
    out = sentinel_output(tmp_path)
    rc = continuum_main([str(path), "-o", str(out), *extra])
    assert_refused(rc, capsys, str(path) if origin == "SCENE" else origin, field, words)
    assert_untouched(out)


def test_continuum_refuses_unusable_output_paths(tmp_path, capsys):
    path = write_scene_file(tmp_path, MODEL, {})
    afile = tmp_path / "afile"
    afile.write_text("x")
    assert_refused(continuum_main([str(path), "-o", str(afile)]), capsys, "<command line>", "-o", "existing file")
    assert afile.read_text() == "x"
    out = sentinel_output(tmp_path)
    (out / "run.json").mkdir()
    assert_refused(continuum_main([str(path), "-o", str(out)]), capsys, "<command line>", "-o",
                   "is a folder where the output file run.json goes")
    assert sorted(p.name for p in out.iterdir()) == ["manifest.json", "previous.txt", "run.json"]
    assert_refused(continuum_main([str(path)]), capsys, "<command line>", "python -m continuum",
                   "the following arguments are required: -o/--out")
    assert_refused(continuum_main([str(tmp_path / "none.yaml"), "-o", str(tmp_path / "o")]), capsys,
                   str(tmp_path / "none.yaml"), "<file>", "cannot read")
    assert_refused(continuum_main([str(tmp_path), "-o", str(tmp_path / "o")]), capsys, str(tmp_path), "<file>",
                   "is a folder")
    assert not (tmp_path / "o").exists()


def test_continuum_failure_leaves_the_previous_output(tmp_path, capsys, monkeypatch):
    """An internal error keeps its traceback and leaves the previous output whole."""
    import continuum.cli as cli

    path = write_scene_file(tmp_path, MODEL, {"t_end": 2})
    out = sentinel_output(tmp_path)

    def broken_writer(result, scene, folder):
        (Path(folder) / "timeseries.csv").write_text("t\n0\n")    # half-written, then fails
        raise RuntimeError("disk full")

    monkeypatch.setattr(cli, "write_outputs", broken_writer)
    with pytest.raises(RuntimeError, match="disk full"):
        cli.main([str(path), "-o", str(out)])
    assert_untouched(out)
    monkeypatch.undo()
    assert cli.main([str(path), "-o", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["manifest.json", "profiles.csv", "run.json", "scene.yaml",
                                                     "timeseries.csv"]
    assert json.loads((out / "manifest.json").read_text())["entries"] == ["profiles.csv", "run.json", "scene.yaml",
                                                                          "timeseries.csv"]


# -- the deck generator -------------------------------------------------------------------------
LAMMPS_CASES = [
    ("seed-negative", DEM, {}, ["--seed", "-1"], "<command line>", "--seed", "must be >= 1, got -1"),
    ("seed-zero", DEM, {}, ["--seed", "0"], "<command line>", "--seed", "must be >= 1"),
    ("seed-string", DEM, {}, ["--seed", "one"], "<command line>", "--seed", "must be a whole number"),
    ("ranks-zero", DEM, {}, ["--ranks", "0"], "<command line>", "--ranks", "must be >= 1"),
    ("lmp-missing", DEM, {}, ["--lmp", "/nonexistent/lmp"], "<command line>", "--lmp", "no LAMMPS executable"),
    ("variant-unknown", DEM, {}, ["--variant", "huge"], "<command line>", "--variant", "invalid choice"),
    ("set-kn-malformed", DEM, {}, ["--set", "dem.contact.kn=["], "<command line>", "--set dem.contact.kn",
     "not valid YAML"),
    ("model-only", MODEL, {}, [], "SCENE", "dem", "model-only scene has no DEM variant"),
    ("small-skipped", DEM, {"dem": {"small": {"skip": "too thin to flow"}}}, [], "SCENE", "dem.small.skip",
     "no small-scale DEM variant: too thin to flow"),
    ("dump-interval-below-dt", DEM, {}, ["--set", "dem.contact.kn=2e4", "--set", "dem.sampling.dump_interval=2.5e-4"],
     "<command line>", "--set dem.sampling.dump_interval", "shorter than the time step"),
    ("restart-interval-below-dt", DEM, {}, ["--set", "dem.contact.kn=2e4", "--set", "dem.sampling.restart_interval=2.5e-4"],
     "<command line>", "--set dem.sampling.restart_interval", "shorter than the time step"),
    ("thermo-interval-below-dt", DEM, {}, ["--set", "dem.contact.kn=2e4", "--set", "dem.sampling.thermo_interval=2.5e-4"],
     "<command line>", "--set dem.sampling.thermo_interval", "shorter than the time step"),
    ("dump-frames-too-many", DEM, {}, ["--set", "dem.sampling.dump_interval=1e-4", "--set", "dem.small.t_end=20"],
     "<command line>", "--set dem.sampling.dump_interval", "outputs to dem.small.t_end = 20, more than 100000"),
    ("small-t_end-zero", DEM, {"dem": {"small": {"t_end": 0}}}, [], "SCENE", "dem.small.t_end", "must be positive"),
    ("dump-beyond-small-end", DEM, {"dem": {"small": {"t_end": 0.5}}}, [], "SCENE", "dem.sampling.dump_interval",
     "exceeds dem.small.t_end = 0.5"),
    ("paper-t_end-zero", DEM, {"t_end": 0}, ["--variant", "paper"], "SCENE", "t_end", "must be positive"),
    ("dump-beyond-paper-end", DEM, {"t_end": 0.5}, ["--variant", "paper"], "SCENE", "dem.sampling.dump_interval",
     "exceeds t_end = 0.5"),
    ("base-sphere-wider-than-box", DEM, {"dem": {"base_roughness": {"d": 7}}}, [], "SCENE", "dem.base_roughness.d",
     "wider than a quarter"),
    ("init-table", DEM, {**init(table([(y * 0.3 + 0.15, 0.5, 0.5) for y in range(20)]))}, [], "SCENE", "init",
     "the DEM starts from mixed, snb or lnb"),
    ("steep", DEM, {"theta": 50}, [], "SCENE", "theta", "DEM scene needs 0 < theta <= 45"),
    ("too-few-particles", DEM, {"species": [{"name": "L", "d": 1.5, "fraction": 0.001}, {"name": "S", "d": 1.0, "fraction": 0.999}]},
     [], "SCENE", "depth", "too few particles"),
    ("small-base-narrow", DEM, {"dem": {"small": {"base": [3, 3]}}}, [], "SCENE", "dem.small.base", "narrower"),
    ("small-depth-thin", DEM, {"dem": {"small": {"depth": 2}}}, [], "SCENE", "dem.small.depth",
     "less than two largest diameters"),
    ("settle-too-short", DEM, {"dem": {"settle": {"max_time": 1}}}, [], "SCENE", "dem.settle.max_time", "too short"),
    ("kn-negative", DEM, {}, ["--set", "dem.contact.kn=-2e4"], "<command line>", "--set dem.contact.kn", "must be positive"),
    ("restitution-one", DEM, {}, ["--set", "dem.contact.restitution=1"], "<command line>",
     "--set dem.contact.restitution",
     "must lie in (0, 1)"),
    ("seeds-zero", DEM, {"dem": {"small": {"seeds": [0]}}}, [], "SCENE", "dem.small.seeds", "positive integers"),
    ("case-unknown", DEM, {"cases": {"a": {}}}, ["--case", "z"], "SCENE", "cases", "no case 'z'"),
    ("cases-number", DEM, {"cases": {"a": 3}}, [], "SCENE", "cases.a", "must be a mapping of overrides"),
    ("unknown-option", DEM, {}, ["--colour"], "<command line>", "python -m lammps_inputs", "unrecognized arguments"),
    # -- a --set that would do nothing or that the variant would drop is refused, naming the command line
    ("set-small-at-paper", DEM, {}, ["--variant", "paper", "--set", "dem.small.t_end=8"], "<command line>",
     "--set dem.small.t_end", "this run is at the paper variant: it would have no effect"),
    ("set-profile-time-dropped", DEM, {"t_end": 40}, ["--set", "output.profile_times=[0, 10, 30]"], "<command line>",
     "--set output.profile_times", "times [30] lie beyond t_end = 20: the run cannot write them"),
    ("set-small-t_end-bad", DEM, {}, ["--set", "dem.small.t_end=-8"], "<command line>", "--set dem.small.t_end",
     "must be positive"),
    ("set-small-t_end-short", DEM, {}, ["--set", "dem.small.t_end=8"], "SCENE", "dem.sampling.restart_interval",
     "10 exceeds dem.small.t_end = 8 (no frame after the tilt) (dem.small.t_end: <command line> --set)"),
    # -- the contact stiffness is named when its collision time sets the step
    ("kn-soft", DEM, {"dem": {"sampling": {"dump_interval": 0.5}}}, ["--set", "dem.contact.kn=1e-3"], "<command line>",
     "--set dem.contact.kn",
     "0.001 sets the shortest collision time 70.31 and the time step 1"),
    ("kn-soft-in-file", DEM, {"dem": {"contact": {"kn": 1e-3}, "sampling": {"dump_interval": 0.5}}}, [], "SCENE",
     "dem.contact.kn",
     "the contact is too soft (default 200000)"),
    # -- the plane-shear cell (kind: shear)
    ("shear-pressure-negative", SHEAR, {"shear": {"pressure": -5}}, [], "SCENE", "shear.pressure",
     "normal load must be positive"),
    ("shear-pressure-zero", SHEAR, {}, ["--set", "shear.pressure=0"], "<command line>", "--set shear.pressure", "must be positive"),
    ("shear-gap-zero", SHEAR, {"shear": {"gap": 0}}, [], "SCENE", "shear.gap", "must be positive, got 0"),
    ("shear-gap-thin", SHEAR, {"shear": {"gap": 6}}, [], "SCENE", "shear.gap", "narrower than 4 largest diameters"),
    ("shear-no-walls", SHEAR, {"shear": {"walls": None}}, [], "SCENE", "shear.walls", "needs its two rough walls"),
    ("shear-wall-sphere-zero", SHEAR, {"shear": {"walls": {"d": 0}}}, [], "SCENE", "shear.walls.d", "must be positive"),
    ("shear-walls-unknown-field", SHEAR, {"shear": {"walls": {"glue": 1}}}, [], "SCENE", "shear.walls.glue",
     "unknown field"),
    ("shear-box-narrow", SHEAR, {"shear": {"box": [8, 6]}}, [], "SCENE", "shear.box[1]", "narrower than 4 largest"),
    ("shear-velocity-and-I", SHEAR, {"shear": {"wall_velocity": 2.0}}, [], "SCENE", "shear.inertial_number",
     "exactly one of inertial_number and wall_velocity, not both"),
    ("shear-velocity-negative", SHEAR, {"shear": {"inertial_number": None, "wall_velocity": -1}}, [], "SCENE",
     "shear.wall_velocity", "must be positive"),
    ("shear-too-slow", SHEAR, {"shear": {"inertial_number": 1e-5}}, [], "SCENE", "shear.inertial_number",
     "more than shear.t_max"),
    ("shear-theta", SHEAR, {"theta": 25}, [], "SCENE", "theta", "a shear cell has no inclination"),
    ("shear-no-dem", SHEAR, {"dem": None}, [], "SCENE", "dem", "a shear cell is a DEM scene"),
    ("shear-field-on-a-chute", DEM, {"shear": {"gap": 8}}, [], "SCENE", "shear", "only a `kind: shear` scene"),
    ("shear-frames-few", SHEAR, {"shear": {"frames": 3}}, [], "SCENE", "shear.frames", "at least 8 frames"),
    ("shear-boundaries-unknown", SHEAR, {"shear": {"boundaries": "slip"}}, [], "SCENE", "shear.boundaries",
     "is not one of"),
    ("shear-le-pressure-negative", SHEAR, {"shear": {"boundaries": "lees-edwards", "walls": None, "pressure": -1}},
     [], "SCENE", "shear.pressure", "normal load must be positive"),
    ("shear-le-gap-zero", SHEAR, {"shear": {"boundaries": "lees-edwards", "gap": 0}}, [], "SCENE", "shear.gap",
     "must be positive, got 0"),
]


@pytest.mark.parametrize("case", LAMMPS_CASES, ids=scene_case_id)
def test_deck_generator_refuses_bad_input(tmp_path, capsys, case):
    _, base, changes, extra, origin, field, words = case
    path = write_scene_file(tmp_path, base, changes)
    out = sentinel_output(tmp_path, "shear-deck" if base is SHEAR else "dem-deck")
    rc = lammps_main([str(path), "-o", str(out), *extra])
    assert_refused(rc, capsys, str(path) if origin == "SCENE" else origin, field, words)
    assert_untouched(out)


def test_the_model_refuses_a_shear_cell(tmp_path, capsys):
    path = write_scene_file(tmp_path, SHEAR, {})
    out = sentinel_output(tmp_path)
    assert_refused(continuum_main([str(path), "-o", str(out)]), capsys, str(path), "kind", "a shear cell is DEM only")
    assert_untouched(out)


def test_deck_generator_refuses_unusable_output_paths_and_reads_2e4(tmp_path, capsys):
    path = write_scene_file(tmp_path, DEM, {})
    afile = tmp_path / "afile"
    afile.write_text("x")
    assert_refused(lammps_main([str(path), "-o", str(afile)]), capsys, "<command line>", "-o", "existing file")
    out = sentinel_output(tmp_path, "dem-deck")
    (out / "dem.json").mkdir()
    assert_refused(lammps_main([str(path), "-o", str(out)]), capsys, "<command line>", "-o",
                   "is a folder where the output file dem.json goes")
    # the deck's own --help example: 2e4 is a number; the deck replaces a previous deck whole
    (out / "dem.json").rmdir()
    assert lammps_main([str(path), "-o", str(out), "--set", "dem.contact.kn=2e4"]) == 0
    meta = json.loads((out / "dem.json").read_text())
    assert meta["contact"]["kn"] == 2e4 and not (out / "previous.txt").exists()
    assert json.loads((out / "manifest.json").read_text())["kind"] == "dem-deck"


# -- output folders: only a previous output of the same kind is replaced -------------------------
def _user_folder(tmp_path):
    """A user's folder of notes (no manifest)."""
    folder = tmp_path / "notes"
    folder.mkdir()
    (folder / "notes.txt").write_text("my notes")
    return folder


def _model_output(tmp_path):
    """A previous model run, and a user's file put beside it."""
    folder = sentinel_output(tmp_path, "model", "modelrun")
    (folder / "notes.txt").write_text("my notes")
    return folder


def _deck_output(tmp_path):
    return sentinel_output(tmp_path, "dem-deck", "deck")


def _cwd(tmp_path):
    return Path(".")


def _parent_of_cwd(tmp_path):
    return Path("..")


def _scene_folder(tmp_path):
    return tmp_path / "input"


#: (id, command, the output folder (made from tmp_path; tmp_path/input/scene.yaml is the
#: command's input, tmp_path/cwd the current directory), words of the reason)
OUTPUT_CASES = [
    ("model-over-its-scene", "continuum", _scene_folder, "holds the command's input"),
    ("model-over-a-user-folder", "continuum", _user_folder, "holds notes.txt and no manifest.json"),
    ("model-beside-a-user-file", "continuum", _model_output, "holds notes.txt beside its previous output"),
    ("model-over-a-deck", "continuum", _deck_output, "holds a DEM deck (python -m lammps_inputs) (manifest.json), "
     "not a model run"),
    ("model-over-the-cwd", "continuum", _cwd, "'.' is the current directory"),
    ("model-over-a-parent-of-the-cwd", "continuum", _parent_of_cwd, "'..' holds the current directory"),
    ("deck-over-its-scene", "lammps", _scene_folder, "holds the command's input"),
    ("deck-over-a-user-folder", "lammps", _user_folder, "holds notes.txt and no manifest.json"),
    ("deck-over-a-model-run", "lammps", _model_output, "holds a model run (python -m continuum)"),
    ("deck-over-the-cwd", "lammps", _cwd, "'.' is the current directory"),
    ("summary-over-a-user-folder", "summary", _user_folder, "holds notes.txt and no manifest.json"),
    ("summary-over-a-model-run", "summary", _model_output, "holds a model run (python -m continuum)"),
    ("compare-over-the-cwd", "compare", _cwd, "'.' is the current directory"),
]


def _snapshot(folder: Path) -> dict:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


@pytest.mark.parametrize("name, command, output, words", OUTPUT_CASES, ids=[c[0] for c in OUTPUT_CASES])
def test_an_output_folder_that_holds_what_the_command_did_not_write_is_refused(tmp_path, capsys, monkeypatch, name,
                                                                             command, output, words):
    (tmp_path / "cwd").mkdir()
    monkeypatch.chdir(tmp_path / "cwd")
    (tmp_path / "input").mkdir()
    path = write_scene_file(tmp_path / "input", DEM, {})
    (tmp_path / "compare").mkdir()
    (tmp_path / "compare" / "summary.csv").write_text("scene,rms_f_L\nd,0.05\n")
    out = output(tmp_path)
    before = _snapshot(tmp_path)
    argv = {"continuum": [str(path), "-o", str(out)], "lammps": [str(path), "-o", str(out)],
            "summary": ["summary", str(tmp_path / "compare"), "-o", str(out)],
            "compare": ["compare", "--model", str(tmp_path / "m"), "--dem", str(tmp_path / "d"), "-o", str(out)]}[command]
    entry = {"continuum": continuum_main, "lammps": lammps_main}.get(command, analysis_main)
    assert_refused(entry(argv), capsys, "<command line>", "-o", words)
    assert _snapshot(tmp_path) == before            # every file as it was, nothing added
    assert [p.name for p in tmp_path.rglob(".*tmp-*")] == []


def test_the_deck_generator_never_writes_over_a_finished_run_and_resumes_it(tiny_lammps_run, tmp_path, capsys):
    """A finished DEM run (hours of LAMMPS) is refused as an output folder, with or without
    --run under another seed; --run with its own scene and seed resumes it: nothing rewritten."""
    import shutil

    run = tmp_path / "run"
    shutil.copytree(tiny_lammps_run.run, run)
    before = _snapshot(run)
    scene_file = str(tiny_lammps_run.scene_file)
    for extra in ([], ["--run", "--seed", "2"], ["--set", "dem.small.t_end=1.5", "--run"]):
        rc = lammps_main([scene_file, "--variant", "small", "-o", str(run), *extra])
        assert_refused(rc, capsys, "<command line>", "-o", "holds a finished DEM run (dem.json complete: true); a "
                       "deck is never written over a run")
        assert _snapshot(run) == before
    assert lammps_main([scene_file, "--variant", "small", "--seed", "1", "-o", str(run), "--run"]) == 0
    assert f"{run} complete" in capsys.readouterr().out
    assert _snapshot(run) == before
    # a run that started and was killed (no dem.json complete) is refused as well
    meta = json.loads((run / "dem.json").read_text())
    (run / "dem.json").write_text(json.dumps({**meta, "complete": False}))
    assert_refused(lammps_main([scene_file, "--variant", "small", "--seed", "2", "-o", str(run)]), capsys,
                   "<command line>", "-o", "holds a started DEM run (its log, frames or restarts)")


def test_set_on_a_small_variant_key_reaches_the_deck(tmp_path, capsys):
    """--set dem.small.t_end=12 sets the duration of the small deck (it was applied after the
    variant was resolved, and the deck kept the variant's t_end)."""
    path = write_scene_file(tmp_path, DEM, {})
    assert lammps_main([str(path), "-o", str(tmp_path / "deck"), "--set", "dem.small.t_end=12"]) == 0
    meta = json.loads((tmp_path / "deck" / "dem.json").read_text())
    assert meta["t_end"] == 12 and meta["end_step"] == round(12 / meta["dt"])
    assert lammps_main([str(path), "-o", str(tmp_path / "deck20")]) == 0      # the scene's own: 20
    meta20 = json.loads((tmp_path / "deck20" / "dem.json").read_text())
    assert meta20["t_end"] == 20 and meta20["end_step"] == round(20 / meta20["dt"]) and meta20["dt"] == meta["dt"]
    # the model at the small variant takes it too
    assert continuum_main([str(path), "-o", str(tmp_path / "model"), "--variant", "small",
                           "--set", "dem.small.t_end=12"]) == 0
    assert json.loads((tmp_path / "model" / "run.json").read_text())["t_end"] == 12


# -- the analysis command line (its top-level wrapper and output checks) --------------------------
def test_analysis_refuses_bad_input(tmp_path, capsys):
    scene_file = write_scene_file(tmp_path, MODEL, {"theta": "steep"})
    (tmp_path / "b").mkdir()
    binary = write_scene_file(tmp_path / "b", MODEL, {})
    (tmp_path / "sh").mkdir()
    shear = write_scene_file(tmp_path / "sh", SHEAR, {})
    folder_tables = tmp_path / "tables"
    (folder_tables / "timeseries.csv").mkdir(parents=True)
    afile = tmp_path / "afile"
    afile.write_text("x")
    model_dir = tmp_path / "model"
    model_dir.mkdir()
    # a previous output of each subcommand (its manifest): refusals leave them as they were
    outs = {kind: sentinel_output(tmp_path, kind, f"out-{kind}") for kind in ("alpha-map", "dem-analysis", "summary",
                                                                             "figures")}
    busy = tmp_path / "busy"
    busy.mkdir()
    (busy / "summary.csv").mkdir()
    cases = [
        (["summary", str(tmp_path / "none"), "-o", str(afile)], "<command line>", "-o", "existing file"),
        (["summary", str(tmp_path / "none"), "-o", str(busy)], "<command line>", "-o",
         "is a folder where the output file summary.csv goes"),
        (["compare", "--model", str(model_dir), "--dem", str(tmp_path / "dem"), "-o", str(model_dir)],
         "<command line>", "-o", "holds the command's input"),
        (["compare", "--model", str(model_dir), "--dem", str(tmp_path / "dem"), "-o", str(tmp_path)],
         "<command line>", "-o", "holds the command's input"),
        (["figures", "--dem", str(model_dir), "-o", str(model_dir)], "<command line>", "-o",
         "holds the command's input"),
        (["alpha-map", "--scene", str(scene_file), "-o", str(outs["alpha-map"])], str(scene_file), "theta", "not of type 'number'"),
        (["alpha-map", "--scene", str(binary), "-o", str(outs["alpha-map"])], None, None, "the map is for ternaries"),
        (["alpha-map", "-o", str(outs["alpha-map"])], None, None, "--scene is required"),
        (["alpha-map", "--scene", str(tmp_path / "none.yaml"), "-o", str(outs["alpha-map"])], str(tmp_path / "none.yaml"),
         "<file>", "cannot read"),
        (["dem", str(tmp_path / "norun"), "--scene", str(scene_file), "-o", str(outs["dem-analysis"])], str(scene_file), "theta",
         "not of type 'number'"),
        (["dem", str(tmp_path / "norun"), "--bin-width", "wide", "-o", str(outs["dem-analysis"])], "<command line>", "--bin-width",
         "must be a number, got 'wide'"),
        (["dem", str(tmp_path / "norun"), "--bin-width", "-0.5", "-o", str(outs["dem-analysis"])], "<command line>",
         "--bin-width", "must be a positive finite number, got -0.5"),
        (["dem", str(tmp_path / "norun"), "--slices", "0", "-o", str(outs["dem-analysis"])], "<command line>",
         "--slices", "must be >= 1, got 0"),
        (["dem", str(tmp_path / "norun"), "--variant", "huge", "-o", str(outs["dem-analysis"])], "<command line>", "--variant",
         "invalid choice"),
        (["dem", str(tmp_path / "norun"), "--variant", "paper", "-o", str(outs["dem-analysis"])], "<command line>",
         "--variant", "picks a case of --scene, and no --scene is given"),
        (["dem", str(tmp_path / "norun"), "--scene", str(binary), "--variant", "small", "-o", str(outs["dem-analysis"])],
         str(binary), "dem", "a model-only scene has no DEM variant"),
        (["dem", str(tmp_path / "norun"), "-o", str(outs["dem-analysis"])], None, None, "norun"),
        (["summary", str(tmp_path / "none"), "-o", str(outs["summary"])], None, None, "summary.csv"),
        (["bogus"], "<command line>", "command", "invalid choice"),
        (["dem", str(tmp_path / "norun")], "<command line>", "python -m analysis dem",
         "the following arguments are required: -o/--output"),
        (["figures", "-o", str(outs["figures"])], None, None, "give --scene or a DEM directory"),
        # a figure option for a figure the call does not draw
        (["figures", "--dem", str(model_dir), "--snapshot-times", "0", "5", "-o", str(outs["figures"])],
         "<command line>", "--snapshot-times", "sets the snapshots of a DEM run, and no --run is given"),
        (["figures", "--dem", str(model_dir), "--slice-width", "2", "-o", str(outs["figures"])],
         "<command line>", "--slice-width", "no --run is given: it would have no effect"),
        (["figures", "--scene", str(binary), "--model-dashed", str(model_dir), "-o", str(outs["figures"])],
         "<command line>", "--model-dashed", "is drawn in the y_com figure of --dem or --model"),
        (["figures", "--scene", str(shear), "--dem", str(model_dir), "-o", str(outs["figures"])],
         "<command line>", "--scene", "s is a shear case: it has none of these figures"),
        # a folder where a table goes
        (["figures", "--scene", str(binary), "--dem", str(folder_tables), "-o", str(outs["figures"])],
         str(folder_tables / "timeseries.csv"), "timeseries.csv", "is a folder, not a table"),
    ]
    for argv, origin, field, words in cases:
        rc = analysis_main(argv)
        err = capsys.readouterr().err
        lines = err.strip().splitlines()
        assert rc == 2 and len(lines) == 1 and "Traceback" not in err, (argv, err)
        if origin is not None:
            assert f"{origin}: {field}: " in lines[0], (argv, lines[0])
        assert words in lines[0], (argv, lines[0])
        for out in outs.values():
            assert_untouched(out)
    assert afile.read_text() == "x" and [p.name for p in busy.iterdir()] == ["summary.csv"]
    assert list(model_dir.iterdir()) == []


#: (id, the damage: (model dir, DEM dir) -> the compare arguments' change, the refused file
#: (relative to tmp_path), field, words of the reason)
COMPARE_CASES = [
    ("dem-nan", "dem/timeseries.csv", "y_com_L", "not a finite number in row 3 of 11 (t = 20.0): nan"),
    ("dem-inf-in-profile", "dem/profiles.csv", "v", "not a finite number in row 2 of 72 (t = 0.0): inf"),
    ("model-f-above-one", "model/profiles.csv", "f_L", "1.000001 in row 1 of 60 (t = 0.0) lies outside [0, 1] beyond "
     "round-off"),
    ("dem-f-below-zero", "dem/profiles.csv", "f_S", "-0.001 in row 1 of 72 (t = 0.0) lies outside [0, 1]"),
    ("model-as-dem", "model", "--dem", "holds a model run (python -m continuum), not DEM tables (python -m analysis dem)"),
    ("dem-as-model", "dem", "--model", "holds DEM tables (python -m analysis dem), not a model run"),
    ("same-folder-twice", "model", "--dem", "is the --model folder too"),
    ("table-is-a-folder", "dem/timeseries.csv", "timeseries.csv", "is a folder, not a table"),
]


def _damaged_compare_inputs(name, tables, tmp_path):
    """A model run and DEM tables (with their marker files), one of them damaged by ``name``;
    returns the --model and --dem folders."""
    model = tables.write(tmp_path / "model", *tables.model())
    (model / "run.json").write_text("{}")
    dem = tables.write(tmp_path / "dem", *tables.dem())
    (dem / "dem_analysis.json").write_text("{}")

    def edit(path, column, row, value):
        table = pd.read_csv(path)
        table.loc[row, column] = value
        table.to_csv(path, index=False)

    if name == "dem-nan":
        edit(dem / "timeseries.csv", "y_com_L", 2, float("nan"))
    elif name == "dem-inf-in-profile":
        edit(dem / "profiles.csv", "v", 1, float("inf"))
    elif name == "model-f-above-one":
        edit(model / "profiles.csv", "f_L", 0, 1.000001)
    elif name == "dem-f-below-zero":
        edit(dem / "profiles.csv", "f_S", 0, -0.001)
    elif name == "model-as-dem":
        dem = model
        model = tables.write(tmp_path / "model2", *tables.model())
    elif name == "dem-as-model":
        model = dem
        dem = tables.write(tmp_path / "dem2", *tables.dem())
        (dem / "dem_analysis.json").write_text("{}")
    elif name == "same-folder-twice":
        dem = model
    elif name == "table-is-a-folder":
        (dem / "timeseries.csv").unlink()
        (dem / "timeseries.csv").mkdir()
    return model, dem


@pytest.mark.parametrize("name, origin, field, words", COMPARE_CASES, ids=[c[0] for c in COMPARE_CASES])
def test_compare_refuses_damaged_tables_and_the_wrong_kind(tables, tmp_path, capsys, name, origin, field, words):
    model, dem = _damaged_compare_inputs(name, tables, tmp_path)
    out = sentinel_output(tmp_path, "compare", "cmp")
    before = _snapshot(tmp_path)
    rc = analysis_main(["compare", "--model", str(model), "--dem", str(dem), "-o", str(out)])
    assert_refused(rc, capsys, str(tmp_path / origin), field, words)
    assert_untouched(out)
    assert _snapshot(tmp_path) == before


def test_summary_refuses_the_same_case_twice_a_damaged_row_and_the_wrong_kind(tables, tmp_path, capsys):
    def compared(name, body):
        folder = tmp_path / name
        folder.mkdir()
        (folder / "summary.csv").write_text(body)
        (folder / "errors.json").write_text("{}")
        return folder

    a = compared("a", "scene,rms_f_L,dem_flow\ntern,0.05,flowing\n")
    b = compared("b", "scene,rms_f_L,dem_flow\ntern,0.07,flowing\n")
    c = compared("c", "scene,rms_f_L,dem_flow\nquat,inf,flowing\n")
    d = compared("d", "scene,rms_f_L,dem_flow\nbin,lots,flowing\n")
    model = tables.write(tmp_path / "model", *tables.model())
    (model / "run.json").write_text("{}")
    out = sentinel_output(tmp_path, "summary", "sum")
    for dirs, origin, field, words in (
            ([a, b], b / "summary.csv", "scene", f"'tern' is compared in {a / 'summary.csv'} too: the same case twice"),
            ([a, c], c / "summary.csv", "rms_f_L", "not a number in row 1: inf"),
            ([d], d / "summary.csv", "rms_f_L", "not a number in row 1: lots"),
            ([a, model], model, "COMPARE_DIR", "holds a model run (python -m continuum), not a comparison")):
        rc = analysis_main(["summary", *map(str, dirs), "-o", str(out)])
        assert_refused(rc, capsys, str(origin), field, words)
        assert_untouched(out)


def test_analysis_output_appears_whole(tmp_path, capsys):
    compared = tmp_path / "compare"
    compared.mkdir()
    (compared / "summary.csv").write_text("scene,rms_f_L,dem_flow\ntern,0.05,flowing\n")
    out = sentinel_output(tmp_path, "summary")
    assert analysis_main(["summary", str(compared), "-o", str(out)]) == 0
    # a previous summary is replaced whole
    assert sorted(p.name for p in out.iterdir()) == ["manifest.json", "summary.csv", "summary.md"]
    assert pd.read_csv(out / "summary.csv")["rms_f_L"].tolist() == [0.05]
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".out.")] == []


# -- snakemake -n: the same refusals at DAG time -------------------------------------------------
SNAKEMAKE_CASES = [
    ("above-window", MODEL, {"theta": 40}, "theta", "above the steady-flow window"),
    ("header-only-table", MODEL, {**init("y,f_L,f_S\n")}, "init.table", "header only"),
    ("fraction-zero", MODEL, {"species": [{"name": "L", "d": 2.0, "fraction": 0.0}, {"name": "S", "d": 1.0, "fraction": 1.0}]},
     "species[0].fraction", "is 0"),
    ("cases-number", MODEL, {"cases": {"a": 3}}, "cases.a", "must be a mapping of overrides"),
    ("overlay-unknown-case", MODEL, {**TWO_CASES, "overlays": [{"name": "p", "cases": ["a", "z"]}]},
     "overlays[0].cases[1]", "no case 'z'"),
    ("overlay-one-case", MODEL, {**TWO_CASES, "overlays": [{"name": "p", "cases": ["b"]}]}, "overlays[0].cases",
     "is too short"),
    ("dump-below-dt", DEM, {"dem": {"contact": {"kn": 2e4}, "sampling": {"dump_interval": 2.5e-4}}},
     "dem.sampling.dump_interval",
     "shorter than the time step"),
    ("base-sphere-wide", DEM, {"dem": {"base_roughness": {"d": 7}}}, "dem.base_roughness.d", "wider than a quarter"),
]


def test_snakemake_dry_run_refuses_what_the_command_lines_refuse(tmp_path, capsys):
    runs = []
    for name, base, changes, field, words in SNAKEMAKE_CASES:
        folder = tmp_path / name
        (folder / "scenes").mkdir(parents=True)
        path = write_scene_file(folder / "scenes", base, changes)
        config = yaml.safe_load((ROOT / "config/config.yaml").read_text())
        config.update(scenes_dir=str(folder / "scenes"), calibration={**config["calibration"], "enabled": False},
                      accuracy={**config["accuracy"], "enabled": False})
        (folder / "config.yaml").write_text(yaml.safe_dump(config))
        cmd = [sys.executable, "-m", "snakemake", "-n", "--cores", "1", "--snakefile", str(ROOT / "Snakefile"),
               "--configfile", str(folder / "config.yaml"), "--directory", str(folder)]
        proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                env={**os.environ, "PYTHONPATH": str(ROOT)})
        runs.append((proc, path, field, words))
    for proc, path, field, words in runs:
        stdout, stderr = proc.communicate(timeout=300)
        refusals = [line for line in stderr.splitlines() if line.startswith("error: ")]
        assert proc.returncode == 2, stderr[-2000:]
        assert len(refusals) == 1 and "Traceback" not in stderr, stderr[-2000:]
        assert refusals[0].startswith(f"error: {path}: {field}: ") and words in refusals[0], refusals[0]
        # the command line refuses it with the same line
        entry = lammps_main if field.startswith("dem.") else continuum_main
        assert entry([str(path), "-o", str(path.parent / "cli")]) == 2
        assert capsys.readouterr().err.strip() == refusals[0]
        assert not (path.parent / "cli").exists() and not (path.parent.parent / "results").exists()


def test_snakemake_reads_nested_config_values_by_their_types_and_refuses_bad_settings(tmp_path):
    """Snakemake hands nested --config values over as strings ({'enabled': 'false'}): they
    are read by the schema's types, so a nested boolean takes effect and a nested number is
    validated as a number; a scenes_dir that does not exist or holds no scene, and a config
    file with a key given twice, stop the DAG with one line."""
    tiny = ROOT / "tests" / "data" / "scenes"
    (tmp_path / "empty").mkdir()
    twice = tmp_path / "twice.yaml"
    twice.write_text((ROOT / "config/config.yaml").read_text() + "dem: true\n")
    line_of_dem = next(k for k, line in enumerate(twice.read_text().splitlines(), 1) if line.startswith("dem:"))
    n_lines = len(twice.read_text().splitlines())
    base = ["scenes_dir=" + str(tiny), "scenes=[tiny-dem]", "accuracy={enabled: false}"]
    runs = {
        "calibration-off": ([*base, "calibration={enabled: false}"], None),
        "calibration-on": ([*base, f"calibration={{enabled: true, scenes_dir: {ROOT / 'config/calibration'}}}"], None),
        "calibration-nowhere": ([*base, "calibration={enabled: true, scenes_dir: nowhere}"], None),
        "angles-5": ([*base, f"calibration={{min_steady_angles: 5, scenes_dir: {ROOT / 'config/calibration'}}}"],
                     None),
        "angles-3": ([*base, "calibration={min_steady_angles: 3}"], None),
        "no-scenes-dir": (["scenes_dir=" + str(tmp_path / "nosuchdir")], None),
        "empty-scenes-dir": (["scenes_dir=" + str(tmp_path / "empty")], None),
        "key-twice": (base, twice),
    }
    procs = {}
    for name, (config, configfile) in runs.items():
        work = tmp_path / name
        work.mkdir()
        cmd = [sys.executable, "-m", "snakemake", "-n", "--cores", "1", "--snakefile", str(ROOT / "Snakefile"),
               "--configfile", str(configfile or ROOT / "config/config.yaml"), "--directory", str(work),
               "--config", *config]
        procs[name] = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                       env={**os.environ, "PYTHONPATH": str(ROOT)})
    result = {name: (proc.wait(timeout=300), proc.stdout.read() + proc.stderr.read()) for name, proc in procs.items()}
    rc, text = result["calibration-off"]
    assert rc == 0 and "dem_run " in text and "calibration_rheology" not in text, text[-3000:]
    rc, text = result["calibration-on"]
    assert rc == 0 and "calibration_rheology" in text, text[-3000:]
    assert result["angles-5"][0] == 0, result["angles-5"][1][-3000:]
    rc, text = result["angles-3"]                 # the string '3' read as the number 3, then validated
    assert rc != 0 and "3 is less than the minimum of 4" in text, text[-3000:]
    for name, words in (("no-scenes-dir", f"error: config: scenes_dir: '{tmp_path / 'nosuchdir'}' does not exist"),
                        ("empty-scenes-dir", f"error: config: scenes_dir: '{tmp_path / 'empty'}' holds no scene "
                                             "file (*.yaml)"),
                        ("calibration-nowhere", "error: config: calibration.scenes_dir: 'nowhere' does not exist"),
                        ("key-twice", f"error: {twice}: dem: given twice, at lines {line_of_dem} and {n_lines}")):
        rc, text = result[name]
        refusals = [line for line in text.splitlines() if line.startswith("error: ")]
        assert rc == 2 and refusals and refusals[0].startswith(words) and "Traceback" not in text, text[-3000:]


# -- real processes: exit code 2, one line, no traceback; an internal error keeps its traceback --
def test_real_processes_exit_2_with_one_line(tmp_path):
    good = write_scene_file(tmp_path, MODEL, {})
    dem = tmp_path / "dem"
    dem.mkdir()
    dem_scene = write_scene_file(dem, DEM, {})
    commands = [
        (["continuum", str(good), "-o", str(tmp_path / "o1"), "--set", "theta=[1"], "--set theta: not valid YAML"),
        (["continuum", str(good), "-o", str(tmp_path / "o2"), "--set", "output.timeseries_dt=1e-7"],
         "output.timeseries_dt: "),
        (["lammps_inputs", str(dem_scene), "-o", str(tmp_path / "o3"), "--seed", "-1"], "--seed: must be >= 1"),
        (["lammps_inputs", str(dem_scene), "-o", str(tmp_path / "o4"), "--lmp", "/nonexistent/lmp"],
         "--lmp: no LAMMPS executable"),
        (["analysis", "summary", str(tmp_path), "-o", str(good)], "-o: "),
        # the issue's: a model run into the folder of the user's DEM scene, a deck over the model's scene
        (["continuum", str(good), "-o", str(dem)], f"-o: '{dem}' holds scene.yaml and no manifest.json"),
        (["lammps_inputs", str(dem_scene), "-o", str(tmp_path)], f"-o: '{tmp_path}' is the current directory"),
    ]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    procs = [(subprocess.Popen([sys.executable, "-m", *argv], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True, env=env, cwd=tmp_path), words) for argv, words in commands]
    for proc, words in procs:
        _, err = proc.communicate(timeout=120)
        assert proc.returncode == 2 and len(err.strip().splitlines()) == 1 and words in err, err
        assert "Traceback" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["dem", "scene.yaml"]


# -- the valid extremes --------------------------------------------------------------------------
TEN = [{"name": f"s{k}", "d": 1.0 + k * 2.0 / 9, "fraction": 0.1} for k in range(10)]
EXTREMES = [
    ("one-species", {"species": [{"name": "S", "d": 1.0, "fraction": 1.0}]}, None),
    ("ten-species", {"species": TEN}, None),
    ("ratio-10", {"species": [{"name": "L", "d": 10.0, "fraction": 0.5}, {"name": "S", "d": 1.0, "fraction": 0.5}],
                  "depth": 40}, None),
    # written as 1e-6 (a string to YAML 1.1): read as the number
    ("fraction-1e-6", {}, ("{name: L, d: 2.0, fraction: 0.5}", "{name: L, d: 2.0, fraction: 1e-6}",
                           "{name: S, d: 1.0, fraction: 0.5}", "{name: S, d: 1.0, fraction: 0.999999}")),
    ("depth-1e4", {"depth": 10000.0}, ("depth: 10000.0", "depth: 1e4")),
]


@pytest.mark.parametrize("name, changes, text", EXTREMES, ids=[e[0] for e in EXTREMES])
def test_valid_extremes_finish_bounded_without_nan(tmp_path, capsys, name, changes, text):
    data = deep_merge(MODEL, {**changes, "t_end": 20, "model": {"numerics": {"cells": 24}}})
    body = yaml.safe_dump(data, sort_keys=False, default_flow_style=None)
    if text is not None:
        for old, new in zip(text[::2], text[1::2]):
            assert old in body
            body = body.replace(old, new, 1)
    path = tmp_path / "scene.yaml"
    path.write_text(body)
    out = tmp_path / "out"
    assert continuum_main([str(path), "-o", str(out)]) == 0, capsys.readouterr().err
    ts, prof = pd.read_csv(out / "timeseries.csv"), pd.read_csv(out / "profiles.csv")
    assert not ts.isna().any().any() and not prof.isna().any().any()
    f = prof[[c for c in prof if c.startswith("f_")]].to_numpy()
    assert f.min() >= -1e-7 and f.max() <= 1 + 1e-7
    run = json.loads((out / "run.json").read_text())
    assert run["sum_f_error"] < 1e-12 and run["inventory_error"] < 1e-12
    written = yaml.safe_load((out / "scene.yaml").read_text())
    if name == "fraction-1e-6":
        assert written["species"][0]["fraction"] == 1e-6
    if name == "depth-1e4":
        assert written["depth"] == 1e4 and ts["h"].iloc[0] > 1e4


def test_init_table_inventory_renormalised_only_when_asked(tmp_path, capsys):
    """A table holding 0.6 : 0.4 where the scene asks 0.5 : 0.5 is refused, or rescaled (and said so)."""
    path = write_scene_file(tmp_path, MODEL, {**init(table(OFF_ROWS), inventory="renormalise"), "t_end": 2})
    out = tmp_path / "out"
    assert continuum_main([str(path), "-o", str(out)]) == 0
    assert "init.table renormalised to the scene's fractions (L 0.5, S 0.5); it held L 0.6, S 0.4" in capsys.readouterr().err
    prof = pd.read_csv(out / "profiles.csv")
    first = prof[prof["t"] == prof["t"].min()]
    assert abs(first["f_L"].mean() - 0.5) < 0.02 and first["f_L"].std() < 1e-9    # rescaled uniformly
    run = json.loads((out / "run.json").read_text())
    assert run["inventory_error"] < 1e-12
    # a layered table within the tolerance runs as given, from the rows at its time
    rows = [(t, *r) for t in (0.0, 1.0) for r in (LAYERED if t == 1.0 else GOOD_ROWS)]
    path = write_scene_file(tmp_path, MODEL, {**init(table(rows, ("t", "y", "f_L", "f_S")), time=1.0), "t_end": 3})
    assert continuum_main([str(path), "-o", str(out)]) == 0
    prof = pd.read_csv(out / "profiles.csv")
    first = prof[prof["t"] == prof["t"].min()]
    assert first["t"].iloc[0] == 1.0
    assert first["f_L"].iloc[-1] > 0.99 and first["f_L"].iloc[0] < 0.01       # large on top, as the t = 1 rows
