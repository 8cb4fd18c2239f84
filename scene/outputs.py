"""Output folders written all or nothing, and never over what the tool did not write.

A command writes into a temporary sibling folder and renames it into place when complete:
a failure leaves the previous output (or nothing), never a half-written folder. The folder
it writes carries a manifest (:data:`MANIFEST`, the one owner of its format: the kind of
output and the entries written), and an existing folder is replaced only when its manifest
says it holds nothing but a previous output of the same kind. Anything else (the command's
own input, a user's file, another kind of output, the current directory) is refused before
any work, with one line naming the folder and what it holds.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import tempfile
from pathlib import Path
from typing import Iterable, Iterator

from .errors import SceneError

#: origin of refusals about command-line arguments
COMMAND_LINE = "<command line>"


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


#: the manifest of an output folder: ``{"kind": ..., "written_by": ..., "entries": [...]}``
MANIFEST = "manifest.json"

#: the kinds of output folder, as a refusal names them (the key is the manifest's ``kind``)
OUTPUT_KINDS = {
    "model": "a model run (python -m continuum)",
    "dem-deck": "a DEM deck (python -m lammps_inputs)",
    "shear-deck": "a plane-shear deck (python -m lammps_inputs)",
    "dem-analysis": "DEM tables (python -m analysis dem)",
    "compare": "a comparison (python -m analysis compare)",
    "summary": "a summary (python -m analysis summary)",
    "figures": "figures (python -m analysis figures)",
    "alpha-map": "an alpha map (python -m analysis alpha-map)",
    "scale-record": "a recorded DEM scale study (scripts/record_scale_study.py)",
}

#: files that say what a folder without a manifest holds (written by the workflow's scripts
#: before manifests, or by the library functions they call)
KIND_MARKERS = (("run.json", "model"), ("dem_analysis.json", "dem-analysis"), ("errors.json", "compare"),
                ("summary.md", "summary"))


def write_manifest(folder: str | Path, kind: str, entries: Iterable[str] | None = None) -> Path:
    """Write ``folder``'s manifest: output ``kind`` and its ``entries`` (default: every entry
    of the folder, top level). Returns the manifest's path."""
    if kind not in OUTPUT_KINDS:
        raise ValueError(f"unknown output kind {kind!r} (one of {sorted(OUTPUT_KINDS)})")
    folder = Path(folder)
    if entries is None:
        entries = [p.name for p in folder.iterdir()]
    body = {"kind": kind, "written_by": OUTPUT_KINDS[kind], "entries": sorted(set(entries) - {MANIFEST})}
    path = folder / MANIFEST
    with atomic_output_file(path) as tmp:
        tmp.write_text(json.dumps(body, indent=1) + "\n")
    return path


def read_manifest(folder: str | Path) -> dict | None:
    """``folder``'s manifest (``kind``, ``entries``), or None when it has none or a garbled one."""
    try:
        body = json.loads((Path(folder) / MANIFEST).read_text())
    except (OSError, ValueError):
        return None
    if (not isinstance(body, dict) or body.get("kind") not in OUTPUT_KINDS
            or not isinstance(body.get("entries"), list)):
        return None
    return body


def output_kind(folder: str | Path) -> str | None:
    """What kind of output ``folder`` holds: its manifest's kind, else that of a marker file
    (:data:`KIND_MARKERS`), else None."""
    manifest = read_manifest(folder)
    if manifest is not None:
        return manifest["kind"]
    for marker, kind in KIND_MARKERS:
        if (Path(folder) / marker).is_file():
            return kind
    return None


def _listing(names: Iterable[str], limit: int = 3) -> str:
    names = sorted(names)
    shown = ", ".join(names[:limit])
    return shown + (f" and {len(names) - limit} more" if len(names) > limit else "")


def _is_within(inner: Path, outer: Path) -> bool:
    return inner == outer or outer in inner.parents


def check_output_dir(path: str | Path, names: Iterable[str] = (), field: str = "-o", kind: str | None = None,
                     inputs: Iterable[str | Path] = ()) -> Path:
    """Refuse, before any work, an output folder that cannot receive ``names`` or that holds
    anything but a previous output of ``kind``.

    Parameters
    ----------
    path : path
        The output folder (need not exist).
    names : iterable of str
        Files the command writes into it (relative paths).
    field : str
        The option that gave the path, named in the refusal.
    kind : str, optional
        The kind of output (:data:`OUTPUT_KINDS`) the command writes. Given, an existing
        folder must be empty or hold, by its manifest, a previous output of this kind and no
        entry beside it; it must not be (or hold) the current directory or an input.
    inputs : iterable of path
        Files and folders the command reads: the output folder must not be or hold one.

    Raises
    ------
    SceneError
        The path is an existing file, one of ``names`` exists there as a folder, the parent
        cannot hold the folder, or (``kind``) the folder holds what the command did not write.
    """
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise SceneError(COMMAND_LINE, field, f"'{path}' is an existing file, not a folder")
    target = path.resolve()
    if _is_within(Path.cwd().resolve(), target):
        what = "is" if Path.cwd().resolve() == target else "holds"
        raise SceneError(COMMAND_LINE, field, f"'{path}' {what} the current directory: an output folder is "
                         "replaced whole; give a new folder")
    for source in inputs:
        if _is_within(Path(source).resolve(), target):
            raise SceneError(COMMAND_LINE, field, f"'{path}' holds the command's input '{source}': an output "
                             "folder is replaced whole; give another folder")
    for name in names:
        target = path / name
        if target.is_dir():
            raise SceneError(COMMAND_LINE, field, f"'{target}' is a folder where the output file {name} goes")
    parent = path.resolve().parent
    ancestor = parent
    while not ancestor.exists():
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise SceneError(COMMAND_LINE, field, f"'{ancestor}' is a file, so '{path}' cannot be made")
    if not os.access(ancestor, os.W_OK):
        raise SceneError(COMMAND_LINE, field, f"cannot write into '{ancestor}'")
    if kind is not None and path.is_dir():
        _check_previous_output(path, kind, field)
    return path


def _check_previous_output(path: Path, kind: str, field: str) -> None:
    """Refuse a folder holding anything but a previous output of ``kind`` (by its manifest)."""
    entries = [p.name for p in path.iterdir()]
    if not entries:
        return
    manifest = read_manifest(path)
    if manifest is None:
        raise SceneError(COMMAND_LINE, field, f"'{path}' holds {_listing(entries)} and no {MANIFEST}: not an "
                         f"output of this command, and an output folder is replaced whole; give an empty or new "
                         "folder")
    if manifest["kind"] != kind:
        raise SceneError(COMMAND_LINE, field, f"'{path}' holds {OUTPUT_KINDS[manifest['kind']]} ({MANIFEST}), "
                         f"not {OUTPUT_KINDS[kind]}; give another folder")
    extra = set(entries) - set(manifest["entries"]) - {MANIFEST}
    if extra:
        raise SceneError(COMMAND_LINE, field, f"'{path}' holds {_listing(extra)} beside its previous output "
                         f"(not in its {MANIFEST}), and an output folder is replaced whole; move them or give "
                         "another folder")


@contextlib.contextmanager
def atomic_output_dir(path: str | Path, kind: str | None = None) -> Iterator[Path]:
    """Yield a temporary sibling of ``path`` to write into; rename it to ``path`` on success.

    On an exception the temporary folder is removed and ``path`` is left as it was. On
    success the previous folder is replaced whole; with ``kind`` the new folder gets its
    manifest (:func:`write_manifest`) listing what was written. Call :func:`check_output_dir`
    with the same ``kind`` first: it refuses a folder that is not a previous output.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{path.name}.tmp-", dir=path.parent))
    os.chmod(tmp, 0o777 & ~_umask())          # mkdtemp makes it private; a plain mkdir would not
    try:
        yield tmp
        if kind is not None:
            write_manifest(tmp, kind)
        if path.is_dir():
            old = Path(tempfile.mkdtemp(prefix=f".{path.name}.old-", dir=path.parent))
            os.replace(path, old / path.name)
            os.replace(tmp, path)
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.replace(tmp, path)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


@contextlib.contextmanager
def atomic_output_file(path: str | Path) -> Iterator[Path]:
    """Yield a temporary sibling file of ``path``; rename it onto ``path`` on success (removed on failure)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, name = tempfile.mkstemp(prefix=f".{path.name}.tmp-", dir=path.parent)
    os.close(fd)
    tmp = Path(name)
    os.chmod(tmp, 0o666 & ~_umask())
    try:
        yield tmp
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
