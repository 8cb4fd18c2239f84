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


def face_reconstruction(grid: Grid) -> tuple[np.ndarray, np.ndarray]:
    """Fourth-order face value and gradient of cell averages at the faces ``2..cells-2``.

    At face ``j`` the cubic whose averages over cells ``j-2 .. j+1`` are the cell values has
    the value ``sum_c value_weights[j-2, c] f[j-2+c]`` and the gradient (``d/dxi``)
    ``sum_c gradient_weights[j-2, c] f[j-2+c]`` there: the derivatives of the quartic through
    the cumulative integral at the five faces ``j-2 .. j+2``. On a uniform grid of width
    ``dx`` these are ``(-1, 7, 7, -1)/12`` and ``(1, -15, 15, -1)/(12 dx)``.

    Returns
    -------
    value_weights, gradient_weights : ndarray, shape (cells - 3, 4)
    """
    nc = grid.cells
    if nc < 4:
        raise ValueError("a fourth-order face reconstruction needs at least 4 cells")
    x, cell_widths = grid.faces, grid.widths
    j = np.arange(2, nc - 1)
    scale = cell_widths[j][:, None]
    s = (x[j[:, None] + np.arange(-2, 3)] - x[j][:, None]) / scale          # (F, 5) local face positions
    vandermonde = s[:, :, None] ** np.arange(5)                               # V[m, p] = s_m^p
    inverse = np.linalg.inv(vandermonde)                                      # coefficients = inv @ F_m
    d1 = inverse[:, 1, :]                                                     # P'(0) per F_m
    d2 = 2.0 * inverse[:, 2, :]                                               # P''(0) per F_m
    widths = cell_widths[j[:, None] + np.arange(-2, 2)]                       # (F, 4) stencil widths
    # F_m = sum_{c < m} f_c w_c: the weight of cell c is w_c sum_{m > c} L_m
    tail1 = np.cumsum(d1[:, ::-1], axis=1)[:, ::-1][:, 1:]
    tail2 = np.cumsum(d2[:, ::-1], axis=1)[:, ::-1][:, 1:]
    value_weights = widths * tail1 / scale
    gradient_weights = widths * tail2 / scale ** 2
    return value_weights, gradient_weights
