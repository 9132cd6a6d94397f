"""Approximate cell decomposition of the field (Belkhouche & Belkhouche 2004, §VI).

The field rectangle is split into square cells of side ``cell_size`` (the last
row and column may be narrower so the grid covers the field exactly). Each
cell is labelled against the obstacle region CB = ∪ B_i, where B_i is the
closed disc of obstacle i grown by the robot radius (the robot becomes a
point), plus the band along the walls that a robot's centre cannot enter:

- EMPTY: the cell's interior does not meet CB;
- FULL: the whole cell lies inside one B_i (or entirely in the wall band);
- MIXED: otherwise.

The tests are exact: a closed disc meets the open interior of a rectangle iff
the distance from the disc's centre to the rectangle is strictly less than its
radius (a disc that only touches the border leaves the cell EMPTY), and a
rectangle lies in a disc iff its farthest corner does. A cell covered by the
union of several discs but by none alone is labelled MIXED: both labels make
the cell "not free", which is all the avoidance mode asks.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

EMPTY, MIXED, FULL = 0, 1, 2
MAX_CELLS = 4_000_000  # cells in one grid: bounds the memory and time of a build
LABEL_NAMES = {EMPTY: "empty", MIXED: "mixed", FULL: "full"}

Circle = tuple[float, float, float]  # centre x (m), centre y (m), radius (m)


def label_rectangle(rect: tuple[float, float, float, float], circles: Sequence[Circle]) -> int:
    """EMPTY, MIXED or FULL for one rectangle (x0, y0, x1, y1) against closed discs."""
    x0, y0, x1, y1 = rect
    hit = False
    for cx, cy, r in circles:
        nx = min(max(cx, x0), x1) - cx
        ny = min(max(cy, y0), y1) - cy
        if nx * nx + ny * ny >= r * r:
            continue
        fx = max(abs(cx - x0), abs(cx - x1))
        fy = max(abs(cy - y0), abs(cy - y1))
        if fx * fx + fy * fy <= r * r:
            return FULL
        hit = True
    return MIXED if hit else EMPTY


@dataclass(frozen=True)
class CellGrid:
    """A labelled grid over the rectangle ``bounds``; cell (i, j) is column i, row j."""

    bounds: tuple[float, float, float, float]  # m, (x0, y0, x1, y1) of the grid
    cell_size: float  # m
    nx: int  # columns
    ny: int  # rows
    labels: np.ndarray  # (ny, nx) int8 of EMPTY / MIXED / FULL
    circles: tuple[Circle, ...]  # the grown obstacles B_i
    free: bytes  # row-major flags, 1 for an EMPTY cell (fast lookups in ``act``)

    EMPTY: ClassVar[int] = EMPTY  # the labels, for code that holds a grid but not this module
    MIXED: ClassVar[int] = MIXED
    FULL: ClassVar[int] = FULL

    @classmethod
    def build(cls, bounds: tuple[float, float, float, float], circles: Sequence[Circle],
              cell_size: float, wall_margin: float = 0.0) -> CellGrid:
        """Label every cell; ``wall_margin`` (m) is the band along the walls to avoid."""
        if cell_size <= 0:
            raise ValueError("cell_size must be > 0")
        x0, y0, x1, y1 = bounds
        nx = max(1, math.ceil((x1 - x0) / cell_size - 1e-9))
        ny = max(1, math.ceil((y1 - y0) / cell_size - 1e-9))
        if nx * ny > MAX_CELLS:
            raise ValueError(f"cell_size {cell_size:g} m makes {nx} x {ny} cells on this "
                             f"field; at most {MAX_CELLS:,} (use a larger cell_size)")
        xs = np.minimum(x0 + cell_size * np.arange(nx + 1), x1)
        ys = np.minimum(y0 + cell_size * np.arange(ny + 1), y1)
        cx0, cy0 = np.meshgrid(xs[:-1], ys[:-1])  # lower-left corners, (ny, nx)
        cx1, cy1 = np.meshgrid(xs[1:], ys[1:])  # upper-right corners
        hit = np.zeros((ny, nx), dtype=bool)
        full = np.zeros((ny, nx), dtype=bool)
        for ox, oy, r in circles:
            dx = np.clip(ox, cx0, cx1) - ox
            dy = np.clip(oy, cy0, cy1) - oy
            meets = dx * dx + dy * dy < r * r
            fx = np.maximum(np.abs(ox - cx0), np.abs(ox - cx1))
            fy = np.maximum(np.abs(oy - cy0), np.abs(oy - cy1))
            inside = fx * fx + fy * fy <= r * r
            hit |= meets
            full |= inside
        if wall_margin > 0:
            # The band outside the shrunk rectangle: a cell meets its interior when
            # it sticks out of the shrunk rectangle, and lies in it when it is wholly
            # outside.
            sx0, sy0, sx1, sy1 = x0 + wall_margin, y0 + wall_margin, x1 - wall_margin, \
                y1 - wall_margin
            sticks_out = (cx0 < sx0) | (cy0 < sy0) | (cx1 > sx1) | (cy1 > sy1)
            outside = (cx1 <= sx0) | (cy1 <= sy0) | (cx0 >= sx1) | (cy0 >= sy1)
            hit |= sticks_out
            full |= outside
        labels = np.where(full, FULL, np.where(hit, MIXED, EMPTY)).astype(np.int8)
        free = bytes((labels == EMPTY).astype(np.uint8).ravel())
        return cls((x0, y0, x1, y1), cell_size, nx, ny, labels,
                   tuple((float(a), float(b), float(c)) for a, b, c in circles), free)

    def cell_of(self, x: float, y: float) -> tuple[int, int] | None:
        """(column, row) of the cell holding (x, y), None outside the grid."""
        x0, y0, x1, y1 = self.bounds
        if not (x0 <= x <= x1 and y0 <= y <= y1):
            return None
        i = min(int((x - x0) / self.cell_size), self.nx - 1)
        j = min(int((y - y0) / self.cell_size), self.ny - 1)
        return i, j

    def cell_rect(self, i: int, j: int) -> tuple[float, float, float, float]:
        """(x0, y0, x1, y1) of cell (i, j) in metres."""
        x0, y0, x1, y1 = self.bounds
        c = self.cell_size
        return (x0 + i * c, y0 + j * c, min(x0 + (i + 1) * c, x1), min(y0 + (j + 1) * c, y1))

    def label(self, x: float, y: float) -> int:
        """The label of the cell holding (x, y); FULL outside the grid."""
        cell = self.cell_of(x, y)
        return FULL if cell is None else int(self.labels[cell[1], cell[0]])

    def is_free(self, x: float, y: float) -> bool:
        """True when (x, y) lies in an EMPTY cell."""
        x0, y0, x1, y1 = self.bounds
        if not (x0 <= x <= x1 and y0 <= y <= y1):
            return False
        c = self.cell_size
        i = int((x - x0) / c)
        j = int((y - y0) / c)
        nx = self.nx
        return bool(self.free[min(j, self.ny - 1) * nx + min(i, nx - 1)])

    def segment_free(self, x0: float, y0: float, x1: float, y1: float) -> bool:
        """True when points every half cell along the segment, end included, are free."""
        length = math.hypot(x1 - x0, y1 - y0)
        n = max(1, math.ceil(2.0 * length / self.cell_size))
        is_free = self.is_free
        for k in range(1, n + 1):
            s = k / n
            if not is_free(x0 + s * (x1 - x0), y0 + s * (y1 - y0)):
                return False
        return True


def segment_hits_circles(x0: float, y0: float, x1: float, y1: float,
                         circles: Sequence[Circle]) -> bool:
    """True when the closed segment meets the interior of any disc (exact)."""
    dx, dy = x1 - x0, y1 - y0
    length_sq = dx * dx + dy * dy
    for cx, cy, r in circles:
        s = 0.0 if length_sq == 0 else ((cx - x0) * dx + (cy - y0) * dy) / length_sq
        s = min(max(s, 0.0), 1.0)
        px, py = x0 + s * dx - cx, y0 + s * dy - cy
        if px * px + py * py < r * r:
            return True
    return False
