"""A human at the keyboard, as just another controller.

The controller never reads the keyboard itself (and never imports pygame):
the window loop hands it the names of the keys held down each frame with
:meth:`KeyboardController.set_keys`, so tests drive it with plain sets of
names. Keys (pygame's names): ``up``/``w`` forward, ``down``/``s`` backward,
``left``/``a`` turn left, ``right``/``d`` turn right, ``left shift`` for a
slow, precise mode, ``k`` or ``x`` to kick (where robots have a kicker).
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Annotated

from soccer_sim.control import Param
from soccer_sim.sim.observation import Command, Observation

FORWARD = frozenset({"up", "w"})
BACKWARD = frozenset({"down", "s"})
LEFT = frozenset({"left", "a"})
RIGHT = frozenset({"right", "d"})
SLOW = frozenset({"left shift", "right shift"})
KICK = frozenset({"k", "x"})


class KeyboardController:
    """A human at the keyboard: arrows or WASD drive, shift is slow, K or X kicks."""

    name = "keyboard"

    def __init__(self,
                 speed: Annotated[float | None, Param(
                     "m/s", "speed at full forward; null: the robot's max", gt=0.0)] = None,
                 turn_rate: Annotated[float, Param(
                     "rad/s", "turn rate at full turn", gt=0.0)] = 5.0) -> None:
        self.speed = speed  # m/s at full forward; None: the robot's max speed
        self.turn_rate = turn_rate  # rad/s at full turn (a robot's max is too quick for hands)
        self.pressed: frozenset[str] = frozenset()
        self.last_telemetry: dict[str, object] = {}

    def set_keys(self, keys: Iterable[str]) -> None:
        """The keys held down now (pygame key names, e.g. ``"up"``, ``"left shift"``)."""
        self.pressed = frozenset(keys)

    def reset(self, observation: Observation, *, seed: int = 0) -> None:
        """Forget held keys."""
        self.pressed = frozenset()

    def act(self, observation: Observation) -> Command:
        """Speed from up/down, turn from left/right, kick from k/x."""
        keys = self.pressed
        spec = observation.robot_spec
        forward = (1.0 if keys & FORWARD else 0.0) - (1.0 if keys & BACKWARD else 0.0)
        turn = (1.0 if keys & LEFT else 0.0) - (1.0 if keys & RIGHT else 0.0)
        scale = 0.35 if keys & SLOW else 1.0
        speed = spec.max_speed if self.speed is None else min(self.speed, spec.max_speed)
        omega = min(self.turn_rate, spec.max_turn_rate)
        kick = spec.kicker.max_speed if (keys & KICK and spec.kicker is not None) else 0.0
        self.last_telemetry = {"keys": sorted(keys)}
        return Command(forward * speed * scale, turn * omega * scale, kick)
