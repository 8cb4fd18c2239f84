"""Output folders written all or nothing: one helper every command line and workflow script uses.

A command writes into a temporary sibling folder and renames it into place when complete:
a failure leaves the previous output (or nothing), never a half-written folder. An output
path that cannot become a folder of those files is refused before any work.
"""

from __future__ import annotations

import contextlib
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


def check_output_dir(path: str | Path, names: Iterable[str] = (), field: str = "-o") -> Path:
    """Refuse, before any work, an output folder that cannot receive ``names``.

    Parameters
    ----------
    path : path
        The output folder (need not exist).
    names : iterable of str
        Files the command writes into it (relative paths).
    field : str
        The option that gave the path, named in the refusal.

    Raises
    ------
    SceneError
        The path is an existing file, one of ``names`` exists there as a folder, or the
        parent cannot hold the folder.
    """
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise SceneError(COMMAND_LINE, field, f"'{path}' is an existing file, not a folder")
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
    return path


@contextlib.contextmanager
def atomic_output_dir(path: str | Path) -> Iterator[Path]:
    """Yield a temporary sibling of ``path`` to write into; rename it to ``path`` on success.

    On an exception the temporary folder is removed and ``path`` is left as it was. On
    success the previous folder is replaced whole.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{path.name}.tmp-", dir=path.parent))
    os.chmod(tmp, 0o777 & ~_umask())          # mkdtemp makes it private; a plain mkdir would not
    try:
        yield tmp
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
