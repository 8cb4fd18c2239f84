"""Finite-volume grid on the scaled depth ``xi = y/h in [0, 1]``."""

from __future__ import annotations

import dataclasses

import numpy as np


@dataclasses.dataclass(frozen=True)
class Grid:
    """Cells ``[faces[k], faces[k+1]]`` of the unit interval.

    ``centres`` are the cell midpoints, ``widths`` the cell sizes and ``spacing`` the
    distances between neighbouring centres (``spacing[0]`` is centre 0 to the base).
    """

    faces: np.ndarray

    @property
    def cells(self) -> int:
        return self.faces.size - 1

    @property
    def centres(self) -> np.ndarray:
        return 0.5 * (self.faces[1:] + self.faces[:-1])

    @property
    def widths(self) -> np.ndarray:
        return np.diff(self.faces)

    @property
    def spacing(self) -> np.ndarray:
        c = self.centres
        return np.concatenate(([c[0]], np.diff(c)))


def stretched_grid(cells: int, refinement: float = 1.0) -> Grid:
    """Cells that shrink smoothly towards base and surface.

    The map ``xi = s - delta sin(2 pi s)/(2 pi)`` of a uniform ``s`` has
    ``dxi/ds = 1 - delta cos(2 pi s)``: the ratio of the middle to the end cells is
    ``(1 + delta)/(1 - delta) = refinement``. The free surface (where P -> 0 and the
    segregation Peclet number grows like 1/(h - y)) and the base (no-slip shear layer) get
    the small cells.
    """
    if cells < 2:
        raise ValueError("a grid needs at least 2 cells")
    if refinement < 1:
        raise ValueError("refinement must be >= 1")
    delta = (refinement - 1.0) / (refinement + 1.0)
    s = np.linspace(0.0, 1.0, cells + 1)
    xi = s - delta * np.sin(2.0 * np.pi * s) / (2.0 * np.pi)
    xi[0], xi[-1] = 0.0, 1.0
    return Grid(faces=xi)
