"""Tools for controller authors' own tests: :func:`check_controller`, the conformance check.

::

    from soccer_sim.testing import check_controller

    def test_my_bot_conforms():
        report = check_controller(MyBot, field="vss")   # raises AssertionError on problems
        print(report)                                   # includes the cost per act

It runs the controller in real worlds on the field: random scenes played for
a while with its own commands (so it sees the states it leads itself into),
and edge cases (the ball on top of the robot, robots against walls and in
corners, the ball at its maximum speed, no teammates, no match information,
a scripted target on the robot). It checks that ``reset`` and ``act`` work;
that every command is a finite :class:`~soccer_sim.sim.observation.Command`
within the robot's limits; that two instances given the same seed answer the
same observations identically; that it changes nothing in its observation;
and it reports the cost of ``act`` in microseconds. An ``act`` that overruns
``act_timeout`` (a ``reset`` that takes more than 30 s) is a problem that ends
the check, so a controller that hangs fails the test instead of hanging it.
"""

from __future__ import annotations

import copy
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from dataclasses import field as dataclass_field
from typing import Any

import numpy as np

from .control import (
    ControllerSpec,
    build,
    checked_command,
    checked_team_commands,
    controller_spec,
    exits,
    kind_of,
)
from .control.failure import is_users_interrupt
from .control.guard import Guard, takes_lateral
from .errors import BadCommand, BudgetExceeded
from .sim.field import FieldSpec, load_field
from .sim.observation import Command, MatchInfo, Observation, PointTarget, Restart, Side
from .sim.world import World

_TOLERANCE = 1e-9  # relative slack on the limits


@dataclass
class ConformanceReport:
    """What :func:`check_controller` found."""

    controller: str  # its label
    kind: str  # "robot" or "team"
    field: str
    acts: int = 0  # act calls made
    act_us_mean: float = 0.0  # µs per act call
    act_us_max: float = 0.0  # µs, slowest act call
    problems: list[str] = dataclass_field(default_factory=list)

    @property
    def ok(self) -> bool:
        """True when nothing was wrong."""
        return not self.problems

    def __str__(self) -> str:
        head = (f"{self.controller} ({self.kind} controller) on {self.field}: "
                f"{self.acts} acts, {self.act_us_mean:.1f} µs mean, {self.act_us_max:.1f} µs max")
        if self.ok:
            return head + ": OK"
        return head + f": {len(self.problems)} problem(s)\n" + "\n".join(
            f"  - {p}" for p in self.problems)


class _Scenes:
    """Worlds to put a controller in: random ones and edge cases (seeded)."""

    def __init__(self, field: FieldSpec, team_size: int, seed: int) -> None:
        self.field = field
        self.team_size = team_size
        self.rng = np.random.default_rng(seed)

    def _free_point(self, world: World, margin: float) -> tuple[float, float]:
        x0, y0, x1, y1 = self.field.bounds
        for _ in range(200):
            x = float(self.rng.uniform(x0 + margin, x1 - margin))
            y = float(self.rng.uniform(y0 + margin, y1 - margin))
            if not self.field.contains((x, y), margin):
                continue
            if all(math.hypot(x - r.x, y - r.y) > 2.2 * self.field.robot.radius
                   for r in (world.robot_state(i) for i in world.robot_ids)):
                return x, y
        return self.field.center

    def random(self, opponents: bool = True) -> World:
        """Both teams at random poses, the ball rolling somewhere."""
        world = World(self.field, seed=int(self.rng.integers(1 << 31)))
        r = self.field.robot.radius
        teams = ("blue", "yellow") if opponents else ("blue",)
        for team in teams:
            for _ in range(self.team_size):
                x, y = self._free_point(world, r * 1.2)
                world.add_robot(team, (x, y, float(self.rng.uniform(-math.pi, math.pi))))
        bx, by = self._free_point(world, self.field.ball.radius * 2)
        speed = float(self.rng.uniform(0, 0.6 * self.field.ball.max_speed))
        angle = float(self.rng.uniform(-math.pi, math.pi))
        world.place_ball((bx, by), (speed * math.cos(angle), speed * math.sin(angle)))
        return world

    def edge_cases(self) -> list[tuple[str, World]]:
        """Named worlds at the corners of what a controller may see."""
        f = self.field
        x0, y0, x1, y1 = f.bounds
        cx, cy = f.center
        r = f.robot.radius
        cases: list[tuple[str, World]] = []

        def world_with(poses: Sequence[tuple[float, float, float]],
                       ball: tuple[float, float], velocity: tuple[float, float] = (0.0, 0.0),
                       speed: float = 0.0) -> World:
            world = World(f, seed=0)
            for k, pose in enumerate(poses):
                team = "blue" if k < self.team_size else "yellow"
                world.add_robot(team, pose, speed=speed if k == 0 else 0.0)
            world.place_ball(ball, velocity)
            return world

        spread = [(cx - 0.3 * f.length * (k + 1) / self.team_size, cy + 0.2 * f.width
                   * ((-1) ** k), 0.0) for k in range(1, self.team_size)]
        others = [(cx + 0.3 * f.length * (k + 1) / (self.team_size + 1), cy - 0.2 * f.width
                   * ((-1) ** k), math.pi) for k in range(self.team_size)]
        me_mid = (cx - 0.1 * f.length, cy, 0.0)
        cases.append(("ball on the robot's centre",
                      world_with([me_mid, *spread, *others], (me_mid[0], me_mid[1]))))
        corner = (x0 + 1.05 * r + f.corner_cut, y0 + 1.05 * r + f.corner_cut, -2.0)
        cases.append(("robot in a corner, ball beside it",
                      world_with([corner, *spread, *others],
                                 (corner[0] + 1.5 * r, corner[1] + 0.2 * r))))
        wall = (cx, y1 - 1.02 * r, math.pi / 2)
        cases.append(("robot against a wall, facing it",
                      world_with([wall, *spread, *others], (cx + 0.2 * f.length, cy))))
        cases.append(("ball at its maximum speed toward the robot",
                      world_with([me_mid, *spread, *others], (cx + 0.2 * f.length, cy),
                                 (-f.ball.max_speed, 0.0))))
        cases.append(("robot at full speed, heading backwards to the ball",
                      world_with([(cx, cy, math.pi), *spread, *others], (x1 - 0.05, cy),
                                 speed=f.robot.max_speed)))
        alone = World(f, seed=0)
        alone.add_robot("blue", me_mid)
        alone.place_ball((cx + 0.1 * f.length, cy))
        cases.append(("no other robot on the field", alone))
        return cases


def _match_info(world: World, robot_id: int, phase: str) -> MatchInfo:
    team = world.robot_team(robot_id)
    ids = tuple(i for i in world.robot_ids if world.robot_team(i) == team)
    defend: Side = "left" if team == "blue" else "right"
    attack: Side = "right" if defend == "left" else "left"
    restart = Restart("kickoff", 0.0, world.field.center, "blue")
    return MatchInfo(team, ids.index(robot_id), ids, attack, defend, (0, 0), phase, restart,
                     300.0)


class _Harness:
    """Runs one controller (robot or team kind) against observations and checks it."""

    def __init__(self, make: Callable[[], Any], kind: str, report: ConformanceReport,
                 guard: Guard) -> None:
        self.make = make
        self.kind = kind
        self.report = report
        # the match's budgets: per act, and SETUP_TIMEOUT per reset (None: no limit)
        self.budgets = (guard.budget, guard.setup_budget)
        self.stalled = False  # a call overran its budget: the check stops there
        self.times: list[float] = []
        self.found: dict[str, tuple[str, set[str]]] = {}

    def problem(self, text: str, kind: str = "") -> None:
        """Note a problem once per kind, with the scenes it showed in (a law that breaks
        a limit on every tick is one problem, said where it first happened)."""
        scene = text.split(", tick ")[0].split(": ")[0]
        key = kind or text
        if key not in self.found:
            if len(self.found) >= 50:
                return
            self.found[key] = (text, set())
        self.found[key][1].add(scene)

    def finish(self) -> None:
        """Write the problems into the report."""
        for text, scenes in self.found.values():
            more = len(scenes) - 1
            self.report.problems.append(text if not more else
                                        f"{text} (and in {more} more scene(s))")

    def observations(self, world: World, phase: str | None,
                     target: PointTarget | None) -> list[Observation]:
        ids = [i for i in world.robot_ids if world.robot_team(i) == "blue"]
        ids = ids if self.kind == "team" else ids[:1]
        return [world.observe(i, target=target,
                              match=None if phase is None else _match_info(world, i, phase))
                for i in ids]

    def _check(self, command: Command, obs: Observation, where: str) -> None:
        spec = obs.robot_spec
        if command.lateral:  # (an omni robot's: the checks refused it for a unicycle)
            speed = math.hypot(command.v, command.vy)
            if speed > spec.max_speed * (1 + _TOLERANCE):
                self.problem(f"{where}: |(v, vy)| = {speed:.4g} m/s exceeds max_speed "
                             f"{spec.max_speed:g} m/s", "v")
        elif abs(command.v) > spec.max_speed * (1 + _TOLERANCE):
            self.problem(f"{where}: |v| = {abs(command.v):.4g} m/s exceeds max_speed "
                         f"{spec.max_speed:g} m/s", "v")
        if abs(command.omega) > spec.max_turn_rate * (1 + _TOLERANCE):
            self.problem(f"{where}: |omega| = {abs(command.omega):.4g} rad/s exceeds "
                         f"max_turn_rate {spec.max_turn_rate:g} rad/s", "omega")
        if command.kick > 0 and spec.kicker is None:
            self.problem(f"{where}: kicks ({command.kick:g} m/s) but the robot has no kicker",
                         "kick")
        elif spec.kicker is not None and command.kick > spec.kicker.max_speed * (1 + _TOLERANCE):
            self.problem(f"{where}: kick {command.kick:g} m/s exceeds the kicker's "
                         f"{spec.kicker.max_speed:g} m/s", "kick")

    def _call(self, which: int, fn: Callable[..., Any], *args: Any, **kwargs: Any) -> Any:
        budget = self.budgets[which]
        # an os._exit in it is a failure to report, as in a match (see control/exits.py)
        if budget is None:
            return exits.call(fn, *args, **kwargs)
        return exits.call(budget.call, fn, *args, **kwargs)

    def _overran(self, where: str, exc: BudgetExceeded) -> None:
        self.stalled = True
        self.problem(f"{where}: {exc} (the check stopped there)", "budget")

    def reset(self, ctrl: Any, observations: list[Observation], seed: int, where: str) -> bool:
        try:
            if self.kind == "team":
                self._call(1, ctrl.reset, tuple(observations), seed=seed)
            else:
                self._call(1, ctrl.reset, observations[0], seed=seed)
        except BudgetExceeded as exc:
            self._overran(where, exc)
            return False
        except BaseException as exc:
            if is_users_interrupt(exc):
                raise
            self.problem(f"{where}: reset raised {type(exc).__name__}: {exc}",
                         f"reset raised {type(exc).__name__}")
            return False
        return True

    def act(self, ctrl: Any, observations: list[Observation],
            where: str) -> dict[int, Command] | None:
        """One act call, checked; returns the commands by robot id (None on failure)."""
        before = copy.deepcopy(observations)
        start = time.perf_counter()
        try:
            answer = self._call(0, ctrl.act,
                                tuple(observations) if self.kind == "team" else observations[0])
        except BudgetExceeded as exc:
            self._overran(where, exc)
            return None
        except BaseException as exc:
            if is_users_interrupt(exc):
                raise
            self.problem(f"{where}: act raised {type(exc).__name__}: {exc}",
                         f"act raised {type(exc).__name__}")
            return None
        finally:
            self.times.append(time.perf_counter() - start)
        if observations != before or any(
                o.field.model_dump() != b.field.model_dump()
                or o.robot_spec.model_dump() != b.robot_spec.model_dump()
                for o, b in zip(observations, before, strict=True)):
            self.problem(f"{where}: act changed its observation", "mutation")
        try:
            if self.kind == "team":
                commands = checked_team_commands(
                    answer, [o.me.id for o in observations],
                    {o.me.id for o in observations if not takes_lateral(o)})
            else:
                commands = {observations[0].me.id: checked_command(
                    answer, lateral=takes_lateral(observations[0]))}
        except BadCommand as exc:
            self.problem(f"{where}: {exc}", "bad command")
            return None
        by_id = {o.me.id: o for o in observations}
        for robot_id, command in commands.items():
            self._check(command, by_id[robot_id], where)
        return commands

    def episode(self, world: World, seed: int, ticks: int, where: str,
                phase: str | None = "play",
                target: PointTarget | None = None) -> list[tuple[float, ...]] | None:
        """Reset a fresh instance, then play ``ticks`` ticks with its own commands; returns
        what it answered (for the determinism check)."""
        if self.stalled:
            return None
        try:
            ctrl = self.make()
        except BudgetExceeded as exc:
            self._overran(f"{where}: __init__", exc)
            return None
        except BaseException as exc:
            if is_users_interrupt(exc):
                raise
            self.problem(f"constructing it raised {type(exc).__name__}: {exc}")
            return None
        observations = self.observations(world, phase, target)
        if not self.reset(ctrl, observations, seed, where):
            return None
        answers: list[tuple[float, ...]] = []
        for tick in range(ticks):
            commands = self.act(ctrl, observations, f"{where}, tick {tick}")
            if commands is None:
                return None
            answers.append(tuple(x for rid in sorted(commands) for x in commands[rid]))
            world.step(commands)
            observations = self.observations(world, phase, target)
        return answers


def check_controller(factory: Callable[..., Any] | str | ControllerSpec, field: str = "vss",
                     *, params: dict[str, Any] | None = None, seed: int = 0, episodes: int = 4,
                     ticks: int = 90, team_size: int = 3, raise_on_problem: bool = True,
                     act_timeout: float | None = 1.0,
                     setup_timeout: float | None = None) -> ConformanceReport:
    """Check a controller against the protocol on ``field`` (a bundled name or a path).

    ``factory`` is a controller class (or factory function), or a name as
    anywhere else (``"pure_pursuit[gain=10]"``); ``params`` are keyword
    arguments for it. Returns a :class:`ConformanceReport`; with
    ``raise_on_problem`` (the default) any problem raises ``AssertionError``
    with the whole report. ``act_timeout`` (s of CPU and of wall time per ``act``,
    the match's default; None: no limit) bounds each call; ``setup_timeout`` (s,
    default :data:`~soccer_sim.control.budget.SETUP_TIMEOUT`) each ``__init__`` and
    ``reset``, always.
    """
    field_spec = load_field(field)
    if isinstance(factory, str | ControllerSpec):
        ref = controller_spec(factory)
        if params:
            ref = ref.with_params(**params)

        def make() -> Any:
            return build(ref)
        label = ref.label
    else:
        given = dict(params or {})

        def make() -> Any:
            return factory(**given)
        label = getattr(factory, "__name__", type(factory).__name__)
    # as in a match: act_timeout s of CPU and of wall time per act, and an __init__ or a
    # reset that never returns fails
    guard = Guard(act_timeout=act_timeout, act_wall=act_timeout, setup_timeout=setup_timeout)
    probe = guard.construct(make)
    kind = kind_of(probe)
    report = ConformanceReport(label, kind, field_spec.name)
    harness = _Harness(lambda: guard.construct(make), kind, report, guard)
    scenes = _Scenes(field_spec, team_size, seed)
    for k in range(episodes):
        phase = ("kickoff", "play", "free_ball", "play")[k % 4]
        episode_seed = seed + k
        world = scenes.random()
        twin = copy.deepcopy(world.state())
        first = harness.episode(world, episode_seed, ticks, f"random scene {k}", phase)
        # the same scene again, a fresh instance, the same seed: the same answers
        again = _rebuild(field_spec, twin, world)
        if first is not None:
            second = harness.episode(again, episode_seed, ticks, f"random scene {k} (again)",
                                     phase)
            if second is not None and second != first:
                tick = next((i for i, (a, b) in enumerate(zip(first, second, strict=False))
                             if a != b), min(len(first), len(second)))
                harness.problem(f"random scene {k}: not deterministic under seed "
                                f"{episode_seed}: two instances answered differently at tick "
                                f"{tick}", "determinism")
    for name, world in scenes.edge_cases():
        harness.episode(world, seed, 3, name, "play")
    edge = scenes.random()
    harness.episode(edge, seed, 3, "no match information (a drill)", None)
    edge = scenes.random(opponents=False)
    me = edge.robot_state(edge.robot_ids[0])
    harness.episode(edge, seed, 3, "a scripted target on the robot", None,
                    PointTarget(me.x, me.y, 0.5, 0.0))
    harness.finish()
    if harness.times:
        report.acts = len(harness.times)
        report.act_us_mean = 1e6 * sum(harness.times) / len(harness.times)
        report.act_us_max = 1e6 * max(harness.times)
    if raise_on_problem and report.problems:
        raise AssertionError(str(report))
    return report


def _rebuild(field_spec: FieldSpec, state: Any, template: World) -> World:
    """A new world with the bodies of ``template`` as they were in ``state``."""
    world = World(field_spec, seed=template.seed)
    for k, row in enumerate(state.robots):
        world.add_robot(template.robot_team(k), (float(row[0]), float(row[1]), float(row[2])))
    b = state.ball
    world.place_ball((float(b[0]), float(b[1])), (float(b[2]), float(b[3])))
    return world


def facing_lines(field_name: str | FieldSpec, per_team: int, *, seed: int = 0) -> World:
    """A World on bundled field ``field_name`` (or that field spec) with two lines of
    ``per_team`` robots facing each other across the centre (blue on the left, facing
    +x) and the ball sent from the centre at 60 % and 20 % of its top speed along x
    and y: a repeatable busy scene for speed benchmarks and bit-for-bit engine tests."""
    field = field_name if isinstance(field_name, FieldSpec) else load_field(field_name)
    world = World(field, seed=seed)
    x0, y0, x1, y1 = field.bounds
    for team, sign in (("blue", -1.0), ("yellow", 1.0)):
        for i in range(per_team):
            y = y0 + (i + 1) * (y1 - y0) / (per_team + 1)
            world.add_robot(team, (sign * 0.3 * (x1 - x0) / 2, y, 0.0 if sign < 0 else math.pi))
    world.place_ball(field.center, (0.6 * field.ball.max_speed, 0.2 * field.ball.max_speed))
    return world


def keeper_saves(controller: str = "default_ai", field: str = "ssl", *, shots: int = 10,
                 speed: float | None = None, seed: int = 0, settle: float = 1.0,
                 flight: float = 3.0) -> list[tuple[float, bool]]:
    """Straight kicks from the centre spot at the blue goal: does blue's goalkeeper stop
    them? One match per shot, (aim y in m, saved) for each.

    Each shot is a 2 v 2 match on ``field`` (seed ``seed + k``): blue is ``controller``
    with its robot 0 idle and parked out of the way, so its goalkeeper (team index 1)
    plays alone; yellow stands still. After ``settle`` s with the ball at rest on the
    centre spot, yellow's robot 0 is put just behind the ball facing a point of the
    goal line and kicks it with the world's own kick at ``speed`` (default: the
    kicker's top speed, the most the rules allow). The aims are spread evenly across
    the goal mouth (a ball's width and 2 cm inside the posts). A shot is saved when no
    goal is scored in the blue goal within ``flight`` s.
    """
    from .match.game import Match, MatchSpec  # (the top layer: the match is imported late)

    spec_field = load_field(field)
    goal = spec_field.goal
    kicker = spec_field.robot.kicker
    if goal is None or kicker is None:
        raise ValueError(f"field {spec_field.name!r} needs goals and kickers for shots")
    x0, _, _, _ = spec_field.bounds
    cx, cy = spec_field.center
    edge = goal.width / 2 - spec_field.ball.radius - 0.02
    out: list[tuple[float, bool]] = []
    for k in range(shots):
        aim_y = cy - edge + 2 * edge * k / max(shots - 1, 1)
        match = Match(MatchSpec(field=field, team_size=2, blue=controller, yellow="idle",
                                seed=seed + k, duration=settle + flight + 1.0),
                      controllers={0: build("idle")})
        world = match.world
        blue0, _ = match.teams["blue"]
        shooter, yellow_keeper = match.teams["yellow"]
        x_max = spec_field.bounds[2]
        half = spec_field.robot.size / 2
        # parked far from the ball and the shot's path; yellow's keeper in its goal
        world.place_robots({blue0: (cx - 1.5, cy + 0.4 * spec_field.width, 0.0),
                            shooter: (cx + 1.5, cy + 0.4 * spec_field.width, math.pi),
                            yellow_keeper: (x_max - half - 0.02, cy, math.pi / 2)})
        world.place_ball((cx, cy))
        for _ in range(round(settle / world.control_dt)):
            match.step()
        ux, uy = x0 - cx, aim_y - cy
        n = math.hypot(ux, uy)
        ux, uy = ux / n, uy / n
        back = spec_field.robot.radius + spec_field.ball.radius + 0.005
        world.place_robots({shooter: (cx - ux * back, cy - uy * back, math.atan2(uy, ux))})
        if not world.kick(shooter, kicker.max_speed if speed is None else speed):
            raise AssertionError("the shot's kicker did not reach the ball")
        scored = False
        for _ in range(round(flight / world.control_dt)):
            events = match.step()
            if any(e.kind == "goal" and e.side == "left" for e in events):
                scored = True
                break
            if match.finished:
                break
        out.append((aim_y, not scored))
    return out


__all__ = ["ConformanceReport", "check_controller", "facing_lines", "keeper_saves"]
