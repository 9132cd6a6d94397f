"""The pursuit law's turn rate, shared by every controller that pursues something.

The line-of-sight kinematics it steers by are core geometry
(:mod:`soccer_sim.geometry`), re-exported here for the laws.
"""

from __future__ import annotations

from soccer_sim.geometry import LineOfSight, line_of_sight, wrap_angle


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


__all__ = ["LineOfSight", "line_of_sight", "pursuit_turn_rate", "wrap_angle"]
