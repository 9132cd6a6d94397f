"""Heading regulation then pursuit (Belkhouche & Belkhouche 2004, §IV-A).

If at the start the robot's heading is off the line of sight by more than a
tolerance, it first drives a circular arc at constant ω (radius v/ω), turning
the shorter way, until θ_r = λ; then it switches to pure pursuit. The arc's
last tick uses exactly the ω that lands θ on the predicted λ, so pursuit starts
with no heading error. The switch time is reported in the telemetry.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, ClassVar

from mypy_extensions import mypyc_attr

from soccer_sim.control import Param
from soccer_sim.sim.observation import Command, Observation

from .pure_pursuit import PurePursuit, los_of
from .pursuit_law import Speed, check_param, drive_speed, wrap_angle


@mypyc_attr(allow_interpreted_subclasses=True)  # users subclass it
class HeadingRegulation:
    """The paper's two phases: a constant-ω arc onto the line of sight, then pure pursuit.

    ``tolerance`` (rad): initial |θ − λ| above which the arc phase is used.
    ``turn_rate`` (rad/s): the arc's |ω|, None for the robot's max turn rate;
    either way at most what the robot can drive at its speed (its grip caps
    |v·ω|, see ``RobotSpec.turn_limit``), so the arc really
    is the constant-ω circle of radius v/ω the switch is predicted on.
    ``gain`` and ``speed`` are those of :class:`PurePursuit`. The decision is
    taken once, at ``reset``: a robot already on the LOS pursues from t = 0.
    """

    name: ClassVar[str] = "heading_regulation"

    def __init__(self,
                 tolerance: Annotated[float, Param(
                     "rad", "initial |θ − λ| above which the arc is driven", ge=0.0,
                     le=math.pi)] = 0.05,
                 turn_rate: Annotated[float | None, Param(
                     "rad/s", "the arc's |ω|; null: the robot's max turn rate", gt=0.0)] = None,
                 gain: Annotated[float, Param("1/s", "pursuit heading-error feedback k",
                                              ge=0.0, le=1e4)] = 30.0,
                 speed: Speed = None,
                 ) -> None:
        self.tolerance = check_param("tolerance", tolerance)  # rad
        # rad/s or None
        self.turn_rate = None if turn_rate is None else check_param("turn_rate", turn_rate,
                                                                    strict=True)
        self.pursuit = PurePursuit(gain=gain, speed=speed)
        self.speed = self.pursuit.speed  # m/s or None
        self.phase = "pursuit"
        self.direction = 1.0  # +1 counter-clockwise, −1 clockwise
        self.switch_time: float | None = None  # s, end of the arc phase
        self.last_telemetry: dict[str, Any] = {}

    def reset(self, observation: Observation, *, seed: int = 0) -> None:
        """Decide whether an arc is needed and which way to turn."""
        self.pursuit.reset(observation, seed=seed)
        error = wrap_angle(los_of(observation).angle - observation.me.theta)
        self.switch_time = None
        if abs(error) > self.tolerance:
            self.phase = "regulate"
            # wrap_angle maps exactly 180° to −π: a tie turns clockwise.
            self.direction = 1.0 if error > 0 else -1.0
        else:
            self.phase = "pursuit"
        self.last_telemetry = {}

    def act(self, observation: Observation) -> Command:
        """The arc's constant ω until θ reaches λ, then the pursuit law."""
        if self.phase == "pursuit":
            command = self.pursuit.act(observation)
            self.last_telemetry = {**self.pursuit.last_telemetry,
                                   "switch_time": self.switch_time}
            return command
        spec = observation.robot_spec
        v = drive_speed(self.speed, observation)
        limit = spec.turn_limit(v)
        w_arc = min(self.turn_rate or limit, limit)
        dt = observation.control_dt
        los = los_of(observation)
        # Angle still to turn in the chosen direction, in [0, 2π): near 180° the
        # wrapped error may flip sign, the turning direction must not. A value
        # just below 2π means θ has just passed λ.
        remaining = (self.direction * (los.angle - observation.me.theta)) % (2 * math.pi)
        if remaining > 2 * math.pi - 2 * w_arc * dt:
            remaining -= 2 * math.pi
        # ... and what is left at the end of this tick if the arc continues: the
        # LOS moves by λ'·dt while the heading moves by ω·dt.
        if remaining + self.direction * los.rate * dt <= w_arc * dt:
            # Last tick of the arc: land θ on the predicted λ exactly.
            omega = self.direction * remaining / dt + los.rate
            omega = max(-limit, min(omega, limit))
            self.phase = "pursuit"
            self.switch_time = observation.time + dt
        else:
            omega = self.direction * w_arc
        self.last_telemetry = {"mode": "regulate", "los": los.angle, "los_rate": los.rate,
                               "distance": los.distance, "saturated": False,
                               "switch_time": self.switch_time}
        return Command(v, omega)


__all__ = ["HeadingRegulation"]
