"""Trivial controllers: useful as opponents, in tests and as examples."""

from __future__ import annotations

from typing import Annotated, ClassVar

from mypy_extensions import mypyc_attr

from soccer_sim.control import Param
from soccer_sim.sim.observation import Command, Observation


@mypyc_attr(allow_interpreted_subclasses=True)  # users subclass it
class Idle:
    """Stands still."""

    name: ClassVar[str] = "idle"

    def reset(self, observation: Observation, *, seed: int = 0) -> None:
        """Nothing to prepare."""

    def act(self, observation: Observation) -> Command:
        """Always (0, 0)."""
        return Command(0.0, 0.0)


@mypyc_attr(allow_interpreted_subclasses=True)  # users subclass it
class Constant:
    """Drives a constant (v, ω): a straight line or a circle."""

    name: ClassVar[str] = "constant"

    def __init__(self, v: Annotated[float, Param("m/s", "forward speed")] = 0.5,
                 omega: Annotated[float, Param("rad/s", "turn rate")] = 0.0) -> None:
        self.v = v  # m/s
        self.omega = omega  # rad/s

    def reset(self, observation: Observation, *, seed: int = 0) -> None:
        """Nothing to prepare."""

    def act(self, observation: Observation) -> Command:
        """Always the same command."""
        return Command(self.v, self.omega)
