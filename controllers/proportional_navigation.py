"""Proportional navigation: the turn rate is N times the line-of-sight rate.

    ω = N·λ'

PN does not point the robot at the target: it nulls the rotation of the line
of sight, which puts the robot on a collision course. Against a straight-line
target λ' decays to zero for N ≥ 2 (it grows without bound for pure pursuit
when v_r/v_b > 2), so PN's turn rate stays bounded to the end and a much
lower turn-rate limit suffices (docs/laws.md).

PN only works with the target ahead: λ' says nothing useful about a target
behind the robot. While |wrap(λ − θ)| exceeds ``acquire`` the robot turns
toward it with the pursuit law ω = λ' + k·wrap(λ − θ) ("acquire" mode),
then switches to PN.
"""

from __future__ import annotations

import math
from typing import Annotated, ClassVar

from mypy_extensions import mypyc_attr

from soccer_sim.control import Param
from soccer_sim.sim.observation import Observation

from .pursuit_law import (
    Speed,
    Steer,
    SteeringLaw,
    Target,
    check_param,
    clamp,
    los_to,
    pursuit_turn_rate,
    wrap_angle,
)


@mypyc_attr(allow_interpreted_subclasses=True)  # users subclass it
class ProportionalNavigation(SteeringLaw):
    """ω = N·λ' at constant speed, after turning toward a target behind the robot.

    ``n`` [-] is the navigation constant N; ``acquire`` (rad) the heading error
    above which the robot first turns toward the target with the pursuit law
    (feedback ``gain``, 1/s); ``speed`` (m/s) as in pure pursuit.
    """

    name: ClassVar[str] = "proportional_navigation"

    def __init__(self,
                 n: Annotated[float, Param("", "navigation constant N", ge=1.0, le=100.0)] = 3.0,
                 acquire: Annotated[float, Param(
                     "rad", "heading error above which the robot turns toward the target "
                     "first", gt=0.0, le=math.pi)] = math.pi / 2,
                 gain: Annotated[float, Param("1/s", "feedback k of the acquire turn",
                                              ge=0.0, le=1e4)] = 30.0,
                 speed: Speed = None,
                 ) -> None:
        super().__init__(gain, speed)
        self.n = check_param("n", n, minimum=1.0)  # [-]
        self.acquire = check_param("acquire", acquire, strict=True)  # rad

    def extra_rate(self, observation: Observation, target: Target, los_angle: float,
                   speed: float, ball: bool) -> float:
        """A term added to N·λ' (rad/s); none for plain PN."""
        return 0.0

    def steer(self, observation: Observation, heading: float, velocity: tuple[float, float],
              speed: float, target: Target, limit: float, ball: bool) -> Steer:
        """N·λ' (plus :meth:`extra_rate`), or the pursuit turn while acquiring."""
        los = los_to(observation, velocity, target)
        if abs(wrap_angle(los.angle - heading)) > self.acquire:
            omega, saturated = pursuit_turn_rate(heading, los, self.gain, limit)
            return Steer(omega, saturated, los, "acquire")
        omega = self.n * los.rate + self.extra_rate(observation, target, los.angle, speed, ball)
        omega, saturated = clamp(omega, limit)
        return Steer(omega, saturated, los, "pn")


__all__ = ["ProportionalNavigation"]
