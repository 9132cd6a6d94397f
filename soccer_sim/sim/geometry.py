"""Plane geometry every controller needs: the line of sight and angle wrapping.

The line-of-sight kinematics are those of Belkhouche & Belkhouche (2004); the
laws built on them live in ``controllers/``.
"""

from __future__ import annotations

import math
from typing import NamedTuple


class LineOfSight(NamedTuple):
    """The line of sight from robot to target at one instant."""

    angle: float  # rad, λ = atan2(y_t − y_r, x_t − x_r)
    rate: float  # rad/s, λ' from relative kinematics
    distance: float  # m, r_d


def line_of_sight(robot_xy: tuple[float, float], robot_vel: tuple[float, float],
                  target_xy: tuple[float, float],
                  target_vel: tuple[float, float]) -> LineOfSight:
    """λ, λ' and r_d; λ' = (x_d y_d' − y_d x_d') / r_d² (no angle differencing)."""
    xd = target_xy[0] - robot_xy[0]
    yd = target_xy[1] - robot_xy[1]
    vxd = target_vel[0] - robot_vel[0]
    vyd = target_vel[1] - robot_vel[1]
    r2 = xd * xd + yd * yd
    if r2 == 0.0:
        return LineOfSight(0.0, 0.0, 0.0)
    return LineOfSight(math.atan2(yd, xd), (xd * vyd - yd * vxd) / r2, math.sqrt(r2))


def wrap_angle(angle: float) -> float:
    """``angle`` wrapped to [−π, π)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi
