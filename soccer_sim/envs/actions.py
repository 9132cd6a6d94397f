"""Actions: normalised (v, ω[, kick]) in [-1, 1] to robot commands.

A robot's action is ``(v, ω)`` in [-1, 1]²: the share of its ``max_speed``
(negative drives backwards) and of its ``max_turn_rate`` (counter-clockwise
positive). On a field whose robots have a kicker a third component is the kick:
``a > 0`` asks for a kick at ``a`` × the kicker's ``max_speed`` this tick, ``a ≤ 0``
for none. The world then applies its usual limits on top (acceleration ramps,
the grip's cap on the turn rate), exactly as for any controller's command.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from gymnasium import spaces

from ..sim.field import RobotSpec
from ..sim.observation import Command


def action_size(robot: RobotSpec) -> int:
    """2 for (v, ω), 3 when the robot has a kicker."""
    return 3 if robot.kicker is not None else 2


def action_space(robot: RobotSpec, robots: int | None = None) -> spaces.Box:
    """The Box of one robot's action, or of ``robots`` robots' actions (one row each)."""
    n = action_size(robot)
    shape = (n,) if robots is None else (robots, n)
    return spaces.Box(-1.0, 1.0, shape=shape, dtype=np.float32)


class ActionDecoder:
    """Turns one robot's normalised action into a :class:`Command`."""

    def __init__(self, robot: RobotSpec) -> None:
        self.v_max = robot.max_speed  # m/s
        self.w_max = robot.max_turn_rate  # rad/s
        self.kick_max = robot.kicker.max_speed if robot.kicker is not None else 0.0  # m/s
        self.size = action_size(robot)

    def command(self, action: Sequence[float]) -> Command:
        """The command for ``action`` (each component clipped to [-1, 1]); a NaN is a
        ValueError, since it would mean the policy itself is broken."""
        if len(action) != self.size:
            raise ValueError(f"expected an action of {self.size} numbers, got {len(action)}")
        v, w = float(action[0]), float(action[1])
        kick = float(action[2]) if self.size == 3 else 0.0
        if v != v or w != w or kick != kick:  # NaN, without a call per number
            raise ValueError(f"action contains NaN: {list(action)}")
        v = -1.0 if v < -1.0 else (1.0 if v > 1.0 else v)
        w = -1.0 if w < -1.0 else (1.0 if w > 1.0 else w)
        kick = 0.0 if kick <= 0.0 else min(kick, 1.0) * self.kick_max
        return Command(v * self.v_max, w * self.w_max, kick)

    def commands(self, actions: np.ndarray, robot_ids: Sequence[int]) -> dict[int, Command]:
        """Commands for several robots from one row of ``actions`` each."""
        rows = np.asarray(actions, dtype=np.float64).reshape(len(robot_ids), self.size).tolist()
        return {rid: self.command(row) for rid, row in zip(robot_ids, rows, strict=True)}


__all__ = ["ActionDecoder", "action_size", "action_space"]
