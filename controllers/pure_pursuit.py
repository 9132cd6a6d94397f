"""Pure pursuit (Belkhouche & Belkhouche 2004, eqs. 12–13): θ_r = λ, ω = λ'.

λ' comes from the relative kinematics (no angle differencing). A sampled
controller holds ω for a whole control tick, so a small feedback on the
wrapped heading error keeps θ from drifting off λ between ticks.
"""

from __future__ import annotations

from typing import Any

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
    """The line of sight from this robot to its target (see :func:`target_of`)."""
    me = observation.me
    x, y, vx, vy = target_of(observation)
    return line_of_sight((me.x, me.y), (me.vx, me.vy), (x, y), (vx, vy))


def drive_speed(speed: float | None, observation: Observation) -> float:
    """The constant forward speed to hold (m/s): ``speed`` or the robot's limit, clamped."""
    limit = observation.robot_spec.max_speed
    return limit if speed is None else max(-limit, min(speed, limit))


class PurePursuit:
    """Head along the line of sight at constant speed.

    ``gain`` (1/s) is the heading-error feedback k in ω = λ' + k·wrap(λ − θ);
    ``speed`` (m/s) is the constant forward speed, None for the robot's limit.
    ω is clamped to the robot's max turn rate; ``last_telemetry["saturated"]``
    says when it was.
    """

    name = "pure_pursuit"

    def __init__(self, gain: float = 30.0, speed: float | None = None) -> None:
        if gain < 0:
            raise ValueError("gain must be >= 0")
        self.gain = gain  # 1/s
        self.speed = speed  # m/s or None
        self.last_telemetry: dict[str, Any] = {}

    def reset(self, observation: Observation, *, seed: int = 0) -> None:
        """Nothing to prepare: pure pursuit has no memory."""
        self.last_telemetry = {}

    def act(self, observation: Observation) -> Command:
        """ω = λ' + k·wrap(λ − θ), clamped; v constant."""
        los = los_of(observation)
        omega, saturated = pursuit_turn_rate(observation.me.theta, los, self.gain,
                                             observation.robot_spec.max_turn_rate)
        self.last_telemetry = {"mode": "pursuit", "los": los.angle, "los_rate": los.rate,
                               "distance": los.distance, "saturated": saturated}
        return Command(drive_speed(self.speed, observation), omega)
