"""Drawing with pygame-ce: :class:`Renderer`, overlays, trails and PNG helpers.

pygame is imported only when something that draws is first used (the
transform, style and overlay classes and the display probe do not need it), so importing this
package, like importing :mod:`soccer_sim`, costs nothing until you draw.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from .display import display_available, display_warning
from .overlays import (
    Banner,
    Circle,
    Cross,
    Hud,
    Overlay,
    Points,
    Polyline,
    Rect,
    ScoreBand,
    Text,
    Trails,
)
from .style import Style
from .transform import Transform, field_extent, wall_thickness

if TYPE_CHECKING:
    from .renderer import Renderer, render_field_png, render_world_png

_LAZY = {"Renderer", "render_field_png", "render_world_png"}

__all__ = [
    "Banner", "Circle", "Cross", "Hud", "Overlay", "Points", "Polyline", "Rect", "Renderer",
    "ScoreBand", "Style",
    "Text", "Trails", "Transform", "display_available", "display_warning", "field_extent",
    "render_field_png",
    "render_world_png", "wall_thickness",
]


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(importlib.import_module(".renderer", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
