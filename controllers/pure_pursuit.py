"""Pure pursuit (Belkhouche & Belkhouche 2004, eqs. 12–13): θ_r = λ, ω = λ'.

λ' comes from the relative kinematics (no angle differencing). A sampled
controller holds ω for a whole control tick, so a small feedback on the
wrapped heading error keeps θ from drifting off λ between ticks.
"""

from __future__ import annotations

import math
from typing import Annotated, Any

from soccer_sim.control import Param
from soccer_sim.observation import Command, Observation

from .pursuit_law import LineOfSight, line_of_sight, pursuit_turn_rate


def target_of(observation: Observation) -> tuple[float, float, float, float]:
    """(x, y, vx, vy) of what to pursue: the scripted target if set, else the ball."""
    t = observation.target
    if t is not None:
        return t.x, t.y, t.vx, t.vy
    b = observation.ball
    return b.x, b.y, b.vx, b.vy


def los_of(observation: Observation) -> LineOfSight:
    """The line of sight from this robot to its target (see :func:`target_of`).

    The robot's velocity in λ' is its forward speed along its heading θ: a
    unicycle moves along θ. The body's velocity vector itself points along the
    chord of the next physics step, ω·dt/2 ahead of θ, and that lead (ω/480 rad
    at 240 Hz physics) would make λ' depend on the physics rate near capture.
    """
    me = observation.me
    x, y, vx, vy = target_of(observation)
    c, s = math.cos(me.theta), math.sin(me.theta)
    speed = me.vx * c + me.vy * s
    return line_of_sight((me.x, me.y), (speed * c, speed * s), (x, y), (vx, vy))


def drive_speed(speed: float | None, observation: Observation) -> float:
    """The constant forward speed to hold (m/s): ``speed`` or the robot's limit, clamped."""
    limit = observation.robot_spec.max_speed
    return limit if speed is None else min(speed, limit)


def check_param(name: str, value: Any, *, minimum: float = 0.0, strict: bool = False) -> float:
    """``value`` as a finite float >= ``minimum`` (> if ``strict``), or a ValueError.

    Controller parameters come from YAML drill files; a bool, a string, NaN or
    infinity must fail with a message naming the parameter, not deep in ``act``.
    """
    if isinstance(value, bool) or not isinstance(value, int | float) \
            or not math.isfinite(value):
        raise ValueError(f"{name} must be a finite number, got {value!r}")
    if value < minimum or (strict and value == minimum):
        raise ValueError(f"{name} must be {'>' if strict else '>='} {minimum:g}, got {value!r}")
    return float(value)


class PurePursuit:
    """The paper's pure pursuit: ω = λ' + k·wrap(λ − θ) at constant speed (θ → λ).

    ``gain`` (1/s) is the heading-error feedback k in ω = λ' + k·wrap(λ − θ);
    ``speed`` (m/s, >= 0) is the constant forward speed, None for the robot's
    limit (a larger one is clamped to it). ω is clamped to what the robot can
    drive at that speed (``RobotSpec.turn_limit``: its max turn rate and its grip);
    ``last_telemetry["saturated"]`` says when it was.
    """

    name = "pure_pursuit"

    def __init__(self,
                 gain: Annotated[float, Param("1/s", "heading-error feedback k",
                                              ge=0.0, le=1e4)] = 30.0,
                 speed: Annotated[float | None, Param(
                     "m/s", "forward speed; null: the robot's max speed", ge=0.0)] = None,
                 ) -> None:
        self.gain = check_param("gain", gain)  # 1/s
        self.speed = None if speed is None else check_param("speed", speed)  # m/s or None
        self.last_telemetry: dict[str, Any] = {}

    def reset(self, observation: Observation, *, seed: int = 0) -> None:
        """Nothing to prepare: pure pursuit has no memory."""
        self.last_telemetry = {}

    def act(self, observation: Observation) -> Command:
        """ω = λ' + k·wrap(λ − θ), clamped; v constant."""
        los = los_of(observation)
        v = drive_speed(self.speed, observation)
        omega, saturated = pursuit_turn_rate(observation.me.theta, los, self.gain,
                                             observation.robot_spec.turn_limit(v))
        self.last_telemetry = {"mode": "pursuit", "los": los.angle, "los_rate": los.rate,
                               "distance": los.distance, "saturated": saturated}
        return Command(v, omega)
