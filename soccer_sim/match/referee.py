"""The referee of a match: kickoff formations, goals, free balls, the clock.

The referee owns no physics: it reads the world's state and events after each
control tick and, when the rules say so, puts the ball and the robots back
with :meth:`World.place_ball` / :meth:`World.place_robots`. Every decision is a
function of the world's state and ``world.rng``, so a re-simulation from the
same seed and commands makes the same calls.

Rules (after the IEEE VSS rules, simplified):

- Kickoff: every robot in its own half; the kicking team's first robot stands
  just behind the ball on the centre spot, every other robot is outside the
  centre circle. After a goal the conceding team kicks off.
- Goal: the world reports a goal once the whole ball is past the goal line;
  the referee counts the first such event and restarts at once, so one goal is
  never counted twice.
- Free ball: when the ball has stayed within ``stuck_distance`` of one point
  for ``stuck_time``, it goes to the free-ball spot of its quarter of the field,
  the nearest robot of each team 0.2 m (for VSS) from it on its own side, and
  any other robot too close to it is moved clear.
- End: the match ends when the clock reaches its duration.

The configurable rules (:class:`~soccer_sim.sim.rules.RulesSpec`: halves, ball out of
play, goal/free/penalty kicks, fouls) are listed with where they depart from the
official VSS and SSL rules in ``docs/rules.md``. Each call is a ``foul`` or
``ball_out`` event naming the reason and the robot involved, followed by the
restart it gives.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from operator import itemgetter
from typing import Any, Literal

from mypy_extensions import mypyc_attr

from ..sim.field import FieldSpec
from ..sim.observation import Call, Restart
from ..sim.rules import RulesSpec, footprint_x, goal_area_box
from ..sim.state import Event, Pose
from ..sim.world import World

Side = Literal["left", "right"]

TEAMS = ("blue", "yellow")
DEFENDS_DEFAULT: dict[str, Side] = {"blue": "left", "yellow": "right"}  # goal each defends

# Normalised spots of a team's half, by robot index, for team sizes beyond the
# first two robots (striker, goalkeeper). u: 0 at the own goal line, 1 at the
# halfway line; v: -1..1 across the field's width.
_SPOTS: tuple[tuple[float, float], ...] = (
    (0.40, 0.0), (0.65, 0.55), (0.65, -0.55), (0.30, 0.60), (0.30, -0.60),
    (0.85, 0.80), (0.85, -0.80), (0.15, 0.45), (0.15, -0.45), (0.50, 0.85),
    (0.50, -0.85), (0.75, 0.0), (0.20, 0.0),
)
_JITTER = 0.01  # m, random offset of robots at a kickoff (makes seeds differ)
_JITTER_ANGLE = 0.15  # rad


@mypyc_attr(native_class=False)  # a plain class: copied, pickled, compared
@dataclass(frozen=True, slots=True)
class MatchEvent:
    """Something the referee decided, with the match time it happened."""

    time: float  # s
    # "kickoff", "goal", "free_ball", "free_kick", "goal_kick", "penalty_kick", "foul",
    # "ball_out", "half_time", "end" or "controller_error"
    kind: str
    # goal: the scoring team; a restart: the kicking team; foul: the offending team;
    # ball_out: the team that touched the ball last
    team: str | None = None
    side: Side | None = None  # goal: the goal the ball went into
    score: tuple[int, int] | None = None  # goal, end: (blue, yellow) after it
    position: tuple[float, float] | None = None  # a restart: the ball's spot (m)
    # controller_error: the robot whose controller failed; foul, ball_out: the robot
    robot: int | None = None
    detail: str | None = None  # controller_error, foul: what went wrong, in words
    reason: str | None = None  # foul, ball_out, restart: why (see docs/rules.md)

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict without the empty fields."""
        out: dict[str, Any] = {"time": round(self.time, 6), "kind": self.kind}
        if self.team is not None:
            out["team"] = self.team
        if self.side is not None:
            out["side"] = self.side
        if self.score is not None:
            out["score"] = {"blue": self.score[0], "yellow": self.score[1]}
        if self.position is not None:
            out["position"] = [round(p, 6) for p in self.position]
        if self.robot is not None:
            out["robot"] = self.robot
        if self.detail is not None:
            out["detail"] = self.detail
        if self.reason is not None:
            out["reason"] = self.reason
        return out


def clearance(field: FieldSpec) -> float:
    """Centre-to-centre distance (m) two robots need to be sure not to overlap."""
    return 2.0 * field.robot.radius + 0.005


def in_play_area(field: FieldSpec, x: float, y: float, margin: float) -> bool:
    """True when a circle of radius ``margin`` at (x, y) is inside the walls and corners."""
    x0, y0, x1, y1 = field.bounds
    if not (x0 + margin <= x <= x1 - margin and y0 + margin <= y <= y1 - margin):
        return False
    c = field.corner_cut
    if c <= 0:
        return True
    # Distance to each corner's cut line x' + y' = c (in that corner's frame).
    for cx, cy, sx, sy in ((x0, y0, 1, 1), (x1, y0, -1, 1), (x0, y1, 1, -1), (x1, y1, -1, -1)):
        if (sx * (x - cx) + sy * (y - cy) - c) / math.sqrt(2.0) < margin:
            return False
    return True


def placement_problems(field: FieldSpec, poses: Mapping[int, Pose], ball: tuple[float, float],
                       teams: Mapping[int, str] | None = None,
                       defends: Mapping[str, Side] | None = None,
                       kickoff_team: str | None = None) -> list[str]:
    """Why a placement of robots (and ball) is illegal; empty when it is legal.

    Always checked: robots inside the field, robots not overlapping each other or
    the ball. With ``teams``/``defends``/``kickoff_team`` (a kickoff) also: each
    robot in its own half, and only the kicking team's first robot inside the
    centre circle.
    """
    problems: list[str] = []
    r = field.robot.radius
    need = clearance(field) - 1e-9
    ball_gap = r + field.ball.radius
    ids = sorted(poses)
    for i in ids:
        x, y, _ = poses[i]
        if not in_play_area(field, x, y, r):
            problems.append(f"robot {i} at ({x:.3f}, {y:.3f}) is not inside the field")
        if math.hypot(x - ball[0], y - ball[1]) < ball_gap:
            problems.append(f"robot {i} overlaps the ball")
    for k, i in enumerate(ids):
        for j in ids[k + 1:]:
            d = math.hypot(poses[i][0] - poses[j][0], poses[i][1] - poses[j][1])
            if d < need:
                problems.append(f"robots {i} and {j} overlap ({d:.3f} m apart)")
    if teams is None or defends is None or kickoff_team is None:
        return problems
    cx, cy = field.center
    circle = field.markings.center_circle_radius
    kicker_seen = False
    for i in ids:
        x, y, _ = poses[i]
        team = teams[i]
        own_sign = -1.0 if defends[team] == "left" else 1.0
        if (x - cx) * own_sign < -1e-9:
            problems.append(f"robot {i} ({team}) is not in its own half")
        if math.hypot(x - cx, y - cy) < circle + r:
            if team == kickoff_team and not kicker_seen:
                kicker_seen = True
            else:
                problems.append(f"robot {i} ({team}) is inside the centre circle")
    return problems


def _free_spot(field: FieldSpec, want: tuple[float, float], placed: Sequence[tuple[float, float]],
               ball: tuple[float, float], ball_gap: float,
               half: tuple[float, float] | None = None) -> tuple[float, float]:
    """The legal point nearest ``want`` on a spiral search (deterministic).

    ``half`` = (x_low, x_high) keeps the point in a band of x (a team's half). When the
    spiral around ``want`` finds nothing (``want`` far off the field or outside the band,
    as a long restart distance on a big field asks), it searches again from the nearest
    point of both.
    """
    spot = _spiral_spot(field, want, placed, ball, ball_gap, half)
    if spot is None:
        r = field.robot.radius
        x0, y0, x1, y1 = field.bounds
        lo, hi = (x0, x1) if half is None else (max(x0, half[0]), min(x1, half[1]))
        inside = (min(max(want[0], lo + r), hi - r), min(max(want[1], y0 + r), y1 - r))
        spot = _spiral_spot(field, inside, placed, ball, ball_gap, half)
    if spot is None:
        raise ValueError(f"no room on field {field.name!r} to place a robot near {want}")
    return spot


def _spiral_spot(field: FieldSpec, want: tuple[float, float],
                 placed: Sequence[tuple[float, float]], ball: tuple[float, float],
                 ball_gap: float, half: tuple[float, float] | None) -> tuple[float, float] | None:
    """The first legal point of the spiral around ``want``, or None (see _free_spot)."""
    r = field.robot.radius
    need = clearance(field)
    step = r
    for ring in range(0, 60):
        count = 1 if ring == 0 else 8 * ring
        for k in range(count):
            a = 2 * math.pi * k / count
            x = want[0] + ring * step * math.cos(a)
            y = want[1] + ring * step * math.sin(a)
            if half is not None and not (half[0] <= x <= half[1]):
                continue
            if not in_play_area(field, x, y, r + 0.002):
                continue
            if math.hypot(x - ball[0], y - ball[1]) < ball_gap:
                continue
            if all(math.hypot(x - px, y - py) >= need for px, py in placed):
                return (x, y)
    return None


def kickoff_formation(field: FieldSpec, team_size: int, defends: Side,
                      kicking: bool) -> list[Pose]:
    """Kickoff poses of one team (index 0 striker, 1 goalkeeper, then others).

    Poses are legal on their own (in the team's half, clear of the centre circle
    except the kicker); :func:`kickoff_positions` combines both teams.
    """
    cx, cy = field.center
    half_len = field.length / 2
    half_w = field.width / 2
    sign = -1.0 if defends == "left" else 1.0  # own goal is at cx + sign * half_len
    facing = 0.0 if defends == "left" else math.pi
    r = field.robot.radius
    circle = field.markings.center_circle_radius
    # Keep every robot a whole robot away from the halfway line and, unless it is
    # the kicker, out of the centre circle and clear of the ball on its spot.
    outside = max(circle + r + 0.01, r + field.ball.radius + 0.01)
    poses: list[Pose] = []
    for i in range(team_size):
        if i == 0:
            gap = (r + field.ball.radius + 0.01) if kicking else outside
            x, y, theta = cx + sign * gap, cy, facing
        elif i == 1:
            x = cx + sign * (half_len - field.robot.size / 2 - 0.02)
            y, theta = cy, math.pi / 2
        else:
            u, v = _SPOTS[(i - 2) % len(_SPOTS)]
            x = cx + sign * half_len * (1.0 - u)
            y = cy + v * (half_w - 2 * r)
            theta = facing
            if math.hypot(x - cx, y - cy) < outside:
                x = cx + sign * outside
        poses.append((x, y, theta))
    return poses


def kickoff_positions(field: FieldSpec, team_size: int, defends: Mapping[str, Side],
                      kickoff_team: str) -> dict[str, list[Pose]]:
    """Legal kickoff poses for both teams (before any jitter), by team name."""
    out: dict[str, list[Pose]] = {}
    placed: list[tuple[float, float]] = []
    ball = field.center
    ball_gap = field.robot.radius + field.ball.radius + 0.005
    cx = field.center[0]
    circle = field.markings.center_circle_radius
    r = field.robot.radius
    for team in TEAMS:
        raw = kickoff_formation(field, team_size, defends[team], team == kickoff_team)
        x0, _, x1, _ = field.bounds
        half = (x0, cx - r) if defends[team] == "left" else (cx + r, x1)
        legal: list[Pose] = []
        for k, (x, y, theta) in enumerate(raw):
            if k == 0 and team == kickoff_team:
                legal.append((x, y, theta))
                placed.append((x, y))
                continue
            fx, fy = _free_spot(field, (x, y), placed, ball, max(ball_gap, circle + r), half)
            legal.append((fx, fy, theta))
            placed.append((fx, fy))
        out[team] = legal
    return out


def free_ball_spot(field: FieldSpec, ball: tuple[float, float]) -> tuple[float, float]:
    """The free-ball mark of the quarter of the field the ball is in (VSS style)."""
    cx, cy = field.center
    sx = 1.0 if ball[0] >= cx else -1.0
    sy = 1.0 if ball[1] >= cy else -1.0
    return (cx + sx * field.length / 4, cy + sy * field.width * 0.3)


_RESTART_KINDS = ("kickoff", "free_ball", "free_kick", "goal_kick", "penalty_kick")


def _other(team: str) -> str:
    return "yellow" if team == "blue" else "blue"


def _picker(ids: Sequence[int]) -> Callable[[Sequence[float]], tuple[float, ...]]:
    """``values[i]`` for every id in ``ids``, as a tuple taken in C."""
    if len(ids) == 1:  # (an itemgetter of one key gives the value, not a tuple)
        one = itemgetter(ids[0])
        return lambda values: (one(values),)
    return itemgetter(*ids) if ids else lambda values: ()


@mypyc_attr(allow_interpreted_subclasses=True)  # users subclass it
class Referee:
    """Applies the rules to a :class:`World` after each control tick.

    ``teams`` maps team name to its robot ids in team order (index 0 is the
    striker/kicker, index 1 the goalkeeper); ``defends`` maps team name to the
    goal it defends (teams change ends at half time when the rules say so).
    ``events`` is the match's one event log: the referee appends its calls to it
    (a new list if not given). ``rules`` are the match's rules (default: today's
    kickoffs, goals and stuck-ball free balls, nothing else).

    :attr:`phase` is the latest restart's kind (``"kickoff"``, ``"free_ball"``,
    ``"free_kick"``, ``"goal_kick"``, ``"penalty_kick"``) from that restart until
    the ball has moved ``stuck_distance`` from its spot, then ``"play"``, and
    ``"end"`` once the clock has run out; :attr:`last_restart` is the latest
    restart and :attr:`last_call` the latest foul or ball-out call. Controllers
    see them in ``observation.match``.
    """

    def __init__(self, world: World, teams: Mapping[str, Sequence[int]],
                 defends: Mapping[str, Side], *, duration: float, stuck_time: float = 10.0,
                 stuck_distance: float = 0.05, events: list[MatchEvent] | None = None,
                 rules: RulesSpec | None = None) -> None:
        if world.field.goal is None:
            raise ValueError(f"field {world.field.name!r} has no goals: no match possible")
        self.world = world
        self.field = world.field
        self.rules = rules if rules is not None else RulesSpec()
        self.teams = {team: list(ids) for team, ids in teams.items()}
        self.team_of = {i: team for team, ids in self.teams.items() for i in ids}
        self.defends: dict[str, Side] = dict(defends)
        self.scorer_of: dict[Side, str] = {}
        self._sides_changed()
        halves = self.rules.halves
        # s: a half's length, and the match's (count × length when the rules set it)
        self.half_length = halves.length if halves.length is not None else duration / halves.count
        self.duration = halves.count * halves.length if halves.length is not None else duration
        self.half = 1
        self.stuck_time = stuck_time  # s
        self.stuck_distance = stuck_distance  # m
        self.score = {"blue": 0, "yellow": 0}
        self.events: list[MatchEvent] = [] if events is None else events
        self.finished = False
        self.restarts = 0  # restarts of any kind so far
        self.phase = "play"
        self.last_restart: Restart | None = None
        self.last_call: Call | None = None
        self.last_touch: int | None = None  # robot id that touched the ball last
        self._first_kickoff: str | None = None
        self._anchor = (0.0, 0.0)
        self._anchor_time = 0.0
        # When each timed condition began (s), one table per rule: a rule with nothing
        # timed and nothing that can start skips its work.
        self._in_goal_since: dict[int, float] = {}  # robot id -> wholly in a goal
        self._area_since: dict[Any, float] = {}  # robot id -> in its area; team -> too many
        self._push_since: dict[int, float] = {}  # robot id -> pushing the goalkeeper
        self._near_since: dict[int, float] = {}  # robot id -> too near a restart's spot
        # team -> its robots in its area when their timers were last brought up to date
        # (emptied with the timers)
        self._area_inside: dict[str, list[int]] = {}
        self._timers = (self._in_goal_since, self._area_since, self._push_since,
                        self._near_since)
        r = self.field.robot.radius
        self._touch = r + self.field.ball.radius + 0.005  # m, robot centre to ball centre
        x0, _, x1, _ = self.field.bounds
        # m: a robot whose centre is between these cannot be wholly in a goal (1 nm
        # margin: a robot on the gate is judged in full)
        half = 0.5 * self.field.robot.size
        self._goal_gate = (x0 - half + 1e-9, x1 + half - 1e-9)
        self._opponents = {team: sorted(i for i, t in self.team_of.items() if t != team)
                           for team in TEAMS}
        self._opponents_of = {team: _picker(ids) for team, ids in self._opponents.items()}
        self._reach = clearance(self.field)
        self._boxes: dict[str, tuple[float, float, float, float]] = {}  # goal-area boxes
        self._prev_ball: tuple[float, float, float, float] | None = None
        fouls = self.rules.fouls
        # which rules are judged, asked once (the specs are frozen): (ball out, robot in
        # goal, defenders in area, pushing, restart distance, holding)
        self._rule_flags = (self.rules.restarts.ball_out, fouls.robot_in_goal.enabled,
                            fouls.defenders_in_area.enabled, fouls.pushing_goalkeeper.enabled,
                            fouls.restart_distance.enabled, fouls.holding.enabled)
        self._judging = any(self._rule_flags)
        self._free_ball_on = self.rules.restarts.free_ball.enabled
        self._area_most = fouls.defenders_in_area.max_defenders
        self._halves = self.rules.halves.count
        x0, y0, x1, y1 = self.field.bounds
        # what _ball_out's common tick reads: the walls, the ball's radius, the tick
        self._ball_walls = (x0, y0, x1, y1, self.field.ball.radius, world.control_dt)
        # per team (team, robot ids, its goal area box, its goalkeeper, its opponents,
        # the goal it defends, their picker), made again whenever ``defends`` is (half
        # time)
        self._geometry: tuple[tuple[Any, ...], ...] = ()
        self._geometry_of: tuple[Side, Side] | None = None  # (blue's side, yellow's)

    def _sides_changed(self) -> None:
        self.scorer_of = {side: next(t for t in TEAMS if self.defends[t] != side)
                          for side in ("left", "right")}

    # ---------------------------------------------------------------- restarts
    def _score_tuple(self) -> tuple[int, int]:
        return (self.score["blue"], self.score["yellow"])

    def kickoff(self, team: str, reason: str | None = None) -> None:
        """Put every robot in kickoff formation and the ball on the centre spot."""
        if self._first_kickoff is None:
            self._first_kickoff = team
        world = self.world
        size = max(len(ids) for ids in self.teams.values())
        poses = kickoff_positions(self.field, size, self.defends, team)
        ball = self.field.center
        placed: dict[int, Pose] = {}
        rng = world.rng
        for name, ids in self.teams.items():
            for k, robot_id in enumerate(ids):
                x, y, theta = poses[name][k]
                # A small seeded shuffle so that different seeds play different matches;
                # kept only when it leaves the formation legal.
                jx, jy, ja = rng.uniform(-1.0, 1.0, 3)
                if not (k == 0 and name == team):
                    cand = (x + _JITTER * jx, y + _JITTER * jy, theta + _JITTER_ANGLE * ja)
                    trial = {**placed, robot_id: cand}
                    if not placement_problems(self.field, trial, ball, self.team_of,
                                              self.defends, team):
                        x, y, theta = cand
                placed[robot_id] = (x, y, theta)
        self._restart(placed, ball, MatchEvent(world.time, "kickoff", team=team,
                                               reason=reason))

    def free_ball(self, spot: tuple[float, float] | None = None,
                  reason: str | None = None) -> None:
        """Restart from ``spot`` (default: the free-ball mark of the ball's quarter)."""
        world = self.world
        f = self.field
        bx, by = world.ball_state().position
        spot = free_ball_spot(f, (bx, by)) if spot is None else spot
        r = f.robot.radius
        gap = 2.5 * f.robot.size + f.ball.radius  # 0.21 m on VSS, as its rules
        ball_gap = r + f.ball.radius + 0.005
        current = self._poses()
        new: dict[int, Pose] = {}
        # One robot per team (the nearest, not the goalkeeper when there is another)
        # faces the ball from its own side.
        for team, ids in self.teams.items():
            field_ids = [i for k, i in enumerate(ids) if k != 1] or list(ids)
            near = min(field_ids, key=lambda i: (math.hypot(current[i][0] - spot[0],
                                                            current[i][1] - spot[1]), i))
            own = -1.0 if self.defends[team] == "left" else 1.0
            x, y = spot[0] + own * gap, spot[1]
            if not in_play_area(f, x, y, r + 0.002):
                x, y = _free_spot(f, (x, y), [p[:2] for p in new.values()], spot, gap)
            new[near] = (x, y, 0.0 if own < 0 else math.pi)
        placed = [(p[0], p[1]) for p in new.values()]
        self._clear(new, placed, current, spot, lambda i: gap, ball_gap)
        self._restart(new, spot, MatchEvent(world.time, "free_ball", position=spot,
                                            reason=reason))

    def _poses(self) -> dict[int, Pose]:
        world = self.world
        return {i: (s.x, s.y, s.theta) for i in world.robot_ids
                for s in (world.robot_state(i),)}

    def _clear(self, new: dict[int, Pose], placed: list[tuple[float, float]],
               current: Mapping[int, Pose], spot: tuple[float, float],
               need_of: Any, ball_gap: float,
               band: Mapping[int, tuple[float, float]] | None = None) -> None:
        """Keep every robot not in ``new`` where it is, unless it is closer to ``spot``
        than ``need_of(id)``, overlaps a placed robot, is off the field or outside its
        x ``band``: then move it straight away from the spot to the nearest legal point."""
        f = self.field
        r = f.robot.radius
        for i in sorted(current):
            if i in new:
                continue
            x, y, theta = current[i]
            need = max(need_of(i), ball_gap)
            half = band.get(i) if band else None
            too_close = math.hypot(x - spot[0], y - spot[1]) < need
            overlaps = any(math.hypot(x - px, y - py) < clearance(f) for px, py in placed)
            outside = half is not None and not half[0] <= x <= half[1]
            if too_close or overlaps or outside or not in_play_area(f, x, y, r):
                dx, dy = x - spot[0], y - spot[1]
                d = math.hypot(dx, dy) or 1.0
                want = (spot[0] + dx / d * (need + r), spot[1] + dy / d * (need + r))
                x, y = _free_spot(f, want, placed, spot, need, half)
            new[i] = (x, y, theta)
            placed.append((x, y))

    def _ball_spot(self, spot: tuple[float, float]) -> tuple[float, float]:
        """``spot`` moved toward the centre until a robot fits around the ball."""
        f = self.field
        cx, cy = f.center
        room = f.ball.radius + 2 * f.robot.radius + 0.01
        x, y = spot
        for _ in range(400):
            if in_play_area(f, x, y, room):
                break
            x, y = x + (cx - x) * 0.02, y + (cy - y) * 0.02
        return (x, y)

    def set_piece(self, kind: str, team: str, spot: tuple[float, float],
                  reason: str | None = None) -> None:
        """A free, goal or penalty kick (``kind``) for ``team`` from ``spot``.

        The kicker (the team's striker for a penalty, else its nearest robot but the
        goalkeeper) stands behind the ball facing the goal it attacks; every robot
        of the other team is at least ``restarts.distance`` from the ball. At a
        penalty the defending goalkeeper stands on its goal line and every other
        robot at least that far from the ball on the far side of it from the goal.
        """
        world = self.world
        f = self.field
        r, br = f.robot.radius, f.ball.radius
        spot = self._ball_spot(spot)
        current = self._poses()
        ids = self.teams[team]
        keeper = min(self.rules.goalkeeper, len(ids) - 1)
        if kind == "penalty_kick":
            kicker = ids[0]
        else:
            field_ids = [i for k, i in enumerate(ids) if k != keeper] or list(ids)
            kicker = min(field_ids, key=lambda i: (math.hypot(current[i][0] - spot[0],
                                                              current[i][1] - spot[1]), i))
        x0, _, x1, _ = f.bounds
        cy = f.center[1]
        attack = "right" if self.defends[team] == "left" else "left"
        gx = x1 if attack == "right" else x0
        dx, dy = gx - spot[0], cy - spot[1]
        d = math.hypot(dx, dy) or 1.0
        ux, uy = dx / d, dy / d
        back = r + br + 0.01
        kx, ky = spot[0] - ux * back, spot[1] - uy * back
        ball_gap = r + br + 0.005
        if not in_play_area(f, kx, ky, r + 0.002):
            kx, ky = _free_spot(f, (kx, ky), [], spot, ball_gap)
        new: dict[int, Pose] = {kicker: (kx, ky, math.atan2(uy, ux))}
        placed = [(kx, ky)]
        distance = self.rules.restarts.distance
        band: dict[int, tuple[float, float]] = {}
        if kind == "penalty_kick":
            other = _other(team)
            gk = self._goalkeeper(other)
            inward = 1.0 if attack == "left" else -1.0
            gxk = gx + inward * (r + 0.005)  # on its line, wholly in the field
            new[gk] = (gxk, cy, math.pi / 2)
            placed.append((gxk, cy))
            # Everyone else behind the mark, away from the goal.
            far = (spot[0] + inward * (distance + r), x1 if inward > 0 else x0)
            lo, hi = min(far), max(far)
            band = {i: (lo, hi) for i in current if i not in new}
        self._clear(new, placed, current, spot,
                    lambda i: distance if (self.team_of[i] != team or kind == "penalty_kick")
                    else 0.0, ball_gap, band)
        self._restart(new, spot, MatchEvent(world.time, kind, team=team, position=spot,
                                            reason=reason))

    def _restart(self, poses: dict[int, Pose], ball: tuple[float, float],
                 event: MatchEvent) -> None:
        """Put robots and the ball in place (by robot id, in order) and log the restart."""
        self.world.place_robots(poses)
        self.world.place_ball(ball)
        self._reset_stuck(ball)
        for timers in self._timers:
            timers.clear()
        self._area_inside.clear()
        self._prev_ball = None
        self.restarts += 1
        self.phase = event.kind
        self.last_restart = Restart(event.kind, event.time, (float(ball[0]), float(ball[1])),
                                    event.team, event.reason)
        self.events.append(event)

    def _reset_stuck(self, ball: tuple[float, float]) -> None:
        self._anchor = ball
        self._anchor_time = self.world.time

    # ------------------------------------------------------------------- calls
    def _call(self, kind: str, reason: str, team: str | None, robot: int | None,
              detail: str) -> None:
        t = self.world.time
        self.events.append(MatchEvent(t, kind, team=team, robot=robot, detail=detail,
                                      reason=reason))
        self.last_call = Call(kind, t, reason, team, robot)

    def _held(self, since: dict[Any, float], key: Any, now: bool, limit: float) -> bool:
        """True once condition ``key`` (timed in ``since``) has held for ``limit``
        seconds (it must hold now)."""
        if not now:
            since.pop(key, None)
            return False
        start = since.setdefault(key, self.world.time)
        return self.world.time - start >= limit - 1e-9

    def _goal_kick_spot(self, side: Side, toward_y: float) -> tuple[float, float]:
        """Where a goal kick (or a free kick for the defenders near their goal) is taken:
        the front corner of the goal area on the ball's side."""
        f = self.field
        depth, width = self._area()
        x0, _, x1, _ = f.bounds
        cy = f.center[1]
        x = x0 + depth if side == "left" else x1 - depth
        y = cy + (width / 2 if toward_y >= cy else -width / 2)
        return (x, y)

    def _area(self) -> tuple[float, float]:
        """(depth, width) of the goal area, or a stand-in when the field draws none."""
        f = self.field
        area = f.markings.goal_area
        if area is not None:
            return area
        assert f.goal is not None
        return (min(f.length / 10, f.length / 2), min(f.goal.width * 1.5, f.width))

    def penalty_spot(self, side: Side) -> tuple[float, float]:
        """The penalty mark in front of the goal on ``side`` (m)."""
        f = self.field
        mark = self.rules.restarts.penalty_mark
        if mark is None:
            mark = 2.5 * self._area()[0]
        mark = min(mark, f.length / 2 - f.robot.size)
        x0, _, x1, _ = f.bounds
        return (x0 + mark if side == "left" else x1 - mark, f.center[1])

    def _judge(self, world_events: Sequence[Event]) -> bool:
        """Apply the configured rules; True when one of them restarted play.

        This runs every tick, so it reads the world's flat state once, and each rule
        first asks, cheaply and exactly, whether the state can produce its foul or
        whether it is timing one; only then does it do its work.
        """
        world = self.world
        # robot x, y, θ by id and the ball's x, y, vx, vy: numbers of state_values()
        xs, ys, thetas, (bx, by, bvx, bvy) = world.positions()
        if world_events:
            for e in world_events:
                if e.kind == "kick" and e.robot is not None:
                    self.last_touch = e.robot
        # Touching: the ball's centre within ``touch`` of the robot's (hypot, as ever;
        # hypot >= |dx| and |dy|, so a robot farther along either axis is not touching).
        touch = self._touch
        touching: list[int] = []
        near = [i for i, x in enumerate(xs) if -touch <= x - bx <= touch]
        if near:
            nearest: tuple[float, int] | None = None
            for robot_id in near:  # ids in order: ``touching`` is sorted
                dx, dy = xs[robot_id] - bx, ys[robot_id] - by
                if -touch <= dy <= touch:
                    d = math.hypot(dx, dy)
                    if d <= touch:
                        touching.append(robot_id)
                        if nearest is None or d < nearest[0]:
                            nearest = (d, robot_id)
            if nearest is not None:
                self.last_touch = nearest[1]
        prev, self._prev_ball = self._prev_ball, (bx, by, bvx, bvy)
        ball_out, in_goal, in_area, pushing, restart_distance, holding = self._rule_flags
        if ball_out and self._ball_out(bx, by, bvx, bvy, prev):
            return True
        if in_goal and self._robot_in_goal(thetas, xs, ys):
            return True
        if in_area and self._defenders_in_area(xs, ys):
            return True
        if pushing and self._pushing(xs, ys, thetas):
            return True
        if restart_distance and self._restart_distance(xs, ys):
            return True
        return bool(holding and touching and self._holding(world.ball_state(), touching))

    def _ball_out(self, bx: float, by: float, bvx: float, bvy: float,
                  prev: tuple[float, float, float, float] | None) -> bool:
        """The ball (at bx, by m, moving bvx, bvy m/s) went over a goal line (outside the
        goal) or a touch line: it touched that wall now or bounced off it during the
        tick (``prev``: its state a tick ago)."""
        x0, y0, x1, y1, br, dt = self._ball_walls
        pvx, pvy = (prev[2], prev[3]) if prev is not None else (bvx, bvy)
        # the farthest from a wall the ball can be and still have bounced off it this tick
        reach_x = abs(bvx) * dt + abs(pvx) * dt + 0.003
        reach_y = abs(bvy) * dt + abs(pvy) * dt + 0.003
        gap_x0, gap_x1 = bx - br - x0, x1 - bx - br
        gap_y0, gap_y1 = by - br - y0, y1 - by - br
        if min(gap_x0, gap_x1) > reach_x and min(gap_y0, gap_y1) > reach_y:
            return False  # the common tick: far from every wall, nothing to call
        f = self.field
        assert f.goal is not None
        walls = ((gap_x0, -1.0), (gap_x1, 1.0))
        lines = ((gap_y0, -1.0), (gap_y1, 1.0))

        def hit(gap: float, reach: float, v_before: float, v_now: float,
                toward: float) -> bool:
            # touching, or it came toward the wall, is near and now moves away
            if gap <= 0.003:
                return True
            bounced = v_before * toward > 0 and v_now * toward <= 0
            return bounced and gap <= reach

        outside_mouth = abs(by - f.center[1]) > f.goal.width / 2
        for side, (gap, toward) in zip(("left", "right"), walls, strict=True):
            if outside_mouth and hit(gap, reach_x, pvx, bvx, toward):
                self._out_over_goal_line(side, self.world.ball_state())  # type: ignore[arg-type]
                return True
        for gap, toward in lines:
            if hit(gap, reach_y, pvy, bvy, toward):
                self._out_over_touch_line(self.world.ball_state(), toward)
                return True
        return False

    def _last_team(self) -> str | None:
        return self.team_of.get(self.last_touch) if self.last_touch is not None else None

    def _out_over_goal_line(self, side: Side, ball: Any) -> None:
        defending = next(t for t in TEAMS if self.defends[t] == side)
        last = self._last_team()
        self._call("ball_out", "goal_line", last, self.last_touch,
                   f"ball over the {side} goal line, last touched by "
                   f"{'robot ' + str(self.last_touch) if last else 'nobody'}")
        if last == defending:
            # A corner: a free kick for the attackers from the corner on the ball's side.
            f = self.field
            x0, y0, x1, y1 = f.bounds
            m = self.rules.restarts.margin
            x = x0 + m if side == "left" else x1 - m
            y = y0 + m if ball.y < f.center[1] else y1 - m
            self.set_piece("free_kick", _other(defending), (x, y), "ball_out")
        else:
            self.set_piece("goal_kick", defending, self._goal_kick_spot(side, ball.y),
                           "ball_out")

    def _out_over_touch_line(self, ball: Any, toward: float) -> None:
        f = self.field
        x0, y0, x1, y1 = f.bounds
        m = self.rules.restarts.margin
        last = self._last_team()
        self._call("ball_out", "touch_line", last, self.last_touch,
                   f"ball over the {'lower' if toward < 0 else 'upper'} touch line, last "
                   f"touched by {'robot ' + str(self.last_touch) if last else 'nobody'}")
        spot = (min(max(ball.x, x0 + m), x1 - m), y0 + m if toward < 0 else y1 - m)
        if last is None:
            self.free_ball(spot, "ball_out")
        else:
            self.set_piece("free_kick", _other(last), spot, "ball_out")

    def _robot_in_goal(self, thetas: Sequence[float], xs: Sequence[float],
                       ys: Sequence[float]) -> bool:
        """Robot in a goal, from the robots' headings, x and y (see :meth:`_judge`)."""
        since = self._in_goal_since
        # A body reaches at least size/2 from its centre along x: a robot whose centre is
        # not that far past a goal line cannot be wholly in the goal (its timer resets).
        gate_lo, gate_hi = self._goal_gate
        if not since and gate_lo <= min(xs) and max(xs) <= gate_hi:
            return False  # the common tick: nobody near a goal, nothing timed
        f = self.field
        x0, _, x1, _ = f.bounds
        spec = f.robot
        candidates = [i for i, x in enumerate(xs) if x < gate_lo or x > gate_hi]
        if since:
            for robot_id in [i for i in since if i not in candidates]:
                del since[robot_id]
        if not candidates:
            return False
        limit = self.rules.fouls.robot_in_goal.time
        reach = self._reach
        team_of = self.team_of
        opponents = self._opponents
        opponents_of = self._opponents_of
        for i in candidates:
            x, y = xs[i], ys[i]
            lo, hi = footprint_x(spec.shape, spec.size, x, thetas[i])
            side: Side | None = "left" if hi < x0 else "right" if lo > x1 else None
            team = team_of[i]
            # A robot an opponent is pushing (a goalkeeper shoved in with the ball) is
            # not at fault: the call is for a robot that stays in on its own.
            # (hypot >= |dx|, |dy|: only an opponent within reach on both axes can push;
            # along x first, in C: x' - x only grows with x', so when the opponents
            # nearest on either side are out of reach, all are)
            pushed = False
            if side is not None:
                ox = opponents_of[team](xs)
                pushed = bool(ox) and min(ox) - x <= reach and max(ox) - x >= -reach and any(
                    -reach <= xs[o] - x <= reach and -reach <= ys[o] - y <= reach
                    and math.hypot(xs[o] - x, ys[o] - y) <= reach for o in opponents[team])
            inside = side is not None and not pushed
            if not self._held(since, i, inside, limit) or side is None:
                continue
            own = self.defends[team] == side
            self._call("foul", "robot_in_goal", team, i,
                       f"robot {i} ({team}) wholly inside the {side} goal")
            if own:
                self.set_piece("penalty_kick", _other(team), self.penalty_spot(side),
                               "robot_in_goal")
            else:
                self.set_piece("goal_kick", _other(team), self._goal_kick_spot(side, y),
                               "robot_in_goal")
            return True
        return False

    def _goalkeeper(self, team: str) -> int:
        """The id of ``team``'s goalkeeper (the rules' index, or its last robot)."""
        ids = self.teams[team]
        return ids[min(self.rules.goalkeeper, len(ids) - 1)]

    def _team_geometry(self) -> tuple[tuple[Any, ...], ...]:
        """Per team, in TEAMS order: (team, ids, goal-area box, goalkeeper id, opponent
        ids, the side it defends, a picker of values by opponent id); rebuilt only when
        the sides in :attr:`defends` change (half time), however they are changed."""
        defends = self.defends
        key = (defends["blue"], defends["yellow"])
        if self._geometry_of != key:
            out = []
            for team in TEAMS:
                ids = self.teams[team]
                side = self.defends[team]
                out.append((team, ids, self._area_box(side), self._goalkeeper(team),
                            self._opponents[team], side, self._opponents_of[team]))
            self._geometry = tuple(out)
            self._geometry_of = key
        return self._geometry

    def _area_box(self, side: Side) -> tuple[float, float, float, float]:
        # the field does not change during a match: one box per goal, made once
        box = self._boxes.get(side)
        if box is None:
            box = self._boxes[side] = goal_area_box(self.field.bounds, self.field.center[1],
                                                    self._area(), side)
        return box

    def _defenders_in_area(self, xs: Sequence[float], ys: Sequence[float]) -> bool:
        """Too many defenders in their goal area, from robot x and y by id."""
        since = self._area_since  # robot id -> when it went in; team -> too many since
        inside_last = self._area_inside
        most = self._area_most
        geometry = self._team_geometry()
        for team, ids, (lo_x, lo_y, hi_x, hi_y), _, _, side, _ in geometry:
            inside_ids = [i for i in ids if lo_x <= xs[i] <= hi_x and lo_y <= ys[i] <= hi_y]
            # The team's robot timers are those of the robots inside when they were last
            # brought up to date: with the same robots inside, there is nothing to do.
            if inside_ids != inside_last.get(team):
                if inside_ids or since:
                    t = self.world.time
                    for i in ids:
                        if i in inside_ids:
                            since.setdefault(i, t)
                        elif i in since:
                            del since[i]
                inside_last[team] = inside_ids
            many = len(inside_ids) > most
            if not (many or team in since):
                continue
            rule = self.rules.fouls.defenders_in_area
            if not self._held(since, team, many, rule.time):
                continue
            robot = max((since[i], i) for i in inside_ids)[1]  # the last one in
            self._call("foul", "defenders_in_area", team, robot,
                       f"{len(inside_ids)} {team} robots in their goal area for "
                       f"{rule.time:g} s (at most {rule.max_defenders})")
            self.set_piece("penalty_kick", _other(team), self.penalty_spot(side),
                           "defenders_in_area")
            return True
        return False

    def _pushing(self, xs: Sequence[float], ys: Sequence[float],
                 thetas: Sequence[float]) -> bool:
        """An opponent pushing a goalkeeper in its area, from the robots' x, y and
        headings."""
        rule = self.rules.fouls.pushing_goalkeeper
        since = self._push_since  # attacker id -> pushing since
        reach = self._reach
        geometry = self._team_geometry()
        for team, _, (lo_x, lo_y, hi_x, hi_y), gk, opponents, side, opponents_x in geometry:
            gx, gy = xs[gk], ys[gk]
            in_area = lo_x <= gx <= hi_x and lo_y <= gy <= hi_y
            if not since:
                if not in_area:
                    continue  # no push can start, and none is being timed
                # nothing timed: only an opponent within reach on both axes can start one
                # (the test the loop below makes first, on the same numbers). Along x
                # first, in C: gx - x only falls as x grows (rounded too), so when the
                # opponents nearest on either side are out of reach, all are.
                ox = opponents_x(xs)
                if not ox or gx - min(ox) < -reach or gx - max(ox) > reach:
                    continue
                if not any(-reach <= gx - xs[o] <= reach and -reach <= gy - ys[o] <= reach
                           for o in opponents):
                    continue
            for o in opponents:
                dx, dy = gx - xs[o], gy - ys[o]
                pushing = False
                # hypot >= |dx|, |dy|: only a robot within reach on both axes can push
                if in_area and -reach <= dx <= reach and -reach <= dy <= reach:
                    d = math.hypot(dx, dy)
                    if 0 < d <= reach:
                        # What the attacker's wheels drive, not how fast it moves: a robot
                        # pinning the goalkeeper against its goal hardly moves.
                        v = self.world.driven(o)[0]
                        theta = thetas[o]
                        toward = v * (math.cos(theta) * dx + math.sin(theta) * dy) / d
                        pushing = toward > rule.speed
                if not pushing:
                    if o in since:
                        del since[o]
                    continue
                if not self._held(since, o, True, rule.time):
                    continue
                self._call("foul", "pushing_goalkeeper", self.team_of[o], o,
                           f"robot {o} pushed the {team} goalkeeper (robot {gk}) in "
                           "its goal area")
                self.set_piece("free_kick", team, self._goal_kick_spot(side, gy),
                               "pushing_goalkeeper")
                return True
        return False

    def _restart_distance(self, xs: Sequence[float], ys: Sequence[float]) -> bool:
        """A robot too near a restart's spot, from robot x and y by id (no robot states
        built: in play, every tick, there is nothing to judge)."""
        rule = self.rules.fouls.restart_distance
        last = self.last_restart
        since = self._near_since
        active = self.phase in _RESTART_KINDS and last is not None and last.team is not None
        if not active:
            if since:
                since.clear()  # nobody can be too near: every timer resets
            return False
        assert last is not None
        kicking = last.team
        assert kicking is not None
        # Measured to the restart's spot: the ball is at rest there until kicked.
        bx, by = last.position
        near = rule.distance - 0.01
        # Only the other team's robots (at a penalty, not its goalkeeper) can be too
        # near: the kicking team's never start a timer, so the others are judged alone,
        # in id order as ever (the first one due is called).
        ids = self._opponents[kicking]
        keeper = self._goalkeeper(_other(kicking)) if last.kind == "penalty_kick" and ids \
            else -1
        for robot_id in ids:
            close = robot_id != keeper and math.hypot(xs[robot_id] - bx,
                                                      ys[robot_id] - by) < near
            if not self._held(since, robot_id, close, rule.time):
                continue
            team = self.team_of[robot_id]
            self._call("foul", "restart_distance", team, robot_id,
                       f"robot {robot_id} ({team}) within {rule.distance:g} m of the ball "
                       f"at a {last.kind.replace('_', ' ')}")
            if last.kind == "kickoff":
                self.kickoff(kicking, "restart_distance")
            else:
                self.set_piece(last.kind, kicking, last.position, "restart_distance")
            return True
        return False

    def _holding(self, ball: Any, touching: Sequence[int]) -> bool:
        f = self.field
        rule = self.rules.fouls.holding
        if not touching or self.world.time - self._anchor_time < rule.time - 1e-9:
            return False
        br = f.ball.radius
        x0, _, x1, _ = f.bounds
        assert f.goal is not None
        at_mouth = (abs(ball.y - f.center[1]) < f.goal.width / 2 - br
                    and min(ball.x - x0, x1 - ball.x) < br + rule.gap)
        if at_mouth or in_play_area(f, ball.x, ball.y, br + rule.gap):
            return False
        teams = sorted({self.team_of[i] for i in touching})
        robot = touching[0]
        spot = free_ball_spot(f, (ball.x, ball.y))
        if len(teams) == 1:
            self._call("foul", "holding", teams[0], robot,
                       f"{teams[0]} held the ball against the wall for {rule.time:g} s")
            self.set_piece("free_kick", _other(teams[0]), spot, "holding")
        else:
            self._call("foul", "holding", None, robot,
                       f"both teams held the ball against the wall for {rule.time:g} s")
            self.free_ball(spot, "holding")
        return True

    def _half_time(self) -> None:
        self.half += 1
        self.events.append(MatchEvent(self.world.time, "half_time", score=self._score_tuple(),
                                      detail=f"half {self.half} of {self.rules.halves.count}"))
        if self.rules.halves.swap_sides:
            self.defends = {t: ("right" if s == "left" else "left")
                            for t, s in self.defends.items()}
            self._sides_changed()
        first = self._first_kickoff or TEAMS[0]
        self.kickoff(first if self.half % 2 == 1 else _other(first), "half_time")

    # -------------------------------------------------------------------- tick
    def update(self, world_events: Sequence[Event]) -> list[MatchEvent]:
        """Apply the rules after one control tick; returns the referee's new events."""
        first = len(self.events)
        if self.finished:
            return []
        world = self.world
        goal = next((e for e in world_events if e.kind == "goal"), None) if world_events \
            else None
        if goal is not None and goal.side is not None:
            scorer = self.scorer_of[goal.side]
            self.score[scorer] += 1
            self.events.append(MatchEvent(goal.time, "goal", team=scorer, side=goal.side,
                                          score=self._score_tuple()))
            conceding = next(t for t in TEAMS if t != scorer)
            self.kickoff(conceding)
        elif not (self._judging and self._judge(world_events)):
            bx, by, _, _ = world.ball_state()
            ax, ay = self._anchor
            if math.hypot(bx - ax, by - ay) > self.stuck_distance:
                self._anchor = (bx, by)
                self._anchor_time = world.time
                self.phase = "play"
            elif self._free_ball_on and world.time - self._anchor_time >= self.stuck_time:
                self.free_ball()
        if world.time >= self.duration - 1e-9:
            self.finished = True
            self.phase = "end"
            self.events.append(MatchEvent(world.time, "end", score=self._score_tuple()))
        elif self.half < self._halves and world.time >= self.half * self.half_length - 1e-9:
            self._half_time()
        return self.events[first:]
