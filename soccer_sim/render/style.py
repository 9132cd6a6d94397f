"""Colours and sizes of the picture (no pygame here)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

RGB = tuple[int, int, int]

# Team colours by name. "blue" and "yellow" are the RoboCup pair; the others let
# a team named after a colour look like it.
NAMED_TEAM_COLOURS: Mapping[str, RGB] = {
    "blue": (40, 110, 235),
    "yellow": (250, 208, 30),
    "red": (220, 50, 50),
    "green": (60, 200, 90),
    "cyan": (40, 210, 220),
    "magenta": (220, 60, 200),
    "purple": (140, 80, 220),
    "pink": (255, 130, 180),
    "white": (245, 245, 245),
    "black": (30, 30, 34),
}

# Colours for teams with other names, handed out in order of first appearance.
# None of them is close to the floor green or the ball orange.
FALLBACK_PALETTE: tuple[RGB, ...] = (
    (220, 50, 50),  # red
    (40, 210, 220),  # cyan
    (220, 60, 200),  # magenta
    (245, 245, 245),  # white
    (140, 80, 220),  # purple
    (255, 130, 180),  # pink
    (30, 30, 34),  # black
    (150, 150, 160),  # grey
)


@dataclass(frozen=True)
class Style:
    """Every colour (RGB) and minimum size (px) the renderer uses."""

    backdrop: RGB = (54, 60, 70)  # outside the walls
    floor: RGB = (46, 128, 62)  # grass
    floor_stripe: RGB = (52, 140, 68)  # alternate mowing stripe
    line: RGB = (236, 240, 236)  # field markings
    grid: RGB = (70, 152, 86)  # metre grid on fields without markings
    grid_axis: RGB = (120, 190, 130)  # the x = 0 and y = 0 grid lines
    grid_label: RGB = (150, 205, 160)
    wall: RGB = (18, 20, 24)
    wall_edge: RGB = (92, 98, 110)  # the inner face of the walls
    goal_floor: RGB = (38, 104, 50)
    goal_net: RGB = (170, 190, 175)
    obstacle: RGB = (112, 118, 128)
    obstacle_edge: RGB = (40, 44, 50)
    ball: RGB = (255, 128, 0)
    ball_edge: RGB = (90, 40, 0)
    ball_halo: RGB = (255, 236, 200)  # ring that keeps a tiny ball visible
    robot_edge: RGB = (16, 16, 20)
    heading_mark: RGB = (250, 250, 250)
    label_dark: RGB = (16, 16, 20)
    label_light: RGB = (250, 250, 250)
    hud_text: RGB = (240, 240, 240)
    hud_back: tuple[int, int, int, int] = (10, 12, 16, 170)  # RGBA, alpha 0..255
    band_back: RGB = (14, 16, 20)  # the score band across the top (opaque)
    call_text: RGB = (255, 196, 70)  # a referee call on the band: amber, apart from both teams
    banner_back: tuple[int, int, int, int] = (8, 10, 14, 190)  # RGBA, behind "GOAL!"
    overlay: RGB = (255, 60, 220)  # default colour of overlays (a magenta that shows)
    label_min_px: int = 10  # px; robot ids are drawn only when their font is this large
    min_robot_radius: float = 6.0  # px; robots never shrink below this
    min_ball_radius: float = 3.5  # px
    halo_below: float = 6.0  # px; a ball drawn smaller than this gets a halo
    team_colours: Mapping[str, RGB] = field(default_factory=lambda: dict(NAMED_TEAM_COLOURS))
    palette: tuple[RGB, ...] = FALLBACK_PALETTE


def luminance(colour: RGB) -> float:
    """Relative brightness 0..1 (Rec. 709 weights), to choose a readable label colour."""
    r, g, b = colour
    return (0.2126 * r + 0.7152 * g + 0.0722 * b) / 255.0


def lighten(colour: RGB, amount: float) -> RGB:
    """``colour`` mixed with white (``amount`` 0..1)."""
    r, g, b = (round(c + (255 - c) * amount) for c in colour)
    return (r, g, b)


def darken(colour: RGB, amount: float) -> RGB:
    """``colour`` mixed with black (``amount`` 0..1)."""
    r, g, b = (round(c * (1.0 - amount)) for c in colour)
    return (r, g, b)
