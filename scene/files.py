"""Scene files: reading one (its cases, overlays and comparisons), picking a case, applying
overrides (``--set``, a workflow case's changes) and writing a resolved scene."""

from __future__ import annotations

import contextlib
import copy
import dataclasses
import re
from pathlib import Path
from typing import Any, Iterable, Iterator, Mapping

import yaml

from .case import Scene, resolve_mapping
from .errors import SceneError
from .outputs import COMMAND_LINE, atomic_output_file
from .schema import FILE_FIELDS, _file_fields_schema, validate_with_defaults
from .yamlio import YamlError, parse_yaml, read_yaml


def deep_merge(base: Mapping[str, Any], overrides: Mapping[str, Any]) -> dict[str, Any]:
    """Recursive dict merge; ``overrides`` wins, lists are replaced whole."""
    out = copy.deepcopy(dict(base))
    for key, value in overrides.items():
        if isinstance(value, Mapping) and isinstance(out.get(key), Mapping):
            out[key] = deep_merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def parse_overrides(items: Iterable[str]) -> dict[str, Any]:
    """``["model.mu_s=0.4", "theta=27"]`` -> nested mapping (values parsed as YAML, ``2e4`` a number)."""
    result: dict[str, Any] = {}
    for item in items:
        if "=" not in item:
            raise SceneError("<command line>", f"--set {item}", "an override must read KEY=VALUE, e.g. model.mu_s=0.38")
        key, raw = item.split("=", 1)
        parts = key.strip().split(".")
        if not all(p.strip() for p in parts):
            raise SceneError("<command line>", f"--set {item}", "the key must be a dotted field name, e.g. model.mu_s")
        try:
            value = parse_yaml(raw)
        except YamlError as exc:
            inner = "" if exc.field == "<file>" else f" ({exc.field})"
            raise SceneError("<command line>", f"--set {key.strip()}", exc.reason + inner) from None
        node = result
        for depth, part in enumerate(parts[:-1]):
            node = node.setdefault(part, {})
            if not isinstance(node, dict):
                raise SceneError("<command line>", f"--set {key.strip()}",
                                 f"{'.'.join(parts[:depth + 1])} is set to a value by another --set")
        if isinstance(node.get(parts[-1]), dict) and not isinstance(value, dict):
            raise SceneError("<command line>", f"--set {key.strip()}", "its fields are set by another --set")
        node[parts[-1]] = value
    return result


@dataclasses.dataclass(frozen=True)
class Overlay:
    """Two cases of a scene file drawn together (``overlays`` in the scene schema).

    ``name`` is ``<file name>-<overlay name>`` (as a case's), ``cases`` the two case names
    (first: lines, second: symbols), ``legend`` their labels.
    """

    name: str
    cases: tuple[str, str]
    legend: tuple[str, str]


@dataclasses.dataclass(frozen=True)
class SceneFile:
    """A scene file resolved: its cases, and what it asks to be drawn and compared beyond them.

    ``overlays``: the :class:`Overlay` pairs (in the file's order); ``compare``: the file's
    ``compare`` mapping, defaults filled (``phi_composition``: bool).
    """

    path: Path
    scenes: tuple[Scene, ...]
    overlays: tuple[Overlay, ...] = ()
    compare: Mapping[str, Any] = dataclasses.field(default_factory=dict)


def read_scene_file(path: str | Path, overrides: Mapping[str, Any] | None = None) -> list[Scene]:
    """All cases of a scene file, resolved (:func:`read_scene_document` without its file fields)."""
    return list(read_scene_document(path, overrides).scenes)


def read_scene_document(path: str | Path, overrides: Mapping[str, Any] | None = None) -> SceneFile:
    """A scene file: all its cases, resolved, and its own fields (overlays, comparisons), checked.

    ``overrides`` apply to every case. A refusal inside a case names the case's field
    (``cases.<key>.<field>``) when the case sets it, else the file's own field; a refusal of
    an overlay names it by position (``overlays[0].cases[1]``).
    """
    path = Path(path)
    origin = str(path)
    if path.is_dir():
        raise SceneError(origin, "<file>", "is a folder, not a scene file")
    try:
        raw = read_yaml(path)
    except YamlError as exc:
        raise SceneError(origin, exc.field, exc.reason) from None
    if not isinstance(raw, dict):
        raise SceneError(origin, "<top>", f"a scene file must be a mapping, got {type(raw).__name__}"
                                          + (" (the file is empty)" if raw is None else ""))
    own = validate_with_defaults({key: raw.pop(key) for key in FILE_FIELDS if key in raw}, origin,
                                 _file_fields_schema())
    cases = raw.pop("cases", None)
    if cases is not None and not isinstance(cases, dict):
        raise SceneError(origin, "cases", "must map a case key to its overrides")
    for key, case in (cases or {}).items():
        if not isinstance(case, dict):
            raise SceneError(origin, f"cases.{key}", f"must be a mapping of overrides, got {case!r}")
        if "name" in case or "cases" in case:
            raise SceneError(origin, f"cases.{key}.{'name' if 'name' in case else 'cases'}",
                             "a case takes its name from the file's name and its key, and holds no cases")
        for field in FILE_FIELDS:
            if field in case:
                raise SceneError(origin, f"cases.{key}.{field}",
                                 "a field of the scene file (it relates the file's cases), not of one case")
    if not cases:
        scenes = [resolve_mapping(_with_overrides(raw, overrides), origin, base_dir=path.parent)]
    else:
        scenes = []
        for key, case in cases.items():
            merged = _with_overrides(deep_merge(raw, {**case, "name": f"{raw.get('name', path.stem)}-{key}"}),
                                     overrides)
            try:
                scenes.append(resolve_mapping(merged, origin, base_dir=path.parent))
            except SceneError as exc:
                top = exc.field.split(".")[0].split("[")[0]
                if top in case and not (overrides and top in overrides):
                    raise SceneError(origin, f"cases.{key}.{exc.field}", exc.reason) from None
                raise SceneError(origin, exc.field, f"{exc.reason} (in case {key})") from None
    prefix = raw.get("name", path.stem)
    by_key = {key: sc for key, sc in zip(cases or {}, scenes)}
    overlays = _check_overlays(own["overlays"], by_key, prefix, origin)
    _check_compare(own["compare"], scenes, origin)
    return SceneFile(path=path, scenes=tuple(scenes), overlays=overlays, compare=own["compare"])


def _with_overrides(data: Mapping[str, Any], overrides: Mapping[str, Any] | None) -> dict[str, Any]:
    """``data`` with ``overrides`` merged; an override that shortens the run (``t_end``) and
    gives no profile times keeps the file's that it reaches (a shorter run of the scene, as a
    variant is), while profile times the overrides give are the user's, checked as given."""
    merged = deep_merge(data, overrides or {})
    shortens = "t_end" in (overrides or {}) and "profile_times" not in ((overrides or {}).get("output") or {})
    times = (merged.get("output") or {}).get("profile_times") if isinstance(merged.get("output"), Mapping) else None
    if shortens and isinstance(times, list) and isinstance(merged["t_end"], (int, float)):
        merged["output"]["profile_times"] = [t for t in times if not isinstance(t, (int, float)) or t <= merged["t_end"]]
    return merged


def _check_overlays(items: list, by_key: Mapping[str, Scene], prefix: str, origin: str) -> tuple[Overlay, ...]:
    """The file's overlays as :class:`Overlay` pairs; refuses an overlay the file cannot draw."""
    if items and not by_key:
        raise SceneError(origin, "overlays", "a file without cases has no two cases to overlay")
    overlays, names = [], set()
    for k, item in enumerate(items):
        where = f"overlays[{k}]"
        if item["name"] in names:
            raise SceneError(origin, f"{where}.name", f"'{item['name']}' names another overlay of this file too")
        names.add(item["name"])
        for j, key in enumerate(item["cases"]):
            if key not in by_key:
                raise SceneError(origin, f"{where}.cases[{j}]",
                                 f"no case '{key}' in this file (its cases: {', '.join(by_key)})")
            if by_key[key].kind != "chute":
                raise SceneError(origin, f"{where}.cases[{j}]",
                                 f"case '{key}' is an {by_key[key].kind} case: an overlay draws two chute runs")
        first, second = (by_key[key] for key in item["cases"])
        if first is second:
            raise SceneError(origin, f"{where}.cases[1]", "the same case as cases[0]: an overlay draws two cases")
        overlays.append(Overlay(name=f"{prefix}-{item['name']}", cases=(first.name, second.name),
                                legend=tuple(item.get("legend", item["cases"]))))
    return tuple(overlays)


def _check_compare(compare: Mapping[str, Any], scenes: list[Scene], origin: str) -> None:
    """Refuses a comparison the file's cases cannot have (the composition model of a DEM case)."""
    if not compare["phi_composition"]:
        return
    dem = [sc for sc in scenes if sc.has_dem]
    if not dem:
        raise SceneError(origin, "compare.phi_composition", "the file has no DEM case to compare with the model")
    for sc in dem:
        try:
            sc.with_changes(model={**sc.model, "phi_composition": True})
        except SceneError as exc:
            raise SceneError(origin, "compare.phi_composition",
                             f"case {sc.name} cannot run with model.phi_composition: {exc.reason}") from None


def load_scene(source: str | Path | Mapping[str, Any], case: str | None = None,
               overrides: Mapping[str, Any] | None = None) -> Scene:
    """One resolved case from a file (``case``: its name, needed when the file has several) or a mapping."""
    if isinstance(source, Mapping):
        return resolve_mapping(deep_merge(source, overrides or {}))
    scenes = read_scene_file(source, overrides)
    if case is None:
        if len(scenes) > 1:
            names = ", ".join(s.name for s in scenes)
            raise SceneError(str(source), "cases", f"file holds several cases ({names}); name one")
        return scenes[0]
    for s in scenes:
        if s.name == case or s.name.endswith(f"-{case}"):
            return s
    raise SceneError(str(source), "cases", f"no case '{case}'")


def load_case(path: str | Path, case: str, variant: str | None = None,
              changes: Mapping[str, Any] | None = None) -> Scene:
    """A workflow case: ``case`` of the scene file at ``path``, at a DEM ``variant`` if given,
    with ``changes`` (top-level fields, merged into the scene's own) on top, re-validated.

    ``changes`` derive a case from a scene (accuracy: a second seed, a larger box, a shorter
    run; a command line's ``--set``). Changes of the small variant itself (``dem.small``) are
    made before the variant is taken, so that they reach it; every other change is made on
    top of the variant (``t_end`` is the run's, whatever the variant says).
    """
    changes = dict(changes or {})
    small = (changes.get("dem") or {}).get("small") if isinstance(changes.get("dem"), Mapping) else None
    sc = load_scene(path, case=case, overrides={"dem": {"small": small}} if small is not None else None)
    if variant:
        sc = sc.at_variant(variant)
    if changes:
        merged = deep_merge(sc.data, changes)
        sc = sc.with_changes(**{key: merged[key] for key in changes})
    return sc


def _leaves(tree: Mapping[str, Any], prefix: str = "") -> Iterator[tuple[str, Any]]:
    """``(dotted key, value)`` of every leaf of a nested mapping of overrides."""
    for key, value in tree.items():
        here = f"{prefix}.{key}" if prefix else str(key)
        if isinstance(value, Mapping) and value:
            yield from _leaves(value, here)
        else:
            yield here, value


def _set_key_of(field: str, overrides: Mapping[str, Any]) -> str | None:
    """The ``--set`` key a refused ``field`` lies in (the key itself or a field under it), or None."""
    for key, _ in _leaves(overrides):
        if field == key or field.startswith((f"{key}.", f"{key}[")):
            return key
    return None


@contextlib.contextmanager
def overrides_named(overrides: Mapping[str, Any]) -> Iterator[None]:
    """Name the command line, not the scene file, in a refusal of a field a ``--set`` gave:
    ``<command line>: --set theta: ...``; the scene file named it before, wrongly."""
    try:
        yield
    except SceneError as exc:
        if exc.origin == COMMAND_LINE:
            raise
        if _set_key_of(exc.field, overrides) is not None:
            raise SceneError(COMMAND_LINE, f"--set {exc.field}", exc.reason) from None
        # a file's field refused against a value the command line set: say where that came from
        named = [key for key, _ in _leaves(overrides) if re.search(rf"(?<![\w.]){re.escape(key)}(?![\w.])", exc.reason)]
        if not named:
            raise
        raise SceneError(exc.origin, exc.field, f"{exc.reason} ({', '.join(named)}: <command line> --set)") from None


def check_overrides_applied(scene: Scene, overrides: Mapping[str, Any]) -> None:
    """Refuse a ``--set`` that the resolved ``scene`` does not carry: a key the run does not
    use (``dem.small`` away from the small variant) or a value the variant dropped or replaced
    (profile times beyond its t_end): every option takes effect or is refused.

    Raises
    ------
    SceneError
        Naming ``<command line>: --set KEY`` and what became of it.
    """
    for key, value in _leaves(overrides):
        if key.startswith("dem.small") and scene.variant != "small":
            at = f"the {scene.variant} variant" if scene.variant else "no DEM variant (give --variant small)"
            raise SceneError(COMMAND_LINE, f"--set {key}", f"dem.small is the small DEM variant's, and this run "
                             f"is at {at}: it would have no effect")
        node: Any = scene.data
        for part in key.split("."):
            if not isinstance(node, Mapping) or part not in node:
                raise SceneError(COMMAND_LINE, f"--set {key}", "resolves to no field of the scene: it would "
                                 "have no effect")
            node = node[part]
        if isinstance(value, (str, Mapping)) or (isinstance(value, list) and any(isinstance(v, Mapping) for v in value)):
            continue                    # paths are resolved (init.table), mappings filled with defaults
        if node != value:
            raise SceneError(COMMAND_LINE, f"--set {key}", f"{value!r} cannot be honoured: the run "
                             f"{'at the ' + scene.variant + ' variant ' if scene.variant else ''}has {node!r}")


def write_scene(scene: Scene, path: str | Path) -> None:
    """Write the resolved scene (all defaults, parameter values and provenance) as YAML, all or nothing."""
    with atomic_output_file(path) as tmp, open(tmp, "w") as fh:
        yaml.safe_dump(scene.to_dict(), fh, sort_keys=False)
