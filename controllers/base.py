"""The one protocol every controller follows."""

from __future__ import annotations

from typing import Any, Protocol, runtime_checkable

from soccer_sim.observation import Command, Observation


@runtime_checkable
class Controller(Protocol):
    """A control law for one robot.

    ``reset`` is called once before the first tick of an episode, ``act`` once
    per control tick. A controller may keep state between ticks; it must not
    touch the world (it only sees the read-only Observation).
    """

    name: str

    def reset(self, observation: Observation, *, seed: int = 0) -> None:
        """Prepare for a new episode that starts with ``observation``."""
        ...

    def act(self, observation: Observation) -> Command:
        """The command for this tick."""
        ...


def telemetry(controller: Controller) -> dict[str, Any]:
    """What a controller reports about its last tick (mode, saturation, …), if anything."""
    report = getattr(controller, "last_telemetry", None)
    return dict(report) if isinstance(report, dict) else {}
