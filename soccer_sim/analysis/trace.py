"""What the analysis reads: a match's states, commands and events, tick by tick.

A :class:`Trace` is built from a recording (:meth:`Trace.from_recording`) or
collected from a live match by a :class:`TraceCollector` (a match listener that
takes each tick's :class:`~soccer_sim.match.game.TickRecord` and the world's
state after it). Both give the same arrays, bit for bit, so one function,
:func:`soccer_sim.analysis.analyze`, computes the statistics of either.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..match.game import Match, MatchSpec, TickRecord
from ..replay.recording import Recording
from ..sim.field import FieldSpec
from ..sim.rules import RulesSpec


@dataclass(frozen=True, eq=False)
class Trace:
    """One match as numbers: state k is the world before the first tick (k = 0) or
    after tick k; ``commands[k - 1]`` led to state k."""

    spec: MatchSpec
    field: FieldSpec
    teams: tuple[str, ...]  # by robot id
    controllers: tuple[str, ...]  # by robot id: the label of what drove it
    times: np.ndarray  # (T+1,) s
    robots: np.ndarray  # (T+1, N, 6) x, y, θ, vx, vy, ω (m, rad, m/s, rad/s)
    ball: np.ndarray  # (T+1, 4) x, y, vx, vy (m, m/s)
    commands: np.ndarray  # (T, N, 3) v, ω, kick
    events: tuple[dict[str, Any], ...]  # the match's events, as MatchEvent.to_dict() gives
    team_labels: dict[str, str]  # team -> controller label as the result names it

    @property
    def rules(self) -> RulesSpec:
        """The rules the match was played by."""
        return self.spec.rules_for(self.field)

    @property
    def ticks(self) -> int:
        """Control ticks played."""
        return int(self.commands.shape[0])

    @property
    def control_dt(self) -> float:
        """Seconds per control tick."""
        return float(self.spec.control_dt)

    @classmethod
    def from_recording(cls, rec: Recording) -> Trace:
        """The trace of a recording read with :func:`soccer_sim.replay.load`."""
        spec = rec.spec
        robots_meta = rec.meta["robots"]
        teams = tuple(str(r["team"]) for r in robots_meta)
        controllers = tuple(str(r.get("controller", "")) for r in robots_meta)
        labels = {team: spec.controller(team).label for team in ("blue", "yellow")}
        return cls(spec, rec.field_spec, teams, controllers, rec.times, rec.robots,
                   rec.ball, rec.commands, tuple(rec.meta.get("events", [])), labels)


class TraceCollector:
    """Collects a live match's trace: attach it before the first tick.

    Example::

        match = Match(spec)
        collector = TraceCollector(match)
        match.run()
        analysis = analyze(collector.trace())
    """

    def __init__(self, match: Match) -> None:
        if match.world.tick != 0:
            raise ValueError("attach the collector before the first tick")
        self.match = match
        world = match.world
        self._n = len(world.robot_ids)
        self._times: list[float] = [world.time]
        self._states: list[tuple[float, ...]] = [world.state_values()]
        self._commands: list[tuple[float, ...]] = []
        # the events before the first tick (the first kickoff) are in no tick record
        self._events: list[dict[str, Any]] = [e.to_dict() for e in match.events]
        match.listeners.append(self)

    def __call__(self, match: Match, record: TickRecord) -> None:
        """Take one tick: its commands and events, and the state after it."""
        world = match.world
        self._times.append(world.time)
        self._states.append(world.state_values())
        self._commands.append(tuple(x for c in record.commands for x in (c.v, c.omega, c.kick)))
        self._events.extend(e.to_dict() for e in record.events)

    def trace(self) -> Trace:
        """The trace so far."""
        match = self.match
        n = self._n
        states = np.array(self._states, dtype=np.float64)
        commands = np.array(self._commands, dtype=np.float64).reshape(-1, n, 3)
        world = match.world
        return Trace(match.spec, match.field,
                     tuple(world.robot_team(i) for i in world.robot_ids),
                     tuple(match.driver_label(i) for i in world.robot_ids),
                     np.array(self._times, dtype=np.float64),
                     states[:, :6 * n].reshape(-1, n, 6), states[:, 6 * n:].copy(),
                     commands, tuple(self._events), match.result().controllers)
