"""Matches: two teams of unicycle robots, a referee, a clock and a result.

A :class:`MatchSpec` says everything that decides a match (field, team size,
controllers with their parameters, duration, seed, rates, referee settings);
:class:`Match` builds the world from it and steps it one control tick at a
time, asking the controllers for commands (or taking given commands, for a
replay or a learning agent), then letting the
:class:`~soccer_sim.match.referee.Referee` apply the rules. Same spec, same match,
bit for bit.

Teams: ``blue`` defends the left goal (x = x_min) and attacks right;
``yellow`` the opposite. A team's robots are ordered (team index 0 kicks
off; the default AI keeps index 1 in goal), and the kickoff formation puts
them in matching places.

A team's controller is a team controller (one object for the team) or a
robot controller (one instance per robot). A controller that fails (raises,
returns something that is not a finite Command, fails in ``__init__`` or
``reset``) is benched: its robots stand still for the rest of the match and a
``controller_error`` event says who, when, what and where (file:line). With
``strict=True`` the failure is raised instead.
"""

from __future__ import annotations

import hashlib
import json
import sys
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, cast

from pydantic import Field

from ..control import (
    AnyController,
    Controller,
    ControllerCrash,
    ControllerSpec,
    Failure,
    Guard,
    TeamController,
    build,
    kind_of,
)
from ..control.output import CappedLog, ControllerLogs, redirected
from ..control.remote import is_remote
from ..errors import ConfigError
from ..sim.config import MAX_SEED, Spec
from ..sim.field import FieldSpec, RobotSpec, load_field, rules_problem
from ..sim.observation import Command, MatchInfo, Observation
from ..sim.rules import RulesSpec
from ..sim.sensing import SensingSpec, Sensors
from ..sim.state import WorldState
from ..sim.world import World
from .referee import DEFENDS_DEFAULT, TEAMS, MatchEvent, Referee, Side

DEFAULT_DURATION = 60.0  # s of match time; a VSS half is 300 s
MAX_DURATION = 24 * 3600.0  # s: a day of match time, about 10 minutes of CPU per minute here
DEFENDS: dict[str, Side] = DEFENDS_DEFAULT


def _default_ai() -> ControllerSpec:
    return ControllerSpec(name="default_ai")


class MatchSpec(Spec):
    """Everything that decides a match; hashed into recordings."""

    field: str = "vss"  # a bundled field name or a YAML path
    team_size: int = Field(3, ge=1, le=11)  # robots per team
    # The teams' controllers: "NAME", "NAME[key=value,...]" or {name: ..., params: {...}}
    blue: ControllerSpec = Field(default_factory=_default_ai)
    yellow: ControllerSpec = Field(default_factory=_default_ai)
    duration: float = Field(DEFAULT_DURATION, gt=0.0, le=MAX_DURATION)  # s of match time
    # seeds world.rng (kickoff toss, formation jitter) and controllers
    seed: int = Field(0, ge=0, le=MAX_SEED)
    physics_dt: float = Field(1 / 240, ge=1 / 2000, le=1 / 60)  # s
    # s, controllers and referee run at this rate
    control_dt: float = Field(1 / 60, ge=1 / 2000, le=1.0)
    stuck_time: float = Field(10.0, gt=0.0, le=MAX_DURATION)  # s without progress: free ball
    stuck_distance: float = Field(0.05, gt=0.0, le=100.0)  # m, what counts as progress
    # what the controllers see: noise, latency, dropped frames (default: exact)
    sensing: SensingSpec = Field(default_factory=SensingSpec)
    # the match's rules instead of its field's ``rules`` section (see docs/rules.md)
    rules: RulesSpec | None = None

    def load_field(self) -> FieldSpec:
        """The field this match is played on."""
        return load_field(self.field)

    def rules_for(self, field_spec: FieldSpec) -> RulesSpec:
        """The rules this match is played by on ``field_spec``: its own, or the field's."""
        return self.rules if self.rules is not None else field_spec.rules

    def controller(self, team: str) -> ControllerSpec:
        """The controller spec of a team."""
        return self.blue if team == "blue" else self.yellow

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
    controllers: dict[str, str]  # team -> controller label (robots driven otherwise noted)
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
            why = f"  ({e.reason.replace('_', ' ')})" if e.reason else ""  # a restart's cause
            if e.kind == "goal" and e.score:
                lines.append(f"  {e.time:7.2f} s  goal {e.team:<6} ({e.side} goal)  "
                             f"{e.score[0]}-{e.score[1]}")
            elif e.kind == "free_ball" and e.position:
                lines.append(f"  {e.time:7.2f} s  free ball at "
                             f"({e.position[0]:.2f}, {e.position[1]:.2f})" + why)
            elif e.kind == "kickoff":
                lines.append(f"  {e.time:7.2f} s  kickoff {e.team}" + why)
            elif e.kind in ("free_kick", "goal_kick", "penalty_kick") and e.position:
                lines.append(f"  {e.time:7.2f} s  {e.kind.replace('_', ' ')} {e.team:<6} at "
                             f"({e.position[0]:.2f}, {e.position[1]:.2f})" + why)
            elif e.kind in ("foul", "ball_out"):
                # (a call on both teams, as a ball both hold, names a robot but no team)
                who = "-" if e.robot is None else f"robot {e.robot}" + \
                    (f" ({e.team})" if e.team is not None else "")
                lines.append(f"  {e.time:7.2f} s  {e.kind.replace('_', ' ')}: "
                             f"{(e.reason or '').replace('_', ' ')}, {who}: {e.detail}")
            elif e.kind == "half_time" and e.score:
                lines.append(f"  {e.time:7.2f} s  half time  {e.score[0]}-{e.score[1]}  "
                             f"({e.detail})")
            elif e.kind == "end":
                lines.append(f"  {e.time:7.2f} s  end")
            elif e.kind == "controller_error":
                lines.append(_benched_line(e))
        return "\n".join(lines)

    def benched(self) -> list[str]:
        """One line for each robot whose controller failed (as :meth:`summary` writes
        it): what a short summary must never leave out."""
        return [_benched_line(e) for e in self.events if e.kind == "controller_error"]


def _benched_line(e: MatchEvent) -> str:
    return (f"  {e.time:7.2f} s  robot {e.robot} ({e.team}) benched: "
            f"its controller failed: {e.detail}")


@dataclass
class TickRecord:
    """What one control tick did (handed to tick listeners such as a recorder)."""

    tick: int
    commands: list[Command]  # by robot id, as held this tick
    events: list[MatchEvent] = field(default_factory=list)  # every event of the tick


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


def _label_of(controller: Any) -> str:
    """How results name a controller instance handed to a match."""
    name = getattr(controller, "name", None)
    if name == "keyboard":
        return "human"
    return name if isinstance(name, str) and name else type(controller).__name__


class Match:
    """One match, stepped a control tick at a time.

    ``controllers`` overrides what drives some robots or teams: keys are robot
    ids (a robot controller instance, e.g. a keyboard for a human) or team
    names (a team or robot controller instance for that team). Robots in
    ``external`` have no controller: they hold what :meth:`step` gives them
    (a learning agent); ``scripted=True`` makes every robot external (replays).
    ``strict=True`` raises a controller's failure instead of benching it.
    ``act_timeout`` (s of CPU time) is a budget per ``act`` call, with a wall-time
    backstop (``act_wall`` s, by default the budget's): a call that overruns is
    interrupted and fails like a raise (see :mod:`soccer_sim.control.budget`).
    ``setup_timeout`` (s of CPU and of wall time, default
    :data:`~soccer_sim.control.budget.SETUP_TIMEOUT`) bounds every controller's
    ``__init__`` and ``reset``, always; a team's robot controllers share one reset
    budget. With ``logs`` what each team's controllers print (stdout and stderr) goes
    to ``logs[team]``, capped (see :mod:`soccer_sim.control.output`).
    """

    def __init__(self, spec: MatchSpec, *,
                 controllers: Mapping[int | str, Any] | None = None,
                 scripted: bool = False, field_spec: FieldSpec | None = None,
                 external: Iterable[int] = (), strict: bool = False,
                 act_timeout: float | None = None, act_wall: float | None = None,
                 setup_timeout: float | None = None,
                 logs: ControllerLogs | None = None) -> None:
        self.spec = spec
        # each team's controller output (stdout and stderr), capped; None: not redirected
        self.logs = logs
        self.field = field_spec or spec.load_field()
        unplayable = self.field.match_problem()
        if unplayable is not None:
            raise ConfigError(f"field {self.field.name!r} {unplayable}", key_path="field")
        self.world = World(self.field, physics_dt=spec.physics_dt, control_dt=spec.control_dt,
                           seed=spec.seed)
        world = self.world
        # Robots are added blue first, team order within a team: ids are stable.
        self.teams: dict[str, list[int]] = {}
        for team in TEAMS:
            self.teams[team] = [world.add_robot(team, (0.0, 0.0, 0.0))
                                for _ in range(spec.team_size)]
        self.team_of = {i: team for team, ids in self.teams.items() for i in ids}
        # Park robots apart before the first kickoff so no two start overlapped.
        for team in TEAMS:
            for k, robot_id in enumerate(self.teams[team]):
                world.place_robot(robot_id, (-1.0 + 0.2 * k, 5.0 + robot_id, 0.0))
        self.events: list[MatchEvent] = []  # the one log: referee calls and controller errors
        rules = spec.rules_for(self.field)
        world.max_kick_speed = rules.max_kick_speed  # the match's rules, not the field's
        if spec.rules is not None:
            problem = rules_problem(self.field, rules)
            if problem is not None:
                raise ConfigError(problem[1], key_path=".".join(("rules", *problem[0])))
        self.referee = Referee(world, self.teams, DEFENDS, duration=spec.duration,
                               stuck_time=spec.stuck_time, stuck_distance=spec.stuck_distance,
                               events=self.events, rules=rules)
        # The coin toss for the first kickoff comes from the seeded world rng.
        first = TEAMS[int(world.rng.integers(0, 2))]
        try:
            self.referee.kickoff(first)
        except ValueError as exc:  # no legal formation: too many robots for the field
            raise ConfigError(str(exc), key_path="team_size") from None
        self.scripted = scripted
        self.guard = Guard(strict=strict, act_timeout=act_timeout, act_wall=act_wall,
                           setup_timeout=setup_timeout)
        n = len(world.robot_ids)
        # Each robot's controller sees its own copy of the field and of its limits:
        # nothing one controller holds is read by the world, the referee or another.
        self._fields = [self.field.model_copy(deep=True) for _ in range(n)]
        self._specs: list[RobotSpec] = [world.robot_spec(i).model_copy(deep=True)
                                        for i in range(n)]
        self._info_key: tuple[Any, ...] | None = None
        self._infos: list[MatchInfo] = []
        self.labels = {team: spec.controller(team).label for team in TEAMS}
        self.benched: dict[int, float] = {}  # robot id -> match time its controller failed
        # robots driven by a robot controller of their own, teams by one team controller
        self.robot_controllers: dict[int, Controller] = {}
        self.team_controllers: dict[str, TeamController] = {}
        self._own: dict[int, Controller] = {}  # each robot's controller from the spec
        self._overridden: dict[int, str] = {}  # robot id -> label of what drives it instead
        self.external: set[int] = set(world.robot_ids) if scripted else set(external)
        self.built: dict[int, AnyController] = {}  # see _build_controllers
        self.commands: list[Command] = [Command() for _ in world.robot_ids]
        self.listeners: list[Callable[[Match, TickRecord], None]] = []
        # Called after each tick, after the listeners, with the match alone (no
        # TickRecord is built for them: a recorder reads the world and :attr:`commands`).
        self.tick_hooks: list[Callable[[Match], None]] = []
        # Called once a tick, before any controller is asked, with the observations
        # they are about to be handed (by robot id): a recorder digests them and checks
        # that the controllers asked are the ones the match started with.
        self.sense_hooks: list[Callable[[Match, list[Observation]], None]] = []
        # Called after each :meth:`teleport` (a body put somewhere by hand, between
        # ticks) with the match, the body ("ball" or a robot id) and the pose placed:
        # a recorder keeps them so that verify places them again on the same tick.
        self.teleport_hooks: list[Callable[[Match, int | str, tuple[float, ...]], None]] = []
        self.wall_time = 0.0
        # Imperfect sensing changes only what controllers are handed (see sensing.py).
        self.sensors = Sensors(spec.sensing, spec.seed, list(world.robot_ids))
        if not scripted:
            self._build_controllers(controllers or {})
        # teams whose controller keeps its own act budget: a proxy of this package for a
        # controller in another process, killed past it (control/remote.py: by type, not
        # by anything a controller says of itself)
        self._bounded = {team for team, ctrl in self.team_controllers.items()
                         if is_remote(ctrl)}

    # ------------------------------------------------------------ controllers
    def _seed_for(self, robot_id: int) -> int:
        return self.spec.seed * 1000 + robot_id

    def _build_controllers(self, overrides: Mapping[int | str, Any]) -> None:
        observations = self.observations()
        for team in TEAMS:
            ids = [i for i in self.teams[team] if i not in self.external]
            given = overrides.get(team)
            ref = self.spec.controller(team)
            with redirected(self._log(team)):
                if given is not None:
                    instances: list[AnyController] = self._given_for_team(team, given, ids)
                else:
                    instances = self._instantiate(ref, team, ids)
            if not instances:
                continue
            first_instance = instances[0]
            if isinstance(first_instance, TeamController) and kind_of(first_instance) == "team":
                self.team_controllers[team] = first_instance
            else:
                for robot_id, ctrl in zip(ids, instances, strict=True):
                    robot_ctrl = cast(Controller, ctrl)
                    self.robot_controllers[robot_id] = robot_ctrl
                    self._own[robot_id] = robot_ctrl
        for key, ctrl in overrides.items():
            if isinstance(key, int) and not isinstance(key, bool):
                if key not in self.team_of:
                    raise ConfigError(f"no robot {key} (ids are 0..{len(self.team_of) - 1})",
                                      key_path="controllers")
                self.robot_controllers[key] = ctrl
                self._overridden[key] = _label_of(ctrl)
        # What drives each robot as built or handed in, before any reset runs (a
        # recorder checks that the controllers asked later are these).
        self.built = {i: c for i in self.team_of if (c := self.controller_of(i)) is not None}
        # reset: robot controllers one by one, team controllers with their robots. A
        # team's robot controllers from its spec share one reset budget (a reset that
        # never returns costs the team's budget once, not once per robot).
        left = {team: self.guard.setup_timeout for team in TEAMS}
        for robot_id in sorted(self.robot_controllers):
            if robot_id in self.benched:
                continue
            ctrl = self.robot_controllers[robot_id]
            if self._own.get(robot_id) is not ctrl:
                self._reset_robot(robot_id, observations)
                continue
            team = self.team_of[robot_id]
            start = time.monotonic()
            with redirected(self._log(team)):
                _, failure = self.guard.setup_within(left[team], ctrl.reset,
                                                     observations[robot_id],
                                                     seed=self._seed_for(robot_id))
            left[team] -= time.monotonic() - start
            if failure is not None:
                self._bench([robot_id], failure, "reset")
        # a controller that computes elsewhere (an isolated one) is sent its reset ahead,
        # so that it resets while the others do; it is then reset as usual
        for team, team_ctrl in self.team_controllers.items():
            if is_remote(team_ctrl):
                ids = self._team_driven(team)
                proxy: Any = team_ctrl  # (a remote proxy: it has prepare_reset)
                proxy.prepare_reset(tuple(observations[i] for i in ids),
                                    seed=self._seed_for(self.teams[team][0]))
        for team, team_ctrl in self.team_controllers.items():
            ids = self._team_driven(team)
            with redirected(self._log(team)):
                _, failure = self.guard.setup(team_ctrl.reset,
                                              tuple(observations[i] for i in ids),
                                              seed=self._seed_for(self.teams[team][0]))
            if failure is not None:
                self._bench(ids, failure, "reset")

    def _given_for_team(self, team: str, given: Any, ids: list[int]) -> list[AnyController]:
        """A team's controller handed in: a team controller instance, or a factory (a
        class) called once per robot."""
        if isinstance(given, type):
            self.labels[team] = getattr(given, "name", None) or given.__name__
            return [given()] if kind_of(given) == "team" else [given() for _ in ids]
        if kind_of(given) == "team":
            self.labels[team] = _label_of(given)
            return [given]
        raise ConfigError(f"controllers[{team!r}] must be a team controller instance or a "
                          f"controller class, got {type(given).__name__}",
                          key_path="controllers")

    def _instantiate(self, ref: ControllerSpec, team: str,
                     ids: list[int]) -> list[AnyController]:
        """The team's controllers from its spec: one team controller or one per robot.
        A failing ``__init__`` benches the team's robots (name and parameter mistakes
        are ConfigErrors, raised)."""
        if not ids:
            return []
        out: list[AnyController] = []
        for _ in ids:
            try:
                ctrl = self.guard.construct(build, ref)
            except ControllerCrash as exc:
                if self.guard.strict:
                    raise exc.__cause__ or exc from None
                self._bench(ids, exc.failure, "__init__")
                return []
            out.append(ctrl)
            if kind_of(ctrl) == "team":
                return out
        return out

    def _log(self, team: str) -> CappedLog | None:
        """Where the team's controllers print (None: not redirected)."""
        return None if self.logs is None else self.logs[team]

    def _reset_robot(self, robot_id: int, observations: list[Observation]) -> None:
        ctrl = self.robot_controllers[robot_id]
        with redirected(self._log(self.team_of[robot_id])):
            _, failure = self.guard.setup(ctrl.reset, observations[robot_id],
                                          seed=self._seed_for(robot_id))
        if failure is not None:
            self._bench([robot_id], failure, "reset")

    def _team_driven(self, team: str) -> list[int]:
        """The robots the team's team controller drives now."""
        return [i for i in self.teams[team] if i not in self.robot_controllers
                and i not in self.benched and i not in self.external]

    def _bench(self, robot_ids: Sequence[int], failure: Failure, stage: str = "act") -> None:
        """Stop robots whose controller failed; log one ``controller_error`` per robot."""
        detail = str(failure if stage == "act" else failure.during(stage))
        for robot_id in robot_ids:
            if robot_id in self.benched:
                continue
            self.benched[robot_id] = self.world.time
            self.robot_controllers.pop(robot_id, None)
            self.commands[robot_id] = Command()
            self.world.set_command(robot_id, Command())
            self.events.append(MatchEvent(self.world.time, "controller_error",
                                          team=self.team_of[robot_id], robot=robot_id,
                                          detail=detail))

    def set_controller(self, robot_id: int, controller: Controller | None) -> None:
        """Drive one robot by ``controller`` from now on (reset first), e.g. hand it to a
        human; ``None`` gives it back to its team's controller. A benched robot stays
        benched."""
        if robot_id not in self.team_of:
            raise ConfigError(f"no robot {robot_id}", key_path="controllers")
        if robot_id in self.benched:
            return
        if controller is None:
            self._overridden.pop(robot_id, None)
            own = self._own.get(robot_id)
            if own is not None:
                self.robot_controllers[robot_id] = own
            else:
                self.robot_controllers.pop(robot_id, None)
            return
        self.robot_controllers[robot_id] = controller
        self._overridden[robot_id] = _label_of(controller)
        self._reset_robot(robot_id, self.observations())

    def controller_of(self, robot_id: int) -> AnyController | None:
        """What drives a robot now: its robot controller, its team's team controller, or
        None (external, scripted or benched)."""
        if robot_id in self.benched or robot_id in self.external:
            return None
        if robot_id in self.robot_controllers:
            return self.robot_controllers[robot_id]
        return self.team_controllers.get(self.team_of[robot_id])

    def driver_label(self, robot_id: int) -> str:
        """The label of what drives (or drove, if benched) a robot."""
        return self._overridden.get(robot_id, self.labels[self.team_of[robot_id]])

    # -------------------------------------------------------------- teleports
    def teleport(self, body: int | str, pose: Sequence[float]) -> None:
        """Put a body somewhere by hand between two ticks, at rest: ``"ball"`` at
        ``(x, y)`` or a robot id at ``(x, y, theta)`` (m, rad), through the world's
        :meth:`~soccer_sim.sim.world.World.place_ball` /
        :meth:`~soccer_sim.sim.world.World.place_robot`. This is an external placement
        (a mouse drag in a window), not a referee's: :attr:`teleport_hooks` are told, so a
        recording holds it and verify places it again on the same tick."""
        values = tuple(float(v) for v in pose)
        if body == "ball":
            if len(values) != 2:
                raise ValueError(f"the ball's pose is (x, y), got {tuple(pose)!r}")
            self.world.place_ball((values[0], values[1]))
        elif isinstance(body, int) and not isinstance(body, bool) and body in self.team_of:
            if len(values) != 3:
                raise ValueError(f"a robot's pose is (x, y, theta), got {tuple(pose)!r}")
            self.world.place_robot(body, (values[0], values[1], values[2]))
        else:
            raise ValueError(f"no body {body!r} (\"ball\" or a robot id "
                             f"0..{len(self.team_of) - 1})")
        for hook in self.teleport_hooks:
            hook(self, body, values)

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

    def state(self) -> WorldState:
        """The world's state now."""
        return self.world.state()

    def match_infos(self) -> list[MatchInfo]:
        """Each robot's :class:`MatchInfo` now (rebuilt only when the referee's state
        changes)."""
        ref = self.referee
        key = (ref.score["blue"], ref.score["yellow"], ref.phase, ref.last_restart,
               ref.last_call, ref.half)
        if key != self._info_key:
            infos = []
            for robot_id in self.world.robot_ids:
                team = self.team_of[robot_id]
                other = "yellow" if team == "blue" else "blue"
                defend = ref.defends[team]  # teams may change ends at half time
                infos.append(MatchInfo(
                    team, self.teams[team].index(robot_id), tuple(self.teams[team]),
                    "right" if defend == "left" else "left", defend,
                    (ref.score[team], ref.score[other]), ref.phase, ref.last_restart,
                    ref.duration, ref.half, ref.last_call))
            self._infos = infos
            self._info_key = key
        return self._infos

    def observations(self) -> list[Observation]:
        """What every robot sees now, by robot id (robot states built once per tick)."""
        world = self.world
        robots = world.robot_states()
        ball = world.ball_state()
        t, dt = world.time, world.control_dt
        infos = self.match_infos()
        new = tuple.__new__  # Observation's own __new__ minus its Python frame: still immutable
        return [new(Observation, (t, me, ball, robots, view, spec, dt, None, info))
                for me, view, spec, info in zip(robots, self._fields, self._specs, infos,
                                                strict=True)]

    def step(self, commands: Mapping[int, Command] | None = None) -> list[MatchEvent]:
        """Play one control tick; returns every event of this tick.

        ``commands`` maps robot ids to commands, as :meth:`World.step` does: a
        robot named there takes that command instead of asking its controller,
        and a robot with no controller (external, scripted, benched) that is
        not named keeps its last command.
        """
        if self.referee.finished:
            return []
        first = len(self.events)
        world = self.world
        given: Mapping[int, Command] = commands or {}
        if given:
            for robot_id in given:
                if robot_id not in self.team_of or isinstance(robot_id, bool):
                    raise ValueError(f"no robot {robot_id!r} "
                                     f"(ids are 0..{len(self.team_of) - 1})")
        if self.robot_controllers or self.team_controllers:
            self._ask_controllers(given)
        for robot_id, command in given.items():
            if robot_id not in self.benched:
                world.set_command(robot_id, command)  # checks what a caller gives
                self.commands[robot_id] = command
        # Every command held is checked now (controllers' answers by the guard), so the
        # world takes them as they are.
        world.hold(self.commands)
        world_events = world.step()
        self.referee.update(world_events)
        events = self.events[first:]
        if self.listeners:
            record = TickRecord(self.world.tick, list(self.commands), events)
            for listener in self.listeners:
                listener(self, record)
        if self.tick_hooks:
            for hook in self.tick_hooks:
                hook(self)
        return events

    def _ask_controllers(self, given: Mapping[int, Command]) -> None:
        """Every controller's commands for this tick, into :attr:`commands`; a failure
        benches the robots of the controller that failed (see the module docstring).
        With :attr:`logs`, each team's output goes to its log around its calls."""
        observations = self.sensors.sense(self.observations())
        if self.sense_hooks:
            for hook in self.sense_hooks:
                hook(self, observations)
        if self.logs is None:
            self._ask(observations, given, None)
            return
        out, err = sys.stdout, sys.stderr
        try:
            self._ask(observations, given, self.logs)
        finally:
            sys.stdout, sys.stderr = out, err

    def _ask(self, observations: list[Observation], given: Mapping[int, Command],
             logs: ControllerLogs | None) -> None:
        guard = self.guard
        if self.robot_controllers:
            # (benched after everyone was asked: asking the next robot reads nothing a
            # bench changes, and the benches come in the same order)
            items = list(self.robot_controllers.items())
            if logs is None:
                failures = guard.ask_each(items, observations, given, self.commands)
            else:
                failures = []
                start = 0
                while start < len(items):  # runs of robots of one team, in the dict's order
                    team = self.team_of[items[start][0]]
                    end = start
                    while end < len(items) and self.team_of[items[end][0]] == team:
                        end += 1
                    sys.stdout = sys.stderr = logs[team]
                    failures += guard.ask_each(items[start:end], observations, given,
                                               self.commands)
                    start = end
            for robot_id, robot_failure in failures:
                self._bench([robot_id], robot_failure)
        if not self.team_controllers:
            return
        if self._bounded:
            self._send_ahead(observations, given)
        # the common match: every robot driven by its team's controller
        everyone = not (self.robot_controllers or self.benched or self.external)
        for team, team_ctrl in self.team_controllers.items():
            ids = self.teams[team] if everyone else self._team_driven(team)
            if given:
                ids = [i for i in ids if i not in given]
            if not ids:
                continue
            if logs is not None:
                sys.stdout = sys.stderr = logs[team]
            commands, failure = guard.ask_team(team_ctrl.act,
                                               tuple([observations[i] for i in ids]), ids,
                                               bounded=team in self._bounded)
            if failure is not None:
                self._bench(ids, failure)
            elif commands is not None:
                held = self.commands
                for robot_id, command in commands.items():
                    held[robot_id] = command

    def _send_ahead(self, observations: list[Observation],
                    given: Mapping[int, Command]) -> None:
        """Hand the observations to every controller that computes elsewhere (an isolated
        one: ``prepare``) before asking any, so that they compute at the same time; each
        is then asked as usual, with the same observations."""
        for team in TEAMS:  # (in a fixed order: _bounded is a set)
            if team not in self._bounded:
                continue
            ctrl: Any = self.team_controllers[team]  # (a remote proxy: it has prepare)
            ids = [i for i in self._team_driven(team) if i not in given]
            if ids:
                ctrl.prepare(tuple([observations[i] for i in ids]))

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
        names = dict(self.labels)
        for team in TEAMS:
            # Robots driven by something else than the team's controller (a human, a
            # test's own controller) are noted by team index: "default_ai + human:0".
            others: dict[str, list[str]] = {}
            for k, robot_id in enumerate(self.teams[team]):
                label = self._overridden.get(robot_id)
                if label is not None and label != self.labels[team]:
                    others.setdefault(label, []).append(str(k))
            for label, ks in others.items():
                names[team] += f" + {label}:" + ",".join(ks)
        return MatchResult(self.spec, dict(self.score), list(self.events), names,
                           self.world.tick, self.world.time, self.wall_time,
                           self.world.state_hash(), self.referee.finished)


def play(spec: MatchSpec, **kwargs: Any) -> MatchResult:
    """Build and play one match headless; returns its result."""
    return Match(spec, **kwargs).run()


__all__ = ["DEFAULT_DURATION", "Match", "MatchResult", "MatchSpec", "TickRecord",
           "parse_robot_ref", "play"]
