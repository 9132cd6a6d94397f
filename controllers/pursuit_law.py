"""The line-of-sight kinematics of Belkhouche & Belkhouche (2004), as pure functions.

Shared by every controller that pursues something (drills, the match AI).
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class LineOfSight:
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


def pursuit_turn_rate(heading: float, los: LineOfSight, gain: float,
                      max_turn_rate: float) -> tuple[float, bool]:
    """ω = λ' + k·wrap(λ − θ), clamped to ±max_turn_rate; returns (ω, saturated).

    The feedback term keeps a sampled controller from drifting off θ = λ.
    """
    omega = los.rate + gain * wrap_angle(los.angle - heading)
    if omega > max_turn_rate:
        return max_turn_rate, True
    if omega < -max_turn_rate:
        return -max_turn_rate, True
    return omega, False
