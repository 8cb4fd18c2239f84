"""The particle dumps of a DEM run directory: their file names and columns, and their reader.

One owner for what the deck writes and the analysis reads (docs/INTERFACES.md, "DEM run
directory"): the dump directory and file-name pattern ``dump/flow.<timestep>[.gz]``
(:func:`dump_pattern`, :func:`dump_step`, :func:`dump_files`), the columns
(:func:`dump_columns`), and the streaming reader of LAMMPS ``dump custom`` text files,
plain or gzipped (:func:`iter_frames`, :func:`iter_run_frames`, :func:`read_frame`).
It sits in ``scene`` because both ``lammps_inputs`` and ``analysis`` use it and neither
may import the other.

A file is read frame by frame: only one frame's atoms (and a few MB of buffered text) are
in memory at a time. The ATOMS block of a frame is located with one byte search for the
next ``ITEM:`` and parsed in one call of pandas' C tokenizer, never line by line in Python.
Gzipped files are inflated with libdeflate when the system has it (about twice as fast as
zlib; a per-frame file is then inflated whole) and stream through zlib otherwise.

Every defect (bad header, missing column, short or non-numeric atom line, truncated file or
compressed stream) raises :class:`DumpError` (a :class:`scene.SceneError`), whose message
names the file and the frame.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import dataclasses
import functools
import io
import re
import struct
import warnings
import zlib
from pathlib import Path
from typing import Iterator, Sequence

import numpy as np
import pandas as pd

from .errors import SceneError

#: Directory of the particle dumps inside a run directory.
DUMP_DIR = "dump"
#: File-name stem of the particle dumps: ``flow.<timestep>`` or ``flow.<timestep>.gz``.
DUMP_STEM = "flow"
#: Particle columns of every dump, in the order the deck writes them.
DUMP_COLUMNS = ("id", "type", "radius", "x", "y", "z", "vx", "vy", "vz")
#: Marker LAMMPS writes after the last step of a run: ``finished step <N> time <t>``.
FINISHED_FILE = "finished.txt"
#: Per-atom virial stress x volume (xx, yy, zz, xy) appended with ``dem.sampling.stress``.
STRESS_COLUMNS = ("c_satom[1]", "c_satom[2]", "c_satom[3]", "c_satom[4]")
_DUMP_NAME = re.compile(rf"^{DUMP_STEM}\.(\d+)(\.gz)?$")

#: Compressed files up to this size are inflated in one libdeflate call; larger ones stream.
WHOLE_FILE_LIMIT = 64 << 20
#: Bytes read (or inflated) per refill when streaming.
CHUNK = 1 << 22


def dump_columns(stress: bool) -> tuple[str, ...]:
    """Columns of the particle dumps: the particle columns, and the stress ones when asked."""
    return DUMP_COLUMNS + (STRESS_COLUMNS if stress else ())


def dump_pattern(gz: bool) -> str:
    """The deck's ``dump`` file argument, relative to the run directory (``*`` = timestep)."""
    return f"{DUMP_DIR}/{DUMP_STEM}.*" + (".gz" if gz else "")


def dump_step(path: str | Path) -> int | None:
    """Timestep in a dump file's name (``flow.<timestep>[.gz]``); None for any other name."""
    m = _DUMP_NAME.match(Path(path).name)
    return int(m.group(1)) if m else None


def dump_files(run_dir: str | Path) -> list[tuple[int, Path]]:
    """Dump files of a run directory as ``(timestep, path)``, by timestep (then name).

    Only names of the pattern count; a plain and a gzipped file of one step both appear
    (the caller decides: the analysis refuses such a pair).
    """
    found = [(dump_step(p), p) for p in (Path(run_dir) / DUMP_DIR).glob(f"{DUMP_STEM}.*") if p.is_file()]
    return sorted(((s, p) for s, p in found if s is not None), key=lambda sp: (sp[0], sp[1].name))


class DumpError(SceneError):
    """A dump file that cannot be read; names the file, the frame (0-based) and the reason."""

    def __init__(self, path: str | Path, frame: int | None, reason: str, timestep: int | None = None):
        self.path, self.frame, self.timestep = str(path), frame, timestep
        where = "file" if frame is None else f"frame {frame}" + ("" if timestep is None else f" (timestep {timestep})")
        super().__init__(str(path), where, reason)


@dataclasses.dataclass(frozen=True)
class Frame:
    """One dump snapshot.

    Attributes
    ----------
    timestep : int
        LAMMPS time step of the snapshot.
    box : ndarray, shape (3, 2)
        ``[[xlo, xhi], [ylo, yhi], [zlo, zhi]]`` in the dump's length unit.
    boundary : tuple of str
        The box boundary flags, e.g. ``("pp", "ff", "pp")``.
    columns : tuple of str
        Names of the columns held in ``data`` (a subset of the file's, in requested order).
    data : ndarray, shape (n_atoms, len(columns))
        Per-atom values as float64.
    source : str
        File the frame came from; ``index`` is its 0-based position in that file.
    """

    timestep: int
    box: np.ndarray
    boundary: tuple[str, ...]
    columns: tuple[str, ...]
    data: np.ndarray
    source: str = ""
    index: int = 0

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.data[:, self.columns.index(name)]
        except ValueError:
            raise KeyError(f"frame has no column '{name}' (has {', '.join(self.columns)})") from None

    @property
    def n_atoms(self) -> int:
        return self.data.shape[0]

    @property
    def lengths(self) -> np.ndarray:
        """Box edge lengths ``[Lx, Ly, Lz]``."""
        return self.box[:, 1] - self.box[:, 0]


# ----------------------------------------------------------------------------------------
# decompression
# ----------------------------------------------------------------------------------------
@functools.lru_cache(maxsize=1)
def _libdeflate():
    """The system's libdeflate through ctypes, or None."""
    name = ctypes.util.find_library("deflate") or "libdeflate.so.0"
    try:
        lib = ctypes.CDLL(name)
        lib.libdeflate_alloc_decompressor.restype = ctypes.c_void_p
        lib.libdeflate_free_decompressor.argtypes = [ctypes.c_void_p]
        lib.libdeflate_gzip_decompress_ex.argtypes = [
            ctypes.c_void_p, ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p, ctypes.c_size_t,
            ctypes.POINTER(ctypes.c_size_t), ctypes.POINTER(ctypes.c_size_t)]
        lib.libdeflate_gzip_decompress_ex.restype = ctypes.c_int
    except (OSError, AttributeError):
        return None
    return lib


def _inflate_whole(comp: bytes) -> bytearray | None:
    """Inflate a complete gzip file (all members) with libdeflate; None if unavailable or bad data."""
    lib = _libdeflate()
    if lib is None or len(comp) < 18:
        return None
    handle = lib.libdeflate_alloc_decompressor()
    try:
        parts, pos = [], 0
        src = ctypes.c_char_p(comp)
        base = ctypes.cast(src, ctypes.c_void_p).value
        while pos < len(comp):
            # the trailer holds the last member's size mod 2^32: a good first guess unless
            # the file is damaged (then it is noise: cap it at a text-like ratio and grow)
            left = len(comp) - pos
            size = max(struct.unpack("<I", comp[-4:])[0], 1 << 16)
            if size > 16 * left:
                size = 8 * left
            while size <= 1100 * left + (1 << 16):  # deflate cannot expand beyond ~1032:1
                out = bytearray(size)
                view = (ctypes.c_char * size).from_buffer(out)
                n_in, n_out = ctypes.c_size_t(), ctypes.c_size_t()
                res = lib.libdeflate_gzip_decompress_ex(handle, base + pos, len(comp) - pos, ctypes.addressof(view),
                                                        size, ctypes.byref(n_in), ctypes.byref(n_out))
                del view
                if res != 3:  # 3: insufficient space
                    break
                size *= 2
            if res != 0:  # bad or short data: the streaming path finds and reports the frame
                return None
            del out[n_out.value:]
            parts.append(out)
            pos += n_in.value
        return parts[0] if len(parts) == 1 else bytearray(b"".join(parts))
    finally:
        lib.libdeflate_free_decompressor(handle)


def _is_gzip(path: Path) -> bool:
    with open(path, "rb") as fh:
        return fh.read(2) == b"\x1f\x8b"


class _Bytes:
    """The text of one file, consumed from the front, refilled in chunks."""

    def __init__(self, path: Path):
        self.path = path
        self.buf = b""
        self.pos = 0
        self.truncated = False  # compressed stream ended early
        self._chunks = self._open(path)

    def _open(self, path: Path) -> Iterator[bytes] | None:
        if _is_gzip(path):
            if path.stat().st_size <= WHOLE_FILE_LIMIT:
                with open(path, "rb") as fh:
                    comp = fh.read()
                whole = _inflate_whole(comp)
                if whole is not None:
                    self.buf = whole
                    return None
            return self._gunzip_chunks(path)
        return self._plain_chunks(path)

    @staticmethod
    def _plain_chunks(path: Path) -> Iterator[bytes]:
        with open(path, "rb") as fh:
            while chunk := fh.read(CHUNK):
                yield chunk

    def _gunzip_chunks(self, path: Path) -> Iterator[bytes]:
        inflater = zlib.decompressobj(31)
        with open(path, "rb") as fh:
            while comp := fh.read(CHUNK // 4):
                try:
                    while comp:
                        if inflater.eof:  # a further gzip member follows
                            inflater = zlib.decompressobj(31)
                        out = inflater.decompress(comp, CHUNK)
                        if out:
                            yield out
                        comp = inflater.unused_data if inflater.eof else inflater.unconsumed_tail
                except zlib.error as exc:
                    self.truncated, self.error = True, f"corrupt compressed data ({exc})"
                    return
        tail = inflater.flush()
        if tail:
            yield tail
        if not inflater.eof:
            self.truncated, self.error = True, "compressed stream ends early (file truncated)"

    def _fill(self) -> bool:
        if self._chunks is None:
            return False
        chunk = next(self._chunks, None)
        if chunk is None:
            self._chunks = None
            return False
        self.buf = self.buf[self.pos:] + chunk
        self.pos = 0
        return True

    def at_end(self) -> bool:
        while self.pos >= len(self.buf):
            if not self._fill():
                return True
        return False

    def readline(self) -> bytes | None:
        """Next line without its newline; None at the end of the data."""
        while True:
            end = self.buf.find(b"\n", self.pos)
            if end >= 0:
                line = self.buf[self.pos:end]
                self.pos = end + 1
                return line
            if not self._fill():
                if self.pos >= len(self.buf):
                    return None
                line = self.buf[self.pos:]
                self.pos = len(self.buf)
                return line

    def take_until(self, token: bytes) -> bytes:
        """Bytes up to (not including) the next line starting with ``token``, or to the end."""
        start, search = self.pos, self.pos
        while True:
            if self.buf.startswith(token, start):
                return b""
            # numbers never hold the token's first letter ("ITEM:"): a one-byte search
            # (memchr) finds candidates, and a candidate must start a line
            hit = self.buf.find(token[:1], search)
            while hit >= 0 and not (self.buf[hit - 1:hit] == b"\n" and self.buf.startswith(token, hit)):
                hit = self.buf.find(token[:1], hit + 1)
            if hit >= 0:
                self.pos = hit
                return self.buf[start:hit]
            search = max(len(self.buf) - start - len(token), 0)  # relative to start
            self.pos = start
            if not self._fill():
                self.pos = len(self.buf)
                return self.buf[start:]
            start = 0


# ----------------------------------------------------------------------------------------
# frames
# ----------------------------------------------------------------------------------------
#: Frames are parsed in batches of about this many atoms (one tokenizer call per batch).
BATCH_ATOMS = 20000


@dataclasses.dataclass
class _Raw:
    """A frame's header and its ATOMS block, not yet parsed."""

    path: Path
    index: int
    timestep: int
    box: np.ndarray
    boundary: tuple[str, ...]
    file_columns: tuple[str, ...]
    n_atoms: int
    block: bytes
    single_space: bool

    def fail(self, reason: str):
        raise DumpError(self.path, self.index, reason, self.timestep)


def _raw_frames(path: Path) -> Iterator[_Raw]:
    """Headers and ATOMS blocks of one file, checked for completeness."""
    try:
        src = _Bytes(path)
    except OSError as exc:
        raise DumpError(path, None, f"cannot read: {exc.strerror}") from None
    index = 0
    while True:
        if src.at_end():
            if src.truncated:
                raise DumpError(path, index, f"{src.error} after {index} complete frame(s)")
            return
        timestep = n_atoms = box = file_columns = None
        boundary: tuple[str, ...] = ()

        def fail(reason: str):
            raise DumpError(path, index, reason, timestep)

        while file_columns is None:
            line = src.readline()
            if line is None:
                fail(src.error if src.truncated else "file ends inside the frame header (truncated)")
            line = line.strip()
            if not line and timestep is None:
                if src.at_end():
                    return
                continue
            if not line.startswith(b"ITEM:"):
                fail(f"expected an 'ITEM:' header line, got {line[:60]!r}")
            item = line[5:].strip().decode("ascii", "replace")
            try:
                if item == "TIMESTEP":
                    timestep = int(src.readline())
                elif item == "NUMBER OF ATOMS":
                    n_atoms = int(src.readline())
                elif item.startswith("BOX BOUNDS"):
                    flags = item.split()[2:]
                    box = np.array([[float(v) for v in src.readline().split()[:2]] for _ in range(3)])
                    boundary = tuple(f for f in flags if f not in ("xy", "xz", "yz"))
                elif item.startswith("ATOMS"):
                    file_columns = tuple(item.split()[1:])
                elif item in ("TIME", "UNITS"):
                    src.readline()
                else:
                    fail(f"unknown header item 'ITEM: {item}'")
            except DumpError:
                raise
            except (TypeError, ValueError, IndexError, AttributeError):
                fail(f"unreadable value after 'ITEM: {item}' (file truncated or corrupt)")
        if timestep is None or n_atoms is None or box is None or box.shape != (3, 2):
            fail("frame header lacks TIMESTEP, NUMBER OF ATOMS or BOX BOUNDS")
        block = src.take_until(b"ITEM:")
        if src.truncated and src.at_end():
            fail(src.error)
        if n_atoms == 0:
            if block.strip():
                fail("NUMBER OF ATOMS is 0 but atom lines follow")
            single = True
        else:
            if not block.strip():
                fail(f"no atom lines (expected {n_atoms}): file truncated")
            if not block.endswith(b"\n"):
                block += b"\n"
            first = block[:block.find(b"\n")]
            # LAMMPS writes one space between values (and one after the last); other layouts
            # (padded formats) go through the slower any-whitespace tokenizer.
            single = not first.startswith((b" ", b"\t")) and b"  " not in first and b"\t" not in first
            last = block[block.rfind(b"\n", 0, len(block) - 1) + 1:].split()
            if len(last) != len(file_columns):
                fail(f"last atom line has {len(last)} values, expected {len(file_columns)}: file truncated")
        yield _Raw(path, index, timestep, box, boundary, file_columns, n_atoms, block, single)
        index += 1


def _tokenize(block: bytes, single_space: bool, usecols: list[int]) -> np.ndarray:
    """Whitespace-separated numbers -> float array, columns ``usecols`` in that order."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # float_precision is deprecated (but still the fast path)
        table = pd.read_csv(io.BytesIO(block), sep=" " if single_space else r"\s+", header=None,
                            usecols=usecols, engine="c", dtype=np.float64, index_col=False,
                            na_filter=False, float_precision="legacy")
    order = np.argsort(np.argsort(usecols))  # read_csv returns usecols in file order
    return table.to_numpy(dtype=np.float64)[:, order]


def _bad_atom_line(raw: _Raw) -> str | None:
    """Why the first bad atom line of a frame is bad, naming the atom (its id) and the column:
    a value that is not a finite number (LAMMPS writes ``nan``, ``inf``), or a short line.
    Only called once parsing failed, so a slow pass over the lines costs nothing otherwise."""
    lines = raw.block.decode(errors="replace").splitlines()
    for k, line in enumerate(lines):
        words = line.split()
        atom = f"atom {words[0]}" if words and raw.file_columns[0] == "id" else f"atom line {k + 1}"
        if len(words) != len(raw.file_columns):
            return (f"{atom}: atom line {k + 1} of {raw.n_atoms} has {len(words)} values, expected "
                    f"{len(raw.file_columns)}: incomplete")
        for column, word in zip(raw.file_columns, words):
            try:
                finite = np.isfinite(float(word))
            except ValueError:
                finite = False
            if not finite:
                return f"{atom}: finite values: {column} = '{word}' is not a finite number: a damaged frame"
    return None


def _parse_one(raw: _Raw, wanted: Sequence[str]) -> np.ndarray:
    """Parse one frame's ATOMS block with checks that name the bad line."""
    if raw.n_atoms == 0:
        return np.empty((0, len(wanted)))
    idx = [raw.file_columns.index(c) for c in wanted]
    try:
        data = _tokenize(raw.block, raw.single_space, idx)
    except (pd.errors.ParserError, ValueError) as exc:
        raw.fail(_bad_atom_line(raw) or f"atom lines are not {len(raw.file_columns)} numbers each ({str(exc).strip()})")
    if data.shape[0] != raw.n_atoms:
        raw.fail(f"expected {raw.n_atoms} atom lines, found {data.shape[0]}: file truncated or frame corrupt")
    bad = ~np.isfinite(data).all(axis=1)
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        raw.fail(_bad_atom_line(raw) or f"atom line {k + 1} of {raw.n_atoms} is incomplete or not numeric")
    return data


def _parse_batch(batch: list[_Raw], wanted: Sequence[str]) -> Iterator[Frame]:
    """Frames of a batch; one tokenizer call when all is well, one per frame to locate a defect."""
    def frame(raw, data):
        return Frame(raw.timestep, raw.box, raw.boundary, tuple(wanted), data, str(raw.path), raw.index)

    if len(batch) > 1:
        idx = [batch[0].file_columns.index(c) for c in wanted]
        counts = [r.n_atoms for r in batch]
        try:
            data = _tokenize(b"".join(r.block for r in batch), batch[0].single_space, idx)
            ok = data.shape[0] == sum(counts) and np.isfinite(data).all()
        except (pd.errors.ParserError, ValueError):
            ok = False
        if ok:
            for raw, part in zip(batch, np.split(data, np.cumsum(counts)[:-1])):
                yield frame(raw, part)
            return
    for raw in batch:
        yield frame(raw, _parse_one(raw, wanted))


def _frames(raws: Iterator[_Raw], columns: Sequence[str] | None, batch_atoms: int) -> Iterator[Frame]:
    batch: list[_Raw] = []
    wanted: Sequence[str] = ()
    try:
        for raw in raws:
            want = raw.file_columns if columns is None else tuple(columns)
            missing = [c for c in want if c not in raw.file_columns]
            if missing:
                yield from _parse_batch(batch, wanted)
                batch = []
                raw.fail(f"dump lacks column(s) {', '.join(missing)} (has {', '.join(raw.file_columns)})")
            if batch and (raw.file_columns != batch[0].file_columns or raw.single_space != batch[0].single_space
                          or want != wanted):
                yield from _parse_batch(batch, wanted)
                batch = []
            batch.append(raw)
            wanted = want
            if sum(r.n_atoms for r in batch) >= batch_atoms:
                yield from _parse_batch(batch, wanted)
                batch = []
    except DumpError:
        yield from _parse_batch(batch, wanted)  # the good frames before the defect
        raise
    yield from _parse_batch(batch, wanted)


def iter_frames(path: str | Path, columns: Sequence[str] | None = None,
                batch_atoms: int = BATCH_ATOMS) -> Iterator[Frame]:
    """Yield the frames of one dump file in order.

    Parameters
    ----------
    path : str or Path
        A LAMMPS ``dump custom`` text file, plain or gzipped (detected from its first bytes).
    columns : sequence of str, optional
        Columns to keep, in this order (default: all the file's columns). Asking only for
        the ones needed saves parsing time.
    batch_atoms : int
        Consecutive frames are parsed together up to this many atoms (memory vs speed).

    Raises
    ------
    DumpError
        On any malformed or truncated frame, after yielding the good frames before it; the
        message names the file and the frame (0-based index in the file, and its time step).
    """
    yield from _frames(_raw_frames(Path(path)), columns, batch_atoms)


def iter_run_frames(files: Sequence[str | Path], columns: Sequence[str] | None = None,
                    batch_atoms: int = BATCH_ATOMS) -> Iterator[Frame]:
    """Frames of several files one after another (one file open at a time, batched parsing)."""
    def raws():
        for path in files:
            yield from _raw_frames(Path(path))

    yield from _frames(raws(), columns, batch_atoms)


def read_frames(path: str | Path, columns: Sequence[str] | None = None) -> list[Frame]:
    """All frames of one file (convenience for small files and tests)."""
    return list(iter_frames(path, columns))


def read_frame(path: str | Path, columns: Sequence[str] | None = None) -> Frame:
    """The one frame of a one-frame file (the deck writes one file per frame)."""
    frames = read_frames(path, columns)
    if len(frames) != 1:
        raise DumpError(path, None, f"holds {len(frames)} frames, expected one")
    return frames[0]
