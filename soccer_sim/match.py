"""Matches: two teams of unicycle robots, a referee, a clock and a result.

A :class:`MatchSpec` says everything that decides a match (field, team size,
controllers, duration, seed, rates, referee settings); :class:`Match` builds
the world from it and steps it one control tick at a time, asking each robot's
controller for a command (or taking recorded commands, for a replay), then
letting the :class:`~soccer_sim.referee.Referee` apply the rules. Same spec,
same match, bit for bit.

Teams: ``blue`` defends the left goal (x = x_min) and attacks right;
``yellow`` the opposite. A team's robots are ordered; the default AI gives
index 0 the striker, index 1 the goalkeeper, then support and defenders in
turn (see ``controllers/team_ai.py``), and the kickoff formation puts them in
matching places.
"""

from __future__ import annotations

import hashlib
import json
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from pydantic import Field

from .config import Spec
from .errors import ConfigError
from .field import FieldSpec, load_field
from .observation import Command, Observation
from .referee import DEFENDS_DEFAULT, TEAMS, MatchEvent, Referee, Side
from .world import World, WorldState

DEFAULT_DURATION = 60.0  # s of match time; a VSS half is 300 s
DEFENDS: dict[str, Side] = DEFENDS_DEFAULT


class MatchSpec(Spec):
    """Everything that decides a match; hashed into recordings."""

    field: str = "vss"  # a bundled field name or a YAML path
    team_size: int = Field(3, ge=1, le=11)  # robots per team
    blue: str = "default_ai"  # controller name (registry) of the blue team
    yellow: str = "default_ai"  # controller name of the yellow team
    duration: float = Field(DEFAULT_DURATION, gt=0.0)  # s of match time
    seed: int = Field(0, ge=0)  # seeds world.rng (kickoff toss, formation jitter) and controllers
    physics_dt: float = Field(1 / 240, gt=0.0)  # s
    control_dt: float = Field(1 / 60, gt=0.0)  # s, controllers and referee run at this rate
    stuck_time: float = Field(10.0, gt=0.0)  # s without ball progress before a free ball
    stuck_distance: float = Field(0.05, gt=0.0)  # m, what counts as progress

    def load_field(self) -> FieldSpec:
        """The field this match is played on."""
        return load_field(self.field)

    def config_hash(self, field_spec: FieldSpec | None = None) -> str:
        """SHA-256 of this spec and of the field's full definition (not just its name)."""
        field_spec = field_spec or self.load_field()
        blob = json.dumps({"match": self.model_dump(mode="json"),
                           "field": field_spec.model_dump(mode="json")},
                          sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(blob.encode()).hexdigest()


@dataclass
class MatchResult:
    """How a match ended."""

    spec: MatchSpec
    score: dict[str, int]  # goals by team
    events: list[MatchEvent]
    controllers: dict[str, str]  # team -> controller name (a human robot is noted)
    ticks: int  # control ticks played
    sim_time: float  # s of match time
    wall_time: float  # s of real time it took
    final_hash: str = ""  # digest of the last state
    finished: bool = True  # False: stopped before the clock ran out (a window closed early)

    @property
    def winner(self) -> str | None:
        """The team with more goals, or None for a draw."""
        if self.score["blue"] == self.score["yellow"]:
            return None
        return "blue" if self.score["blue"] > self.score["yellow"] else "yellow"

    def to_dict(self) -> dict[str, Any]:
        """One JSON-ready object (what ``soccer-sim match --json`` prints)."""
        return {
            "score": dict(self.score),
            "winner": self.winner,
            "events": [e.to_dict() for e in self.events],
            "seed": self.spec.seed,
            "controllers": dict(self.controllers),
            "field": self.spec.field,
            "team_size": self.spec.team_size,
            "duration": self.sim_time,
            "finished": self.finished,
            "wall_time": round(self.wall_time, 4),
            "ticks": self.ticks,
            "x_real_time": round(self.sim_time / self.wall_time, 1) if self.wall_time > 0 else None,
            "final_hash": self.final_hash,
        }

    def summary(self) -> str:
        """A few human-readable lines."""
        s = self.score
        lines = [f"blue ({self.controllers['blue']}) {s['blue']} - {s['yellow']} "
                 f"yellow ({self.controllers['yellow']})   "
                 f"{self.sim_time:.1f} s in {self.wall_time:.2f} s wall "
                 f"({self.sim_time / max(self.wall_time, 1e-9):.0f}x real time), "
                 f"seed {self.spec.seed}"
                 + ("" if self.finished else
                    f"   (stopped at {self.sim_time:.1f} of {self.spec.duration:g} s)")]
        for e in self.events:
            if e.kind == "goal" and e.score:
                lines.append(f"  {e.time:7.2f} s  goal {e.team:<6} ({e.side} goal)  "
                             f"{e.score[0]}-{e.score[1]}")
            elif e.kind == "free_ball" and e.position:
                lines.append(f"  {e.time:7.2f} s  free ball at "
                             f"({e.position[0]:.2f}, {e.position[1]:.2f})")
            elif e.kind == "kickoff":
                lines.append(f"  {e.time:7.2f} s  kickoff {e.team}")
            elif e.kind == "end":
                lines.append(f"  {e.time:7.2f} s  end")
            elif e.kind == "controller_error":
                lines.append(f"  {e.time:7.2f} s  robot {e.robot} ({e.team}) benched: "
                             f"its controller failed ({e.detail})")
        return "\n".join(lines)


@dataclass
class TickRecord:
    """What one control tick did (handed to tick listeners such as a recorder)."""

    tick: int
    commands: list[Command]  # by robot id, as applied this tick
    events: list[MatchEvent] = field(default_factory=list)


def parse_robot_ref(text: str, team_size: int) -> tuple[str, int]:
    """``"blue:0"`` -> ("blue", 0); a bare team name means its robot 0."""
    team, _, index = text.partition(":")
    if team not in TEAMS:
        raise ConfigError(f"unknown team {team!r} in {text!r} (use blue:N or yellow:N)",
                          key_path="human")
    try:
        k = int(index) if index else 0
    except ValueError:
        raise ConfigError(f"robot index must be an integer in {text!r}",
                          key_path="human") from None
    if not 0 <= k < team_size:
        raise ConfigError(f"robot index {k} out of range 0..{team_size - 1}",
                          key_path="human")
    return team, k


class Match:
    """One match, stepped a control tick at a time.

    ``controllers`` overrides some robots' controllers (by robot id), e.g. a
    keyboard controller for a human. With ``scripted=True`` no controllers are
    built and :meth:`step` must be given every robot's command (replays).
    """

    def __init__(self, spec: MatchSpec, *, controllers: Mapping[int, Any] | None = None,
                 scripted: bool = False, field_spec: FieldSpec | None = None) -> None:
        self.spec = spec
        self.field = field_spec or spec.load_field()
        if self.field.goal is None:
            raise ConfigError(f"field {self.field.name!r} has no goals; matches need goals",
                              key_path="field")
        self.world = World(self.field, physics_dt=spec.physics_dt, control_dt=spec.control_dt,
                           seed=spec.seed)
        world = self.world
        # Robots are added blue first, team order within a team: ids are stable.
        self.teams: dict[str, list[int]] = {}
        for team in TEAMS:
            self.teams[team] = [world.add_robot(team, (0.0, 0.0, 0.0))
                                for _ in range(spec.team_size)]
        # Park robots apart before the first kickoff so no two start overlapped.
        for team in TEAMS:
            for k, robot_id in enumerate(self.teams[team]):
                world.place_robot(robot_id, (-1.0 + 0.2 * k, 5.0 + robot_id, 0.0))
        self.referee = Referee(world, self.teams, DEFENDS, duration=spec.duration,
                               stuck_time=spec.stuck_time, stuck_distance=spec.stuck_distance)
        # The coin toss for the first kickoff comes from the seeded world rng.
        first = TEAMS[int(world.rng.integers(0, 2))]
        try:
            self.referee.kickoff(first)
        except ValueError as exc:  # no legal formation: too many robots for the field
            raise ConfigError(str(exc), key_path="team_size") from None
        self.scripted = scripted
        self.controllers: list[Any] = []
        self.controller_names = {"blue": spec.blue, "yellow": spec.yellow}
        # Each robot's controller name as it was given (a benched robot keeps its name
        # here) and when its controller was benched, by robot id.
        self.robot_controllers = [self.controller_names[world.robot_team(i)]
                                  for i in world.robot_ids]
        self.benched: dict[int, float] = {}
        self._own_team_controller: set[int] = set()  # robots playing their team's controller
        self._extras: list[dict[str, object]] = []
        for robot_id in world.robot_ids:
            team = world.robot_team(robot_id)
            self._extras.append({
                "team_index": self.teams[team].index(robot_id),
                "team_ids": tuple(self.teams[team]),
                "team_size": spec.team_size,
                "attack_side": "right" if DEFENDS[team] == "left" else "left",
                "defend_side": DEFENDS[team],
            })
        self._specs = [world.robot_spec(i) for i in world.robot_ids]
        if not scripted:
            self._build_controllers(controllers or {})
        self.commands: list[Command] = [Command() for _ in world.robot_ids]
        self.listeners: list[Callable[[Match, TickRecord], None]] = []
        self.wall_time = 0.0

    def _build_controllers(self, overrides: Mapping[int, Any]) -> None:
        from controllers import make_controller
        self.controllers = []
        for robot_id in self.world.robot_ids:
            if robot_id in overrides:
                ctrl = overrides[robot_id]
                self.robot_controllers[robot_id] = getattr(ctrl, "name", "?")
            else:
                team = self.world.robot_team(robot_id)
                ctrl = make_controller(self.controller_names[team])
                self._own_team_controller.add(robot_id)
            self.controllers.append(ctrl)
        observations = self.observations()
        for robot_id, ctrl in enumerate(self.controllers):
            ctrl.reset(observations[robot_id], seed=self.spec.seed * 1000 + robot_id)

    def set_controller(self, robot_id: int, controller: Any) -> None:
        """Replace one robot's controller (e.g. hand it to a human) mid-match."""
        controller.reset(self.observations()[robot_id], seed=self.spec.seed * 1000 + robot_id)
        self.controllers[robot_id] = controller
        self.robot_controllers[robot_id] = getattr(controller, "name", "?")
        self._own_team_controller.discard(robot_id)

    # ------------------------------------------------------------------ ticks
    @property
    def finished(self) -> bool:
        """True once the clock has run out."""
        return self.referee.finished

    @property
    def time(self) -> float:
        """Match time (s)."""
        return self.world.time

    @property
    def score(self) -> dict[str, int]:
        """Goals by team so far."""
        return self.referee.score

    @property
    def events(self) -> list[MatchEvent]:
        """The referee's events so far."""
        return self.referee.events

    def state(self) -> WorldState:
        """The world's state now."""
        return self.world.state()

    def observations(self) -> list[Observation]:
        """What every robot sees now, by robot id (robot states built once per tick)."""
        world = self.world
        robots = tuple(world.robot_state(i) for i in world.robot_ids)
        ball = world.ball_state()
        t, f, dt = world.time, self.field, world.control_dt
        extras, specs = self._extras, self._specs
        return [Observation(t, robots[i], ball, robots, f, specs[i], dt, None, extras[i])
                for i in range(len(robots))]

    def step(self, commands: Sequence[Command] | None = None) -> list[MatchEvent]:
        """Play one control tick; returns the referee's events of this tick.

        ``commands`` (one per robot id) replace the controllers' answers.
        """
        if self.finished:
            return []
        world = self.world
        if commands is None:
            if self.scripted:
                raise ValueError("a scripted match needs commands for every tick")
            commands = self._ask_controllers(self.observations())
        elif len(commands) != len(self.commands):
            raise ValueError(f"expected {len(self.commands)} commands, got {len(commands)}")
        self.commands = list(commands)
        world_events = world.step(dict(enumerate(self.commands)))
        events = self.referee.update(world_events)
        if self.listeners:
            record = TickRecord(world.tick, self.commands, events)
            for listener in self.listeners:
                listener(self, record)
        return events

    def _ask_controllers(self, observations: list[Observation]) -> list[Command]:
        """Every controller's command; a controller that raises or answers garbage
        (not a Command, NaN, inf) is benched: its robot stands still for the rest of
        the match and a ``controller_error`` event says who, when and why."""
        commands = []
        for robot_id, (ctrl, obs) in enumerate(zip(self.controllers, observations,
                                                   strict=True)):
            try:
                command = ctrl.act(obs)
                if not isinstance(command, Command) or not command.is_finite():
                    raise ValueError(f"returned {command!r}")
            except Exception as exc:  # any failure of user code is the robot's, not ours
                detail = f"{type(exc).__name__}: {exc}"
                team = self.world.robot_team(robot_id)
                self.referee.events.append(MatchEvent(self.world.time, "controller_error",
                                                      team=team, robot=robot_id,
                                                      detail=detail[:200]))
                from controllers.simple import Idle
                self.controllers[robot_id] = Idle()
                self.benched[robot_id] = self.world.time
                command = Command()
            commands.append(command)
        return commands

    def run(self) -> MatchResult:
        """Play to the end as fast as possible."""
        start = time.perf_counter()
        step = self.step
        while not self.referee.finished:
            step()
        self.wall_time += time.perf_counter() - start
        return self.result()

    def result(self) -> MatchResult:
        """The result so far (final once :attr:`finished`)."""
        names = dict(self.controller_names)
        if self.controllers:
            for team in TEAMS:
                # Robots not played by the team's controller (a human, a test's own
                # controller) are noted by team index: "default_ai + human:0".
                others: dict[str, list[str]] = {}
                for k, i in enumerate(self.teams[team]):
                    if i in self._own_team_controller and i not in self.benched:
                        continue
                    live = getattr(self.controllers[i], "name", "?")
                    name = self.robot_controllers[i] if i in self.benched else live
                    if name != self.controller_names[team]:
                        label = "human" if name == "keyboard" else name
                        others.setdefault(label, []).append(str(k))
                for label, ks in others.items():
                    names[team] += f" + {label}:" + ",".join(ks)
        return MatchResult(self.spec, dict(self.score), list(self.events), names,
                           self.world.tick, self.world.time, self.wall_time,
                           self.world.state_hash(), self.referee.finished)


def play(spec: MatchSpec, **kwargs: Any) -> MatchResult:
    """Build and play one match headless; returns its result."""
    return Match(spec, **kwargs).run()
