"""PNG files of rendered figures, written without Pillow's per-row filter search.

Pillow's PNG encoder chooses one of the five PNG filters for every row and has no switch to turn
that off; on the workbench's many-panel figures (up to 2560 x 8160 pixels) the search was most of
the encoding time. These flat-coloured plots compress as well with no filter (PNG filter type 0):
zlib at level 1 over the raw rows gives files up to a sixth smaller than Pillow's at its level 1, in
about half the CPU (``benchmarks/png_cost.py``). An opaque figure is written as RGB, one with any
transparency as RGBA; the pixels are those matplotlib renders, unchanged.

The format (PNG specification, ISO/IEC 15948): the signature, then chunks of
``length | type | data | CRC-32(type + data)``: IHDR (size, 8 bits per sample, colour type 2 RGB or
6 RGBA), pHYs (pixels per metre), tEXt (keyword NUL text), one IDAT (zlib stream of the rows, each
led by its filter byte) and IEND.
"""

from __future__ import annotations

import os
import struct
import zlib
from pathlib import Path
from typing import Mapping

import numpy as np

SIGNATURE = b"\x89PNG\r\n\x1a\n"
#: image rows compressed per zlib call (a block of the widest figure, 2560 px RGB, is ~0.5 MB)
ROWS_PER_BLOCK = 64


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def png_bytes(rgba: np.ndarray, dpi: float, text: Mapping[str, str] | None = None, level: int = 1) -> bytes:
    """A PNG file of an ``(height, width, 4)`` uint8 RGBA image (rows top first).

    ``dpi``: stored as pixels per metre (pHYs, rounded as Pillow does); ``text``: tEXt entries
    (Latin-1 keywords and values); ``level``: zlib's compression level (0-9).
    """
    rgba = np.asarray(rgba)
    if rgba.dtype != np.uint8 or rgba.ndim != 3 or rgba.shape[2] != 4:
        raise ValueError(f"need an (height, width, 4) uint8 image, got {rgba.dtype} {rgba.shape}")
    height, width = rgba.shape[:2]
    opaque = bool(np.all(rgba[..., 3] == 255))
    pixels = rgba[..., :3] if opaque else rgba
    # the rows, each led by filter type 0 (none), compressed a block at a time: a block buffer
    # that stays in cache instead of a second copy of the whole image
    block = np.empty((min(height, ROWS_PER_BLOCK), 1 + width * pixels.shape[2]), dtype=np.uint8)
    block[:, 0] = 0
    stream = zlib.compressobj(level)
    compressed = []
    for start in range(0, height, ROWS_PER_BLOCK):
        rows = block[: min(ROWS_PER_BLOCK, height - start)]
        rows[:, 1:] = pixels[start:start + rows.shape[0]].reshape(rows.shape[0], -1)
        compressed.append(stream.compress(rows))
    compressed.append(stream.flush())
    per_metre = int(dpi / 0.0254 + 0.5)
    parts = [SIGNATURE,
             _chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2 if opaque else 6, 0, 0, 0)),
             _chunk(b"pHYs", struct.pack(">IIB", per_metre, per_metre, 1))]
    for key, value in (text or {}).items():
        parts.append(_chunk(b"tEXt", key.encode("latin-1") + b"\0" + value.encode("latin-1")))
    parts += [_chunk(b"IDAT", b"".join(compressed)), _chunk(b"IEND", b"")]
    return b"".join(parts)


def write_png(path: str | Path, rgba: np.ndarray, dpi: float, text: Mapping[str, str] | None = None,
              level: int = 1) -> Path:
    """Write :func:`png_bytes` to ``path`` through a temporary file (no half-written PNG is left)."""
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    try:
        tmp.write_bytes(png_bytes(rgba, dpi, text, level))
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return path
