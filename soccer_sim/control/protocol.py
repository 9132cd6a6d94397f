"""The two controller protocols: one robot, or a whole team.

A **robot controller** drives one robot: ``reset(observation, *, seed)`` once
before an episode, then ``act(observation) -> Command`` every control tick.
A match builds one instance per robot.

A **team controller** drives every robot of a team with one object, so that
roles and plans are one decision per tick: it declares ``kind = "team"`` and
receives the team's observations (a tuple, in team order) in
``reset(observations, *, seed)`` and ``act(observations)``, which returns a
command for each of its robots, as a mapping from robot id to
:class:`~soccer_sim.sim.observation.Command` (or a sequence in team order). A
robot it leaves out keeps its last command.

Neither kind may touch the world: everything it may know is in the
observations, which are immutable.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, Literal, Protocol, runtime_checkable

from ..sim.observation import Command, Observation

Kind = Literal["robot", "team"]
TeamCommands = Mapping[int, Command] | Sequence[Command]


@runtime_checkable
class Controller(Protocol):
    """A control law for one robot (``kind = "robot"``, the default)."""

    def reset(self, observation: Observation, *, seed: int = 0) -> None:
        """Prepare for a new episode that starts with ``observation``."""
        ...

    def act(self, observation: Observation) -> Command:
        """The command for this tick."""
        ...


@runtime_checkable
class TeamController(Protocol):
    """A control law for a whole team; its class says ``kind = "team"``."""

    kind: str

    def reset(self, observations: Sequence[Observation], *, seed: int = 0) -> None:
        """Prepare for a new episode; ``observations`` holds one per robot, in team order."""
        ...

    def act(self, observations: Sequence[Observation]) -> TeamCommands:
        """A command for each robot (robot id -> Command, or a sequence in team order)."""
        ...


AnyController = Controller | TeamController


def kind_of(controller: Any) -> Kind:
    """``"team"`` for a team controller (class or instance), else ``"robot"``."""
    return "team" if getattr(controller, "kind", "robot") == "team" else "robot"


def has_protocol_methods(controller: Any) -> bool:
    """True when ``controller`` (a class or an instance) has callable ``reset`` and ``act``."""
    return callable(getattr(controller, "reset", None)) and callable(
        getattr(controller, "act", None))


def telemetry(controller: Any) -> dict[str, Any]:
    """What a controller reports about its last tick (mode, saturation, …), if anything.

    A controller may keep a dict in ``last_telemetry``; drills read ``mode``,
    ``saturated`` and ``switch_time`` from it.
    """
    report = getattr(controller, "last_telemetry", None)
    return dict(report) if isinstance(report, dict) else {}
