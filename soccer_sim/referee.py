"""The referee of a match: kickoff formations, goals, free balls, the clock.

The referee owns no physics: it reads the world's state and events after each
control tick and, when the rules say so, puts the ball and the robots back
with :meth:`World.place_ball` / :meth:`World.place_robot`. Every decision is a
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
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Literal

from .field import FieldSpec
from .observation import Restart
from .world import Event, Pose, World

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


@dataclass(frozen=True, slots=True)
class MatchEvent:
    """Something the referee decided, with the match time it happened."""

    time: float  # s
    kind: str  # "kickoff", "goal", "free_ball", "end" or "controller_error"
    team: str | None = None  # goal: the scoring team; kickoff: the kicking team
    side: Side | None = None  # goal: the goal the ball went into
    score: tuple[int, int] | None = None  # goal, end: (blue, yellow) after it
    position: tuple[float, float] | None = None  # free ball: the spot (m)
    robot: int | None = None  # controller_error: the robot whose controller failed
    detail: str | None = None  # controller_error: what went wrong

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

    ``half`` = (x_low, x_high) keeps the point in a band of x (a team's half).
    """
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
    raise ValueError(f"no room on field {field.name!r} to place a robot near {want}")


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
    # the kicker, out of the centre circle.
    outside = max(circle + r + 0.01, r + 0.01)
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


class Referee:
    """Applies the rules to a :class:`World` after each control tick.

    ``teams`` maps team name to its robot ids in team order (index 0 is the
    striker/kicker, index 1 the goalkeeper); ``defends`` maps team name to the
    goal it defends. ``events`` is the match's one event log: the referee
    appends its calls to it (a new list if not given).

    :attr:`phase` is ``"kickoff"`` or ``"free_ball"`` from that restart until
    the ball has moved ``stuck_distance`` from its spot, then ``"play"``, and
    ``"end"`` once the clock has run out; :attr:`last_restart` is the latest
    restart. Controllers see both in ``observation.match``.
    """

    def __init__(self, world: World, teams: Mapping[str, Sequence[int]],
                 defends: Mapping[str, Side], *, duration: float, stuck_time: float = 10.0,
                 stuck_distance: float = 0.05, events: list[MatchEvent] | None = None) -> None:
        if world.field.goal is None:
            raise ValueError(f"field {world.field.name!r} has no goals: no match possible")
        self.world = world
        self.field = world.field
        self.teams = {team: list(ids) for team, ids in teams.items()}
        self.team_of = {i: team for team, ids in self.teams.items() for i in ids}
        self.defends = dict(defends)
        self.scorer_of: dict[Side, str] = {side: next(t for t in TEAMS if defends[t] != side)
                                           for side in ("left", "right")}
        self.duration = duration  # s
        self.stuck_time = stuck_time  # s
        self.stuck_distance = stuck_distance  # m
        self.score = {"blue": 0, "yellow": 0}
        self.events: list[MatchEvent] = [] if events is None else events
        self.finished = False
        self.restarts = 0  # kickoffs and free balls so far
        self.phase = "play"
        self.last_restart: Restart | None = None
        self._anchor = (0.0, 0.0)
        self._anchor_time = 0.0

    # ---------------------------------------------------------------- restarts
    def _score_tuple(self) -> tuple[int, int]:
        return (self.score["blue"], self.score["yellow"])

    def kickoff(self, team: str) -> None:
        """Put every robot in kickoff formation and the ball on the centre spot."""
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
        self._restart(placed, ball, MatchEvent(world.time, "kickoff", team=team))

    def free_ball(self) -> None:
        """Restart from the free-ball spot of the ball's quarter."""
        world = self.world
        f = self.field
        bx, by = world.ball_state().position
        spot = free_ball_spot(f, (bx, by))
        r = f.robot.radius
        gap = 2.5 * f.robot.size + f.ball.radius  # 0.21 m on VSS, as its rules
        ball_gap = r + f.ball.radius + 0.005
        current = {i: (s.x, s.y, s.theta) for i in world.robot_ids
                   for s in (world.robot_state(i),)}
        new: dict[int, Pose] = {}
        # One robot per team (the nearest, not the goalkeeper when there is another)
        # faces the ball from its own side.
        for team, ids in self.teams.items():
            field_ids = [i for k, i in enumerate(ids) if k != 1] or list(ids)
            near = min(field_ids, key=lambda i: (math.hypot(current[i][0] - spot[0],
                                                            current[i][1] - spot[1]), i))
            own = -1.0 if self.defends[team] == "left" else 1.0
            x, y = spot[0] + own * gap, spot[1]
            new[near] = (x, y, 0.0 if own < 0 else math.pi)
        placed = [(p[0], p[1]) for p in new.values()]
        for i in sorted(current):
            if i in new:
                continue
            x, y, theta = current[i]
            too_close = math.hypot(x - spot[0], y - spot[1]) < gap
            overlaps = any(math.hypot(x - px, y - py) < clearance(f) for px, py in placed)
            if too_close or overlaps or not in_play_area(f, x, y, r):
                # Move it straight away from the spot until it is clear.
                dx, dy = x - spot[0], y - spot[1]
                d = math.hypot(dx, dy) or 1.0
                want = (spot[0] + dx / d * (gap + r), spot[1] + dy / d * (gap + r))
                x, y = _free_spot(f, want, placed, spot, max(ball_gap, gap))
            new[i] = (x, y, theta)
            placed.append((x, y))
        self._restart(new, spot, MatchEvent(world.time, "free_ball", position=spot))

    def _restart(self, poses: dict[int, Pose], ball: tuple[float, float],
                 event: MatchEvent) -> None:
        """Put robots and the ball in place (by robot id, in order) and log the restart."""
        for robot_id in sorted(poses):
            self.world.place_robot(robot_id, poses[robot_id])
        self.world.place_ball(ball)
        self._reset_stuck(ball)
        self.restarts += 1
        self.phase = event.kind
        self.last_restart = Restart(event.kind, event.time, (float(ball[0]), float(ball[1])),
                                    event.team)
        self.events.append(event)

    def _reset_stuck(self, ball: tuple[float, float]) -> None:
        self._anchor = ball
        self._anchor_time = self.world.time

    # -------------------------------------------------------------------- tick
    def update(self, world_events: Sequence[Event]) -> list[MatchEvent]:
        """Apply the rules after one control tick; returns the referee's new events."""
        first = len(self.events)
        if self.finished:
            return []
        world = self.world
        goal = next((e for e in world_events if e.kind == "goal"), None)
        if goal is not None and goal.side is not None:
            scorer = self.scorer_of[goal.side]
            self.score[scorer] += 1
            self.events.append(MatchEvent(goal.time, "goal", team=scorer, side=goal.side,
                                          score=self._score_tuple()))
            conceding = next(t for t in TEAMS if t != scorer)
            self.kickoff(conceding)
        else:
            ball = world.ball_state()
            ax, ay = self._anchor
            if math.hypot(ball.x - ax, ball.y - ay) > self.stuck_distance:
                self._anchor = (ball.x, ball.y)
                self._anchor_time = world.time
                self.phase = "play"
            elif world.time - self._anchor_time >= self.stuck_time:
                self.free_ball()
        if world.time >= self.duration - 1e-9:
            self.finished = True
            self.phase = "end"
            self.events.append(MatchEvent(world.time, "end", score=self._score_tuple()))
        return self.events[first:]
