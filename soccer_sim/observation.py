"""What a controller sees (read-only snapshots) and what it answers (Command)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from dataclasses import field as dataclass_field
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from .field import FieldSpec, RobotSpec


@dataclass(frozen=True, slots=True)
class Command:
    """A unicycle command for one robot, held until the next control tick."""

    v: float = 0.0  # m/s, forward speed (negative drives backwards)
    omega: float = 0.0  # rad/s, turn rate, counter-clockwise positive
    kick: float = 0.0  # m/s, requested kick speed (0: no kick); needs a kicker

    def is_finite(self) -> bool:
        """True when every component is a finite number."""
        return math.isfinite(self.v) and math.isfinite(self.omega) and math.isfinite(self.kick)


@dataclass(frozen=True, slots=True)
class RobotState:
    """One robot at one instant."""

    id: int  # index in the world, in the order robots were added
    team: str  # team name, e.g. "blue" or "yellow"
    x: float  # m
    y: float  # m
    theta: float  # rad, heading, unwrapped (accumulates turns)
    vx: float  # m/s
    vy: float  # m/s
    omega: float  # rad/s

    @property
    def position(self) -> tuple[float, float]:
        """(x, y) in metres."""
        return (self.x, self.y)

    @property
    def speed(self) -> float:
        """Forward speed along the heading (m/s)."""
        return self.vx * math.cos(self.theta) + self.vy * math.sin(self.theta)


@dataclass(frozen=True, slots=True)
class BallState:
    """The ball at one instant."""

    x: float  # m
    y: float  # m
    vx: float  # m/s
    vy: float  # m/s

    @property
    def position(self) -> tuple[float, float]:
        """(x, y) in metres."""
        return (self.x, self.y)

    @property
    def velocity(self) -> tuple[float, float]:
        """(vx, vy) in m/s."""
        return (self.vx, self.vy)


@dataclass(frozen=True, slots=True)
class PointTarget:
    """A scripted point target (not a physical body), as in the paper."""

    x: float  # m
    y: float  # m
    vx: float  # m/s
    vy: float  # m/s

    @property
    def position(self) -> tuple[float, float]:
        """(x, y) in metres."""
        return (self.x, self.y)


@dataclass(frozen=True, slots=True)
class Observation:
    """Everything a controller may read on one control tick."""

    time: float  # s since the world was built
    me: RobotState
    ball: BallState
    robots: tuple[RobotState, ...]  # every robot, ``me`` included, by id
    field: FieldSpec
    robot_spec: RobotSpec  # this robot's limits
    control_dt: float  # s, time until the next tick
    target: PointTarget | None = None  # the drill's scripted target, if any
    extras: dict[str, object] = dataclass_field(default_factory=dict)  # referee info etc.

    @property
    def teammates(self) -> tuple[RobotState, ...]:
        """Robots of my team other than me."""
        return tuple(r for r in self.robots if r.team == self.me.team and r.id != self.me.id)

    @property
    def opponents(self) -> tuple[RobotState, ...]:
        """Robots of other teams."""
        return tuple(r for r in self.robots if r.team != self.me.team)
