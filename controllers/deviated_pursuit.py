"""Deviated pursuit: pure pursuit with a fixed lead angle δ.

    θ_r = λ + s·δ,    ω = λ' + k·wrap(λ + s·δ − θ)

s = ±1 is the side the target crosses the line of sight toward (the sign of
its velocity normal to the LOS, n = (−sin λ, cos λ)), so the robot leads the
target instead of trailing it; s = 0 (pure pursuit) for a target moving along
the LOS. δ = 0 is pure pursuit; δ equal to the collision-course angle
asin((v_b/v_r)·sin(θ_b − λ)) would be parallel navigation.
"""

from __future__ import annotations

import math
from typing import Annotated, ClassVar

from mypy_extensions import mypyc_attr

from soccer_sim.control import Param
from soccer_sim.sim.observation import Observation

from .pursuit_law import (
    Gain,
    Speed,
    Steer,
    SteeringLaw,
    Target,
    check_param,
    clamp,
    los_to,
    wrap_angle,
)

_CROSSING = 1e-3  # m/s, normal speed below which the target counts as moving along the LOS


@mypyc_attr(allow_interpreted_subclasses=True)  # users subclass it
class DeviatedPursuit(SteeringLaw):
    """θ = λ + s·δ at constant speed: ``lead`` δ (rad), ``gain`` k (1/s), ``speed`` (m/s)."""

    name: ClassVar[str] = "deviated_pursuit"

    def __init__(self,
                 lead: Annotated[float, Param("rad", "lead angle δ ahead of the LOS",
                                              ge=0.0, le=1.2)] = 0.15,
                 gain: Gain = 30.0,
                 speed: Speed = None,
                 ) -> None:
        super().__init__(gain, speed)
        self.lead = check_param("lead", lead)  # rad

    def steer(self, observation: Observation, heading: float, velocity: tuple[float, float],
              speed: float, target: Target, limit: float, ball: bool) -> Steer:
        """ω = λ' + k·wrap(λ + s·δ − θ), clamped."""
        los = los_to(observation, velocity, target)
        lam = los.angle
        normal = -target[2] * math.sin(lam) + target[3] * math.cos(lam)
        side = 1.0 if normal > _CROSSING else -1.0 if normal < -_CROSSING else 0.0
        omega = los.rate + self.gain * wrap_angle(lam + side * self.lead - heading)
        omega, saturated = clamp(omega, limit)
        return Steer(omega, saturated, los, "deviated" if side else "pursuit")


__all__ = ["DeviatedPursuit"]
