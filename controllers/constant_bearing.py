"""Constant bearing (parallel navigation): head on the collision course.

    θ* = λ + asin(q·sin(θ_b − λ)),   q = v_b / v_r
    ω  = θ*' + k·wrap(θ* − θ)

On that heading the robot's and the target's velocities normal to the line of
sight are equal, so the LOS keeps its direction (λ' ≈ 0) and, against a
straight-line target, the robot drives a straight line to the collision
point. θ*' = λ' + q·cos(θ_b − λ)·(θ_b' − λ') / √(1 − q²·sin²(θ_b − λ)), with the
target's turn rate θ_b' = (v_b × a_b)/|v_b|² from its acceleration (zero for a
ball, which only slows down).

No collision course exists when |q·sin(θ_b − λ)| > 1 or when on it the range
would not close (v_r·cos(θ* − λ) ≤ v_b·cos(θ_b − λ)); the law then falls back
to pure pursuit, θ* = λ ("pursuit" mode).
"""

from __future__ import annotations

import math
from typing import ClassVar

from mypy_extensions import mypyc_attr

from soccer_sim.sim.observation import Observation

from .pursuit_law import Steer, SteeringLaw, Target, clamp, los_to, wrap_angle


@mypyc_attr(allow_interpreted_subclasses=True)  # users subclass it
class ConstantBearing(SteeringLaw):
    """The collision-course heading at constant speed: ``gain`` k (1/s), ``speed`` (m/s)."""

    name: ClassVar[str] = "constant_bearing"

    def steer(self, observation: Observation, heading: float, velocity: tuple[float, float],
              speed: float, target: Target, limit: float, ball: bool) -> Steer:
        """θ*' + k·wrap(θ* − θ) on the collision course, else pure pursuit."""
        los = los_to(observation, velocity, target)
        lam = los.angle
        vbx, vby = target[2], target[3]
        vb = math.hypot(vbx, vby)
        if speed > 1e-9 and vb > 1e-9:
            beta = math.atan2(vby, vbx) - lam
            sb, cb = math.sin(beta), math.cos(beta)
            q = vb / speed
            arg = q * sb
            if abs(arg) < 1.0:
                lead = math.asin(arg)
                if speed * math.cos(lead) > vb * cb:  # the range closes on this course
                    ax, ay = self.target_accel(observation, target, ball)
                    turn = (vbx * ay - vby * ax) / (vb * vb)  # θ_b', rad/s
                    rate = los.rate + q * cb * (turn - los.rate) / math.sqrt(1.0 - arg * arg)
                    omega = rate + self.gain * wrap_angle(lam + lead - heading)
                    omega, saturated = clamp(omega, limit)
                    return Steer(omega, saturated, los, "collision")
        omega = los.rate + self.gain * wrap_angle(lam - heading)
        omega, saturated = clamp(omega, limit)
        return Steer(omega, saturated, los, "pursuit")


__all__ = ["ConstantBearing"]
