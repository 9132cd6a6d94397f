"""World-to-pixel transform and the drawn extent of a field (no pygame here).

Screen coordinates are continuous pixels: pixel ``(i, j)`` covers
``[i, i + 1) x [j, j + 1)``, ``u`` grows to the right and ``v`` downwards, so
world ``y`` points up on screen.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..sim.field import FieldSpec

Point = tuple[float, float]


def wall_thickness(field: FieldSpec) -> float:
    """Thickness of the walls as drawn (m).

    The physical walls are a metre thick (to stop tunnelling); drawing them so
    would swamp a 1.5 m VSS field, so the picture shows a band proportional to
    the field instead.
    """
    return 0.025 * max(field.length, field.width)


def field_extent(field: FieldSpec) -> tuple[float, float, float, float]:
    """(x_min, y_min, x_max, y_max) of everything drawn: floor, walls and goals (m)."""
    x0, y0, x1, y1 = field.bounds
    t = wall_thickness(field)
    behind = (field.goal.depth + t) if field.goal is not None else t
    return (x0 - behind, y0 - t, x1 + behind, y1 + t)


@dataclass(frozen=True, slots=True)
class Transform:
    """Maps world metres to screen pixels: ``u = u0 + s·x``, ``v = v0 − s·y``."""

    scale: float  # px/m
    u0: float  # px, screen u of world x = 0
    v0: float  # px, screen v of world y = 0

    @classmethod
    def fit(cls, extent: tuple[float, float, float, float], size: tuple[int, int],
            margin: float) -> Transform:
        """The largest transform that fits ``extent`` (m) into ``size`` (px), centred,
        leaving at least ``margin`` px on every side."""
        x0, y0, x1, y1 = extent
        width, height = size
        if x1 <= x0 or y1 <= y0:
            raise ValueError(f"empty extent {extent}")
        scale = min((width - 2 * margin) / (x1 - x0), (height - 2 * margin) / (y1 - y0))
        if scale <= 0:
            raise ValueError(f"size {size} leaves no room inside a margin of {margin} px")
        return cls.centred(extent, size, scale)

    @classmethod
    def centred(cls, extent: tuple[float, float, float, float], size: tuple[int, int],
                scale: float) -> Transform:
        """The transform at ``scale`` (px/m) that puts the centre of ``extent`` (m) at
        the centre of ``size`` (px)."""
        x0, y0, x1, y1 = extent
        u0 = size[0] / 2 - scale * (x0 + x1) / 2
        v0 = size[1] / 2 + scale * (y0 + y1) / 2
        return cls(scale, u0, v0)

    def to_screen(self, x: float, y: float) -> Point:
        """Continuous screen coordinates (px) of world point (x, y) (m)."""
        return (self.u0 + self.scale * x, self.v0 - self.scale * y)

    def to_pixel(self, x: float, y: float) -> tuple[int, int]:
        """Index (column, row) of the pixel that contains world point (x, y)."""
        u, v = self.to_screen(x, y)
        return (math.floor(u), math.floor(v))

    def to_world(self, u: float, v: float) -> Point:
        """World point (m) under screen coordinates (u, v) (px); e.g. a mouse click."""
        return ((u - self.u0) / self.scale, (self.v0 - v) / self.scale)

    def length(self, metres: float) -> float:
        """A world length in pixels."""
        return metres * self.scale

    def scaled(self, factor: float) -> Transform:
        """The same mapping onto a surface ``factor`` times larger (supersampling)."""
        return Transform(self.scale * factor, self.u0 * factor, self.v0 * factor)


def extent_size(extent: tuple[float, float, float, float], pixels_per_metre: float,
                margin: float) -> tuple[int, int]:
    """Surface size (px) that holds ``extent`` (m) at ``pixels_per_metre``."""
    x0, y0, x1, y1 = extent
    return (math.ceil((x1 - x0) * pixels_per_metre + 2 * margin - 1e-9),
            math.ceil((y1 - y0) * pixels_per_metre + 2 * margin - 1e-9))
