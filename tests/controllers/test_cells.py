"""Cell labels against grown obstacles: exact on hand-made cases, consistent on random ones."""

from __future__ import annotations

import math

import numpy as np
import pytest

from soccer_sim.controllers.cells import (
    EMPTY,
    FULL,
    MIXED,
    CellGrid,
    label_rectangle,
    segment_hits_circles,
)

UNIT = (0.0, 0.0, 1.0, 1.0)


RECT = (0.0, 0.0, 3.0, 4.0)  # a 3-4-5 rectangle: its diagonal is exactly 5


@pytest.mark.parametrize("circle, expected", [
    ((9.0, 9.0, 1.0), EMPTY),        # far away
    ((4.0, 2.0, 1.0), EMPTY),        # touches the right edge only: interior untouched
    ((4.0, 2.0, 1.0 + 1e-9), MIXED),  # just crosses the right edge
    ((1.5, 2.0, 0.5), MIXED),        # small disc inside the cell
    ((0.0, 0.0, 5.0), FULL),         # far corner (3, 4) exactly on the circle
    ((0.0, 0.0, 5.0 - 1e-9), MIXED),
    ((1.5, 2.0, 2.5), FULL),         # all four corners exactly on the circle
    ((6.0, 8.0, 5.0), EMPTY),        # touches the corner (3, 4) only
    ((6.0, 8.0, 5.0 + 1e-9), MIXED),
])
def test_label_rectangle_exact(circle: tuple[float, float, float], expected: int) -> None:
    assert label_rectangle(RECT, [circle]) == expected
    # ... and the same exact cases through the code the controller runs: a grid whose
    # one cell is RECT (cell_size 5 covers 3 x 4 with one clipped cell).
    grid = CellGrid.build(RECT, [circle], cell_size=5.0)
    assert (grid.nx, grid.ny) == (1, 1) and grid.cell_rect(0, 0) == RECT
    assert grid.labels[0, 0] == expected


def test_full_needs_one_disc_union_is_mixed() -> None:
    # Two discs that together cover the cell, neither alone: documented as MIXED.
    left, right = (0.25, 0.5, 0.56), (0.75, 0.5, 0.56)
    assert label_rectangle(UNIT, [left]) == MIXED
    assert label_rectangle(UNIT, [right]) == MIXED
    assert label_rectangle(UNIT, [left, right]) == MIXED
    assert label_rectangle(UNIT, [left, (0.5, 0.5, 1.0)]) == FULL


def test_grid_matches_scalar_labels_on_random_fields() -> None:
    rng = np.random.default_rng(7)
    for _ in range(5):
        circles = [(float(rng.uniform(0, 6)), float(rng.uniform(0, 4)),
                    float(rng.uniform(0.1, 1.5))) for _ in range(4)]
        grid = CellGrid.build((0.0, 0.0, 6.0, 4.0), circles, 0.35)
        assert grid.nx == math.ceil(6.0 / 0.35) and grid.ny == math.ceil(4.0 / 0.35)
        for j in range(grid.ny):
            for i in range(grid.nx):
                assert grid.labels[j, i] == label_rectangle(grid.cell_rect(i, j), circles)


def test_grid_cell_lookup_and_last_narrow_column() -> None:
    grid = CellGrid.build((0.0, 0.0, 1.0, 1.0), [(0.95, 0.5, 0.02)], 0.3)
    assert (grid.nx, grid.ny) == (4, 4)
    assert grid.cell_rect(3, 0) == pytest.approx((0.9, 0.0, 1.0, 0.3))
    assert grid.label(0.95, 0.5) == MIXED
    assert not grid.is_free(0.95, 0.5)
    assert grid.is_free(0.1, 0.1)
    assert grid.label(1.5, 0.5) == FULL  # outside the grid
    assert not grid.is_free(-0.01, 0.5)


def test_wall_band_labels() -> None:
    grid = CellGrid.build((0.0, 0.0, 2.0, 2.0), [], 0.5, wall_margin=0.5)
    # the ring of cells that lie wholly in the 0.5 m band along the walls is FULL
    assert grid.labels[0, 0] == FULL and grid.labels[3, 2] == FULL
    assert grid.labels[1, 1] == EMPTY and grid.labels[2, 2] == EMPTY
    grid = CellGrid.build((0.0, 0.0, 2.0, 2.0), [], 0.5, wall_margin=0.2)
    assert grid.labels[0, 1] == MIXED and grid.labels[1, 1] == EMPTY


def test_segment_tests() -> None:
    circles = [(1.0, 0.0, 0.5)]
    assert segment_hits_circles(0.0, 0.4, 2.0, 0.4, circles)
    assert not segment_hits_circles(0.0, 0.5, 2.0, 0.5, circles)  # tangent: interior missed
    assert not segment_hits_circles(0.0, 0.0, 0.4, 0.0, circles)
    grid = CellGrid.build((-1.0, -1.0, 3.0, 1.0), circles, 0.1)
    assert not grid.segment_free(0.0, 0.0, 2.0, 0.0)
    assert grid.segment_free(-0.5, 0.8, 2.5, 0.8)
